"""Regression tests of issue 25's Python-API defects (items 2, 4, 6, 13, 14, 16, 17, 21, 22,
23): each failed on 4e52933. One test (or a few) per item, named after what it holds."""

from __future__ import annotations

import copy
import math
import warnings
from pathlib import Path
from typing import Any

import frsmc
import frsmc.studies as studies
import frsmc.vehicles as fv
import numpy as np
import pytest
import tomllib
from frsmc.scenario_file import scenario_from_dict

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
MANOEUVRE = EXAMPLES / "remus100_reference_manoeuvre.toml"
DEG = math.pi / 180.0


@pytest.fixture(scope="module")
def setup() -> tuple[Any, ...]:
    auv = fv.Remus100()
    trim = auv.trim(rpm=1525)
    lin = fv.linearize(auv, trim)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        steering = lin.steering()
        design = frsmc.root_locus_design(steering, zeta=0.9, wn=0.5)
    heading = fv.VehicleChannel(steering, design, frsmc.RaisedSine(25 * DEG, 25.0))
    return auv, trim, lin, heading


def _refused(scenario: Any, **overrides: Any) -> frsmc.ConfigError:
    with pytest.raises(frsmc.ConfigError) as err:
        frsmc.simulate(scenario, **overrides)
    return err.value


# ---------------------------------------------------------------- item 2


@pytest.mark.parametrize(
    "change, field",
    [
        ({"states": ("r", "v", "psi")}, "channels[0].states"),  # the design's order, swapped
        ({"states": ("u", "q", "psi")}, "channels[0].states"),  # other states altogether
        ({"input": "n"}, "channels[0].input"),  # the propeller
        ({"input": "n_c"}, "channels[0].input"),
        ({"input": "delta_s"}, "channels[0].input"),  # the other fin
    ],
)
def test_item2_a_channel_contradicting_its_block_is_refused(setup, change, field) -> None:
    auv, trim, _, heading = setup
    sc = fv.VehicleScenario(auv, trim, [fv.VehicleChannel(**{**vars(heading), **change})])
    err = _refused(sc, t_final=1.0)
    assert err.field == field, str(err)
    assert str(err).startswith(field)


def test_item2_names_that_agree_with_the_block_are_accepted(setup) -> None:
    auv, trim, _, heading = setup
    same = fv.VehicleChannel(
        **{**vars(heading), "states": ("v", "r", "psi"), "input": "delta_r_c", "output": "psi"}
    )
    a = frsmc.simulate(fv.VehicleScenario(auv, trim, [heading], t_final=2.0))
    b = frsmc.simulate(fv.VehicleScenario(auv, trim, [same], t_final=2.0))
    np.testing.assert_array_equal(a.x, b.x)


def test_item2_the_propeller_is_no_fin_on_any_block(setup) -> None:
    """A block cut with the propeller as its input (either front end) is refused too."""
    auv, trim, lin, heading = setup
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        block = lin.subsystem(("u", "q", "psi"), "n", "psi", warn=False)
    ch = fv.VehicleChannel(
        block, frsmc.explicit_surface(block, g=[1.0, 1.0, 1.0], lam=0.1), heading.reference
    )
    assert _refused(fv.VehicleScenario(auv, trim, [ch], t_final=1.0)).field == "channels[0].input"


@pytest.mark.parametrize("fin", ["n", "n_c"])
def test_item2_the_scenario_file_refuses_the_propeller_as_the_python_api_does(fin) -> None:
    data = tomllib.loads(MANOEUVRE.read_text())
    ch = data["channels"][0]
    del ch["block"]
    ch.update(states=["u", "q", "psi"], input=fin, output="psi")
    ch["design"] = {"method": "explicit", "g": [1.0, 1.0, 1.0], "lambda": 0.1}
    with pytest.raises(frsmc.ConfigError) as err:
        frsmc.simulate(scenario_from_dict(data, source="auv.toml"), t_final=1.0)
    assert err.value.field == "channels[0].input", str(err.value)
    assert "(in auv.toml)" in str(err.value)


def test_item2_the_file_cuts_the_block_in_the_given_order_and_agrees_with_python(setup) -> None:
    """A file's states in another order cut that block (the same function as lin.subsystem):
    the Python channel on that block is the same run."""
    auv, trim, lin, heading = setup
    data = tomllib.loads(MANOEUVRE.read_text())
    data["channels"] = data["channels"][:1]
    ch = data["channels"][0]
    del ch["block"]
    ch.update(states=["r", "v", "psi"], input="delta_r", output="psi")
    from_file = scenario_from_dict(copy.deepcopy(data), source="auv.toml")
    c = from_file.channels[0]
    assert c.plant.states == ("r", "v", "psi")
    np.testing.assert_array_equal(
        c.plant.A, lin.subsystem(("r", "v", "psi"), "delta_r", "psi", warn=False).A
    )
    assert c.resolved()[0] == ("r", "v", "psi")


# ---------------------------------------------------------------- item 4


def _build_channel(setup, **change):
    auv, trim, _, heading = setup
    return fv.VehicleScenario(auv, trim, [fv.VehicleChannel(**{**vars(heading), **change})])


@pytest.mark.parametrize(
    "build, field",
    [
        (lambda s: _build_channel(s, sampled="False"), "channels[0].sampled"),
        (lambda s: _build_channel(s, sampled=1), "channels[0].sampled"),
        (lambda s: _build_channel(s, sample_time="0.02"), "channels[0].sample_time"),
        (lambda s: _build_channel(s, max_abs_u=0.3 + 0j), "channels[0].max_abs_u"),
        (lambda s: _build_channel(s).replace(rpm=True), "rpm"),
        (lambda s: _build_channel(s).replace(dt="0.01"), "dt"),
        (lambda s: _build_channel(s).replace(t_final=np.complex128(1.0)), "t_final"),
        (lambda s: _build_channel(s).replace(record_every=2.7), "record_every"),
        (lambda s: _build_channel(s).replace(delta_s="0"), "delta_s"),
        (
            lambda s: fv.VehicleScenario(
                s[0], s[1], [fv.BaselineChannel("depth", setpoint="30")], t_final=1.0
            ),
            "channels[0].setpoint",
        ),
    ],
)
def test_item4_vehicle_runs_take_numbers_and_flags_only(setup, build, field) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a ComplexWarning would be an error too
        err = _refused(build(setup))
    assert err.field == field, str(err)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"mass": "30"}, "mass"),
        ({"mass": True}, "mass"),
        ({"mass": 30 + 1j}, "mass"),
        ({"r_g": ["0", 0, 0.02]}, "r_g"),
        ({"inertia": [1, 2, 3 + 0j]}, "inertia"),
        ({"crossflow_strips": 2.5}, "crossflow_strips"),
        ({"current_speed": "0.5"}, "current_speed"),
    ],
)
def test_item4_vehicle_parameters_are_numbers(kwargs, field) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(frsmc.ConfigError) as err:
            fv.Remus100(**kwargs)
    assert err.value.field == field


def test_item4_the_vehicle_s_own_runs_and_trims_take_numbers_only() -> None:
    auv = fv.Remus100()
    for call, field in [
        (lambda: fv.run_open_loop(auv, 1.0, record_every=2.7), "record_every"),
        (lambda: fv.run_open_loop(auv, 1.0, record_every=-1), "record_every"),
        (lambda: fv.run_open_loop(auv, "1.0"), "t_final"),
        (lambda: fv.run_open_loop(auv, 1.0, n=fv.Steps([0.5], ["1000"])), "n.values"),
        (lambda: auv.trim(rpm="1525"), "rpm"),
        (lambda: auv.trim(speed=True), "speed"),
        (lambda: fv.linearize(auv, auv.trim(rpm=1525), step=True), "step"),
        (lambda: auv.rhs(["0"] * 15, [0.0, 0.0, 1000.0]), "state"),
        (lambda: auv.rhs(np.zeros(15), [0.0, 0.0, 1000.0 + 1j]), "command"),
        (lambda: auv.domain_error([True] * 15), "state"),
    ]:
        with pytest.raises(frsmc.ConfigError) as err:
            call()
        assert err.value.field == field, str(err.value)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"value": 1.0, "wrap": "yes"}, "reference.wrap"),
        ({"value": 1.0, "wrap": 1}, "reference.wrap"),
        ({"value": "30"}, "reference.value"),
        ({"value": 1.0, "omega": 0.2 + 0j}, "reference.omega"),
    ],
)
def test_item4_reference_model_fields_are_typed(kwargs, field) -> None:
    with pytest.raises(frsmc.ConfigError) as err:
        frsmc.ReferenceModel(**kwargs)
    assert err.value.field == field


def test_item4_reference_model_stores_what_it_checked() -> None:
    m = frsmc.ReferenceModel(np.float32(0.5), omega=1, wrap=np.bool_(True))
    assert type(m.value) is float and type(m.omega) is float and m.wrap is True


# ---------------------------------------------------------------- items 6 and 13 (reference)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"omega": 3.0, "dt": 1.0},  # the case: a step to 1 became -2.2e6
        {"omega": 0.2, "zeta": 1000.0, "dt": 0.01},  # a pole near -2 zeta omega = -400
        {"omega": 0.2, "zeta": 0.01, "dt": 14.0},
    ],
)
def test_item6_an_unstable_reference_model_step_is_refused(kwargs) -> None:
    with pytest.raises(frsmc.ConfigError, match=r"use dt <= ") as err:
        frsmc.ReferenceModel(1.0, t_final=200.0, **kwargs)
    assert err.value.field == "reference.dt"
    assert "omega" in str(err.value)


def test_item6_at_the_documented_bound_the_model_follows_the_exact_response() -> None:
    """omega * dt = 1 at zeta = 1 (docs/digital.md): accepted, and within 5 % of the exact
    step response (scipy.signal.step, an independent oracle); just beyond it, refused."""
    from scipy import signal

    m = frsmc.ReferenceModel(1.0, omega=1.0, zeta=1.0, dt=1.0, t_final=40.0)
    t, y, _, _ = m.trajectory()
    # (s + 1)(s^2 + 2 s + 1) = s^3 + 3 s^2 + 3 s + 1
    _, exact = signal.step(signal.lti([1.0], [1.0, 3.0, 3.0, 1.0]), T=t)
    assert np.max(np.abs(y - exact)) < 0.05  # 0.039 measured
    with pytest.raises(frsmc.ConfigError) as err:
        frsmc.ReferenceModel(1.0, omega=1.01, dt=1.0, t_final=40.0)
    assert err.value.field == "reference.dt"


@pytest.mark.parametrize("name", ["value", "initial", "time"])
def test_item13_a_nan_reference_model_names_the_callers_field(name) -> None:
    kwargs: dict[str, Any] = {"value": 1.0, name: math.nan}
    with pytest.raises(frsmc.ConfigError) as err:
        frsmc.ReferenceModel(**kwargs)
    assert err.value.field == f"reference.{name}"


def test_item13_a_speed_beyond_the_propeller_says_the_top_speed() -> None:
    auv = fv.Remus100()
    top = auv.trim(rpm=auv.limits[2]).speed  # 2.554 m/s at 1525 rpm
    with pytest.raises(frsmc.ConfigError) as err:
        auv.trim(speed=2.6)
    msg = str(err.value)
    assert err.value.field == "speed"
    assert "beyond the propeller" in msg and f"{top:.4g} m/s" in msg and "singular" not in msg
    assert auv.trim(speed=0.999 * top).speed == pytest.approx(0.999 * top)


# ---------------------------------------------------------------- item 14


@pytest.fixture(scope="module")
def vehicle_result(setup) -> Any:
    auv, trim, _, heading = setup
    return frsmc.simulate(fv.VehicleScenario(auv, trim, [heading], t_final=1.0))


@pytest.mark.parametrize("protocol", [None, 2, 5])
def test_item14_vehicle_results_stay_read_only_through_pickle(vehicle_result, protocol) -> None:
    import pickle

    for r in (vehicle_result, pickle.loads(pickle.dumps(vehicle_result, protocol=protocol))):
        assert not r.t.flags.writeable
        assert not r.x.flags.writeable and not r.u.flags.writeable
        for ch in r.channels.values():
            for name in ("y", "y_ref", "u", "u_nominal", "u_switch", "sigma", "k", "u_command"):
                assert not getattr(ch, name).flags.writeable, name
    again = pickle.loads(pickle.dumps(vehicle_result, protocol=protocol))
    np.testing.assert_array_equal(again.x, vehicle_result.x)


def test_item14_trims_compare_and_hash_by_value() -> None:
    import pickle

    auv = fv.Remus100()
    a, b = auv.trim(rpm=1525), auv.trim(rpm=1525)
    c = auv.trim(rpm=1200)
    assert a == b and hash(a) == hash(b) and a != c
    assert a == pickle.loads(pickle.dumps(a))
    assert len({a, b, c}) == 2
    assert a != "a trim"


# ---------------------------------------------------------------- item 16


def _sweep_factory(mass_scale: float) -> Any:
    return _SWEEP_BASE


_SWEEP_BASE: Any = None


def test_item16_the_vehicle_sweep_memory_estimate_matches_what_is_kept(setup) -> None:
    """tracemalloc of the memory a two-channel vehicle sweep's result holds per run, against
    the estimate its memory check uses (it counted one channel: 1.8x low)."""
    import gc
    import tracemalloc

    from frsmc.batch import _kept_bytes

    global _SWEEP_BASE
    auv, trim, lin, heading = setup
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        diving = lin.diving()
        depth = fv.VehicleChannel(
            diving, frsmc.root_locus_design(diving, zeta=0.9, wn=0.3), frsmc.ConstantReference(0.0)
        )
    _SWEEP_BASE = fv.VehicleScenario(auv, trim, [heading, depth], t_final=0.02)

    def run(n: int) -> Any:
        return frsmc.monte_carlo(
            _sweep_factory, n, ranges={"mass_scale": (0.9, 1.1)}, workers=1, seed=1
        )

    def held(n: int) -> tuple[int, Any]:
        """Bytes still allocated after the sweep, its result alive."""
        gc.collect()
        before = tracemalloc.get_traced_memory()[0]
        r = run(n)
        gc.collect()
        return tracemalloc.get_traced_memory()[0] - before, r

    run(50)  # one-time costs (caches, lazy imports) out of the measurement
    tracemalloc.start()
    try:
        held(50)
        small, _ = held(200)
        large, r = held(1200)
    finally:
        tracemalloc.stop()
    assert len(r.channel_names) == 2
    measured = (large - small) / 1000  # bytes per run, the fixed costs cancelled (307)
    estimate = _kept_bytes(1, 2, 1)
    assert 0.9 * estimate <= measured <= 1.1 * estimate, (measured, estimate)
    assert measured > 1.5 * _kept_bytes(1, 1, 1)  # what was counted before


# ---------------------------------------------------------------- item 21


@pytest.fixture(scope="module")
def comparison() -> Any:
    return studies.compare_autopilots(dataclasses_replace(fv.REFERENCE_MANOEUVRE, t_final=5.0))


def dataclasses_replace(obj: Any, **changes: Any) -> Any:
    import dataclasses

    return dataclasses.replace(obj, **changes)


@pytest.mark.parametrize("plot", ["plot_comparison", "plot_comparison_path"])
def test_item21_the_comparison_figures_are_pyplot_figures(comparison, plot, tmp_path) -> None:
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    plt.close("all")
    fig = getattr(studies, plot)(comparison)
    try:
        assert plt.gcf() is fig and plt.get_fignums()  # plt.show() and plt.gcf() see it
        plt.gcf().savefig(tmp_path / "a.png")
        own = Figure()
        assert getattr(studies, plot)(comparison, fig=own) is own and own.axes
        assert plt.get_fignums() == [fig.number]  # fig= draws there, no pyplot figure
    finally:
        plt.close("all")
    assert (tmp_path / "a.png").stat().st_size > 10_000  # drawn, not a blank page


# ---------------------------------------------------------------- item 22


def test_item22_a_vehicle_current_replaced_by_the_manoeuvre_s_is_warned() -> None:
    auv = fv.Remus100(current_speed=0.3, current_direction=math.radians(90.0))
    with pytest.warns(frsmc.FrsmcWarning, match=r"vehicle's own current \(0\.3 m/s"):
        sc = fv.design_autopilot(auv)
    assert sc.vehicle.current_speed == fv.REFERENCE_MANOEUVRE.current_speed  # documented
    # the vehicle's current flown as documented: given in the manoeuvre, no warning
    m = dataclasses_replace(
        fv.REFERENCE_MANOEUVRE, current_speed=0.3, current_direction=math.radians(90.0)
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert fv.design_autopilot(auv, manoeuvre=m).vehicle.current_speed == 0.3
        fv.design_autopilot(fv.Remus100())  # no current of its own: nothing to say
        fv.design_autopilot()


def test_item22_the_reference_manoeuvre_is_unchanged() -> None:
    """docs/vehicles.md's numbers: the default run still ends at 30 m and 50 deg."""
    sc = fv.design_autopilot()
    assert sc.vehicle.current_speed == 0.5
    assert sc.vehicle.current_direction == pytest.approx(math.radians(170.0))


# ---------------------------------------------------------------- item 23


def test_item23_prints_name_states_and_units(setup) -> None:
    auv, trim, lin, _ = setup
    text = repr(trim)
    assert "array(" not in text and "phi" in text and "rad" in text and "rpm" in text
    assert "m/s" in text and "residual" in text
    lin_text = repr(lin)
    assert "array(" not in lin_text and "steering block" in lin_text
    assert "(v, r, psi; delta_r) -> psi" in lin_text and len(lin_text.splitlines()) < 15
    turn = fv.turning_circle(auv, t_final=30.0)
    zig = fv.zigzag(auv, t_final=30.0)
    for m, key, unit in ((turn, "tactical_diameter", "m"), (zig, "first_overshoot", "rad")):
        text = repr(m)
        assert "array(" not in text and "VehicleRun(" not in text
        line = next(x for x in text.splitlines() if x.split()[0] == key)
        assert line.split()[2] == unit and float(line.split()[1]) == pytest.approx(
            m.metrics[key], rel=1e-4
        )
    for obj in (trim, lin, turn, zig):
        html = obj._repr_html_()
        assert html.startswith("<div>") and "<table>" in html and "array(" not in html


# ---------------------------------------------------------------- item 17


def _fourth_order() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    A = np.diag(np.ones(3), 1)
    A[3] = [-1.0, -4.0, -6.0, -4.0]
    return A, np.eye(4)[3], np.eye(4)[0]


def test_item17_a_design_place_surface_accepts_is_one_simulate_runs() -> None:
    """Fast poles: g ~ 6e12 with g^T b = 1 exactly. simulate refused it ("g^T b must be
    non-zero (g^T b = 1e0)"); both now use the core's one check."""
    A, b, c = _fourth_order()
    d = frsmc.place_surface(A, b, c, [-1e4, -1.1e4, -1.2e4, -1.3e4])
    assert d.gb == 1.0 and np.sum(np.abs(d.g)) > 1e12
    sc = frsmc.Scenario(
        plant=frsmc.Plant(A, b, c),
        design=d,
        reference=frsmc.ConstantReference(0.0),
        gain=frsmc.FixedGain(0.0),
        t_final=1e-3,
        dt=1e-6,
        sample_time=1e-6,
    )
    r = frsmc.simulate(sc)
    assert np.all(np.isfinite(r.x))


def test_item17_a_surface_refused_is_refused_alike_by_design_and_run() -> None:
    import types

    A, b, c = _fourth_order()
    g = np.array([1.0, 0.0, 0.0, 0.0])  # g^T b = 0
    with pytest.raises(frsmc.DesignError) as design_err:
        frsmc.explicit_surface(A, b, c, g=g, lam=1.0)
    sc = frsmc.Scenario(
        plant=frsmc.Plant(A, b, c),
        design=types.SimpleNamespace(g=g, lam=1.0),
        reference=frsmc.ConstantReference(0.0),
    )
    with pytest.raises(frsmc.ConfigError) as run_err:
        frsmc.simulate(sc)
    assert design_err.value.field == "g" and run_err.value.field == "design.g"
    why = "g^T b is zero to within the rounding of the dot product"
    assert why in str(design_err.value) and why in str(run_err.value)
