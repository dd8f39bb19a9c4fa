"""Issue 24, the vehicle runs of a mission: the run ends with the mission (completed, or a leg
not acquired), from Python and from ``frsmc run``; the run checks of a guided channel (no
false "outside the settling band", a pinned fin still reported); the legs' propeller commands;
the baseline autopilot flying the lawnmower; the DVL-fed ALOS."""

from __future__ import annotations

import math
import warnings
from functools import cache
from pathlib import Path

import frsmc
import numpy as np
import pytest
from frsmc import cli, vehicles
from frsmc.guidance import (
    ALOS,
    ILOS,
    LOS,
    Mission,
    Waypoints,
    baseline_mission,
    dumps_mission,
    lawnmower,
    mission_from_dict,
)
from frsmc.vehicles.run_checks import channel_problems

ROOT = Path(__file__).resolve().parent.parent
LAWN = lawnmower(leg_length=200.0, spacing=50.0, legs=4, depth=20.0)
CROSS_CURRENT = {"current_speed": 0.5, "current_direction": math.pi / 2}


def _quiet(scenario: object) -> vehicles.VehicleResult:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        return frsmc.simulate(scenario)  # type: ignore[arg-type]


@cache
def lawn(law: str = "alos", stop: bool = True, autopilot: str = "frsmc") -> vehicles.VehicleResult:
    guidance = {"alos": ALOS(), "los": LOS(), "ilos": ILOS(), "dvl": ALOS(crab="dvl")}[law]
    m = Mission(LAWN, guidance=guidance, t_final=520.0, metrics_from=80.0,
                stop_at_completion=stop, **CROSS_CURRENT)  # fmt: skip
    s = vehicles.design_autopilot(manoeuvre=m) if autopilot == "frsmc" else baseline_mission(m)
    return _quiet(s)


def _unacquired(**kw: object) -> Mission:
    # A current faster than the vehicle, across the leg and away from it: never acquired.
    far = Waypoints([(0.0, 30.0, 5.0), (400.0, 30.0, 5.0)])
    return Mission(far, current_speed=3.0, current_direction=-math.pi / 2, t_final=60.0,
                   acquire_time=30.0, acquire_band=2.0, **kw)  # type: ignore[arg-type]  # fmt: skip


def _off_the_leg(m: Mission) -> object:
    s = vehicles.design_autopilot(manoeuvre=m)
    return s.replace(x0=np.where(np.arange(len(s.x0)) == 1, 0.0, s.x0))  # 30 m off the leg


# ---------------------------------------------------------------- the run ends with the mission


def test_a_completed_mission_ends_the_run_at_its_time() -> None:
    r = lawn()
    g = r.guidance
    assert g is not None and g.status == "completed"
    # The run stops at the completion, well before t_final = 520 s: every array ends there.
    assert g.status_time < 500.0
    assert r.t[-1] <= g.status_time < r.t[-1] + 2 * r.scenario.dt * r.scenario.record_every
    assert r.steps == round(g.status_time / r.scenario.dt)
    n = len(r.t)
    assert r.x.shape[1] == r.u.shape[1] == len(g.cross) == len(g.rpm) == n
    for ch in r.channels.values():
        assert len(ch.y) == len(ch.u) == n
    assert np.isfinite(r.x).all() and np.isfinite(g.cross).all()
    # The last sample is the vehicle at the last waypoint's normal plane (5 m before it).
    assert math.hypot(r["x"][-1], r["y"][-1] - 150.0) < 8.0


def test_flying_on_to_t_final_keeps_the_same_mission_and_metrics() -> None:
    stop, on = lawn(), lawn(stop=False)
    assert on.t[-1] == 520.0 and on.guidance is not None and stop.guidance is not None
    assert on.guidance.status == "completed"
    assert on.guidance.status_time == stop.guidance.status_time
    assert on.guidance.metrics["legs"] == stop.guidance.metrics["legs"]
    n = len(stop.t)
    np.testing.assert_array_equal(on.x[:, :n], stop.x)


def test_a_leg_never_acquired_ends_the_run_cleanly() -> None:
    r = _quiet(_off_the_leg(_unacquired()))
    assert r.guidance is not None and r.guidance.status == "not_acquired"
    assert r.t[-1] == pytest.approx(30.02, abs=1e-9) == r.guidance.status_time
    assert np.isfinite(r.x).all()
    checks = dict(r.run_checks())
    assert any("not acquired" in p for p in checks["frsmc autopilot, mission"])
    on = _quiet(_off_the_leg(_unacquired(stop_at_completion=False)))
    assert on.t[-1] == 60.0 and on.guidance is not None and on.guidance.status == "not_acquired"


def test_stop_at_completion_is_a_flag_and_round_trips_in_the_mission_file() -> None:
    with pytest.raises(frsmc.ConfigError) as info:
        Mission(LAWN, stop_at_completion="yes")  # type: ignore[arg-type]
    assert info.value.field == "stop_at_completion"
    m = Mission(LAWN, stop_at_completion=False, guidance=ALOS(crab="dvl"))
    import tomllib

    back, _ = mission_from_dict(tomllib.loads(dumps_mission(m)))
    assert back == m and back.guidance.crab == "dvl"
    assert 'law = "alos_dvl"' in dumps_mission(m)


def _cli_run(tmp_path: Path, mission: Mission, capsys: pytest.CaptureFixture[str]) -> str:
    tmp_path.mkdir()
    path = tmp_path / "mission.toml"
    path.write_text(dumps_mission(mission))
    out = tmp_path / "out"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        assert cli.main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    io = capsys.readouterr()
    return io.out + io.err


def test_frsmc_run_ends_a_completed_and_an_unacquired_mission(tmp_path, capsys) -> None:
    short = Mission(lawnmower(leg_length=100.0, spacing=30.0, legs=2, depth=10.0), t_final=400.0)
    text = _cli_run(tmp_path / "a", short, capsys)
    assert "mission: completed at t = " in text
    data = np.load(tmp_path / "a" / "out" / "timeseries.npz")
    t_end = float(data["t"][-1])
    assert t_end < 300.0 and np.isfinite(data["x"]).all()
    # A file's vehicle starts on the first leg: the second is the one never acquired. Its
    # circle of acceptance (40 m) ends the first leg 40 m off the second's line, and the
    # current (1.5 m/s south) is faster than the long lookahead (200 m) lets it close.
    corner = Waypoints([(0.0, 0.0, 5.0), (100.0, 0.0, 5.0), (100.0, 400.0, 5.0)])
    m = Mission(corner, guidance=LOS(lookahead=200.0), current_speed=1.5,
                current_direction=math.pi, t_final=200.0, acquire_time=30.0, acquire_band=2.0,
                switching="circle", acceptance_radius=40.0)  # fmt: skip
    text = _cli_run(tmp_path / "b", m, capsys)
    assert "mission: not_acquired at t = " in text
    data = np.load(tmp_path / "b" / "out" / "timeseries.npz")
    assert 35.0 < float(data["t"][-1]) < 120.0 and np.isfinite(data["x"]).all()


# ---------------------------------------------------------------- run checks of a guided run


def test_the_example_lawnmower_runs_with_no_false_warning(tmp_path, capsys) -> None:
    out = tmp_path / "out"
    rc = cli.main(["run", str(ROOT / "examples" / "remus100_lawnmower.toml"), "--out", str(out),
                   "--quiet"])  # fmt: skip
    assert rc == 0
    io = capsys.readouterr()
    assert "run check" not in io.out + io.err
    assert "mission: completed" in io.out
    assert lawn().run_checks() == [
        ("frsmc autopilot, channel heading", []),
        ("frsmc autopilot, channel depth", []),
        ("frsmc autopilot, mission", []),
    ]


def test_a_pinned_fin_on_a_guided_channel_still_warns() -> None:
    # A rudder of 0.05 rad cannot turn the lawnmower's corners: it sits at its stop.
    p = vehicles.Remus100().parameters()
    p["rudder_max"] = 0.05
    m = Mission(lawnmower(leg_length=200.0, spacing=50.0, legs=2, depth=20.0), t_final=300.0)
    s = vehicles.design_autopilot(vehicles.Remus100(**p), manoeuvre=m)
    with pytest.warns(frsmc.FrsmcWarning, match="at its stop"):
        r = frsmc.simulate(s)
    assert r.guidance is not None and r.guidance.status == "completed"
    heading = dict(r.run_checks())["frsmc autopilot, channel heading"]
    assert len(heading) == 1 and "at its stop" in heading[0]


def test_channel_problems_of_a_guided_channel_skip_only_the_settling_check() -> None:
    unsettled = {"warning_flags": 4.0, "saturation_time": 0.0, "settled_fin_rate": 0.0}
    assert channel_problems(unsettled, 100.0) != []
    assert channel_problems(unsettled, 100.0, guided=True) == []
    pinned = {"warning_flags": 5.0, "saturation_time": 60.0, "settled_fin_rate": 0.0}
    problems = channel_problems(pinned, 100.0, guided=True)
    assert len(problems) == 1 and "at its stop" in problems[0]
    chatter = {"warning_flags": 0.0, "saturation_time": 0.0, "settled_fin_rate": 0.1}
    assert "chatters" in channel_problems(chatter, 100.0, guided=True)[0]


# ---------------------------------------------------------------- per-leg propeller commands


def test_a_legs_rpm_sets_the_propeller_and_the_speed_on_that_leg() -> None:
    path = lawnmower(leg_length=200.0, spacing=50.0, legs=2, depth=20.0)
    m = Mission(path, rpm=1525.0, leg_rpm=(None, None, 1000.0), t_final=400.0)
    r = _quiet(vehicles.design_autopilot(manoeuvre=m))
    g = r.guidance
    assert g is not None and g.status == "completed"
    on = [g.leg == k for k in range(3)]
    # the command (the guidance's, recorded in u) and the propeller (the vehicle's servo)
    assert set(r["n_c"][on[0]]) == set(r["n_c"][on[1]]) == {1525.0}
    assert set(r["n_c"][on[2]]) == {1000.0} == set(g.rpm[on[2]])
    assert r["n"][on[2]][-1] == pytest.approx(1000.0, abs=1e-6)
    # The speed: 2.55 m/s at 1525 rpm; on the last leg it falls towards 1000 rpm's trim.
    u_1000 = vehicles.Remus100().trim(rpm=1000.0).state[list(r.state_names).index("u")]
    assert r["u"][on[0]][-1] == pytest.approx(2.55, abs=0.02)
    assert r["u"][on[2]][-1] == pytest.approx(u_1000, abs=0.05)
    assert r["u"][on[2]][-1] < 0.7 * r["u"][on[0]][-1]
    # without leg_rpm the propeller is held at the mission's rpm
    held = _quiet(vehicles.design_autopilot(manoeuvre=Mission(path, t_final=400.0)))
    assert set(held["n_c"]) == {1525.0}


# ---------------------------------------------------------------- the baseline autopilot


def test_the_baseline_heading_channel_flies_the_lawnmower_and_completes_it() -> None:
    r = lawn(autopilot="baseline")
    g = r.guidance
    assert g is not None and g.status == "completed" and g.metrics["legs_completed"] == 7
    assert {c.kind for c in r.channels.values()} == {"baseline"}
    assert r.run_checks()[-1] == ("baseline autopilot, mission", [])
    # The references are the guidance's: heading channel's y_ref + trim = psi_d.
    psi_trim = r.scenario.trim.state[list(r.state_names).index("psi")]
    np.testing.assert_allclose(r.channel("heading").y_ref + psi_trim, g.psi_d, atol=1e-12)
    # The laws differ on it as on FRSMC: ALOS well under LOS's current offset.
    los = lawn("los", autopilot="baseline").guidance
    assert los is not None
    assert g.metrics["cross_track_rms"] < 0.5 * los.metrics["cross_track_rms"]


# ---------------------------------------------------------------- the DVL-fed ALOS


def test_the_dvl_fed_alos_meets_the_issues_half_metre() -> None:
    g = lawn("dvl").guidance
    assert g is not None and g.status == "completed"
    assert g.metrics["cross_track_rms"] <= 0.5
    alos = lawn("alos").guidance
    assert alos is not None
    assert g.metrics["cross_track_rms"] < alos.metrics["cross_track_rms"]


def test_the_dvl_fed_alos_subtracts_the_measured_crab_angle() -> None:
    dvl = Mission(Waypoints([(0.0, 0.0, 5.0), (100.0, 0.0, 5.0)]), guidance=ALOS(crab="dvl"))
    native = dvl.native()
    native.start(0.0, 0.0, 5.0)
    native.measure_crab(0.1)
    psi_los = native.update(0.0, 10.0, 0.0, 5.0, 0.02)[2]
    assert psi_los == pytest.approx(-0.1, abs=1e-15)  # on the line, no estimate: pi_p - beta_m
    plain = Mission(dvl.waypoints).native()
    plain.start(0.0, 0.0, 5.0)
    plain.measure_crab(0.1)  # read only by the DVL-fed law
    assert plain.update(0.0, 10.0, 0.0, 5.0, 0.02)[2] == 0.0


def test_bad_crab_source_names_the_field() -> None:
    with pytest.raises(frsmc.ConfigError) as info:
        ALOS(crab="gps")
    assert info.value.field == "guidance.crab"


# ---------------------------------------------------------------- the 2-hour benchmark


def test_the_survey_benchmark_smoke() -> None:
    import subprocess
    import sys

    out = subprocess.run(
        [sys.executable, str(ROOT / "benches" / "guidance_survey.py"), "--smoke"],
        capture_output=True, text=True, check=True, timeout=300,
    )  # fmt: skip
    assert "smoke: core 2000 steps" in out.stdout


# ---------------------------------------------------------------- frsmc sweep over missions


def test_frsmc_sweep_over_a_mission_files_current_and_lookahead(tmp_path, capsys) -> None:
    import csv

    out = tmp_path / "sweep"
    rc = cli.main([
        "sweep", str(ROOT / "examples" / "remus100_lawnmower.toml"),
        "--range", "mission.current_speed=0:1", "--range", "mission.current_direction=0:6.283",
        "--range", "guidance.lookahead=10:30", "-n", "3", "--seed", "24", "--out", str(out),
        "--quiet",
    ])  # fmt: skip
    assert rc == 0, capsys.readouterr().err
    with open(out / "sweep.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 3
    for key in ("mission.current_speed", "mission.current_direction", "guidance.lookahead"):
        values = [float(r[key]) for r in rows]
        assert len(set(values)) == 3, key
    assert 0.0 <= min(float(r["mission.current_speed"]) for r in rows)
    assert all(10.0 <= float(r["guidance.lookahead"]) <= 30.0 for r in rows)
    # every draw flew (the vehicle's two channels' metrics on each row)
    assert all(r["heading.max_abs_fin"] not in ("", "nan") for r in rows)


def test_frsmc_sweep_writes_each_missions_metrics_equal_to_its_single_run(tmp_path, capsys) -> None:
    import csv

    from frsmc.batch import MISSION_COLUMNS
    from frsmc.sweep import ScenarioFileFactory

    path = ROOT / "examples" / "remus100_lawnmower.toml"
    out = tmp_path / "sweep"
    rc = cli.main([
        "sweep", str(path), "--range", "mission.current_speed=0:1",
        "--range", "guidance.lookahead=10:30", "-n", "2", "--seed", "7", "--out", str(out),
        "--quiet",
    ])  # fmt: skip
    assert rc == 0, capsys.readouterr().err
    with open(out / "sweep.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2
    # the mission's columns beside the channels'
    assert [k for k in rows[0] if k.startswith("mission.c") or k.startswith("mission.v")] == [
        "mission.current_speed", "mission.cross_track_rms", "mission.cross_track_max",
        "mission.vertical_rms", "mission.vertical_max",
    ]  # fmt: skip
    assert all(f"mission.{c}" in rows[0] for c in MISSION_COLUMNS)
    assert "heading.iae" in rows[0]
    factory = ScenarioFileFactory.from_file(path)
    for r in rows:
        draw = {k: float(r[k]) for k in ("mission.current_speed", "guidance.lookahead")}
        one = _quiet(factory(**draw)).guidance
        assert one is not None
        for c in ("cross_track_rms", "cross_track_max", "vertical_rms", "vertical_max"):
            assert float(r[f"mission.{c}"]) == one.metrics[c], c
        assert float(r["mission.legs_completed"]) == one.metrics["legs_completed"]
        assert r["mission.status"] == one.status
        assert float(r["mission.status_time"]) == one.status_time
    # the draws differ, and so do their missions
    assert rows[0]["mission.cross_track_rms"] != rows[1]["mission.cross_track_rms"]


def test_a_batch_of_missions_returns_their_metrics_with_and_without_the_record() -> None:
    from frsmc.batch import MISSION_COLUMNS

    mission = Mission(LAWN, guidance=ALOS(), t_final=120.0, **CROSS_CURRENT)
    scenarios = [vehicles.design_autopilot(manoeuvre=mission)] * 2
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        lean = frsmc.simulate_batch(scenarios)
        full = frsmc.simulate_batch(scenarios, record="full")
        one = frsmc.simulate(scenarios[0]).guidance
    assert one is not None
    for b in (lean, full):
        assert list(b.mission) == list(MISSION_COLUMNS)
        assert b.mission["cross_track_max"][1] == one.metrics["cross_track_max"]
        assert b.mission["status"][0] == one.status == "running"
        assert b.mission["status_time"][0] == one.status_time
    from frsmc.paper import paper_steering

    assert frsmc.simulate_batch([paper_steering(t_final=1.0)]).mission == {}
