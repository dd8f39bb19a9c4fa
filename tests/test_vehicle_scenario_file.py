"""Vehicle scenarios as TOML files (docs/scenario-files.md, "Vehicle scenarios"): the examples
load to what the Python builders make (the same run, bit for bit), the writer round-trips,
and every bad input is a ConfigError naming the file's key and the file."""

from __future__ import annotations

import copy
import math
import re
from pathlib import Path
from typing import Any

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest
import tomllib
from frsmc.scenario_file import dumps_scenario, load_scenario, loads_scenario, scenario_from_dict
from frsmc.vehicles.scenario_file import BLOCKS, VEHICLE_SCHEMA

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
MANOEUVRE = EXAMPLES / "remus100_reference_manoeuvre.toml"
BASELINE = EXAMPLES / "remus100_baseline.toml"


def same_run(a: Any, b: Any) -> None:
    """Two vehicle runs equal bit for bit: every state, command, channel signal, metric."""
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.u, b.u)
    assert list(a.channels) == list(b.channels)
    for name, ca in a.channels.items():
        cb = b.channels[name]
        for sig in ("y", "y_ref", "u", "u_nominal", "u_switch", "sigma", "k", "u_command"):
            np.testing.assert_array_equal(getattr(ca, sig), getattr(cb, sig), err_msg=sig)
        assert ca.metrics == cb.metrics
    assert a.steps == b.steps


@pytest.fixture(scope="module")
def manoeuvre_runs() -> tuple[Any, Any]:
    return frsmc.simulate(load_scenario(MANOEUVRE)), frsmc.simulate(fv.design_autopilot())


def test_the_manoeuvre_file_is_design_autopilot_bit_for_bit(manoeuvre_runs) -> None:
    from_file, built = manoeuvre_runs
    same_run(from_file, built)
    assert from_file.scenario.name == built.scenario.name
    assert from_file.scenario.to_config() == built.scenario.to_config()
    # and it is the manoeuvre: 30 m and 50 deg reached
    assert from_file.channel("depth").metrics["final_value"] == pytest.approx(30.0, abs=0.1)
    assert from_file.channel("heading").metrics["final_value"] == pytest.approx(
        math.radians(50.0), abs=1e-3
    )


def test_the_baseline_file_is_baseline_scenario_bit_for_bit() -> None:
    auv = fv.Remus100(current_speed=0.5, current_direction=math.radians(170.0))
    still = fv.Remus100(current_speed=0.0, current_direction=math.radians(170.0))
    built = fv.baseline_scenario(
        auv,
        still.trim(rpm=1525.0),
        depth=30.0,
        heading=math.radians(50.0),
        t_final=200.0,
        x0=np.zeros(15),
        rpm=1525.0,
        name="baseline autopilot",
    )
    from_file = load_scenario(BASELINE)
    assert from_file.to_config() == built.to_config()
    a, b = frsmc.simulate(from_file), frsmc.simulate(built)
    same_run(a, b)
    # the reference simulator's published end values (issue 12): 29.73 m and 49.999 deg
    assert a.channel("depth").metrics["final_value"] == pytest.approx(29.73, abs=0.005)
    assert math.degrees(a.channel("heading").metrics["final_value"]) == pytest.approx(
        49.999, abs=0.005
    )


@pytest.mark.parametrize("path", [MANOEUVRE, BASELINE], ids=lambda p: p.stem)
def test_the_examples_round_trip(path: Path) -> None:
    s = load_scenario(path)
    text = dumps_scenario(s)
    back = loads_scenario(text)
    assert back.to_config() == s.to_config()
    assert dumps_scenario(back) == text
    same_run(frsmc.simulate(back, t_final=5.0), frsmc.simulate(s, t_final=5.0))


def _unusual() -> fv.VehicleScenario:
    """A scenario off every default: a block of the vehicle's own choosing on a trim in the
    current, a placed surface, a fixed gain and the sign function, a rate limit, sensor
    noise, quantisation and a delay; the baseline's depth channel with its own gains."""
    auv = fv.Remus100(current_speed=0.3, current_direction=1.0, t_fin=0.08, mass=31.0)
    trim = auv.trim(rpm=1200.0, heading=0.3, depth=5.0)
    lin = fv.linearize(auv, trim)
    block = lin.subsystem(("p", "r", "psi"), "delta_r", "psi", warn=False)
    heading = fv.VehicleChannel(
        block,
        frsmc.place_surface(block, poles=[-0.3, -0.4, -2.0]),
        frsmc.StepReference(0.2, time=1.0),
        gain=frsmc.FixedGain(0.01),
        switching=frsmc.Sign(),
        sample_time=0.04,
        sampled=True,
        max_abs_u=0.1,
        max_rate_u=0.5,
        noise_std=[1e-4, 1e-4, 1e-3],
        quantization=[0.0, 0.0, 1e-4],
        delay=1,
        name="yaw",
    )
    depth = fv.BaselineChannel(
        "depth", 6.0, fv.BaselineAutopilot(kp_z=0.12, wn_d=0.2), sample_time=0.04
    )
    return fv.VehicleScenario(
        auv,
        trim,
        [heading, depth],
        t_final=4.0,
        dt=0.02,
        delta_s=None,
        x0=np.asarray(trim.state) + 0.01,
        record_every=3,
        settling_band=0.05,
        name="unusual",
    )


def test_a_scenario_off_every_default_round_trips_bit_for_bit() -> None:
    s = _unusual()
    text = dumps_scenario(s)
    assert "in_current = true" in text  # the trim was taken in the current
    assert 'states = ["p", "r", "psi"]' in text and "block" not in text
    assert 'method = "place"' not in text  # a placed surface is written by its coefficients
    back = loads_scenario(text)
    assert back.to_config() == s.to_config()
    same_run(frsmc.simulate(back), frsmc.simulate(s))


def test_a_channel_on_another_trim_is_written_by_its_matrices() -> None:
    s = fv.design_autopilot()
    other = fv.linearize(fv.Remus100(), fv.Remus100().trim(rpm=1000.0)).steering(warn=False)
    chan = fv.VehicleChannel(
        other, frsmc.root_locus_design(other, zeta=0.8, wn=0.4), frsmc.ConstantReference(0.1)
    )
    s = s.replace(channels=[chan, s.channels[1]], t_final=3.0)
    text = dumps_scenario(s)
    assert "[channels.plant]" in text and 'method = "explicit"' in text
    back = loads_scenario(text)
    assert back.to_config() == s.to_config()
    same_run(frsmc.simulate(back), frsmc.simulate(s))


def test_an_explicit_trim_is_written_when_no_search_gives_it() -> None:
    s = fv.design_autopilot()
    t = s.trim
    nudged = fv.Trim(
        state=np.asarray(t.state) + 1e-9, command=t.command, residual=t.residual, iterations=0
    )
    s = s.replace(trim=nudged, t_final=2.0)
    text = dumps_scenario(s)
    assert "[trim]\nstate = [" in text
    back = loads_scenario(text)
    assert back.to_config() == s.to_config()


def test_the_blocks_are_the_linearisations_named_blocks() -> None:
    auv = fv.Remus100()
    lin = fv.linearize(auv, auv.trim(rpm=1525.0))
    steering, diving = lin.steering(warn=False), lin.diving(warn=False)
    assert BLOCKS["steering"] == (steering.states, steering.input, steering.output)
    assert BLOCKS["diving"] == (diving.states, diving.input, diving.output)


def test_a_reference_model_in_a_linear_file_round_trips() -> None:
    text = (EXAMPLES / "paper_steering.toml").read_text()
    head, _, rest = text.partition("[reference]")
    tail = rest[rest.index("\n[") :] if "\n[" in rest else ""
    text = (
        head
        + '[reference]\ntype = "reference_model"\nvalue = 1.0\nomega = 0.3\nmax_rate = 0.05\n'
        + "wrap = true\nt_final = 60.0\ndt = 0.01\n"
        + tail
    )
    s = loads_scenario(text)
    ref = frsmc.ReferenceModel(1.0, omega=0.3, max_rate=0.05, wrap=True, t_final=60.0, dt=0.01)
    assert s.reference == ref
    back = loads_scenario(dumps_scenario(s))
    assert back.reference == ref
    with pytest.raises(frsmc.ConfigError) as err:
        loads_scenario(text.replace("wrap = true", "wrap = 1"))
    assert err.value.field == "reference.wrap"


# ---------------------------------------------------------------- bad input


def _base() -> dict[str, Any]:
    return tomllib.loads(MANOEUVRE.read_text())


def _drop_block(d: dict[str, Any], i: int, **names: Any) -> None:
    del d["channels"][i]["block"]
    d["channels"][i].update(names)


BAD = [
    ("unknown top-level key", lambda d: d.update(vehicel={}), "vehicel"),
    ("unknown vehicle parameter", lambda d: d["vehicle"].update(mas=30.0), "vehicle.mas"),
    (
        "vehicle parameter of a wrong type",
        lambda d: d["vehicle"].update(mass="heavy"),
        "vehicle.mass",
    ),
    ("non-physical vehicle", lambda d: d["vehicle"].update(mass=-1.0), "vehicle.mass"),
    ("no trim", lambda d: d["trim"].pop("rpm"), "trim"),
    ("trim out of range", lambda d: d["trim"].update(rpm=5000.0), "trim.rpm"),
    ("unknown run setting", lambda d: d["simulation"].update(tfinal=3.0), "simulation.tfinal"),
    ("bad step", lambda d: d["simulation"].update(dt=-0.01), "simulation.dt"),
    ("bad start", lambda d: d["simulation"].update(start="moving"), "simulation.start"),
    ("held rpm of a wrong type", lambda d: d["simulation"].update(rpm="fast"), "simulation.rpm"),
    ("no channels", lambda d: d.pop("channels"), "channels"),
    ("unknown channel kind", lambda d: d["channels"][0].update(kind="pid"), "channels[0].kind"),
    ("unknown channel key", lambda d: d["channels"][1].update(statez=["q"]), "channels[1].statez"),
    (
        "a state that does not exist",
        lambda d: _drop_block(d, 1, states=["q", "theta", "depth"], input="delta_s", output="z"),
        "channels[1].states[2]",
    ),
    (
        "an output that is not a state of the channel",
        lambda d: _drop_block(d, 1, states=["q", "theta", "z"], input="delta_s", output="w"),
        "channels[1].output",
    ),
    (
        "an unknown fin",
        lambda d: _drop_block(d, 1, states=["q", "theta", "z"], input="flap", output="z"),
        "channels[1].input",
    ),
    (
        "two channels on one fin",
        lambda d: d["channels"][1].update(block="steering"),
        "channels[1].block",
    ),
    (
        "two channels on one fin, one of them the baseline's",
        lambda d: d["channels"].__setitem__(1, {"kind": "baseline_heading", "setpoint": 1.0}),
        "channels[1].kind",
    ),
    (
        "a design for a different state set",
        lambda d: d["channels"][0].update(
            design={"method": "explicit", "g": [0.4, 0.4], "lambda": 0.1}
        ),
        "channels[0].design.g",
    ),
    (
        "an explicit block of another order than its states",
        lambda d: _drop_block(
            d,
            0,
            states=["v", "r", "psi"],
            input="delta_r",
            output="psi",
            plant={"A": [[-1.0, 0.0], [1.0, 0.0]], "b": [1.0, 0.0], "c": [0.0, 1.0]},
        ),
        "channels[0].plant.b",
    ),
    (
        "an unknown design method",
        lambda d: d["channels"][0]["design"].update(method="lqr"),
        "channels[0].design.method",
    ),
    (
        "a design that cannot be made",
        lambda d: d["channels"][0]["design"].update(zeta=1.5),
        "channels[0].design.zeta",
    ),
    (
        "block and states",
        lambda d: d["channels"][0].update(states=["v", "r", "psi"]),
        "channels[0].states",
    ),
    (
        "unknown law key",
        lambda d: d["channels"][0]["controller"].update(boundry=0.1),
        "channels[0].controller.boundry",
    ),
    (
        "a servo lag on a vehicle channel (the fin servo is the vehicle's own state)",
        lambda d: d["channels"][0].setdefault("actuator", {}).update(lag=0.1),
        "channels[0].actuator.lag",
    ),
    (
        "sample time not a multiple of dt",
        lambda d: d["channels"][0]["controller"].update(sample_time=0.015),
        "channels[0].controller.sample_time",
    ),
    (
        "law setting of a wrong type",
        lambda d: d["channels"][0]["controller"].update(sampled=1),
        "channels[0].controller.sampled",
    ),
    (
        "a servo lag on the vehicle",
        lambda d: d["channels"][0].update(actuator={"lag": 0.1}),
        "channels[0].actuator.lag",
    ),
    (
        "a negative fin limit",
        lambda d: d["channels"][0].update(actuator={"max_abs": -0.1}),
        "channels[0].actuator.max_abs",
    ),
    (
        "noise of the wrong length",
        lambda d: d["channels"][0].update(sensor={"noise_std": [0.1]}),
        "channels[0].sensor.noise_std",
    ),
    ("no reference", lambda d: d["channels"][0].pop("reference"), "channels[0].reference"),
    (
        "unknown reference key",
        lambda d: d["channels"][0]["reference"].update(omga=1.0),
        "channels[0].reference.omga",
    ),
    (
        "a bad reference model",
        lambda d: d["channels"][0]["reference"].update(omega=-1.0),
        "channels[0].reference.omega",
    ),
    (
        "a baseline gain of the other channel",
        lambda d: d["channels"].__setitem__(
            1, {"kind": "baseline_depth", "setpoint": 30.0, "gains": {"wn_d": 0.1}}
        ),
        "channels[1].gains.wn_d",
    ),
    (
        "a negative baseline gain",
        lambda d: d["channels"].__setitem__(
            1, {"kind": "baseline_depth", "setpoint": 30.0, "gains": {"kp_z": -0.1}}
        ),
        "channels[1].gains.kp_z",
    ),
    (
        "a baseline without its set point",
        lambda d: d["channels"].__setitem__(1, {"kind": "baseline_depth"}),
        "channels[1].setpoint",
    ),
    (
        "two channels of one name",
        lambda d: d["channels"][1].update(name="heading"),
        "channels[1].name",
    ),
]


@pytest.mark.parametrize("change, field", [(c, f) for _, c, f in BAD], ids=[n for n, _, _ in BAD])
def test_bad_input_names_the_key_the_value_and_the_file(change, field) -> None:
    data = copy.deepcopy(_base())
    change(data)
    with pytest.raises(frsmc.ConfigError) as err:
        scenario_from_dict(data, source="my_auv.toml")
    assert err.value.field == field
    message = str(err.value)
    assert message.startswith(f"{field}:"), message
    assert message.endswith("(in my_auv.toml)"), message


def test_a_bad_file_names_itself(tmp_path) -> None:
    path = tmp_path / "auv.toml"
    path.write_text(MANOEUVRE.read_text().replace("wn = 0.5", 'wn = "fast"', 1))
    with pytest.raises(frsmc.ConfigError, match=re.escape(f"(in {path})")) as err:
        load_scenario(path)
    assert err.value.field == "channels[0].design.wn"
    assert "'fast'" in str(err.value)


def test_the_schema_lists_every_table_the_reader_checks() -> None:
    assert VEHICLE_SCHEMA["vehicle"] == frozenset(
        {"model", *fv.Remus100.defaults(), *fv.NpsAuv2.defaults()}
    )
    defaults = fv.BaselineAutopilot().to_config()
    assert VEHICLE_SCHEMA["channels[].gains.depth"] == frozenset(defaults["depth"])
    assert VEHICLE_SCHEMA["channels[].gains.heading"] == frozenset(defaults["heading"])
    # the run's settings are the linear file's [simulation] keys that a VehicleScenario has
    assert {"t_final", "dt", "x0", "record_every", "start", "rpm"} <= VEHICLE_SCHEMA["simulation"]
    # the record limit is every System's (issue 19), no longer the single loop's alone
    assert "max_record_bytes" in VEHICLE_SCHEMA["simulation"]


def test_every_vehicle_key_is_documented() -> None:
    doc = (Path(__file__).resolve().parents[1] / "docs" / "scenario-files.md").read_text()
    section = doc[doc.index("## Vehicle scenarios") :]
    keys = {k for name, ks in VEHICLE_SCHEMA.items() if name != "vehicle" for k in ks}
    keys |= {"model", "current_speed", "current_direction", "mass", "t_fin", "rudder_max"}
    forms = ("`{}`", "`[{}]`", "`[channels.{}]`")
    missing = sorted(k for k in keys if not any(f.format(k) in section for f in forms))
    assert not missing, f"vehicle keys not in docs/scenario-files.md: {missing}"
