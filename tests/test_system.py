"""Issue 19, items 1 and 3: one System for every scenario, one law schema.

* Every scenario is a :class:`frsmc.System`, run by one path (``with_overrides`` ->
  ``to_config`` -> core -> ``result_of``); the modules that run scenarios hold no test of the
  scenario's kind.
* The law's options are one table (``frsmc.schema.LAW``): a vehicle channel has every one
  (``discretization``, ``anti_windup``, ``tracking_time`` too), in Python and in its files,
  and they reach the core.
* A core error carries its location as path segments, mapped once by table to the caller's
  names; the binding raises frsmc's own classes, never a fallback ``ValueError``.
"""

from __future__ import annotations

import ast
import dataclasses
import math
import pickle
import subprocess
import sys
import warnings
from pathlib import Path

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest
import tomllib
from frsmc import _frsmc, schema
from frsmc.paper import paper_steering
from frsmc.scenario_file import dumps_scenario, loads_scenario
from frsmc.simulate import run
from frsmc.vehicles.scenario_file import vehicle_scenario_from_dict

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "python" / "frsmc"
DEG = math.pi / 180.0


@pytest.fixture(scope="module")
def heading():
    auv = fv.Remus100()
    trim = auv.trim(rpm=1525)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        block = fv.linearize(auv, trim).steering()
        design = frsmc.root_locus_design(block, zeta=0.9, wn=0.5)
    channel = fv.VehicleChannel(block, design, frsmc.RaisedSine(10 * DEG, 5.0), sampled=True)
    return fv.VehicleScenario(auv, trim, [channel], t_final=8.0), channel


# ---------------------------------------------------------------- item 1: one System


def _kind_tests(path: Path) -> list[str]:
    """``isinstance`` calls whose class names a scenario or result kind."""
    kinds = ("Scenario", "VehicleScenario", "VehicleResult", "SimulationResult", "_Vehicle")
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Call) and getattr(node.func, "id", "") == "isinstance":
            names = {
                n.id if isinstance(n, ast.Name) else getattr(n, "attr", "")
                for n in ast.walk(node.args[1])
            }
            if names & set(kinds):
                out.append(f"{path.name}:{node.lineno}")
    return out


def test_the_runners_hold_no_test_of_the_scenarios_kind():
    found = []
    for name in ("simulate", "batch", "cli", "sweep", "scenario_file"):
        found += _kind_tests(PACKAGE / f"{name}.py")
    assert not found, found


def test_every_scenario_is_a_system_and_takes_the_one_path(heading):
    vehicle, _ = heading
    single = paper_steering(t_final=1.0)
    for s in (single, vehicle):
        assert isinstance(s, frsmc.System)
        r = run(s, {})
        again = s.result_of(_frsmc.simulate(s.to_config()))
        assert np.array_equal(r.t, again.t)
        assert np.array_equal(r.channel(0).y, again.channel(0).y)
        # the single loop is channel 0, unpacked as t, y
        t, y = r
        assert np.array_equal(y, r.channel(0).y) and np.array_equal(t, r.t)
        assert tuple(r.channels) == s.channel_names


# ---------------------------------------------------------------- item 1: one concrete type


def _single_loops():
    """Single loops of every law timing and stage the flat keywords reach."""
    import frsmc.paper

    steering = frsmc.paper.paper_steering(t_final=3.0)
    return {
        "steering": steering,
        "diving": frsmc.paper.paper_diving(t_final=3.0),
        "digital, noise, delay": steering.replace(
            sampled=True, noise_std=[1e-4, 1e-4, 1e-4], delay=1, seed=7
        ),
        "held, limits, lag": steering.replace(
            sampled=True,
            discretization="held",
            max_abs_u=0.1,
            max_rate_u=0.5,
            actuator_lag=0.05,
            anti_windup="back_calculation",
        ),
        "quantised, fixed gain, sgn": steering.replace(
            sampled=True, quantization=[0.0, 1e-3, 1e-3], gain=2.0, switching=frsmc.Sign()
        ),
        "x0, record_every": steering.replace(x0=[0.1, 0.0, 0.2], record_every=3),
    }


@pytest.mark.parametrize("name", list(_single_loops()))
def test_a_single_loop_is_the_one_system_with_one_channel_bit_for_bit(name, heading):
    s = _single_loops()[name]
    general = s.as_system()
    vehicle, _ = heading
    # one concrete class: the single loop's System is of the vehicle scenario's class
    assert type(general) is type(vehicle) is frsmc.System is fv.VehicleScenario
    assert isinstance(s, frsmc.System) and type(s) is frsmc.Scenario
    a, b = frsmc.simulate(s), frsmc.simulate(general)
    assert np.array_equal(a.t, b.t) and np.array_equal(a.x, b.x)
    ch = b.channel(0)
    assert ch.name == s.output_name
    for key in ("y", "y_ref", "u", "sigma", "k", "u_command"):
        assert np.array_equal(getattr(a, key), getattr(ch, key)), key
    assert a.metrics() == ch.metrics
    # the System fields of the single loop are read through the same one-channel System
    assert s.channels[0].name == s.output_name and s.vehicle.state_names == s.state_names
    assert s.rpm is None and s.guidance is None


def test_the_bit_for_bit_check_can_fail():
    s = _single_loops()["steering"]
    other = s.as_system().replace(dt=s.dt / 2, t_final=s.t_final)
    assert not np.array_equal(frsmc.simulate(other).channel(0).y[::2], frsmc.simulate(s).y)


def _classes_with(method: str) -> set[str]:
    """``module:Class`` of every class in the package that defines ``method``."""
    out = set()
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ClassDef) and any(
                isinstance(f, ast.FunctionDef) and f.name == method for f in node.body
            ):
                out.add(f"{path.relative_to(PACKAGE).as_posix()}:{node.name}")
    return out


def test_there_is_one_concrete_scenario_class():
    # A class that turns a run's core output into a result is a scenario class: System, and
    # Scenario, its subclass adding the single loop's flat keywords. A second one fails here.
    assert _classes_with("result_of") == {"system.py:System", "scenario.py:Scenario"}
    subs, todo = set(), [frsmc.System]
    while todo:
        for sub in todo.pop().__subclasses__():
            subs.add(sub)
            todo.append(sub)
    assert subs == {frsmc.Scenario}
    assert fv.VehicleScenario is frsmc.System
    # the flat keywords are Scenario's additions: every System field is still a field there
    system_fields = {f.name for f in dataclasses.fields(frsmc.System)}
    assert system_fields <= {f.name for f in dataclasses.fields(frsmc.Scenario)}


def test_the_single_loops_channel_is_its_signals_and_metrics():
    r = frsmc.simulate(paper_steering(t_final=2.0))
    ch = r.channel("psi")
    assert ch is not r  # a view with the channel's names
    assert np.array_equal(ch.u, r.u) and np.array_equal(ch.sigma, r.sigma)
    assert ch.metrics == r.metrics() and ch.unit == "rad"
    assert r.channel(0).name == "psi" == r.scenario.output_name


def test_one_batch_result_for_every_kind(heading):
    vehicle, _ = heading
    lin = frsmc.simulate_batch([paper_steering(t_final=1.0)] * 2)
    veh = frsmc.simulate_batch([vehicle.replace(t_final=2.0)] * 2)
    assert type(lin) is type(veh) is frsmc.BatchResult
    assert lin.channel_names == () and "iae" in lin.metrics
    assert veh.channel_names == ("heading",) and "iae" in veh.metrics["heading"]
    with pytest.raises(frsmc.ConfigError, match="not both"):
        frsmc.simulate_batch([paper_steering(t_final=1.0), vehicle])


@pytest.mark.parametrize(
    ("old", "new"),
    [
        ("simulate_vehicle", "simulate"),
        ("simulate_vehicle_batch", "simulate_batch"),
        ("VehicleBatchResult", "BatchResult"),
    ],
)
def test_the_old_names_warn_and_still_work(old, new):
    with pytest.warns(DeprecationWarning, match=f"frsmc.{new}"):
        getattr(fv, old)
    from frsmc.vehicles import run_files

    with pytest.warns(DeprecationWarning, match="frsmc.run_files"):
        assert run_files.channel_units is frsmc.run_files.channel_units


def test_run_files_come_from_the_scenario(heading):
    vehicle, _ = heading
    from frsmc.run_files import RUN_FILES, VEHICLE_RUN_FILES

    assert paper_steering().run_files == RUN_FILES
    assert vehicle.run_files == VEHICLE_RUN_FILES


# ---------------------------------------------------------------- item 3: one law schema


def test_one_table_declares_the_law_of_both_kinds_of_loop():
    lti = {r.python: r for r in schema.settings_of(frsmc.Scenario)}
    chan = {r.python: r for r in schema.settings_of(fv.VehicleChannel)}
    for name, option in schema.LAW.items():
        row = lti[name]
        assert (row.core, row.toml) == (option.core, option.toml)
        # the vehicle channel's servo lag is its ``lag`` (refused: the fin servo is a state)
        crow = chan["lag" if name == "actuator_lag" else name]
        assert (crow.core, crow.toml) == (option.core, option.toml)
        differs = crow.default != option.default
        # one documented difference: the vehicle's 50 Hz sample time
        assert differs == (name == "sample_time"), name
    assert chan["sample_time"].default == 0.02 and lti["sample_time"].default == 0.01


def test_a_vehicle_channel_has_every_law_option_and_each_reaches_the_core(heading):
    vehicle, channel = heading
    base = vehicle.to_config(trajectory=False)["channels"][0]["law"]
    assert (base["discretization"], base.get("anti_windup"), base["tracking_time"]) == (
        "digital",
        None,
        1.0,
    )
    # a rudder limit the turn reaches, so that the anti-windup acts
    limited = dataclasses.replace(channel, max_abs_u=0.5 * DEG)
    back = dataclasses.replace(limited, anti_windup="back_calculation")
    cases = [
        ("discretization", "held", limited),
        ("anti_windup", "none", limited),
        ("tracking_time", 0.25, back),  # acts with back-calculation
    ]
    for key, value, against in cases:
        s = vehicle.replace(channels=[dataclasses.replace(against, **{key: value})])
        assert s.to_config()["channels"][0]["law"][key] == value
        r = frsmc.simulate(s).channel(0)
        ref = frsmc.simulate(vehicle.replace(channels=[against])).channel(0)
        # the option changed the run (the integral, in sigma, if not yet the fin)
        assert not (np.array_equal(r.u, ref.u) and np.array_equal(r.sigma, ref.sigma)), key
    with pytest.raises(frsmc.ConfigError) as err:
        dataclasses.replace(channel, anti_windup="sometimes")
    assert err.value.field == "anti_windup" and "'sometimes'" in str(err.value)


def test_a_vehicle_file_reads_and_writes_every_law_option():
    path = ROOT / "examples" / "remus100_reference_manoeuvre.toml"
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    data["simulation"]["t_final"] = 2.0
    ctl = data["channels"][0]["controller"]
    ctl.update(discretization="held", anti_windup="back_calculation", tracking_time=0.5)
    s = vehicle_scenario_from_dict(data)
    c = s.channels[0]
    assert (c.discretization, c.anti_windup, c.tracking_time) == ("held", "back_calculation", 0.5)
    text = dumps_scenario(s)
    assert 'discretization = "held"' in text and "tracking_time = 0.5" in text
    back = loads_scenario(text)
    assert back.to_config() == s.to_config()
    ctl["anti_windup"] = "never"
    with pytest.raises(frsmc.ConfigError) as err:
        vehicle_scenario_from_dict(data)
    assert err.value.field == "channels[0].controller.anti_windup"


# ---------------------------------------------------------------- errors: one mapping


def test_a_core_error_carries_its_path_and_is_named_once_by_table(heading):
    vehicle, channel = heading
    with pytest.raises(frsmc.ConfigError) as err:
        frsmc.simulate(vehicle, channels=[dataclasses.replace(channel, sample_time=0.015)])
    assert err.value.field == "channels[0].sample_time", str(err.value)
    assert err.value.__cause__.path == ("channels", 0, "law", "sample_time")
    with pytest.raises(frsmc.ConfigError) as err:
        frsmc.simulate(paper_steering(t_final=1.0), dt=-1.0)
    assert err.value.field == "dt" and err.value.__cause__.path == ("solver", "dt")
    # the path and the field survive pickling, and the class stays a ValueError
    back = pickle.loads(pickle.dumps(err.value.__cause__))
    assert back.path == ("solver", "dt") and back.field == "solver.dt"
    assert isinstance(back, ValueError) and isinstance(back, frsmc.ConfigError)


@pytest.mark.parametrize(
    ("core", "python"),
    [
        ("channels[1].law.sample_time", "channels[1].sample_time"),
        ("channels[0].law.actuator.max_abs", "channels[0].max_abs_u"),
        ("channels[0].law.anti_windup", "channels[0].anti_windup"),
        ("channels[0].law.tracking_time", "channels[0].tracking_time"),
        ("channels[0].nominal.a[1][2]", "channels[0].plant.A[1][2]"),
        ("channels[0].law.switching.boundary_layer", "channels[0].switching.phi"),
        ("plant.vehicle.mass", "vehicle.mass"),
        ("plant.trim.state", "trim.state"),
        ("solver.dt", "dt"),
        ("law.actuator.max_abs", "max_abs_u"),
    ],
)
def test_the_table_names_core_paths_of_every_kind(core, python):
    assert schema.user_field(core, "python") == python


def test_the_binding_refuses_to_load_without_frsmcs_exception_classes(tmp_path):
    # a package whose errors module lacks the classes: the native module must not load
    # (it would otherwise raise plain ValueErrors the caller does not catch as ConfigError)
    code = (
        "import sys, types\n"
        f"pkg = types.ModuleType('frsmc'); pkg.__path__ = [{str(PACKAGE)!r}]\n"
        "sys.modules['frsmc'] = pkg\n"
        "sys.modules['frsmc.errors'] = types.ModuleType('frsmc.errors')\n"
        "try:\n"
        "    import frsmc._frsmc\n"
        "except (AttributeError, ImportError) as exc:\n"
        "    print('refused:', type(exc).__name__)\n"
        "else:\n"
        "    print('loaded')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.startswith("refused:"), out.stdout + out.stderr


# ---------------------------------------------------------------- bad input on the new types


def test_bad_channels_and_vehicles_name_the_field_as_written(heading):
    vehicle, channel = heading
    # a channel on a state the vehicle does not have
    with pytest.raises(frsmc.ConfigError) as err:
        frsmc.simulate(vehicle, channels=[dataclasses.replace(channel, states=("v", "r", "yaw"))])
    assert err.value.field == "channels[0].states" and "'yaw'" in str(err.value)
    # two channels on one command
    twin = dataclasses.replace(channel, name="heading 2")
    with pytest.raises(frsmc.ConfigError) as err:
        frsmc.simulate(vehicle, channels=[channel, twin])
    assert (err.value.field or "").startswith("channels[1]"), str(err.value)
    # a vehicle name that does not exist, in a file
    data = tomllib.loads(
        (ROOT / "examples" / "remus100_reference_manoeuvre.toml").read_text(encoding="utf-8")
    )
    data["vehicle"]["model"] = "remus600"
    with pytest.raises(frsmc.ConfigError) as err:
        vehicle_scenario_from_dict(data)
    assert err.value.field == "vehicle.model" and "'remus600'" in str(err.value)
    # NPS AUV II commands of the wrong length
    nps = fv.NpsAuv2()
    with pytest.raises(frsmc.ConfigError) as err:
        nps.rhs(np.zeros(17), np.zeros(3))
    assert "command" in (err.value.field or ""), str(err.value)
    # not a scenario at all
    with pytest.raises(frsmc.ConfigError) as err:
        frsmc.simulate(object())  # type: ignore[arg-type]
    assert err.value.field == "scenario"


def test_pickles_of_the_old_scenario_classes_load_and_run_the_same():
    # pickled by the release before the one concrete System (tests/data/README.md)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)  # the short runs' run checks
        data = pickle.loads(
            (ROOT / "tests" / "data" / "scenarios_pickled_at_93d9f83.pkl").read_bytes()
        )
        single, vehicle = data["single"], data["vehicle"]
        assert type(single) is frsmc.Scenario and type(vehicle) is frsmc.System
        assert np.array_equal(frsmc.simulate(single).y, data["y_single"])
        assert np.array_equal(frsmc.simulate(vehicle).channel(0).y, data["y_vehicle"])
        # a field added since (sources) takes its default; replace() works on the old copy
        assert vehicle.sources == {} and vehicle.replace(t_final=0.5).t_final == 0.5
        assert np.array_equal(data["result"].y, data["y_single"])
        assert data["result"].scenario.k0 == single.k0
