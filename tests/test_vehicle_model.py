"""The REMUS 100 derivative of frsmc.vehicles (computed by the core) against an independent
NumPy implementation of the model written from the equations (tests/vehicle_oracle.py), and
against the reference implementation's own numbers (tests/data/remus100_reference.json)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import frsmc
import numpy as np
import pytest
from frsmc.vehicles import COMMAND_NAMES, STATE_NAMES, Remus100
from vehicle_oracle import Model

DATA = Path(__file__).parent / "data" / "remus100_reference.json"


def random_states(rng, n):
    """States over the envelope, actuators often beyond their limits (up to 1.5x)."""
    lo = np.array([-50, -50, 0, -0.5, -1.2, -np.pi, -0.5, -0.6, -0.6, -0.5, -0.5, -0.6])
    hi = np.array([50, 50, 60, 0.5, 1.2, np.pi, 2.8, 0.6, 0.6, 0.5, 0.5, 0.6])
    x = rng.uniform(lo, hi, size=(n, 12))
    act = rng.uniform([-0.4, -0.4, -2300], [0.4, 0.4, 2300], size=(n, 3))
    cmd = rng.uniform([-0.3, -0.3, -1600], [0.3, 0.3, 1600], size=(n, 3))
    return np.hstack([x, act]), cmd


def close(got, want, rtol):
    scale = np.maximum(np.abs(want), 1e-9 * np.max(np.abs(want)))
    return float(np.max(np.abs(got - want) / scale))


@pytest.mark.parametrize(("vc", "beta"), [(0.0, 0.0), (0.5, math.radians(170)), (1.3, -2.0)])
def test_derivative_matches_numpy_oracle(vc, beta):
    rng = np.random.default_rng(int(vc * 10) + 7)
    xs, us = random_states(rng, 200)
    auv = Remus100(current_speed=vc, current_direction=beta)
    oracle = Model(vc, beta)
    many = auv.rhs(xs, us)
    saturated = 0
    for k in range(xs.shape[0]):
        want = oracle.rhs(xs[k], us[k])
        got = auv.rhs(xs[k], us[k])
        assert close(got, want, 1e-12) <= 1e-12, (k, got - want)
        np.testing.assert_array_equal(many[k], got)  # the vectorised call is the same numbers
        saturated += bool(np.any(np.abs(xs[k, 12:]) > [0.2618, 0.2618, 1525]))
    assert saturated > 50


def test_oracle_can_tell_a_wrong_model():
    # The comparison is sharp: the propeller's roll moment unscaled (no /10) is caught.
    rng = np.random.default_rng(1)
    xs, us = random_states(rng, 5)
    xs[:, 14] = 1000.0
    auv = Remus100(roll_moment_scale=1.0)
    oracle = Model()
    assert (
        max(close(auv.rhs(x, u), oracle.rhs(x, u), 1e-12) for x, u in zip(xs, us, strict=True))
        > 1e-3
    )


def test_reference_cases():
    data = json.loads(DATA.read_text())
    for case in data["derivative_cases"]:
        auv = Remus100(
            current_speed=case["current_speed"], current_direction=case["current_direction"]
        )
        got = auv.rhs(case["state"], case["command"])
        assert close(got, np.array(case["derivative"]), 1e-10) <= 1e-10


def test_spec_numbers():
    d = Remus100().derived
    assert d["mass"] == pytest.approx(31.029385, abs=5e-7)
    np.testing.assert_allclose(
        d["added_mass"], [0.838909, 29.437637, 29.437637, 0.033605, 3.426210, 3.426210], atol=5e-7
    )
    assert d["omega_roll"] == pytest.approx(6.206727, abs=5e-7)
    assert d["omega_pitch"] == pytest.approx(0.902985, abs=5e-7)
    oracle = Model()
    np.testing.assert_allclose(d["M"], oracle.M, rtol=1e-14, atol=1e-14)
    assert d["cd_2d"] == pytest.approx(oracle.cd2d, rel=1e-15)


def test_names_and_units():
    auv = Remus100()
    assert auv.state_names == STATE_NAMES and len(STATE_NAMES) == 15
    assert COMMAND_NAMES == ("delta_r_c", "delta_s_c", "n_c")
    assert STATE_NAMES[:3] == ("x", "y", "z") and STATE_NAMES[12:] == ("delta_r", "delta_s", "n")
    assert auv.state_units["psi"] == "rad" and auv.state_units["n"] == "rpm"
    assert auv.command_units["n_c"] == "rpm"
    assert frsmc.vehicles.Remus100 is Remus100


def test_positive_rudder_gives_positive_yaw_rate():
    x = np.zeros(15)
    x[6], x[12], x[14] = 2.0, 0.1, 1200.0
    assert Remus100().rhs(x, [0.1, 0.0, 1200.0])[11] > 0


def test_domain_error_at_ninety_degrees_pitch():
    auv = Remus100()
    x = np.zeros(15)
    assert auv.domain_error(x) is None
    x[4] = math.pi / 2
    assert "90" in auv.domain_error(x)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"mass": 0.0}, "mass"),
        ({"mass": -2.0}, "mass"),
        ({"diameter": 0.0}, "diameter"),
        ({"r_g": [0.0, 0.0, -0.01]}, "r_g[2]"),
        ({"r_g": [0.0, 0.0, 0.0]}, "r_g[2]"),
        ({"rudder_area": -0.1}, "rudder_area"),
        ({"stern_area": -0.1}, "stern_area"),
        ({"rpm_max": 0.0}, "rpm_max"),
        ({"rudder_max": -0.1}, "rudder_max"),
        ({"t_fin": 0.0}, "t_fin"),
        ({"t_propeller": -1.0}, "t_propeller"),
        ({"current_speed": -1.0}, "current_speed"),
        ({"inertia": [1.0, -1.0, 1.0]}, "inertia[1]"),
        ({"inertia": [1.0, 1.0]}, "inertia"),
        ({"masss": 3.0}, "masss"),
        ({"length": "long"}, "length"),
        ({"crossflow_strips": 0}, "crossflow_strips"),
    ],
)
def test_bad_parameters_are_config_errors_naming_the_field(kwargs, field):
    with pytest.raises(frsmc.ConfigError) as info:
        Remus100(**kwargs)
    assert info.value.field == field
    assert str(info.value).startswith(field)
    value = next(iter(kwargs.values()))
    if isinstance(value, float):
        assert repr(value).rstrip("0").rstrip(".") in str(info.value)


def test_own_vehicle_parameters():
    auv = Remus100(length=2.0, diameter=0.25, mass=None, rudder_max=math.radians(25))
    assert auv.derived["mass"] == pytest.approx(4 / 3 * math.pi * 1026 * 1.0 * 0.125**2)
    assert auv.limits[0] == pytest.approx(math.radians(25))
    again = Remus100(**auv.parameters())
    x = np.zeros(15)
    x[6], x[14] = 1.5, 1000.0
    np.testing.assert_array_equal(again.rhs(x, [0, 0, 1000.0]), auv.rhs(x, [0, 0, 1000.0]))
