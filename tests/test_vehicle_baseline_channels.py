"""The baseline autopilot as channels of a VehicleScenario (``fv.BaselineChannel``,
``fv.baseline_scenario``), run by ``frsmc.simulate`` in the same run path as FRSMC channels:
equal to ``fv.fly`` with RK4 at the same T, h and start, the reference manoeuvre's published
end values, metrics recomputed here from the recorded series, a mixed FRSMC + baseline run,
and bad channels named by their field."""

from __future__ import annotations

import math
import warnings

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest

KEYS = (
    "settling_time",
    "overshoot",
    "iae",
    "max_abs_fin",
    "fin_total_variation",
    "saturation_time",
    "final_value",
)


def _vehicle() -> fv.Remus100:
    return fv.Remus100(current_speed=0.5, current_direction=math.radians(170.0))


def _scenario(t_final: float = 200.0, **kw) -> fv.VehicleScenario:
    auv = _vehicle()
    return fv.baseline_scenario(
        auv,
        auv.trim(rpm=1525.0),
        depth=30.0,
        heading=math.radians(50.0),
        t_final=t_final,
        x0=np.zeros(15),
        rpm=1525.0,
        **kw,
    )


@pytest.fixture(scope="module")
def channel_run() -> fv.VehicleResult:
    return frsmc.simulate(_scenario())


def test_the_channel_path_equals_fly_with_rk4(channel_run):
    flight = fv.fly(
        _vehicle(), z_ref=30.0, psi_ref=math.radians(50.0), rpm=1525.0, t_final=200.0, dt=0.01
    )
    run = channel_run
    # fly records at the 50 Hz samples, the scenario every 0.01 s step.
    x = run.x[:, ::2]
    assert x.shape == flight.x.shape
    scale = np.maximum(np.max(np.abs(flight.x), axis=1), 1e-3)
    worst = np.max(np.abs(x - flight.x).max(axis=1) / scale)
    # The scenario runs about the trim (deviation coordinates): round-off only (measured 1e-13).
    assert worst < 1e-10, worst
    for name in ("heading", "depth"):
        got, want = run.channel(name).metrics, flight.metrics[name]
        for key in KEYS:
            assert got[key] == pytest.approx(want[key], rel=1e-9, abs=1e-12), (name, key)


def test_the_published_end_values_hold_in_the_channel_path(channel_run):
    depth, heading = channel_run.channel("depth"), channel_run.channel("heading")
    assert depth.kind == heading.kind == "baseline"
    assert depth.metrics["final_value"] == pytest.approx(29.73, abs=5e-3)
    assert math.degrees(heading.metrics["final_value"]) == pytest.approx(49.999, abs=5e-4)
    assert depth.metrics["overshoot"] == 0.0 and heading.metrics["overshoot"] == 0.0
    assert math.degrees(depth.metrics["max_abs_fin"]) <= 9.2
    assert depth.input == "delta_s_c" and heading.input == "delta_r_c"


def test_the_metrics_are_those_of_the_recorded_series(channel_run):
    run, h = channel_run, 0.01
    z, ds = run["z"], run["delta_s"]
    m = run.channel("depth").metrics
    assert m["final_value"] == z[-1]
    assert m["max_abs_fin"] == np.max(np.abs(ds))
    assert m["fin_total_variation"] == pytest.approx(np.sum(np.abs(np.diff(ds))), rel=1e-12)
    e = np.abs(z - 30.0)
    assert m["iae"] == pytest.approx(np.sum(0.5 * h * (e[1:] + e[:-1])), rel=1e-12)
    outside = np.flatnonzero(e > 0.02 * 30.0)
    assert m["settling_time"] == pytest.approx(run.t[outside[-1] + 1], abs=1e-9)
    # The recorded channel signals: deviations from the trim, as for an FRSMC channel.
    depth, trim_z = run.channel("depth"), run.scenario.trim.state[2]
    assert np.allclose(depth.y + trim_z, z, atol=1e-12)
    assert np.all(depth.y_ref + trim_z == pytest.approx(30.0))
    assert np.allclose(depth.u + run.scenario.trim.command[1], run["delta_s_c"], atol=1e-15)
    assert np.all(depth.k == 0.0) and np.all(depth.u_switch == 0.0)


def test_an_frsmc_heading_channel_with_the_baseline_depth_channel():
    auv = _vehicle()
    trim = auv.trim(rpm=1525.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        steering = fv.linearize(auv, trim).steering()
    heading = fv.VehicleChannel(
        steering,
        frsmc.root_locus_design(steering, zeta=0.9, wn=0.5),
        frsmc.RaisedSine(math.radians(25.0), 25.0),
        sample_time=0.02,
    )
    depth = fv.BaselineChannel("depth", trim.state[2] + 5.0)
    run = frsmc.simulate(fv.VehicleScenario(auv, trim, [heading, depth], t_final=150.0))
    assert run.channel("heading").kind == "frsmc" and run.channel("depth").kind == "baseline"
    for name in ("heading", "depth"):
        assert set(KEYS) <= set(run.channel(name).metrics)
    h = run.channel("heading").metrics
    assert h["settling_time"] < 150.0
    assert h["final_value"] == pytest.approx(trim.state[5] + math.radians(50.0), abs=1e-3)
    # The baseline's slow outer loop (integral time 100 s): within 0.3 m of a 5 m step.
    d = run.channel("depth").metrics
    assert d["final_value"] == pytest.approx(trim.state[2] + 5.0, abs=0.3)
    assert d["overshoot"] < 0.3


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (
            lambda s: s.replace(
                channels=[s.channels[1], fv.BaselineChannel("depth", 9.0, name="d")]
            ),
            "channels[1].input",
        ),
        (
            lambda s: s.replace(channels=[fv.BaselineChannel("depth", -1.0)]),
            "channels[0].setpoint",
        ),
        (
            lambda s: s.replace(channels=[fv.BaselineChannel("heading", 0.1, sample_time=0.015)]),
            "channels[0].sample_time",
        ),
        (
            lambda s: s.replace(channels=[fv.BaselineChannel("heading", math.nan)]),
            "channels[0].setpoint",
        ),
    ],
)
def test_bad_baseline_channels_are_config_errors_naming_the_field(change, field):
    with pytest.raises(frsmc.ConfigError) as err:
        frsmc.simulate(change(_scenario(t_final=1.0)))
    assert err.value.field == field, str(err.value)


def test_baseline_channel_arguments_are_checked():
    with pytest.raises(frsmc.ConfigError, match="kind") as err:
        fv.BaselineChannel("pitch", 0.1)
    assert err.value.field == "kind"
    with pytest.raises(frsmc.ConfigError) as err:
        fv.BaselineChannel("depth", 1.0, autopilot={"kp_z": 1.0})  # type: ignore[arg-type]
    assert err.value.field == "autopilot"
    with pytest.raises(frsmc.ConfigError):
        fv.baseline_scenario(
            _vehicle(), _vehicle().trim(rpm=1525.0), depth=None, heading=None, t_final=1.0
        )
    s = _scenario(t_final=1.0)
    with pytest.raises(frsmc.ConfigError, match="baseline channel"):
        fv.linear_prediction(s, "depth")


def test_the_docs_section_runs_and_its_numbers_hold():
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parent.parent / "docs" / "vehicles.md").read_text()
    section = text.split("## The baseline as channels of a vehicle scenario", 1)[1]
    section = section.split("\n## ", 1)[0]
    (block,) = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    ns: dict = {}
    exec(compile(block, "vehicles.md", "exec"), ns)
    assert round(ns["flown"].channel("depth").metrics["final_value"], 2) == 29.73
    assert ns["flown"].channel("heading").kind == "baseline"
