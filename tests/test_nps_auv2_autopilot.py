"""The NPS AUV II behind the seams written for the REMUS 100: its trim at 1000 rpm, the
steering and diving blocks of ``linearize``, ``design_autopilot`` flying a heading-and-depth
manoeuvre, the baseline channels on it, and bad input named as written."""

from __future__ import annotations

import json
import math
from pathlib import Path

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest

DATA = json.loads((Path(__file__).parent / "data" / "npsauv2_reference.json").read_text())

MANOEUVRE, DEPTH = fv.NPS_AUV2_MANOEUVRE, fv.NPS_AUV2_DEPTH_DESIGN


@pytest.fixture(scope="module")
def trim1000() -> fv.Trim:
    return fv.NpsAuv2().trim(rpm=1000.0)


def test_trim_at_1000_rpm(trim1000):
    t = trim1000
    assert t.vehicle == "nps_auv2" and t.residual < 1e-12
    # The propeller balances the drag where prop = 0.012 n_p / u = 1: u = 0.012 * 1000 rpm.
    assert t.speed == pytest.approx(0.012 * 1000 * 2 * math.pi / 60, rel=1e-9)
    # The reference's 300 s straight run from 1.5 m/s is still closing in from above.
    straight = DATA["straight_run_1000rpm"]["state"][0]
    assert 0.0 < straight - t.speed < 5e-4
    for name in ("v", "w", "phi", "theta", "delta_r", "delta_s", "delta_bp", "delta_bs"):
        assert abs(t[name]) < 1e-12, name
    assert t.rpm == 1000.0 and t["n_c"] == 1000.0
    np.testing.assert_array_equal(t.command, t.state[12:])


def test_speed_trim_inverts_the_rpm_trim(trim1000):
    t = fv.NpsAuv2().trim(speed=trim1000.speed)
    assert t.rpm == pytest.approx(1000.0, rel=1e-9)


def test_steering_and_diving_blocks(trim1000):
    lin = fv.linearize(fv.NpsAuv2(), trim1000)
    assert lin.A.shape == (17, 17) and lin.B.shape == (17, 5)
    steering, diving = lin.steering(warn=False), lin.diving(warn=False)
    assert steering.states == ("v", "r", "psi") and steering.input == "delta_r"
    assert diving.states == ("q", "theta", "z") and diving.input == "delta_s"
    # Both blocks stable apart from the free integrator of psi and z.
    for block in (steering, diving):
        eig = np.sort(np.linalg.eigvals(block.A).real)
        assert abs(eig[-1]) < 1e-9 and np.all(eig[:-1] < 0)
    # A positive rudder turns the NPS AUV II to port (negative r), a positive stern plane
    # pitches it nose down at first (negative q'), as in the reference model's signs.
    assert steering.b[1] < 0 and diving.b[0] < 0
    # The depth rate is -u theta at the trim.
    assert diving.A[2, 1] == pytest.approx(-trim1000.speed, rel=1e-8)
    # Jacobian columns of smooth terms (surge, stern plane) against a plain central
    # difference of the core (the cross-flow drag's |v| v is not smooth at the trim).
    auv, x, u = fv.NpsAuv2(), trim1000.state.copy(), trim1000.command
    for j in (6, 13):
        h = 1e-5
        xp, xm = x.copy(), x.copy()
        xp[j] += h
        xm[j] -= h
        np.testing.assert_allclose(
            lin.A[:, j], (auv.rhs(xp, u) - auv.rhs(xm, u)) / (2 * h), rtol=1e-6, atol=1e-9
        )


def test_a_remus_trim_is_refused(trim1000):
    remus = fv.Remus100().trim(rpm=1525)
    with pytest.raises(frsmc.ConfigError) as e:
        fv.linearize(fv.NpsAuv2(), remus)
    assert e.value.field == "trim"
    with pytest.raises(frsmc.ConfigError) as e:
        fv.baseline_scenario(fv.NpsAuv2(), remus, depth=5.0, heading=None, t_final=1.0)
    assert e.value.field == "trim"


@pytest.fixture(scope="module")
def flown() -> fv.VehicleResult:
    scenario = fv.design_autopilot(fv.NpsAuv2(), manoeuvre=MANOEUVRE, depth=DEPTH)
    assert scenario.to_config()["plant"]["type"] == "nps_auv2"
    return frsmc.simulate(scenario)


def test_design_autopilot_flies_heading_and_depth(flown):
    r = flown
    assert r.state_names == fv.NpsAuv2.state_names and r.x.shape[0] == 17
    heading, depth = r.channel("heading").metrics, r.channel("depth").metrics
    assert heading["final_value"] == pytest.approx(math.radians(30.0), abs=1e-4)
    assert depth["final_value"] == pytest.approx(10.0, abs=1e-3)
    assert heading["overshoot"] < 0.01 and depth["overshoot"] < 0.02
    assert heading["settling_time"] < 60.0 and depth["settling_time"] < 90.0
    # Within the NPS AUV II's 20 deg fins, the stern plane at its stop for a moment at most.
    assert heading["max_abs_fin"] < math.radians(20.0)
    assert depth["saturation_time"] < 2.0
    # The propeller held at 1000 rpm, the bow planes centred throughout.
    np.testing.assert_array_equal(r["n_c"], 1000.0)
    assert np.all(r["delta_bp"] == 0.0) and np.all(r["delta_bs"] == 0.0)


def test_baseline_channels_run_on_it(trim1000):
    s = fv.baseline_scenario(fv.NpsAuv2(), trim1000, depth=5.0, heading=None, t_final=30.0)
    r = frsmc.simulate(s)
    assert r.channel("depth").input == "delta_s_c"
    assert r.channel("depth").metrics["final_value"] == r["z"][-1]


def test_bad_input_is_named(trim1000):
    auv = fv.NpsAuv2()
    lin = fv.linearize(auv, trim1000)
    steering = lin.steering(warn=False)
    design = frsmc.root_locus_design(steering, zeta=0.9, wn=0.5)
    ref = frsmc.StepReference(0.1)
    # A channel on a state the vehicle does not have.
    bad = fv.VehicleChannel(steering, design, ref, states=("v", "r", "chi"))
    with pytest.raises(frsmc.ConfigError) as e:
        frsmc.simulate(fv.VehicleScenario(auv, trim1000, [bad], t_final=1.0))
    assert e.value.field == "channels[0].states" and "'chi'" in str(e.value)
    # The NPS AUV II's bow plane is a fin of its own (command 2) ...
    from frsmc.vehicles.scenario import channel_fin, input_indices

    assert channel_fin("delta_bp", "channels[0].input", "nps_auv2") == "delta_bp"
    assert input_indices("nps_auv2")["delta_bp"] == input_indices("nps_auv2")["delta_bp_c"] == 2
    # ... but not the input of the rudder's block: the design would drive another actuator
    other = fv.VehicleChannel(steering, design, ref, input="delta_bp")
    with pytest.raises(frsmc.ConfigError) as e:
        fv.VehicleScenario(auv, trim1000, [other], t_final=1.0).to_config()
    assert e.value.field == "channels[0].input" and "'delta_r'" in str(e.value)
    # Two channels on one command.
    twice = [
        fv.VehicleChannel(steering, design, ref),
        fv.VehicleChannel(steering, design, ref, name="again"),
    ]
    with pytest.raises(frsmc.ConfigError) as e:
        frsmc.simulate(fv.VehicleScenario(auv, trim1000, twice, t_final=1.0))
    assert e.value.field == "channels[1].input"
    # x0 of the REMUS 100's length.
    with pytest.raises(frsmc.ConfigError) as e:
        good = fv.VehicleChannel(steering, design, ref)
        fv.VehicleScenario(auv, trim1000, [good], t_final=1.0, x0=np.zeros(15)).to_config()
    assert e.value.field == "x0" and "(17,)" in str(e.value)


NPS_FILE = """
name = "nps turn"
[vehicle]
model = "nps_auv2"
current_speed = 0.2
[trim]
rpm = 1000
[simulation]
t_final = 20.0
[[channels]]
kind = "frsmc"
block = "steering"
[channels.design]
zeta = 0.9
wn = 0.5
[channels.reference]
type = "step"
value = 0.3
[[channels]]
kind = "baseline_depth"
setpoint = 5.0
"""


def test_toml_vehicle_model_nps_auv2_round_trips():
    from frsmc.scenario_file import dumps_scenario, loads_scenario

    s = loads_scenario(NPS_FILE)
    assert isinstance(s.vehicle, fv.NpsAuv2) and s.vehicle.current_speed == 0.2
    assert s.trim.vehicle == "nps_auv2" and s.trim.rpm == 1000.0
    text = dumps_scenario(s)
    assert 'model = "nps_auv2"' in text
    r1, r2 = frsmc.simulate(s), frsmc.simulate(loads_scenario(text))
    np.testing.assert_array_equal(r1.x, r2.x)
    assert r1.x.shape[0] == 17


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (('model = "nps_auv2"', 'model = "nps_auv3"'), "vehicle.model"),
        (("current_speed = 0.2", "mass = 30.0"), "vehicle.mass"),
        (('block = "steering"', 'states = ["v", "r", "chi"]\ninput = "delta_r"\noutput = "psi"'),
         "channels[0].states[2]"),
    ],
)  # fmt: skip
def test_toml_errors_name_the_key(edit, field):
    from frsmc.scenario_file import loads_scenario

    with pytest.raises(frsmc.ConfigError) as e:
        loads_scenario(NPS_FILE.replace(*edit))
    assert e.value.field == field, str(e.value)


def test_a_held_rpm_beyond_the_limit_is_named_rpm(trim1000):
    s = fv.baseline_scenario(
        fv.NpsAuv2(), trim1000, depth=5.0, heading=None, t_final=1.0, rpm=1600.0
    )
    with pytest.raises(frsmc.ConfigError) as e:
        frsmc.simulate(s)
    assert e.value.field == "rpm" and "1500" in str(e.value)


def test_frsmc_run_on_an_nps_file_writes_its_own_states(tmp_path):
    # The run's files name the NPS AUV II's 17 states and 5 commands (a REMUS-only writer
    # failed on the state count).
    from frsmc import cli

    path = tmp_path / "nps.toml"
    path.write_text(NPS_FILE, encoding="utf-8")
    assert cli.main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 0
    header = (tmp_path / "out" / "timeseries.csv").read_text(encoding="utf-8").splitlines()[0]
    for name in (*fv.NpsAuv2.state_names, *fv.NpsAuv2.command_names):
        assert f",{name} [" in header, name
    arrays = np.load(tmp_path / "out" / "timeseries.npz")
    assert tuple(arrays["state_names"]) == fv.NpsAuv2.state_names
    assert arrays["x"].shape[0] == 17 and arrays["u"].shape[0] == 5
