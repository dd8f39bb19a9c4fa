"""Trim and linearisation of the REMUS 100: the spec's numbers, the residual, the Jacobians
against independent finite differences of the NumPy oracle, the steering and diving blocks
and the slow-zero warning."""

from __future__ import annotations

import math
import warnings

import frsmc
import numpy as np
import pytest
from frsmc.vehicles import Remus100, Trim, design_check, linearize, slow_zeros
from vehicle_oracle import Model


@pytest.fixture(scope="module")
def auv():
    return Remus100()


@pytest.fixture(scope="module")
def trim1525(auv):
    return auv.trim(rpm=1525)


@pytest.fixture(scope="module")
def lin(auv, trim1525):
    return linearize(auv, trim1525)


def test_trim_at_1525_rpm(auv, trim1525):
    t = trim1525
    assert t.speed == pytest.approx(2.5537, abs=1e-4)
    assert t["phi"] == pytest.approx(0.0178, abs=1e-4)
    assert t.residual <= 1e-9
    # the residual is what it says: the oracle's derivative at the trim, all but x', y'
    assert np.max(np.abs(Model().rhs(t.state, t.command)[2:])) <= 1e-9
    assert t.rpm == 1525.0 and t["n_c"] == 1525.0
    for name in ("p", "q", "r", "theta", "v", "w", "delta_r", "delta_s"):
        assert abs(t[name]) < 1e-9, name
    # the steady roll balances the propeller torque (K/10) with the restoring moment
    k_prop = (
        1026
        * 0.14**5
        * (
            0.07 * (1525 / 60) ** 2
            + (0.0312 - 0.07) / 0.6632 * (0.944 * t.speed / 0.14) * 1525 / 60
        )
    )
    w_zg = Model().W * 0.02
    assert math.sin(t["phi"]) == pytest.approx(k_prop / 10 / w_zg, rel=1e-6)


def test_trim_by_speed_and_in_a_current(auv, trim1525):
    t = auv.trim(speed=trim1525.speed)
    assert t.rpm == pytest.approx(1525.0, rel=1e-9)
    assert t.residual <= 1e-9
    slow = auv.trim(speed=1.5)
    assert slow.rpm < 1525 and slow.residual <= 1e-9
    cur = Remus100(current_speed=0.5, current_direction=2.0)
    tc = cur.trim(rpm=1200, heading=0.3, depth=10.0)
    assert tc.residual <= 1e-9 and tc["z"] == 10.0 and tc["psi"] == 0.3
    # the vehicle moves with the water: over ground it carries the current's sway component
    assert tc["v"] == pytest.approx(0.5 * math.sin(2.0 - 0.3), abs=1e-6)


def test_trim_errors(auv):
    with pytest.raises(frsmc.ConfigError, match="rpm"):
        auv.trim()
    with pytest.raises(frsmc.ConfigError) as info:
        auv.trim(rpm=2000)
    assert info.value.field == "rpm" and "2000" in str(info.value)
    with pytest.raises(frsmc.ConfigError) as info:
        auv.trim(speed=5.0)  # beyond what 1525 rpm can give
    assert info.value.field == "speed"


def _oracle_jacobian(x0, u0, *, one_sided=False):
    """Finite differences of the NumPy oracle, h = 1e-3 scaled: fourth-order central ones, or
    (``one_sided``, for a trim where the cross-flow drag |v| v has a kink at v = 0 and the
    propeller sits at its limit) one-sided ones extrapolated to third order, forward except
    backward in n."""
    m = Model()
    z0 = np.concatenate([x0, u0])

    def f(z):
        return m.rhs(z[:15], z[15:])

    scale = np.array([1, 1, 1, 0.1, 0.1, 0.1, 1, 1, 1, 0.1, 0.1, 0.1, 0.1, 0.1, 100, 0.1, 0.1, 100])
    jac = np.zeros((15, 18))
    for j in range(18):
        h = 1e-3 * scale[j]
        e = np.zeros(18)
        e[j] = h
        if one_sided:
            sgn = -1.0 if j == 14 else 1.0
            d1, d2, d4 = ((f(z0 + sgn * e / k) - f(z0)) / (sgn * h / k) for k in (1, 2, 4))
            r1, r2 = 2 * d2 - d1, 2 * d4 - d2
            jac[:, j] = (4 * r2 - r1) / 3
        else:
            jac[:, j] = (8 * (f(z0 + e) - f(z0 - e)) - (f(z0 + 2 * e) - f(z0 - 2 * e))) / (12 * h)
    return jac


def test_jacobian_against_oracle_at_a_smooth_state(auv):
    # A turning, pitching state where no hull strip has zero cross-flow: the model is smooth.
    x0 = np.array([1, 2, 5, 0.05, -0.1, 0.3, 1.8, 0.3, 0.05, 0.02, -0.03, 0.1, 0.05, -0.03, 1000.0])
    u0 = np.array([0.02, 0.01, 1100.0])
    lin = linearize(auv, Trim(x0, u0, residual=math.nan, iterations=0))
    want = _oracle_jacobian(x0, u0)
    got = np.hstack([lin.A, lin.B])
    scale = np.maximum(np.abs(want), 1e-6 * np.max(np.abs(want)))
    assert np.max(np.abs(got - want) / scale) < 1e-8
    assert np.max(lin.A_error) < 1e-8 * np.max(np.abs(lin.A))


def test_jacobian_at_the_trim(lin, trim1525):
    want = _oracle_jacobian(np.array(trim1525.state), np.array(trim1525.command), one_sided=True)
    got = np.hstack([lin.A, lin.B])
    assert np.max(np.abs(got - want)) < 1e-8 * np.max(np.abs(want))
    # entries known in closed form
    phi, u = trim1525["phi"], trim1525.speed
    idx = frsmc.vehicles.STATE_NAMES.index
    assert lin.A[idx("psi"), idx("r")] == pytest.approx(math.cos(phi), rel=1e-10)
    assert lin.A[idx("z"), idx("theta")] == pytest.approx(-u, rel=1e-10)
    assert lin.A[idx("delta_r"), idx("delta_r")] == pytest.approx(-10.0, rel=1e-10)
    assert lin.A[idx("n"), idx("n")] == pytest.approx(-1.0, rel=1e-10)  # inside the limit
    assert lin.B[idx("delta_s"), 1] == pytest.approx(10.0, rel=1e-10)


SPEC_STEERING_A = np.array([[-0.0025, -1.2582, 0], [0, -1.0045, 0], [0, 0.9998, 0]])
SPEC_STEERING_B = np.array([-0.3834, 2.3876, 0])
SPEC_DIVING_A = np.array([[-1.4471, -0.8167, 0], [0.9998, 0, 0], [0, -2.5537, 0]])
SPEC_DIVING_B = np.array([-3.3425, 0, 0])


def test_diving_block_matches_the_spec(lin):
    plant = lin.diving()
    assert isinstance(plant, frsmc.Plant)
    np.testing.assert_allclose(plant.A, SPEC_DIVING_A, atol=1e-4)
    np.testing.assert_allclose(plant.b, SPEC_DIVING_B, atol=1e-4)
    np.testing.assert_array_equal(plant.c, [0, 0, 1])
    # the structure of the paper's eq. (2): theta' = q (up to cos phi), z' = -U theta
    assert plant.A[1, 2] == plant.A[0, 2] == plant.A[2, 2] == 0.0


def test_steering_block_matches_the_spec(lin):
    with pytest.warns(
        frsmc.FrsmcWarning, match=r"zero at s = -2.453e-05 \(time constant 40763 s\)"
    ):
        plant = lin.steering()
    np.testing.assert_allclose(plant.b, SPEC_STEERING_B, atol=1e-4)
    mask = np.ones((3, 3), bool)
    mask[0, 0] = mask[1, 1] = False
    np.testing.assert_allclose(plant.A[mask], SPEC_STEERING_A[mask], atol=1e-4)
    # At the exact trim the sway damping is only the faded linear term, D22 exp(-3 U) / M:
    # the cross-flow drag |v| v has zero slope at v = 0.
    assert plant.A[0, 0] == pytest.approx(-2.4532e-5, rel=1e-3)
    assert plant.A[1, 1] == pytest.approx(-1.0, abs=1e-9)


def test_spec_steering_entries_are_a_point_with_residual_sway(auv, trim1525):
    # The spec's -0.0025 and -1.0045 are the Jacobian at a point with a small residual sway
    # velocity (a simulated straight run that has not settled: the sway mode's time constant
    # is 40 000 s). One v fits A[v][v]; the same v then predicts A[r][r].
    def block(v):
        x = np.array(trim1525.state)
        x[7] = v
        return linearize(auv, Trim(x, trim1525.command, math.nan, 0)).steering(warn=False).A

    lo, hi = 1e-4, 1e-3
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if block(mid)[0, 0] > -0.0025 else (lo, mid)
    a = block(0.5 * (lo + hi))
    assert 3e-4 < lo < 4e-4
    assert a[1, 1] == pytest.approx(-1.0045, abs=1e-4)


def test_steering_plant_goes_into_root_locus_design(lin):
    plant = lin.steering(warn=False)
    design = frsmc.root_locus_design(plant, zeta=0.9, wn=0.5)  # the plant itself is accepted
    same = frsmc.root_locus_design(plant.A, plant.b, plant.c, zeta=0.9, wn=0.5)
    np.testing.assert_array_equal(design.g, same.g)
    assert plant.states == ("v", "r", "psi") and plant.input == "delta_r"
    slow = design.poles[np.abs(design.poles.real) < 1e-2]
    assert slow.size == 1 and slow[0].real == pytest.approx(plant.A[0, 0], rel=1e-6)
    with pytest.warns(frsmc.FrsmcWarning, match="cancelled the plant zero"):
        reported = design_check(design)
    assert reported.size == 1
    # a design without slow poles passes silently
    placed = frsmc.place_surface(
        plant.A, plant.b, plant.c, poles=[-0.2, -0.45 + 0.2j, -0.45 - 0.2j]
    )
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert design_check(placed).size == 0


def test_slow_zeros_and_subsystem_errors(lin):
    plant = lin.diving()
    assert slow_zeros(plant.A, plant.b, plant.c).size == 0
    # 1/(s + 1) + 0.001/(s + 0.001) has its zero at -0.002/1.001 (500 s)
    z = slow_zeros(np.diag([-1.0, -0.001]), [1.0, 1.0], [1.0, 0.001])
    assert z.size == 1 and z[0].real == pytest.approx(-0.002 / 1.001)
    with pytest.raises(frsmc.ConfigError) as info:
        lin.subsystem(("v", "rr"), "delta_r", "v")
    assert info.value.field == "states"
    with pytest.raises(frsmc.ConfigError) as info:
        lin.subsystem(("v", "r"), "rudder", "r")
    assert info.value.field == "input"
    with pytest.raises(frsmc.ConfigError) as info:
        lin.subsystem(("v", "r"), "delta_r", "psi")
    assert info.value.field == "output"
    # the command as input: the servo lag's column of B (only the actuator row is non-zero)
    p = lin.subsystem(("v", "r", "psi", "delta_r"), "delta_r_c", "psi", warn=False)
    np.testing.assert_allclose(p.b, [0, 0, 0, 10.0], atol=1e-9)
