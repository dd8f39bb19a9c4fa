"""Open-loop vehicle runs in the core: against scipy's solve_ivp on the NumPy oracle,
command profiles, determinism, batches on 1 and 2 workers, divergence at 90 deg pitch, bad
settings; the turning circle and the zigzag against independent computations from the path;
their plots."""

from __future__ import annotations

import math

import frsmc
import matplotlib
import numpy as np
import pytest
from frsmc.vehicles import (
    Remus100,
    Steps,
    Table,
    plot_heading_rudder,
    plot_path,
    run_config,
    run_open_loop,
    run_open_loop_batch,
    turning_circle,
    zigzag,
)
from scipy.integrate import solve_ivp
from vehicle_oracle import Model

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def auv():
    return Remus100(current_speed=0.3, current_direction=1.0)


def _x0():
    x0 = np.zeros(15)
    x0[6], x0[14] = 2.0, 1300.0
    return x0


def test_run_matches_solve_ivp_on_the_oracle(auv):
    # Smooth commands inside the limits: the RK4 run and an independent adaptive solver on the
    # independent model agree to the accuracy of RK4 at 10 ms.
    rudder = Table([0.0, 2.0, 6.0], [0.0, 0.15, -0.1])
    run = run_open_loop(auv, 8.0, x0=_x0(), delta_r=rudder, delta_s=-0.05, n=1400.0, dt=0.01)
    oracle = Model(0.3, 1.0)

    def f(t, x):
        return oracle.rhs(x, [np.interp(t, rudder.t, rudder.y), -0.05, 1400.0])

    ref = solve_ivp(f, (0, 8.0), _x0(), method="DOP853", rtol=1e-12, atol=1e-12, t_eval=[2.0, 8.0])
    got = run.x[:, [200, 800]]
    assert np.max(np.abs(got - ref.y) / np.maximum(np.abs(ref.y), 1.0)) < 1e-6
    assert np.max(np.abs(run["psi"])) > 0.1  # the run did turn


def test_recorded_commands_follow_the_profiles(auv):
    run = run_open_loop(
        auv,
        4.0,
        x0=_x0(),
        delta_r=Steps([1.0, 2.5], [0.1, -0.2], initial=0.05),
        delta_s=Table([0.0, 4.0], [0.0, 0.2]),
        n=1500.0,
        dt=0.01,
        record_every=5,
    )
    assert run.t.shape == (81,) and run.x.shape == (15, 81) and run.u.shape == (3, 81)
    np.testing.assert_allclose(run.t, np.arange(81) * 0.05, atol=1e-12)
    dr = run["delta_r_c"]
    np.testing.assert_array_equal(dr[run.t < 1.0 - 1e-9], 0.05)
    np.testing.assert_array_equal(dr[(run.t >= 1.0 - 1e-9) & (run.t < 2.5 - 1e-9)], 0.1)
    np.testing.assert_array_equal(dr[run.t >= 2.5 - 1e-9], -0.2)
    np.testing.assert_allclose(run["delta_s_c"], 0.05 * run.t, atol=1e-12)
    assert run.steps == 400 and run.state_units["n"] == "rpm"


def test_runs_are_deterministic_and_batches_do_not_depend_on_workers(auv):
    cfgs = [
        run_config(Remus100(current_speed=0.1 * k), 20.0, x0=_x0(), zigzag=(0.2, 0.2), n=1525.0)
        for k in range(4)
    ]
    one = run_open_loop_batch(cfgs, workers=1)
    two = run_open_loop_batch(cfgs, workers=2)
    for a, b in zip(one, two, strict=True):
        assert a.x.tobytes() == b.x.tobytes() and a.u.tobytes() == b.u.tobytes()
    # the same run outside the batch: the same bits
    again = run_open_loop(Remus100(), 20.0, x0=_x0(), zigzag=(0.2, 0.2), n=1525.0)
    assert again.x.tobytes() == one[0].x.tobytes()
    assert one[0].x.tobytes() != one[1].x.tobytes()


def test_pitch_to_ninety_degrees_is_a_divergence_error():
    x0 = np.zeros(15)
    x0[4], x0[6], x0[10] = -1.569, 1.0, -0.5
    with pytest.raises(frsmc.DivergenceError) as info:
        run_open_loop(Remus100(), 5.0, x0=x0)
    err = info.value
    assert 0 < err.t < 5.0 and len(err.state) == 15
    assert "90 deg" in str(err) or "finite" in str(err)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"n": 1600.0}, "n"),
        ({"delta_s": 0.3}, "delta_s"),
        ({"delta_r": Steps([1.0], [0.5])}, "delta_r.values[0]"),
        ({"delta_r": Table([1.0, 0.5], [0.0, 0.0])}, "delta_r.t[1]"),
        ({"zigzag": (0.5, 0.2)}, "zigzag.rudder"),
        ({"zigzag": (0.2, 0.2), "delta_r": 0.1}, "delta_r"),
        ({"dt": 0.0}, "dt"),
        ({"x0": np.zeros(3)}, "x0"),
        ({"n": float("nan")}, "n"),
    ],
)
def test_bad_settings_name_the_field(kwargs, field):
    with pytest.raises(frsmc.ConfigError) as info:
        run_open_loop(Remus100(), 1.0, **kwargs)
    assert info.value.field == field, str(info.value)
    assert str(info.value).startswith(field)


def _circle_diameter(east, north):
    # Kasa's algebraic least-squares circle fit.
    a = np.column_stack([east, north, np.ones_like(east)])
    sol, *_ = np.linalg.lstsq(a, -(east**2 + north**2), rcond=None)
    xc, yc = -sol[0] / 2, -sol[1] / 2
    return 2 * math.sqrt(xc**2 + yc**2 - sol[2])


@pytest.fixture(scope="module")
def circle():
    return turning_circle(Remus100(), t_final=120.0)


def test_turning_circle_metrics(circle):
    m, run = circle.metrics, circle.run
    assert circle.rudder == pytest.approx(math.radians(15))
    assert 0 < m["transfer"] < m["advance"] < m["tactical_diameter"] < 100
    assert m["steady_yaw_rate"] > 0  # positive rudder, positive yaw rate: to starboard
    assert 0 < m["speed_loss"] < 0.5 and m["time_to_90"] < m["time_to_180"]
    # independent: the heading crossings found on the path by nearest samples (the metrics
    # interpolate), and a circle fitted to the last full turn
    change = run["psi"] - run["psi"][0]
    k90 = int(np.argmin(np.abs(change - math.pi / 2)))
    k180 = int(np.argmin(np.abs(change - math.pi)))
    step = m["steady_speed"] * 0.01 * 1.5
    assert run["x"][k90] == pytest.approx(m["advance"], abs=step)
    assert run["y"][k90] == pytest.approx(m["transfer"], abs=step)
    assert run["y"][k180] == pytest.approx(m["tactical_diameter"], abs=step)
    last = change >= change[-1] - 2 * math.pi
    d_fit = _circle_diameter(run["y"][last], run["x"][last])
    assert d_fit == pytest.approx(m["steady_diameter"], rel=1e-2)


def test_zigzag_metrics():
    test = zigzag(Remus100(), math.radians(10), math.radians(10), t_final=40.0)
    m, run = test.metrics, test.run
    check = math.radians(10)
    change = run["psi"] - run["psi"][0]
    sw = run.switches
    assert m["switches"] == sw.size >= 4
    # each switch happens the step the heading change passes the check angle
    for k, t in enumerate(sw):
        i = int(round(t / 0.01))
        sign = 1 if k % 2 == 0 else -1
        assert sign * change[i] >= check > sign * change[i - 1]
    # overshoots, independently: extremes of the heading between the switches
    first = np.max(change[(run.t >= sw[0]) & (run.t <= sw[1])]) - check
    second = -np.min(change[(run.t >= sw[1]) & (run.t <= sw[2])]) - check
    assert m["first_overshoot"] == pytest.approx(first, abs=1e-12)
    assert m["second_overshoot"] == pytest.approx(second, abs=1e-12)
    assert 0 < m["first_overshoot"] < check and 0 < m["second_overshoot"] < check
    assert m["initial_turning_time"] == pytest.approx(sw[0])
    assert m["period"] == pytest.approx(sw[2] - sw[0])


def test_manoeuvre_plots(circle):
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2)
    lines = plot_path(circle, ax=a1)
    assert len(lines) == 2 and lines[0].get_xdata().size == circle.run.t.size
    assert "(m)" in a1.get_xlabel() and "(m)" in a1.get_ylabel()
    lines = plot_heading_rudder(circle.run, ax=a2)
    assert len(lines) == 3 and a2.get_xlabel() == "time t (s)" and "(deg)" in a2.get_ylabel()
    np.testing.assert_allclose(lines[1].get_ydata(), np.degrees(circle.run["delta_r"]))
    plt.close(fig)
