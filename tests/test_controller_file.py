"""The controller file (issue 23): what ``export_controller`` and ``frsmc export`` write is
what the vehicle's runtime reads, checked here against independent readings of its header
(``struct``) and its checksum (``zlib.crc32``); a damaged file or another version is refused,
naming what is wrong. The bit-for-bit replay of the whole manoeuvre through the C ABI is
``crates/frsmc-law-ffi/tests/replay.rs``."""

from __future__ import annotations

import dataclasses
import struct
import zlib
from pathlib import Path

import frsmc.vehicles as v
import pytest
from frsmc import cli
from frsmc.errors import ConfigError
from frsmc.vehicles.controller_file import read_controller

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.fixture(scope="module")
def autopilot() -> v.VehicleScenario:
    return v.design_autopilot()


@pytest.fixture()
def exported(autopilot: v.VehicleScenario, tmp_path: Path) -> Path:
    return autopilot.export_controller(tmp_path / "autopilot.frsmc")


def test_the_file_is_read_back_as_designed(autopilot: v.VehicleScenario, exported: Path) -> None:
    info = read_controller(exported)
    assert info["version"] == 3
    assert info["guidance"] is None
    assert info["sample_time"] == 0.02
    assert [c["input"] for c in info["channels"]] == [0, 1]
    # heading on (v, r, psi), depth on (q, theta, z): the vehicle's state indices
    names = autopilot.vehicle.state_names
    assert [names[i] for i in info["channels"][0]["states"]] == ["v", "r", "psi"]
    assert [names[i] for i in info["channels"][1]["states"]] == ["q", "theta", "z"]
    trim = autopilot.trim
    for ch in info["channels"]:
        assert ch["x_trim"] == [float(trim.state[i]) for i in ch["states"]]
        assert ch["u_trim"] == float(trim.command[ch["input"]])
        # noise-free and unscheduled: the law reads its three states
        assert (ch["estimator"], ch["measurements"], ch["schedule_speeds"]) == (None, 3, None)


def test_header_and_checksum_by_independent_readers(exported: Path) -> None:
    data = exported.read_bytes()
    magic, version, length = struct.unpack_from("<8sII", data)
    assert magic == b"FRSMCLAW" and version == 3
    assert len(data) == 16 + length + 4
    (stored,) = struct.unpack_from("<I", data, 16 + length)
    assert stored == zlib.crc32(data[: 16 + length])
    (sample_time, states_per_channel, channels) = struct.unpack_from("<dII", data, 16)
    assert (sample_time, states_per_channel, channels) == (0.02, 3, 2)


def _with_crc(data: bytes) -> bytes:
    body = data[:-4]
    return body + struct.pack("<I", zlib.crc32(body))


def test_damaged_files_are_refused_naming_what_is_wrong(exported: Path, tmp_path: Path) -> None:
    data = exported.read_bytes()
    bad = tmp_path / "bad.frsmc"
    flipped = bytearray(data)
    flipped[200] ^= 0x04
    bad.write_bytes(bytes(flipped))
    with pytest.raises(ConfigError, match="corrupted: its checksum is"):
        read_controller(bad)
    for version in (1, 2, 4):
        other = bytearray(data)
        other[8:12] = struct.pack("<I", version)
        bad.write_bytes(_with_crc(bytes(other)))
        with pytest.raises(
            ConfigError, match=f"format version {version}; this runtime reads version 3"
        ):
            read_controller(bad)
    bad.write_bytes(data[: len(data) // 2])
    with pytest.raises(ConfigError, match="truncated"):
        read_controller(bad)
    bad.write_bytes(b"not a controller file at all")
    with pytest.raises(ConfigError, match="does not start with FRSMCLAW"):
        read_controller(bad)


def test_a_continuous_law_is_not_exported(autopilot: v.VehicleScenario, tmp_path: Path) -> None:
    continuous = autopilot.replace(
        channels=[dataclasses.replace(c, sampled=False) for c in autopilot.channels]
    )
    with pytest.raises(
        ConfigError, match="must be true: the controller file carries a sampled law"
    ) as e:
        continuous.export_controller(tmp_path / "c.frsmc")
    assert e.value.field == "channels[0].sampled"
    assert not (tmp_path / "c.frsmc").exists()


def test_a_held_law_is_not_exported(autopilot: v.VehicleScenario, tmp_path: Path) -> None:
    # its integral runs with the plant between the samples, which the runtime does not see
    held = autopilot.replace(
        channels=[dataclasses.replace(c, discretization="held") for c in autopilot.channels]
    )
    with pytest.raises(ConfigError, match='must be "digital"') as e:
        held.export_controller(tmp_path / "c.frsmc")
    assert e.value.field == "channels[0].discretization"
    assert not (tmp_path / "c.frsmc").exists()


def test_a_scheduled_law_is_exported_with_its_grid(tmp_path: Path) -> None:
    scheduled = v.design_autopilot(schedule="speed")
    info = read_controller(scheduled.export_controller(tmp_path / "s.frsmc"))
    for ch in info["channels"]:
        assert ch["schedule_speeds"] is not None and len(ch["schedule_speeds"]) > 1
        assert ch["schedule_speeds"] == sorted(ch["schedule_speeds"])
        assert ch["estimator"] is None


def test_a_channel_with_an_estimator_is_exported_with_its_instruments(
    autopilot: v.VehicleScenario, tmp_path: Path
) -> None:
    filtered = autopilot.replace(
        channels=[
            dataclasses.replace(c, sensors=v.REMUS100_SENSORS, estimator="kalman")
            for c in autopilot.channels
        ]
    )
    info = read_controller(filtered.export_controller(tmp_path / "e.frsmc"))
    # heading: compass, gyro, DVL; depth: its instruments of (q, theta, z)
    for ch in info["channels"]:
        assert ch["estimator"] == "kalman"
        assert ch["measurements"] >= 2


def test_an_existing_file_is_kept_without_force(
    autopilot: v.VehicleScenario, exported: Path
) -> None:
    before = exported.read_bytes()
    exported.write_bytes(b"mine")
    with pytest.raises(ConfigError, match="already exists") as e:
        autopilot.export_controller(exported)
    assert e.value.field == "out"
    autopilot.export_controller(exported, force=True)
    assert exported.read_bytes() == before


def test_frsmc_export_writes_the_designed_autopilot(
    exported: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # the scenario file is documented as what design_autopilot() builds: the same file
    out = tmp_path / "from_file.frsmc"
    assert (
        cli.main(["export", str(EXAMPLES / "remus100_reference_manoeuvre.toml"), "-o", str(out)])
        == 0
    )
    assert "2 channels (heading, depth), T = 0.02 s" in capsys.readouterr().out
    assert out.read_bytes() == exported.read_bytes()
    assert (
        cli.main(["export", str(EXAMPLES / "paper_steering.toml"), "-o", str(out), "--force"]) == 2
    )
    assert "vehicle scenario" in capsys.readouterr().err


def test_a_mission_is_exported_with_its_guidance(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # frsmc export of a mission scenario: its autopilot and its waypoint guidance, checked
    # against the scenario file as tomllib reads it
    import tomllib

    src = EXAMPLES / "remus100_lawnmower.toml"
    out = tmp_path / "mission.frsmc"
    assert cli.main(["export", str(src), "-o", str(out)]) == 0
    capsys.readouterr()
    info = read_controller(out)
    g = info["guidance"]
    assert g is not None
    spec = tomllib.loads(src.read_text())
    assert (g["heading_channel"], g["depth_channel"]) == (0, 1)
    assert g["lookahead"] == spec["guidance"]["lookahead"]
    rpm = spec["mission"]["rpm"]
    assert g["waypoints"] == [[w["north"], w["east"], w["depth"], rpm] for w in spec["waypoints"]]


@pytest.fixture(scope="module")
def envelope() -> v.VehicleScenario:
    return v.design_autopilot(depth=v.ENVELOPE_DEPTH_DESIGN)


def test_the_envelope_design_is_exported_at_four_states(
    envelope: v.VehicleScenario, tmp_path: Path
) -> None:
    # the depth channel on the diving block with heave (w, q, theta, z); the heading channel
    # beside it padded to four states as the core runs it (the surge u, a zero coefficient)
    path = envelope.export_controller(tmp_path / "envelope.frsmc")
    info = read_controller(path)
    assert info["states_per_channel"] == 4
    names = envelope.vehicle.state_names
    assert [names[i] for i in info["channels"][1]["states"]] == ["w", "q", "theta", "z"]
    heading = [names[i] for i in info["channels"][0]["states"]]
    assert heading[:3] == ["v", "r", "psi"] and len(heading) == 4
    assert [c["measurements"] for c in info["channels"]] == [4, 4]
    trim = envelope.trim
    for ch in info["channels"]:
        assert ch["x_trim"] == [float(trim.state[i]) for i in ch["states"]]
    # the payload's size field, read independently
    data = path.read_bytes()
    assert struct.unpack_from("<dII", data, 16) == (0.02, 4, 2)
    # the padded coefficient is zero in the file: the heading channel's g, after its input,
    # 4 states, 4 trims and the trim command
    g = struct.unpack_from("<4d", data, 16 + 16 + 4 + 16 + 32 + 8)
    assert g[3] == 0.0 and all(x != 0.0 for x in g[1:3])
    # a 3-state file says 3
    plain = read_controller(v.design_autopilot().export_controller(tmp_path / "p.frsmc"))
    assert plain["states_per_channel"] == 3


def test_a_file_of_another_channel_size_is_refused_naming_the_sizes(
    exported: Path, tmp_path: Path
) -> None:
    other = bytearray(exported.read_bytes())
    other[24:28] = struct.pack("<I", 5)
    bad = tmp_path / "five.frsmc"
    bad.write_bytes(_with_crc(bytes(other)))
    with pytest.raises(
        ConfigError, match="measure 5 states; this runtime reads channels of 3 to 4"
    ):
        read_controller(bad)


def test_the_envelope_design_replays_bit_for_bit(
    envelope: v.VehicleScenario, tmp_path: Path
) -> None:
    import frsmc
    from frsmc import sil

    scenario = envelope.replace(record_every=1).with_overrides({"t_final": 10.0})
    controller = scenario.export_controller(tmp_path / "envelope.frsmc")
    scenario.write_run(frsmc.simulate(scenario), tmp_path / "run")
    out = sil.replay(controller, tmp_path / "run")
    assert out.identical
    assert [c.samples for c in out.channels.values()] == [501, 501]
