"""Every user-facing object pickles and comes back equal, so that process pools and Dask can
ship scenarios, designs, tuners, results and errors.

The test walks the public API (``frsmc.__all__`` and every public submodule's ``__all__``,
subpackages included): each class found must have an example below, or be constructible with
no arguments, and that instance must round-trip to an equal value. "Equal" is by value:
several classes compare by identity (``eq=False``), so the comparison walks fields, arrays
(and their read-only flag: frozen objects stay frozen) and exceptions' attributes.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import math
import pickle
import pkgutil
import warnings
from pathlib import Path
from typing import Any

import frsmc
import numpy as np
import pytest
from diverging import steering_any_eta
from frsmc.paper import paper_diving, paper_steering

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def same(a: Any, b: Any, path: str = "") -> None:
    """Assert ``a`` and ``b`` are equal values of the same types (``path`` says where not)."""
    assert type(a) is type(b), (path, type(a), type(b))
    if isinstance(a, np.ndarray):
        assert a.dtype == b.dtype and a.shape == b.shape, path
        assert np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"), path
        assert a.flags.writeable == b.flags.writeable, (path, "read-only flag")
    elif isinstance(a, BaseException):
        assert a.args == b.args, path
        same(vars(a), vars(b), path + ".__dict__")
    elif dataclasses.is_dataclass(a):
        for f in dataclasses.fields(a):
            same(getattr(a, f.name), getattr(b, f.name), f"{path}.{f.name}")
    elif isinstance(a, dict):
        assert list(a) == list(b), path
        for k in a:
            same(a[k], b[k], f"{path}[{k!r}]")
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            same(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and math.isnan(a):
        assert math.isnan(b), path
    else:
        assert a == b, (path, a, b)


def roundtrip(obj: Any) -> Any:
    back = pickle.loads(pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL))
    same(obj, back, type(obj).__name__)
    return back


def _public_classes() -> dict[type, str]:
    modules = [frsmc]
    for info in pkgutil.walk_packages(frsmc.__path__, "frsmc."):
        if any(part.startswith("_") for part in info.name.split(".")):
            continue
        if info.name in ("frsmc.scenarios", "frsmc.claims", "frsmc.reproduce"):
            continue  # deprecated shims: they warn on import and re-export frsmc.paper's names
        modules.append(importlib.import_module(info.name))
    found: dict[type, str] = {}
    for mod in modules:
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name, None)
            if inspect.isclass(obj) and obj.__module__.startswith("frsmc"):
                found.setdefault(obj, f"{mod.__name__}.{name}")
    return found


def _examples() -> list[Any]:
    """One instance of each public class, as users make them."""
    steering = paper_steering(eta=2.5, current=0.3, t_final=2.0)
    result = frsmc.simulate(steering)
    diverged = frsmc.simulate_batch([steering_any_eta(-20.0, t_final=4.0)]).errors[0]
    assert isinstance(diverged, frsmc.DivergenceError)
    mc = frsmc.monte_carlo(
        paper_steering, 3, ranges={"eta": (1, 3)}, seed=0, t_final=1.0, keep_scenarios=True
    )
    full = frsmc.simulate_batch([steering, steering_any_eta(-20.0, t_final=4.0)], record="full")
    design = steering.design
    out: list[Any] = [
        steering,
        paper_diving(t_final=2.0),
        steering.replace(gain=frsmc.BoundGain([0.1, 0.2, 0.0], alpha_w=0.5, alpha_0=0.1)),
        design,
        design.steps[0],
        frsmc.place_surface(design.A, design.b, design.c, poles=design.poles),
        frsmc.classic_surface(design.A, design.b, poles=[-1.0, -2.0]),
        steering.plant,
        frsmc.Plant(np.eye(2), [0.0, 1.0], [1.0, 0.0]),
        frsmc.LtiPlant(np.eye(2), [[0.0], [1.0]], state_names=("p", "v")),
        frsmc.FuzzyTuner(defuzzifier="centroid", dk_scale=0.25),
        frsmc.BoundGain([1.0, 2.0, 3.0]),
        result,
        mc,
        full,
        frsmc.RaisedSine(0.5, 10.0, switch_time=12.0, hold=1.0),
        frsmc.StepReference(1.0, 2.0),
        frsmc.ConstantReference(0.3),
        frsmc.TableReference([0.0, 1.0], [0.0, 2.0]),
        frsmc.ConstantProfile(1.0),
        frsmc.StepProfile(1.0, 2.0),
        frsmc.Pulse(1.0, 2.0),
        frsmc.Sine(1.0, 0.5),
        frsmc.SumOfSines([1.0, 2.0], [0.1, 0.2]),
        frsmc.TableProfile([0.0, 1.0], [1.0, 0.0]),
        frsmc.ProfileDisturbance([0.05, 0.0, 0.0], frsmc.Pulse(1.0, 2.0)),
        frsmc.OceanCurrent([0.27, 0.05, 0.0], 0.5),
        frsmc.ConstantDisturbance([0.0, 0.1, 0.0]),
        frsmc.FrsmcError("base"),
        frsmc.ConfigError("dt: must be > 0, got -1", field="dt"),
        frsmc.DesignError("wn: must be > 0", field="wn"),
        diverged,
        frsmc.executors.MissingDaskError("a test"),
    ]
    from frsmc import plot, scenario_file, sweep
    from frsmc.paper import claims

    out.append(claims.Claim("c", "the paper", "ours", {"x": 1.0}, True))
    out.append(claims.PaperRuns(steering={2.0: result}))
    out.append(plot.root_locus(design, points=20))
    toml = scenario_file.load_scenario(EXAMPLES / "auv_yaw_with_rudder_servo.toml")
    out.append(toml)
    out.append(toml.design)
    text = (EXAMPLES / "paper_steering.toml").read_text(encoding="utf-8")
    text = text.replace(
        'method = "root_locus"\nzeta = 0.95\nwn = 7.0',
        ('method = "explicit"\ng = [0.5, -2.0, 10.0]\nlambda = 20.0'),
    )
    explicit = scenario_file.loads_scenario(text)
    assert isinstance(explicit.design, frsmc.SurfaceDesign) and explicit.design.method == "explicit"
    out.append(explicit.design)
    out.append(sweep.ScenarioFileFactory.from_file(EXAMPLES / "paper_steering.toml"))
    from frsmc import vehicles

    out.append(vehicles.BaselineAutopilot(kp_z=0.2))
    auv = vehicles.Remus100(current_speed=0.2)
    trim = auv.trim(rpm=1200.0)
    lin = vehicles.linearize(auv, trim)
    out += [auv, trim, lin]
    with pytest.warns(frsmc.FrsmcWarning):  # the REMUS's slow sway zero
        out.append(lin.steering())
    out += [vehicles.Steps([1.0], [0.1]), vehicles.Table([0.0, 1.0], [0.0, 0.1])]
    out.append(vehicles.run_open_loop(auv, 1.0, x0=trim.state, n=1200.0))
    out.append(vehicles.turning_circle(auv, t_final=20.0))
    out.append(vehicles.zigzag(auv, t_final=20.0))
    out += [frsmc.FixedGain(2.0), frsmc.BoundaryLayer(0.05), frsmc.Sign()]
    # The sensors and estimators (frsmc.sensors, frsmc.estimators, docs/estimation.md).
    from frsmc.vehicles.noise_design import NoisePrediction

    out += [frsmc.Sensor("psi", 0.01, 10.0), vehicles.REMUS100_SENSORS.readings()[0]]
    out += [vehicles.REMUS100_SENSORS, frsmc.Kalman(), frsmc.Complementary(0.2), frsmc.Raw()]
    out.append(NoisePrediction(1e-3, 1e-4, 1e-3, 0.05, 0.01))
    out += [
        design.steps,
        frsmc.place_surface(design.A, design.b, design.c, poles=design.poles).steps,
        frsmc.classic_surface(design.A, design.b, poles=[-1.0, -2.0]).steps,
        explicit.design.steps,
    ]
    from frsmc import schema
    from frsmc.paper import presets

    out += [presets.SWEEP_PRESETS["steering"], schema.rows()[0]]
    out.append(frsmc.metrics.METRICS["iae"])
    out.append(frsmc.ReferenceModel(0.5, omega=0.5, max_rate=0.1))
    # a heading channel on the 6-DOF vehicle, run briefly, alone and in a batch
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        steering = vehicles.linearize(vehicles.Remus100(), vehicles.Remus100().trim(rpm=1525))
        block = steering.steering()
        heading = vehicles.VehicleChannel(
            block, frsmc.root_locus_design(block, zeta=0.9, wn=0.5), frsmc.RaisedSine(0.1, 5.0)
        )
        vs = vehicles.VehicleScenario(steering.vehicle, steering.trim, [heading], t_final=2.0)
        vr = frsmc.simulate(vs)
        out += [heading, vs, vr, vr.channel(0), frsmc.simulate_batch([vs, vs])]
        out.append(vehicles.BaselineChannel("depth", 2.0, vehicles.BaselineAutopilot(kp_z=0.2)))
    # the robustness study: a perturbed-run factory and a tiny study (2 runs, 2 s)
    from vehicle_autopilot import frsmc_run

    out.append(vehicles.PerturbedFactory(frsmc_run, vehicles.VehicleUncertainty(), auv))
    out.append(vehicles.robustness(frsmc_run, n=2, seed=0, t_final=2.0))
    out.append(vehicles.fly(vehicles.Remus100(), z_ref=2.0, psi_ref=0.5, rpm=1000.0, t_final=1.0))
    short = vehicles.Manoeuvre(depth=2.0, heading=0.2, rpm=1200.0, t_final=2.0, start="trim")
    out += [short, vehicles.ChannelDesign(zeta=0.8, wn=0.4, max_rate=0.1)]
    from frsmc import studies

    out.append(studies.compare_autopilots(short))
    from frsmc import guidance

    lawn = guidance.lawnmower(leg_length=200.0, spacing=50.0, legs=2, depth=20.0)
    out += [lawn, guidance.Mission(lawn, guidance=guidance.ILOS(gain=0.5), t_final=100.0)]
    out += list(studies.autopilot_factories(short))  # the documented study's factory pair
    # issue 21: the feasibility check, the speed schedule, the study designed at each speed
    f = vehicles.feasibility(manoeuvre=short)
    out += [f, f.depth]
    sched = vehicles.speed_schedule(speeds=[1.0, 2.2])
    out += [sched, sched.depth]
    out.append(vehicles.design_autopilot(manoeuvre=short, schedule=sched).channels[1].design)
    speed_f, _ = studies.autopilot_factories(short, design="at_speed")
    out += [speed_f, speed_f.plan]
    # the manoeuvre's operating points in a current (the feasibility check's)
    drift = vehicles.Remus100(current_speed=0.3, current_direction=1.0)
    trim = drift.trim(rpm=1200.0)
    checks = importlib.import_module("frsmc.vehicles.feasibility")  # the function shadows it
    out.append(checks.current_conditions(drift, short, trim, trim.state))
    # a SIL run's result (built from an in-process run: the process link is tested in test_sil)
    from frsmc import sil

    out.append(
        sil.SilResult(
            result=result,
            in_process=result,
            identical=True,
            samples={"psi": 10},
            lost={"psi": 1},
            missed={"psi": 2},
            held={"psi": np.array([3, 4])},
        )
    )
    # a replay's result (frsmc.sil.replay; the replay itself is tested in test_replay)
    channel = sil.ChannelReplay(
        samples=10, identical=False, first_difference=3, max_difference=1e-9
    )
    out += [channel, sil.ReplayResult(channels={"psi": channel}, sample_time=0.02)]
    return out


@pytest.fixture(scope="module")
def examples() -> list[Any]:
    return _examples()


def test_every_public_class_pickles_and_round_trips_equal(examples):
    by_type: dict[type, Any] = {}
    for obj in examples:
        by_type.setdefault(type(obj), obj)
    missing = []
    for cls, where in _public_classes().items():
        # an interface (frsmc.System) is pickled as the examples of its kinds
        obj = by_type.get(cls, next((o for o in examples if isinstance(o, cls)), None))
        if obj is None:
            try:
                obj = cls()
            except Exception:  # noqa: BLE001 - then it needs an example above
                missing.append(where)
                continue
        roundtrip(obj)
    assert not missing, f"add an example instance of {missing} to tests/test_pickle.py"


def test_examples_round_trip(examples):
    for obj in examples:
        roundtrip(obj)


def test_unpickled_objects_work():
    s = paper_steering(eta=1.5, t_final=2.0)
    back = pickle.loads(pickle.dumps(s))
    # the native tuner is rebuilt from the configuration: the same numbers
    g = np.linspace(0, 1, 7)
    assert np.array_equal(back.tuner.evaluate(g, -g), s.tuner.evaluate(g, -g))
    assert frsmc.simulate(back).metrics() == frsmc.simulate(s).metrics()
    # frozen stays frozen: a design shared by many scenarios cannot be changed by one
    with pytest.raises(ValueError, match="read-only"):
        back.design.g[0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        back.plant.A[0, 0] = 1.0


def test_divergence_error_keeps_time_and_state():
    err = frsmc.simulate_batch([steering_any_eta(-20.0, t_final=4.0)]).errors[0]
    back = roundtrip(err)
    assert isinstance(back, frsmc.DivergenceError) and isinstance(back, ArithmeticError)
    assert back.t == err.t and 0.0 < back.t < 4.0 and back.state == err.state
    assert len(back.state) == 3 and str(back) == str(err)


def test_config_error_keeps_its_field():
    with pytest.raises(frsmc.ConfigError) as info:
        frsmc.simulate(paper_steering(), dt=-1.0)
    back = roundtrip(info.value)
    assert back.field == "dt" and isinstance(back, ValueError)
