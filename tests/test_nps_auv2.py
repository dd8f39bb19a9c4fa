"""The NPS AUV II through the Python API: the oracle (tests/npsauv2_oracle.py, an independent
NumPy implementation of MSS's npsauv.m) against the reference's 60 derivatives, the core
against the oracle at random states, commands and currents to 1e-10, names, limits, pickling
and bad input."""

from __future__ import annotations

import json
import math
import pickle
from pathlib import Path

import frsmc
import numpy as np
import pytest
from frsmc.vehicles import NpsAuv2
from npsauv2_oracle import deriv as oracle
from npsauv2_oracle import deriv_reference_order, to_frsmc

DATA = json.loads((Path(__file__).parent / "data" / "npsauv2_reference.json").read_text())


def _relative(got: np.ndarray, want: np.ndarray) -> float:
    # Relative to each component, floored at 1e-6 of the case's largest acceleration for
    # components that are zero up to round-off.
    accel = np.max(np.abs(want[6:12]))
    return float(np.max(np.abs(got - want) / np.maximum(np.abs(want), 1e-6 * accel)))


def test_oracle_reproduces_the_reference_derivatives():
    worst = 0.0
    for case in DATA["derivative_cases"]:
        got = deriv_reference_order(
            np.array(case["state"]),
            np.array(case["command"]),
            case["current_speed"],
            case["current_direction"],
        )
        want = np.array(case["derivative"])
        worst = max(worst, _relative(to_frsmc(got), to_frsmc(want)))
    assert worst < 1e-12, worst


def test_core_reproduces_the_reference_derivatives_in_frsmc_order():
    for case in DATA["derivative_cases"]:
        auv = NpsAuv2(
            current_speed=case["current_speed"], current_direction=case["current_direction"]
        )
        got = auv.rhs(to_frsmc(case["state"]), case["command"])
        assert _relative(got, to_frsmc(case["derivative"])) < 1e-10


def _random_states(rng: np.random.Generator, k: int) -> tuple[np.ndarray, np.ndarray]:
    fin = math.radians(20)
    x = np.column_stack(
        [
            rng.uniform(-50, 50, (k, 3)),
            rng.uniform(-0.4, 0.4, k),
            rng.uniform(-0.4, 0.4, k),
            rng.uniform(-math.pi, math.pi, k),
            rng.uniform(0.5, 3.0, k),
            rng.uniform(-0.3, 0.3, (k, 2)),
            rng.uniform(-0.2, 0.2, (k, 3)),
            rng.uniform(-1.3 * fin, 1.3 * fin, (k, 4)),  # some beyond the stops
            rng.uniform(0.0, 1700.0, k),
        ]
    )
    u = np.column_stack([rng.uniform(-1.3 * fin, 1.3 * fin, (k, 4)), rng.uniform(-1600, 1600, k)])
    return x, u


@pytest.mark.parametrize(
    ("speed", "direction"), [(0.0, 0.0), (0.3, 1.1), (1.0, -2.5), (0.7, math.pi)]
)
def test_core_agrees_with_the_oracle_at_random_states(speed, direction):
    rng = np.random.default_rng(int(speed * 1000) + 7)
    auv = NpsAuv2(current_speed=speed, current_direction=direction)
    x, u = _random_states(rng, 200)
    many = auv.rhs(x, u)
    worst = 0.0
    for k in range(x.shape[0]):
        want = oracle(x[k], u[k], speed, direction)
        worst = max(worst, _relative(many[k], want))
        np.testing.assert_array_equal(auv.rhs(x[k], u[k]), many[k])
    assert worst < 1e-10, worst


def test_names_units_limits():
    auv = NpsAuv2()
    assert auv.state_names == (
        "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
        "delta_r", "delta_s", "delta_bp", "delta_bs", "n",
    )  # fmt: skip
    assert auv.command_names == ("delta_r_c", "delta_s_c", "delta_bp_c", "delta_bs_c", "n_c")
    assert set(auv.state_units) == set(auv.state_names)
    assert auv.command_units["n_c"] == "rpm" and auv.state_units["delta_bp"] == "rad"
    np.testing.assert_allclose(auv.limits, [math.radians(20)] * 4 + [1500.0], rtol=1e-15)
    assert auv.derived["mass"] == pytest.approx(5443.43, abs=5e-3)
    m = np.array(auv.derived["M"])
    np.testing.assert_allclose(m, m.T, rtol=0, atol=1e-9 * np.max(np.abs(m)))


def test_pickle_equality_repr():
    auv = NpsAuv2(current_speed=0.4, current_direction=1.0)
    again = pickle.loads(pickle.dumps(auv))
    assert again == auv and hash(again) == hash(auv)
    assert again != NpsAuv2()
    assert auv != frsmc.vehicles.Remus100(current_speed=0.4, current_direction=1.0)
    assert repr(auv) == "NpsAuv2(current_speed=0.4, current_direction=1.0)"


def test_domain_error_names_the_reason():
    auv = NpsAuv2()
    x = np.zeros(17)
    x[6] = 1.0
    assert auv.domain_error(x) is None
    x[4] = math.pi / 2
    assert "pitch" in auv.domain_error(x)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"current_speed": -1.0}, "current_speed"),
        ({"current_speed": "fast"}, "current_speed"),
        ({"current_direction": math.nan}, "current_direction"),
    ],
)
def test_bad_current_names_the_field(kwargs, field):
    with pytest.raises(frsmc.ConfigError) as e:
        NpsAuv2(**kwargs)
    assert e.value.field == field


def test_wrong_shapes_are_config_errors():
    auv = NpsAuv2()
    with pytest.raises(frsmc.ConfigError) as e:
        auv.rhs(np.zeros(17), np.zeros(3))
    assert e.value.field == "command" and "(5,)" in str(e.value)
    with pytest.raises(frsmc.ConfigError) as e:
        auv.rhs(np.zeros(15), np.zeros(5))
    assert e.value.field == "state"
    with pytest.raises(frsmc.ConfigError) as e:
        auv.rhs(np.zeros((4, 17)), np.zeros((3, 5)))
    assert e.value.field == "commands"
