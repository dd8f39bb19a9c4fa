"""What a scenario file may hold before it is parsed or flown (issue 25): bounded size and
dotted keys, TOML's 64-bit integers, a byte-order mark, and an explicit ``[trim]`` that
must be an equilibrium."""

from __future__ import annotations

import resource
import time
from pathlib import Path

import frsmc
import numpy as np
import pytest
from frsmc.scenario_file import (
    MAX_FILE_BYTES,
    MAX_KEY_PARTS,
    dumps_scenario,
    load_scenario,
    loads_scenario,
)
from frsmc.vehicles.scenario_file import TRIM_RESIDUAL_MAX

ROOT = Path(__file__).resolve().parents[1]
STEERING = (ROOT / "examples" / "paper_steering.toml").read_text(encoding="utf-8")
VEHICLE = (ROOT / "examples" / "remus100_reference_manoeuvre.toml").read_text(encoding="utf-8")


def _error(text: str) -> frsmc.ConfigError:
    with pytest.raises(frsmc.ConfigError) as info:
        loads_scenario(text, source="f.toml")
    return info.value


# ---------------------------------------------------------------- item 12: before parsing


@pytest.mark.parametrize("parts", [MAX_KEY_PARTS + 1, 20_000])
def test_a_long_dotted_key_is_refused_before_the_parser_sees_it(parts) -> None:
    key = ".".join(f"k{i}" for i in range(parts))
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    t0 = time.perf_counter()
    exc = _error(f"# a key too long\n{key} = 1\n" + STEERING)
    assert time.perf_counter() - t0 < 1.0
    # 20 000 parts took 2.3 GB in tomllib; the check itself needs next to nothing
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 100_000  # kB
    assert exc.field == "file"
    assert f"more than {MAX_KEY_PARTS} parts" in str(exc) and "f.toml: line 2:" in str(exc)


def test_dotted_keys_of_the_schemas_depth_still_read() -> None:
    # a dotted key within the limit is parsed (and then named by the schema check)
    key = ".".join(f"k{i}" for i in range(MAX_KEY_PARTS))
    text = STEERING.replace("t_final = 60.0", f"t_final = 60.0\n{key} = 1")
    assert str(_error(text)).startswith("simulation.k0: unknown")
    table = "[simulation]\ndt = 0.001\nt_final = 60.0\n"
    assert table in STEERING
    dotted = "simulation.dt = 0.001\nsimulation.t_final = 7.0\n" + STEERING.replace(table, "")
    assert loads_scenario(dotted).t_final == 7.0


def test_a_file_beyond_the_size_limit_is_refused_before_it_is_read(tmp_path) -> None:
    path = tmp_path / "big.toml"
    path.write_text(STEERING + "#" * MAX_FILE_BYTES, encoding="utf-8")
    with pytest.raises(frsmc.ConfigError, match="at most") as info:
        load_scenario(path)
    assert info.value.field == "file"


# ---------------------------------------------------------------- item 17: the file part


@pytest.mark.parametrize(
    ("text", "key"),
    [
        (STEERING.replace("t_final = 60.0", "t_final = " + "9" * 300), "simulation.t_final"),
        (
            VEHICLE.replace("record_every = 2", f"record_every = {2**128 - 1}"),
            "simulation.record_every",
        ),
        (VEHICLE.replace("rpm = 1525.0  ", f"rpm = {2**64}  ", 1), "trim.rpm"),
    ],
)
def test_an_integer_beyond_64_bits_names_its_key(text, key) -> None:
    exc = _error(text)
    assert exc.field == key
    msg = str(exc)
    assert msg.startswith(f"{key}: an integer of ") and "64-bit" in msg
    assert len(msg) < 200  # not the 300 digits back


def test_a_byte_order_mark_is_read_as_the_editor_meant(tmp_path) -> None:
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + STEERING.encode("utf-8"))
    assert dumps_scenario(load_scenario(path)) == dumps_scenario(loads_scenario(STEERING))


# ---------------------------------------------------------------- item 15: explicit trims


def _explicit_trim(state: np.ndarray, command: np.ndarray) -> str:
    head, rest = VEHICLE.split("[trim]", 1)
    _, tail = rest.split("[simulation]", 1)
    trim = f"state = {list(map(float, state))}\ncommand = {list(map(float, command))}\n"
    return f"{head}[trim]\n{trim}\n[simulation]{tail}"


def test_an_explicit_trim_that_is_an_equilibrium_is_used() -> None:
    import frsmc.vehicles as fv

    found = fv.Remus100().trim(rpm=1525.0)
    s = loads_scenario(_explicit_trim(np.asarray(found.state), np.asarray(found.command)))
    assert s.trim.residual <= TRIM_RESIDUAL_MAX


def test_an_explicit_trim_that_is_not_an_equilibrium_is_refused() -> None:
    import frsmc.vehicles as fv

    found = fv.Remus100().trim(rpm=1525.0)
    command = np.asarray(found.command, dtype=float).copy()
    command[0] += 0.1  # 0.1 rad of rudder more: the vehicle turns, it is no trim
    exc = _error(_explicit_trim(np.asarray(found.state), command))
    assert exc.field == "trim.command"
    assert "trim.state, trim.command: not an equilibrium" in str(exc)
    assert f"{TRIM_RESIDUAL_MAX:g}" in str(exc)


def test_a_written_trim_found_in_the_current_reads_back() -> None:
    import frsmc.vehicles as fv

    s = loads_scenario(VEHICLE)
    trim = fv.trim_in_current(s.vehicle, 1.2)  # no search from the file's keys finds it
    again = loads_scenario(frsmc.scenario_file.dumps_scenario(s.replace(trim=trim)))
    np.testing.assert_array_equal(again.trim.state, trim.state)
    assert again.trim.residual <= TRIM_RESIDUAL_MAX
