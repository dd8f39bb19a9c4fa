"""The replay of a recorded run through a controller file (issue 23; ``frsmc.sil.replay``,
``frsmc replay``; the runtime stepped is the law crate's, through ``_frsmc.replay_controller``):
``frsmc run`` of a short reference manoeuvre of the Kalman autopilot on the REMUS 100's
sensors (seed 7), ``frsmc export``, ``frsmc replay``: every command bit-identical. The
comparison can fail: a recorded command or reading changed by one ulp in the NPZ is caught at
its sample. A run recorded with ``record_every != 1``, or without the readings a filtered
channel reads, is refused naming the field."""

from __future__ import annotations

from pathlib import Path

import frsmc
import frsmc.vehicles as v
import numpy as np
import pytest
from frsmc import cli, sil
from frsmc.errors import ConfigError

T_FINAL = 10.0


def _kalman(**overrides: object) -> v.VehicleScenario:
    return v.design_autopilot(
        sensors=v.REMUS100_SENSORS, estimator="kalman", seed=7, **overrides
    ).with_overrides({"t_final": T_FINAL})


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """A scenario file of the Kalman autopilot, run and exported by the command line: the
    controller file and the run folder."""
    root = tmp_path_factory.mktemp("replay")
    scenario = root / "kalman.toml"
    scenario.write_text(_kalman().to_toml())
    run = root / "run"
    assert cli.main(["run", str(scenario), "--out", str(run), "--quiet"]) == 0
    controller = root / "kalman.frsmc"
    assert cli.main(["export", str(scenario), "-o", str(controller)]) == 0
    return controller, run


def _tampered(run: Path, dest: Path, key: str, index: tuple[int, ...]) -> Path:
    """A copy of the run folder whose NPZ array ``key`` has its entry ``index`` one ulp up."""
    dest.mkdir()
    (dest / "scenario.toml").write_bytes((run / "scenario.toml").read_bytes())
    with np.load(run / "timeseries.npz") as npz:
        arrays = {k: npz[k] for k in npz.files}
    a = arrays[key].copy()
    a[index] = np.nextafter(a[index], np.inf)
    arrays[key] = a
    np.savez(dest / "timeseries.npz", **arrays)
    return dest


def test_frsmc_replay_of_the_kalman_autopilot_is_bit_identical(
    recorded: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    controller, run = recorded
    capsys.readouterr()
    assert cli.main(["replay", str(controller), str(run)]) == 0
    out = capsys.readouterr().out
    samples = round(T_FINAL / 0.02) + 1
    for name in ("heading", "depth"):
        assert f"{name}: {samples} samples, every command bit-identical" in out, out
    assert "equals the recorded commands: yes, bit for bit" in out
    r = sil.replay(controller, run)
    assert r.identical and r.sample_time == 0.02
    assert {n: c.samples for n, c in r.channels.items()} == {"heading": samples, "depth": samples}
    assert all(c.max_difference == 0.0 and c.first_difference is None for c in r.channels.values())
    # both channels filter their instruments (what this test is about)
    summary = frsmc._frsmc.read_controller(controller.read_bytes())
    assert [c["estimator"] for c in summary["channels"]] == ["kalman", "kalman"]


def test_a_tampered_command_is_caught_at_its_sample(
    recorded: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    controller, run = recorded
    with np.load(run / "timeseries.npz") as npz:
        t = npz["t"]
        sps = round(0.02 / (t[1] - t[0]))
        u = npz["depth.u"][100 * sps]
    bad = _tampered(run, tmp_path / "bad", "depth.u", (100 * sps,))
    r = sil.replay(controller, bad)
    assert not r.identical
    assert r.channels["heading"].identical
    depth = r.channels["depth"]
    assert depth.first_difference == 100
    assert depth.max_difference == np.nextafter(u, np.inf) - u
    capsys.readouterr()
    assert cli.main(["replay", str(controller), str(bad)]) == 1
    out = capsys.readouterr().out
    assert "depth: 501 samples, differs from sample 100 (t = 2 s)" in out, out
    assert "equals the recorded commands: no" in out


def test_a_tampered_reading_is_caught(recorded: tuple[Path, Path], tmp_path: Path) -> None:
    controller, run = recorded
    with np.load(run / "timeseries.npz") as npz:
        measured = npz["heading.measured"]
        sps = round(0.02 / (npz["t"][1] - npz["t"][0]))
    # the compass's first reading that arrived after 2 s
    row = 2
    k = next(i for i in range(100 * sps, measured.shape[1]) if measured[row, i])
    bad = _tampered(run, tmp_path / "bad", "heading.measurements", (row, k))
    r = sil.replay(controller, bad)
    assert r.channels["depth"].identical
    first = r.channels["heading"].first_difference
    assert first is not None and first >= k // sps, (first, k)


def test_the_replay_of_a_result_equals_the_replay_of_its_files(
    recorded: tuple[Path, Path],
) -> None:
    controller, _ = recorded
    result = frsmc.simulate(_kalman())
    r = sil.replay(controller.read_bytes(), result)
    assert r.identical


def test_a_run_recorded_every_other_step_is_refused_naming_the_field(
    recorded: tuple[Path, Path], tmp_path: Path
) -> None:
    controller, _ = recorded
    scenario = tmp_path / "every2.toml"
    scenario.write_text(_kalman(record_every=2).to_toml())
    run = tmp_path / "run"
    assert cli.main(["run", str(scenario), "--out", str(run), "--quiet"]) == 0
    with pytest.raises(ConfigError, match="record_every") as info:
        sil.replay(controller, run)
    assert info.value.field == "simulation.record_every"
    assert "got 2" in str(info.value)
    result = frsmc.simulate(_kalman(record_every=2))
    with pytest.raises(ConfigError, match="got 2") as info:
        sil.replay(controller, result)
    assert info.value.field == "record_every"


def test_a_run_without_the_readings_is_refused_naming_the_field(
    recorded: tuple[Path, Path],
) -> None:
    controller, _ = recorded
    # the noise-free autopilot records no readings; the Kalman controller filters them
    plain = frsmc.simulate(v.design_autopilot().with_overrides({"t_final": 1.0}))
    with pytest.raises(ConfigError, match=r"heading\.measurements: ") as info:
        sil.replay(controller, plain)
    assert info.value.field == "heading.measurements"


def test_a_folder_that_is_not_a_run_is_refused(recorded: tuple[Path, Path], tmp_path: Path) -> None:
    controller, _ = recorded
    with pytest.raises(ConfigError, match="timeseries.npz") as info:
        sil.replay(controller, tmp_path)
    assert info.value.field == "run"
    with pytest.raises(ConfigError, match="run: must be"):
        sil.replay(controller, 3)
