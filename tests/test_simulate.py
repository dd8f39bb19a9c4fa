"""frsmc.simulate and SimulationResult: the core's RK4 run against an independent closed-loop
ODE solved by scipy, the invariance of sigma under the nominal law, the result's shapes and
conversions, and the keyword overrides."""

from __future__ import annotations

import dataclasses
import math

import control
import frsmc
import matplotlib.pyplot as plt
import numpy as np
import pytest
from frsmc import ConfigError, FuzzyTuner, Plant, root_locus_design
from frsmc._frsmc import metric_names
from frsmc.paper import paper_diving, paper_steering
from scipy.integrate import solve_ivp

# --- an independent closed loop (eqs. 1, 2, 5, 12, 19, 25), solved by DOP853 --------------------


def steering_A(eta: float) -> np.ndarray:  # eq. (1)
    return np.array(
        [[-0.27 * eta, 0.40 * eta, 0.0], [-0.05 * eta, -0.54 * eta, 0.0], [0.0, 1.0, 0.0]]
    )


def diving_A(eta: float, da11: float) -> np.ndarray:  # eq. (2)
    return np.array([[-0.7 + da11, -0.3, 0.0], [1.0, 0.0, 0.0], [0.0, -1.832 * eta, 0.0]])


def eq19(t: float) -> float:
    """Heading reference (19) with amplitude pi/4 (continuous, zero slope at t = 35 s)."""
    return (
        math.pi / 4 * math.sin(math.pi * t / 35 + 1.5 * math.pi) + math.pi / 4
        if t <= 35
        else math.pi / 2
    )


def eq25(t: float) -> float:
    """Depth reference (25) read with pi/85 (continuous)."""
    return 5.3 * math.sin(math.pi * t / 85 + 1.5 * math.pi) + 5.3 if t <= 85 else 10.6


def reference_loop(A, A_nom, b, c, g, lam, yd, w, t_eval, t_switch):
    """x' = A x + b u + w(x), z' = c^T x - y_d, with u = u_o of eq. (12) on A_nom; integrated
    piecewise so that no step straddles the reference's switch at ``t_switch``."""
    gb = g @ b
    gA = g @ A_nom

    def rhs(t, s):
        x = s[:3]
        y = c @ x
        u = -(gA @ x + lam * (y - yd(t))) / gb  # eq. (12)
        return np.r_[A @ x + b * u + w(x), y - yd(t)]

    out = []
    s0 = np.zeros(4)
    for lo, hi, sel in (
        (0.0, t_switch, t_eval <= t_switch),
        (t_switch, t_eval[-1], t_eval > t_switch),
    ):
        sol = solve_ivp(
            rhs,
            (lo, hi),
            s0,
            method="DOP853",
            rtol=1e-12,
            atol=1e-12,
            t_eval=t_eval[sel],
            dense_output=True,
        )
        assert sol.success, sol.message
        out.append(sol.y)
        s0 = sol.sol(hi)
    return np.hstack(out)


B_STEER = np.array([0.12, -0.15, 0.0])
B_DIVE = np.array([0.035, 0.0, 0.0])
C = np.array([0.0, 0.0, 1.0])
VC = 0.5


@pytest.mark.parametrize(
    ("eta", "current"), [(2.0, 0.0), (3.0, 0.0), (2.0, VC), (3.0, VC), (1.0, VC)]
)
def test_smooth_steering_loop_matches_solve_ivp(eta, current):
    # gain = 0: no switching, u = u_o; the current (eq. 1, through cos psi) keeps it smooth.
    s = paper_steering(eta=eta, current=current, t_final=40.0, record_every=10)
    r = frsmc.simulate(s, gain=0.0)
    design = s.design

    def w(x):
        return np.array([0.27 * eta, 0.05 * eta, 0.0]) * current * math.cos(x[2])

    ref = reference_loop(
        steering_A(eta), steering_A(2.0), B_STEER, C, design.g, design.lam, eq19, w, r.t, 35.0
    )
    assert np.max(np.abs(r.x - ref[:3])) < 1e-7
    # the sliding function of eq. (5) agrees as well (x0 = 0)
    sigma = design.g @ ref[:3] + design.lam * ref[3]
    assert np.max(np.abs(r.sigma - sigma)) < 1e-6
    np.testing.assert_array_equal(r.u_switch, 0.0)


def test_smooth_diving_loop_matches_solve_ivp():
    s = paper_diving(eta=1.0, da11=0.1, disturbance=None, t_final=120.0, record_every=20)
    r = frsmc.simulate(s, gain=0.0)
    ref = reference_loop(
        diving_A(1.0, 0.1),
        diving_A(2.0, 0.0),
        B_DIVE,
        C,
        s.design.g,
        s.design.lam,
        eq25,
        lambda x: np.zeros(3),
        r.t,
        85.0,
    )
    assert np.max(np.abs(r.x - ref[:3])) < 1e-7


@pytest.mark.parametrize(
    "make",
    [lambda: paper_steering(eta=2.0, current=0.0), lambda: paper_diving(eta=2.0, disturbance=None)],
)
def test_nominal_law_keeps_sigma_at_zero_on_the_nominal_plant(make):
    # With A = A_o, no disturbance and u = u_o, d sigma / dt = 0 (eq. 12): sigma stays at 0.
    r = frsmc.simulate(make(), gain=0.0)
    assert np.max(np.abs(r.sigma)) < 1e-9
    assert r.metrics()["max_abs_sigma"] < 1e-9
    # Not a vacuous check: off-nominal, sigma does move.
    p = make().plant
    off_plant = Plant(1.5 * p.A, p.b, p.c, A_nominal=p.A_nominal)
    off = frsmc.simulate(make(), gain=0.0, plant=off_plant)
    assert np.max(np.abs(off.sigma)) > 1e-4


# --- SimulationResult -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def steering() -> frsmc.Scenario:
    return paper_steering(eta=3.0, t_final=20.0)


@pytest.fixture(scope="module")
def full(steering) -> frsmc.SimulationResult:
    return frsmc.simulate(steering)


def test_result_shapes_and_time_grid(full, steering):
    n_t = 20001
    assert full.t.shape == (n_t,)
    assert full.x.shape == (3, n_t)
    for name in ("y", "y_ref", "u", "u_nominal", "u_switch", "sigma", "k"):
        assert getattr(full, name).shape == (n_t,), name
    assert len(full) == n_t and full.steps == n_t - 1
    np.testing.assert_array_equal(full.t, np.arange(n_t) * steering.dt)
    np.testing.assert_array_equal(full.y, full.x[2])  # c = [0, 0, 1]
    np.testing.assert_allclose(full.u, full.u_nominal + full.u_switch, rtol=0, atol=1e-14)
    np.testing.assert_array_equal(full.error, full.y - full.y_ref)
    assert full.scenario is steering
    with pytest.raises(ValueError):
        full.x[0, 0] = 1.0  # read-only


def test_result_unpacks_as_t_y(full):
    t, y = full
    assert t is full.t and y is full.y


@pytest.mark.parametrize("every", [7, 10])
def test_record_every_equals_slicing_the_full_run(full, steering, every):
    dec = frsmc.simulate(steering, record_every=every)
    np.testing.assert_array_equal(dec.t, full.t[::every])
    np.testing.assert_array_equal(dec.x, full.x[:, ::every])
    for name in ("y", "y_ref", "u", "u_nominal", "u_switch", "sigma", "k"):
        np.testing.assert_array_equal(getattr(dec, name), getattr(full, name)[::every])
    # metrics use every integration step, not only the recorded ones
    assert dec.metrics() == full.metrics()


def test_metrics_have_exactly_the_cores_names(full):
    m = full.metrics()
    assert list(m) == metric_names()
    assert {
        "iae",
        "ise",
        "max_abs_error",
        "overshoot",
        "settling_time",
        "final_error",
        "control_energy",
        "total_variation",
        "max_abs_u",
        "max_abs_sigma",
    } <= set(m)
    assert all(isinstance(v, float) for v in m.values())
    assert m["max_abs_u"] == pytest.approx(np.max(np.abs(full.u)))
    assert m["max_abs_sigma"] == pytest.approx(np.max(np.abs(full.sigma)))
    assert m["total_variation"] == pytest.approx(np.sum(np.abs(np.diff(full.u))))
    m["iae"] = -1.0  # a copy
    assert full.metrics()["iae"] != -1.0


def test_to_pandas(full):
    df = full.to_pandas()
    assert list(df.columns) == [
        "v",
        "r",
        "psi",
        "y",
        "y_ref",
        "u",
        "u_nominal",
        "u_switch",
        "sigma",
        "k",
        "u_command",
    ]
    assert df.index.name == "t"
    np.testing.assert_array_equal(df.index.to_numpy(), full.t)
    np.testing.assert_array_equal(df["psi"].to_numpy(), full.x[2])
    np.testing.assert_array_equal(df["u"].to_numpy(), full.u)


def test_plot_draws_on_the_given_axes(full):
    fig, ax = plt.subplots()
    try:
        lines = full.plot(ax=ax)
        assert len(lines) == 2 and all(line.axes is ax for line in lines)
        np.testing.assert_array_equal(lines[0].get_xdata(), full.t)
        np.testing.assert_array_equal(lines[0].get_ydata(), full.y)
        np.testing.assert_array_equal(lines[1].get_ydata(), full.y_ref)
        assert "psi" in ax.get_ylabel()
    finally:
        plt.close(fig)


# --- overrides --------------------------------------------------------------------------------


def test_dt_and_t_final_overrides(steering):
    r = frsmc.simulate(steering, dt=2e-3, t_final=5.0)
    assert r.t.shape == (2501,) and r.steps == 2500
    np.testing.assert_allclose(np.diff(r.t), 2e-3, rtol=1e-9)
    assert r.t[-1] == pytest.approx(5.0)


def test_gain_zero_leaves_the_nominal_law_alone(steering):
    r = frsmc.simulate(steering, gain=0.0)
    np.testing.assert_array_equal(r.u_switch, 0.0)
    np.testing.assert_array_equal(r.k, 0.0)
    np.testing.assert_array_equal(r.u, r.u_nominal)


def test_fixed_gain_and_boundary_layer_overrides(steering):
    g_b = float(steering.design.g @ steering.plant.b)
    for phi in (0.2, 0.01):
        r = frsmc.simulate(steering, gain=0.5, boundary_layer=phi, t_final=5.0)
        np.testing.assert_array_equal(r.k, 0.5)
        # eq. (18) with the boundary layer: u_s = -|g^T b|^-1 k sgn(g^T b) sat(sigma / Phi)
        want = -0.5 / g_b * np.clip(r.sigma / phi, -1.0, 1.0)
        np.testing.assert_allclose(r.u_switch, want, rtol=1e-12, atol=1e-15)
    r = frsmc.simulate(steering, gain=0.5, boundary_layer=None, t_final=5.0)
    np.testing.assert_array_equal(r.u_switch, -0.5 / g_b * np.sign(r.sigma))


def test_tuner_override_changes_the_gain(full, steering):
    r = frsmc.simulate(steering, tuner=FuzzyTuner(defuzzifier="centroid"))
    assert r.scenario.tuner.defuzzifier == "centroid"
    assert np.max(np.abs(r.k - full.k)) > 1e-3
    r2 = frsmc.simulate(steering, tuner=FuzzyTuner(dk_scale=1.0))
    assert np.max(np.abs(r2.k - full.k)) > 1e-3


def test_overrides_leave_the_scenario_alone(steering):
    before = dataclasses.asdict(steering)["t_final"], steering.gain
    frsmc.simulate(steering, t_final=1.0, gain=2.0)
    assert (steering.t_final, steering.gain) == before


def test_unknown_override_is_a_config_error_naming_it(steering):
    with pytest.raises(ConfigError) as info:
        frsmc.simulate(steering, d_t=1e-3)
    assert info.value.field == "d_t"
    assert "d_t" in str(info.value)
    assert isinstance(info.value, ValueError)


def test_scenario_is_frozen_and_replace_works(steering):
    with pytest.raises(dataclasses.FrozenInstanceError):
        steering.dt = 1.0  # type: ignore[misc]
    short = dataclasses.replace(steering, t_final=2.0, gain=0.0)
    assert short.t_final == 2.0 and steering.t_final == 20.0
    assert short.plant is steering.plant
    r = frsmc.simulate(short)
    assert r.t[-1] == pytest.approx(2.0)
    np.testing.assert_array_equal(r.u_switch, 0.0)
    assert steering.replace(dt=2e-3).dt == 2e-3


# --- python-control objects -------------------------------------------------------------------


def test_state_space_accepted_by_plant_and_design():
    A = steering_A(2.0)
    ss = control.ss(A, B_STEER.reshape(3, 1), C.reshape(1, 3), 0.0)
    p = Plant(ss)
    np.testing.assert_array_equal(p.A, A)
    np.testing.assert_array_equal(p.b, B_STEER)
    np.testing.assert_array_equal(p.c, C)
    np.testing.assert_array_equal(p.A_nominal, A)
    d_ss = root_locus_design(ss, zeta=0.95, wn=7.0)
    d = root_locus_design(A, B_STEER, C, zeta=0.95, wn=7.0)
    np.testing.assert_allclose(d_ss.g, d.g, rtol=1e-12)
    assert d_ss.lam == pytest.approx(d.lam, rel=1e-12)
    # A scenario built from them runs.
    s = dataclasses.replace(paper_steering(eta=2.0, current=0.0), plant=p, design=d_ss)
    r = frsmc.simulate(s, t_final=1.0, gain=0.0)
    assert np.max(np.abs(r.sigma)) < 1e-9
    with pytest.raises(ConfigError, match="b"):
        Plant(ss, B_STEER, C)
    mimo = control.ss(A, np.ones((3, 2)), C.reshape(1, 3), 0.0)
    with pytest.raises(ConfigError, match="single-input"):
        Plant(mimo)
