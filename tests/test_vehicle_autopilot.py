"""The two-channel FRSMC autopilot on the REMUS 100 against the baseline (design_autopilot,
compare_autopilots): both channels settle on the reference manoeuvre; the goal's inequalities
that hold, from rest and from the trim; the one metric function against an independent NumPy
computation and against the core's own metrics of the baseline; vehicle.json; bad manoeuvres
and designs are ConfigErrors naming the field."""

from __future__ import annotations

import dataclasses
import json
import math
import warnings

import frsmc
import frsmc.studies as studies
import frsmc.vehicles as fv
import numpy as np
import pytest

DEG = math.pi / 180.0


@pytest.fixture(scope="module")
def reference() -> studies.AutopilotComparison:
    return studies.compare_autopilots()


@pytest.fixture(scope="module")
def from_trim() -> studies.AutopilotComparison:
    return studies.compare_autopilots(dataclasses.replace(fv.REFERENCE_MANOEUVRE, start="trim"))


def test_the_reference_manoeuvre_is_the_reference_simulators() -> None:
    m = fv.REFERENCE_MANOEUVRE
    assert (m.depth, m.rpm, m.t_final, m.current_speed, m.start) == (
        30.0,
        1525.0,
        200.0,
        0.5,
        "rest",
    )
    assert m.heading == pytest.approx(50 * DEG) and m.current_direction == pytest.approx(170 * DEG)
    auv = m.vehicle()
    assert auv.current_speed == 0.5 and auv.current_direction == pytest.approx(170 * DEG)
    assert np.array_equal(m.x0(auv.trim(rpm=1525)), np.zeros(15))


def test_design_autopilot_returns_the_digital_two_channel_run() -> None:
    sc = fv.design_autopilot()
    assert isinstance(sc, fv.VehicleScenario) and sc.channel_names == ("heading", "depth")
    assert sc.vehicle.current_speed == 0.5 and sc.rpm == 1525.0
    assert np.array_equal(np.asarray(sc.x0), np.zeros(15))
    assert sc.trim.rpm == 1525.0 and sc.trim.speed == pytest.approx(2.5536, abs=1e-4)
    h, d = sc.channels
    for ch in (h, d):
        assert ch.sampled and ch.sample_time == 0.02
        assert isinstance(ch.reference, frsmc.ReferenceModel)
    assert h.reference.wrap and not d.reference.wrap
    assert h.reference.value == pytest.approx(50 * DEG) and d.reference.value == 30.0
    assert tuple(h.plant.states) == ("v", "r", "psi") and tuple(d.plant.states) == (
        "q",
        "theta",
        "z",
    )
    # The surfaces are the paper's root-locus designs with the defaults' poles.
    dominant = [p for p in h.design.poles if p.imag > 0][0]
    assert abs(dominant) == pytest.approx(fv.HEADING_DESIGN.wn, rel=1e-9)
    assert -dominant.real / abs(dominant) == pytest.approx(fv.HEADING_DESIGN.zeta, rel=1e-9)
    # frsmc.simulate runs it, with no run-check warning.
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        r = frsmc.simulate(sc)
    assert not [w for w in caught if issubclass(w.category, frsmc.FrsmcWarning)]
    assert r.t[-1] == 200.0 and r.t[1] == pytest.approx(0.02)


def test_both_frsmc_channels_settle_on_the_reference_manoeuvre(reference) -> None:
    m = reference.metrics["frsmc"]
    assert 0.0 < m["heading"]["settling_time"] < 100.0
    assert 0.0 < m["depth"]["settling_time"] < 100.0
    assert m["heading"]["final_value"] == pytest.approx(50 * DEG, abs=0.02 * 50 * DEG)
    assert m["depth"]["final_value"] == pytest.approx(30.0, abs=0.02 * 30.0)
    for ch in ("heading", "depth"):
        assert m[ch]["saturation_time"] == 0.0 and m[ch]["max_abs_fin"] < 15 * DEG
    # the baseline of the reference implementation, run the same way (RK4 at 100 Hz)
    b = reference.metrics["baseline"]
    assert round(b["depth"]["final_value"], 2) == 29.73
    assert round(math.degrees(b["heading"]["final_value"]), 3) == 49.999


@pytest.mark.parametrize("which", ["reference", "from_trim"])
def test_the_goal_holds(which, request) -> None:
    c = request.getfixturevalue(which)
    f, b = c.metrics["frsmc"], c.metrics["baseline"]
    travel = {"heading": 50 * DEG, "depth": 30.0}
    for ch in ("heading", "depth"):
        assert f[ch]["settling_time"] < b[ch]["settling_time"], ch
        assert f[ch]["overshoot"] <= 0.02 * travel[ch], ch
        assert f[ch]["fin_total_variation"] <= b[ch]["fin_total_variation"], ch
    assert all(all(g.values()) for g in c.goal().values())
    # The margins measured (docs/vehicles.md): 49.1 s against 83.1 s, 54.9 s against 174 s.
    assert f["heading"]["settling_time"] < 0.7 * b["heading"]["settling_time"]
    assert f["depth"]["settling_time"] < 0.4 * b["depth"]["settling_time"]


def _independent_metrics(t, y, sp, cmd, act, lo, hi):
    """The definitions written out sample by sample, on every RK4 step."""
    band = 0.02 * abs(sp - y[0])
    settling = 0.0
    for i in range(len(t) - 1, -1, -1):
        if abs(y[i] - sp) > band:
            settling = math.inf if i == len(t) - 1 else t[i + 1]
            break
    sign = math.copysign(1.0, sp - y[0])
    iae = sum(
        (t[i + 1] - t[i]) * (abs(y[i] - sp) + abs(y[i + 1] - sp)) / 2 for i in range(len(t) - 1)
    )
    tv = sum(abs(act[i + 1] - act[i]) for i in range(len(t) - 1))
    sat = sum(
        t[i + 1] - t[i] for i in range(len(t) - 1) if cmd[i] <= lo + 1e-12 or cmd[i] >= hi - 1e-12
    )
    return {
        "settling_time": settling,
        "overshoot": max(0.0, max(sign * (v - sp) for v in y)),
        "iae": iae,
        "max_abs_fin": max(abs(v) for v in act),
        "fin_total_variation": tv,
        "saturation_time": sat,
        "final_value": y[-1],
    }


def _limits(scenario):
    """The commands each channel can send: an FRSMC channel the trim command +- its
    max_abs_u within the fin's stops, the baseline the stops."""
    stops = scenario.vehicle.limits
    out = {}
    for name, ch in zip(scenario.channel_names, scenario.channels, strict=True):
        k = 0 if name == "heading" else 1
        m = getattr(ch, "max_abs_u", None)
        if m is None:
            out[name] = (-stops[k], stops[k])
        else:
            u0 = scenario.trim.command[k]
            out[name] = (max(-stops[k], u0 - m), min(stops[k], u0 + m))
    return out


@pytest.mark.parametrize("who", ["frsmc", "baseline"])
def test_the_comparison_metrics_against_an_independent_computation(reference, who) -> None:
    # The core's accumulator, read by comparison_metrics, against the definitions computed
    # here from the series of the same run recorded at every step (against the set point).
    scenario = reference.scenario if who == "frsmc" else reference.baseline.scenario
    run = frsmc.simulate(scenario.replace(record_every=1))
    assert run.t[1] == pytest.approx(scenario.dt)
    got = studies.comparison_metrics(run)
    assert got == reference.metrics[who]
    limits = _limits(scenario)
    sp = {"heading": reference.manoeuvre.heading, "depth": reference.manoeuvre.depth}
    for ch, (state, command, actual) in studies.CHANNELS.items():
        x = {n: run.x[i] for i, n in enumerate(fv.STATE_NAMES)}
        cmd = run.u[fv.COMMAND_NAMES.index(command)]
        want = _independent_metrics(
            run.t.tolist(), x[state].tolist(), sp[ch], cmd.tolist(), x[actual].tolist(), *limits[ch]
        )
        assert set(got[ch]) == set(studies.METRIC_NAMES)
        for k in studies.METRIC_NAMES:
            tol = 1e-9 * max(1.0, abs(want[k]))
            assert got[ch][k] == pytest.approx(want[k], rel=1e-9, abs=tol), (who, ch, k)
    # A channel that is off its set point at the end is not settled.
    short = frsmc.simulate(scenario.replace(t_final=20.0, record_every=100))
    assert studies.comparison_metrics(short)["depth"]["settling_time"] == math.inf


def test_the_baseline_flies_as_channels_of_the_same_simulator(reference) -> None:
    # One run path: the baseline is a VehicleScenario of BaselineChannels, on the FRSMC
    # design's trim, step, sample time and start.
    b, f = reference.baseline.scenario, reference.scenario
    assert isinstance(reference.baseline, fv.VehicleResult)
    assert [c.kind for c in b.channels] == ["heading", "depth"]
    assert all(isinstance(c, fv.BaselineChannel) for c in b.channels)
    assert np.array_equal(b.trim.state, f.trim.state) and b.dt == f.dt
    assert b.vehicle.parameters() == f.vehicle.parameters() and b.record_every == f.record_every
    assert np.array_equal(np.asarray(b.x0), np.asarray(f.x0))
    assert b.channels[0].sample_time == f.channels[0].sample_time == 0.02
    # It is fly()'s RK4 run to round-off (written about the trim, the deviations differ in
    # the last bits).
    old = fv.fly(
        b.vehicle,
        z_ref=30.0,
        psi_ref=reference.manoeuvre.heading,
        rpm=1525.0,
        t_final=200.0,
        dt=0.01,
        x0=np.zeros(15),
    )
    n = old.t.size
    assert np.allclose(reference.baseline.x[:, :n], old.x, rtol=0, atol=1e-9 * np.abs(old.x).max())


def test_vehicle_json_shape_and_keys(reference, tmp_path) -> None:
    path = reference.to_json(tmp_path / "vehicle.json")
    data = json.loads(path.read_text())
    assert list(data) == ["autopilots"]
    assert list(data["autopilots"]) == ["frsmc", "baseline"]
    for who in ("frsmc", "baseline"):
        assert list(data["autopilots"][who]) == ["heading", "depth"]
        for ch in ("heading", "depth"):
            entry = data["autopilots"][who][ch]
            assert list(entry) == list(studies.METRIC_NAMES)
            assert all(isinstance(v, float) for v in entry.values())
            assert entry == pytest.approx(reference.metrics[who][ch])


def test_repr_and_html(reference) -> None:
    text = repr(reference)
    assert "settling_time" in text and "fin_total_variation" in text and "baseline" in text
    html = reference._repr_html_()
    assert "<table>" in html and "FRSMC" in html


def test_the_comparison_figures(reference) -> None:
    fig = studies.plot_comparison(reference)
    axes = fig.axes
    assert len(axes) == 12 and all(a.get_ylabel() for a in axes)
    assert all("(" in a.get_ylabel() for a in axes)  # a unit on every axis
    path = studies.plot_comparison_path(reference)
    a3 = path.axes[0]
    assert a3.name == "3d" and "depth" in a3.get_zlabel()
    assert a3.get_zlim()[0] > a3.get_zlim()[1]  # depth down
    import matplotlib.pyplot as plt

    plt.close(fig)
    plt.close(path)


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"depth": -1.0}, "depth"),
        ({"heading": 4.0}, "heading"),
        ({"heading": "north"}, "heading"),
        ({"rpm": 0.0}, "rpm"),
        ({"t_final": math.nan}, "t_final"),
        ({"current_speed": -0.1}, "current_speed"),
        ({"current_direction": math.inf}, "current_direction"),
        ({"start": "moving"}, "start"),
    ],
)
def test_bad_manoeuvres_name_the_field(change, field) -> None:
    with pytest.raises(frsmc.ConfigError) as info:
        dataclasses.replace(fv.REFERENCE_MANOEUVRE, **change)
    assert info.value.field == field and str(info.value).startswith(field)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"heading": fv.ChannelDesign(zeta=1.5, wn=0.5)}, "heading.zeta"),
        ({"depth": fv.ChannelDesign(zeta=0.9, wn=-1.0)}, "depth.wn"),
        ({"depth": fv.ChannelDesign(zeta=0.9, wn=0.5, omega=0.0)}, "depth.omega"),
        ({"heading": fv.ChannelDesign(zeta=0.9, wn=0.5, max_rate=-1.0)}, "heading.max_rate"),
        ({"heading": {"zeta": 0.9}}, "heading"),
        ({"sample_time": 0.0}, "sample_time"),
        ({"manoeuvre": "dive"}, "manoeuvre"),
        ({"trim": 3}, "trim"),
        ({"vehicle": "remus"}, "vehicle"),
    ],
)
def test_bad_design_inputs_name_the_parameter(kwargs, field) -> None:
    with pytest.raises(frsmc.ConfigError) as info:
        fv.design_autopilot(**kwargs)
    assert info.value.field == field and str(info.value).startswith(field)


def test_bad_comparison_inputs() -> None:
    with pytest.raises(frsmc.ConfigError) as info:
        studies.compare_autopilots(frsmc=3)  # type: ignore[arg-type]
    assert info.value.field == "frsmc"
    with pytest.raises(frsmc.ConfigError) as info:
        studies.compare_autopilots("dive")  # type: ignore[arg-type]
    assert info.value.field == "manoeuvre"
