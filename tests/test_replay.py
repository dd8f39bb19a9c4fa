"""The replay of a recorded run through a controller file (issue 23; ``frsmc.sil.replay``,
``frsmc replay``; the runtime stepped is the law crate's, through ``_frsmc.replay_controller``).

The Kalman autopilot on the REMUS 100's sensors (seed 7), plain and scheduled on the speed,
run for 10 s and written as ``frsmc run`` writes a run (``write_run``: a scenario file cannot
carry instruments yet, so the command line cannot run it), exported, and replayed by
``frsmc replay``: every command bit-identical. The noise-free reference manoeuvre goes the
whole command-line way: ``frsmc run``, ``frsmc export``, ``frsmc replay``. The comparison can
fail: a recorded command or reading one ulp off in the NPZ is caught at its sample. A run not
recorded at every step, or without the readings a filtered channel reads, is refused naming
the field."""

from __future__ import annotations

from pathlib import Path

import frsmc
import frsmc.vehicles as v
import numpy as np
import pytest
from frsmc import cli, sil
from frsmc.errors import ConfigError

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
T_FINAL = 10.0
SAMPLES = round(T_FINAL / 0.02) + 1


def _kalman(**overrides: object) -> v.VehicleScenario:
    # recorded at every integration step (design_autopilot records at the samples, every 2nd)
    kw: dict[str, object] = {"record_every": 1, **overrides}
    return v.design_autopilot(
        sensors=v.REMUS100_SENSORS, estimator="kalman", seed=7, **kw
    ).with_overrides({"t_final": T_FINAL})


def _written(scenario: v.VehicleScenario, root: Path) -> tuple[Path, Path]:
    """The scenario's controller file and its run's folder, as ``frsmc export`` and ``frsmc
    run`` write them."""
    root.mkdir(parents=True, exist_ok=True)
    controller = scenario.export_controller(root / "autopilot.frsmc")
    run = root / "run"
    scenario.write_run(frsmc.simulate(scenario), run)
    return controller, run


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    return _written(_kalman(), tmp_path_factory.mktemp("replay"))


def _tampered(
    run: Path, dest: Path, key: str, index: tuple[int, ...], by: float | None = None
) -> Path:
    """A copy of the run folder whose NPZ array ``key`` has its entry ``index`` one ulp up
    (or ``by`` up)."""
    dest.mkdir()
    (dest / "metrics.json").write_bytes((run / "metrics.json").read_bytes())
    with np.load(run / "timeseries.npz") as npz:
        arrays = {k: npz[k] for k in npz.files}
    a = arrays[key].copy()
    a[index] = np.nextafter(a[index], np.inf) if by is None else a[index] + by
    arrays[key] = a
    np.savez(dest / "timeseries.npz", **arrays)
    return dest


def _steps_per_sample(run: Path) -> int:
    with np.load(run / "timeseries.npz") as npz:
        return round(0.02 / (npz["t"][1] - npz["t"][0]))


def test_frsmc_replay_of_the_kalman_autopilot_is_bit_identical(
    recorded: tuple[Path, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    controller, run = recorded
    # both channels filter their instruments (what this test is about)
    summary = frsmc._frsmc.read_controller(controller.read_bytes())
    assert [c["estimator"] for c in summary["channels"]] == ["kalman", "kalman"]
    capsys.readouterr()
    assert cli.main(["replay", str(controller), str(run)]) == 0
    out = capsys.readouterr().out
    for name in ("heading", "depth"):
        assert f"{name}: {SAMPLES} samples, every command bit-identical" in out, out
    assert "equals the recorded commands: yes, bit for bit" in out
    r = sil.replay(controller, run)
    assert r.identical and r.sample_time == 0.02
    assert {n: c.samples for n, c in r.channels.items()} == {"heading": SAMPLES, "depth": SAMPLES}
    assert all(c.max_difference == 0.0 and c.first_difference is None for c in r.channels.values())


def test_the_replay_of_the_scheduled_kalman_autopilot_is_bit_identical(tmp_path: Path) -> None:
    controller, run = _written(_kalman(schedule="speed"), tmp_path)
    summary = frsmc._frsmc.read_controller(controller.read_bytes())
    assert all(c["schedule_speeds"] for c in summary["channels"])
    assert sil.replay(controller, run).identical


def test_the_command_line_way_with_the_reference_manoeuvre_is_bit_identical(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = (EXAMPLES / "remus100_reference_manoeuvre.toml").read_text()
    text = text.replace("t_final = 200.0", "t_final = 4.0", 1)
    assert "record_every = 2 " in text
    scenario = tmp_path / "short.toml"
    scenario.write_text(text.replace("record_every = 2 ", "record_every = 1 ", 1))
    run, controller = tmp_path / "run", tmp_path / "short.frsmc"
    assert cli.main(["run", str(scenario), "--out", str(run), "--quiet"]) == 0
    assert cli.main(["export", str(scenario), "-o", str(controller)]) == 0
    capsys.readouterr()
    assert cli.main(["replay", str(controller), str(run)]) == 0
    out = capsys.readouterr().out
    assert "heading: 201 samples, every command bit-identical" in out, out
    assert "depth: 201 samples, every command bit-identical" in out, out


def test_a_tampered_command_is_caught_at_its_sample(
    recorded: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    controller, run = recorded
    sps = _steps_per_sample(run)
    with np.load(run / "timeseries.npz") as npz:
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
    assert f"depth: {SAMPLES} samples, differs from sample 100 (t = 2 s)" in out, out
    assert "equals the recorded commands: no" in out


def test_a_tampered_reading_is_caught_at_its_sample(
    recorded: tuple[Path, Path], tmp_path: Path
) -> None:
    controller, run = recorded
    sps = _steps_per_sample(run)
    with np.load(run / "timeseries.npz") as npz:
        measured = npz["heading.measured"]
    # the heading channel's first instrument's first reading from sample 100 on, 1e-6 up
    # (an ulp of one reading can round away in the filter's update)
    k = next(i for i in range(100 * sps, measured.shape[1], sps) if measured[0, i])
    bad = _tampered(run, tmp_path / "bad", "heading.measurements", (0, k), by=1e-6)
    r = sil.replay(controller, bad)
    assert r.channels["depth"].identical
    assert r.channels["heading"].first_difference == k // sps


def test_the_replay_of_a_result_equals_the_replay_of_its_files(
    recorded: tuple[Path, Path],
) -> None:
    controller, _ = recorded
    assert sil.replay(controller.read_bytes(), frsmc.simulate(_kalman())).identical


def test_a_run_recorded_at_the_samples_only_is_refused_naming_the_field(
    recorded: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    controller, _ = recorded
    every2 = _kalman(record_every=2)
    run = tmp_path / "run"
    result = frsmc.simulate(every2)
    every2.write_run(result, run)
    for recorded_run in (run, result):
        with pytest.raises(ConfigError, match=r"record_every = 2\)") as info:
            sil.replay(controller, recorded_run)
        assert info.value.field == "record_every"
    capsys.readouterr()
    assert cli.main(["replay", str(controller), str(run)]) == 2
    assert "record_every" in capsys.readouterr().err


def test_a_run_without_the_readings_is_refused_naming_the_field(
    recorded: tuple[Path, Path],
) -> None:
    controller, _ = recorded
    # the noise-free autopilot records no readings; the Kalman controller filters them
    plain = frsmc.simulate(v.design_autopilot(record_every=1).with_overrides({"t_final": 1.0}))
    with pytest.raises(ConfigError, match=r"heading\.measurements: ") as info:
        sil.replay(controller, plain)
    assert info.value.field == "heading.measurements"


def test_what_is_not_a_run_or_a_controller_is_refused(
    recorded: tuple[Path, Path], tmp_path: Path
) -> None:
    controller, run = recorded
    with pytest.raises(ConfigError, match="timeseries.npz") as info:
        sil.replay(controller, tmp_path)
    assert info.value.field == "run"
    with pytest.raises(ConfigError, match="run: must be"):
        sil.replay(controller, 3)
    with pytest.raises(ConfigError, match="checksum"):
        data = bytearray(controller.read_bytes())
        data[20] ^= 1
        sil.replay(bytes(data), run)
