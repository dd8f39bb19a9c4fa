"""The baseline autopilot (Fossen 2021: depth by successive loop closure, heading by the
integral SMC of eq. 16.479) flying the REMUS 100, against the reference implementation's own
run of the same manoeuvre (tests/data/remus100_reference.json, ``autopilot_manoeuvre``) and a
NumPy re-implementation of the two controllers written here from the equations."""

from __future__ import annotations

import json
import math
from pathlib import Path

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest

DATA = Path(__file__).parent / "data" / "remus100_reference.json"


@pytest.fixture(scope="module")
def data() -> dict:
    return json.loads(DATA.read_text())["autopilot_manoeuvre"]


def _vehicle() -> fv.Remus100:
    return fv.Remus100(current_speed=0.5, current_direction=math.radians(170.0))


def _fly(**kwargs) -> fv.AutopilotRun:
    args = dict(z_ref=30.0, psi_ref=math.radians(50.0), rpm=1525.0, t_final=200.0)
    args.update(kwargs)
    return fv.fly(_vehicle(), fv.BaselineAutopilot(), **args)


@pytest.fixture(scope="module")
def reference_run() -> fv.AutopilotRun:
    return _fly(stepping="reference")


def test_reference_stepping_matches_the_reference_series(reference_run, data):
    run = reference_run
    series = data["series"]
    every = 50  # 1 Hz out of 50 Hz
    assert np.array_equal(run.t[::every], series["t"])
    for name in ("z", "theta", "psi", "u", "delta_r_c", "delta_s_c", "delta_r", "delta_s", "n"):
        want = np.asarray(series[name])
        got = run[name][::every]
        worst = np.max(np.abs(got - want)) / np.max(np.abs(want))
        # Measured 4.3e-14 (rudder command) and below; round-off of the same arithmetic.
        assert worst < 1e-12, (name, worst)


def test_end_values_and_the_published_figures(reference_run, data):
    m = reference_run.metrics
    assert m["depth"]["final_value"] == pytest.approx(29.73, abs=5e-3)
    assert math.degrees(m["heading"]["final_value"]) == pytest.approx(49.999, abs=5e-4)
    assert m["depth"]["final_value"] == pytest.approx(data["final"]["z"], abs=1e-12)
    assert m["heading"]["final_value"] == pytest.approx(data["final"]["psi"], abs=1e-12)
    assert m["depth"]["overshoot"] == 0.0
    assert m["heading"]["overshoot"] == 0.0
    assert 9.0 < math.degrees(m["depth"]["max_abs_fin"]) <= 9.2
    assert round(math.degrees(m["depth"]["max_abs_fin"]), 2) == 9.08
    assert np.max(np.abs(reference_run["delta_s"])) == m["depth"]["max_abs_fin"]
    assert m["depth"]["saturation_time"] == 0.0 and m["heading"]["saturation_time"] == 0.0
    assert 0.0 < m["heading"]["settling_time"] < m["depth"]["settling_time"] < 200.0


def test_rk4_at_100_hz_ends_near_the_reference(data):
    run = _fly(dt=0.01, record_every=50)
    assert run.dt == 0.01 and run.steps == 20_000
    dz = run.metrics["depth"]["final_value"] - data["final"]["z"]
    dpsi = run.metrics["heading"]["final_value"] - data["final"]["psi"]
    # Measured 5.5e-5 m and -1.5e-6 deg: Euler's error at 50 Hz in the reference run.
    assert abs(dz) < 1e-3
    assert abs(math.degrees(dpsi)) < 1e-4
    assert run.metrics["depth"]["overshoot"] == 0.0


def _ssa(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _oracle_commands(x: np.ndarray, dt: float, z_ref: float, psi_ref: float, g: dict) -> np.ndarray:
    """The two controllers from the equations of Fossen (2021), fed the recorded states."""
    z_f = x[2, 0]
    z_int = theta_int = e_int = 0.0
    psi_d, r_d, a_d = x[5, 0], x[11, 0], 0.0
    out = np.zeros((2, x.shape[1]))
    for k in range(x.shape[1]):
        z, theta, psi, w, q, r = x[2, k], x[4, k], x[5, k], x[8, k], x[10, k], x[11, k]
        a = math.exp(-dt * g["wn_d_z"])
        z_f = a * z_f + (1 - a) * z_ref
        theta_d = g["kp_z"] * ((z - z_f) + z_int / g["t_z"])
        e_theta = _ssa(theta - theta_d)
        tau = -g["kp_theta"] * e_theta - g["kd_theta"] * q - g["ki_theta"] * theta_int
        tau -= g["k_w"] * w
        z_int += dt * (z - z_f)
        theta_int += dt * e_theta
        lam = g["lam"]
        e, e_r = _ssa(psi - psi_d), r - r_d
        sigma = e_r + 2 * lam * e + lam**2 * e_int
        rr_dot = a_d - 2 * lam * e_r - lam**2 * e
        rr = r_d - 2 * lam * e - lam**2 * e_int
        sat = np.clip(sigma / g["phi_b"], -1.0, 1.0)
        delta = (g["t_nomoto"] * rr_dot + rr - g["k_d"] * sigma - g["k_sigma"] * sat) / g[
            "k_nomoto"
        ]
        e_int += dt * e
        r_d = min(max(r_d, -g["r_max"]), g["r_max"])
        wn, zeta = g["wn_d"], g["zeta_d"]
        jerk = wn**3 * (psi_ref - psi_d) - (2 * zeta + 1) * (wn**2 * r_d + wn * a_d)
        psi_d, r_d, a_d = psi_d + dt * r_d, r_d + dt * a_d, a_d + dt * jerk
        out[:, k] = (delta, -tau)
    return out


def test_controllers_match_a_numpy_oracle_on_an_rk4_run():
    # Other gains and set points than the published ones, from a state that is not at rest,
    # with the rudder reaching its limit: the commands recorded by the core are those of the
    # oracle fed the same states (before the clamp to the fins' travel).
    ap = fv.BaselineAutopilot(
        kp_theta=3.0, k_w=2.0, lam=0.2, k_sigma=0.2, phi_b=0.05, k_nomoto=0.05
    )
    x0 = np.zeros(15)
    x0[[2, 5, 6, 14]] = [5.0, 0.3, 1.5, 1000.0]
    run = fv.fly(
        _vehicle(), ap, z_ref=12.0, psi_ref=-1.2, rpm=1200.0, t_final=60.0, x0=x0, stepping="rk4"
    )
    want = _oracle_commands(run.x, 0.02, 12.0, -1.2, ap.gains)
    lim = math.radians(15.0)
    np.testing.assert_allclose(run["delta_r_c"], np.clip(want[0], -lim, lim), rtol=0, atol=1e-12)
    np.testing.assert_allclose(run["delta_s_c"], np.clip(want[1], -lim, lim), rtol=0, atol=1e-12)
    assert np.all(run["n_c"] == 1200.0)
    assert run.metrics["heading"]["saturation_time"] > 0.0
    assert np.max(np.abs(run["delta_r"])) <= lim + 1e-12
    assert run["psi_d"][0] == pytest.approx(0.3) and run["z_d"][0] > 5.0


def test_runs_are_deterministic_and_names_carry_units():
    a = _fly(t_final=20.0)
    b = _fly(t_final=20.0)
    assert np.array_equal(a.x, b.x) and np.array_equal(a.u, b.u)
    assert np.array_equal(a.signals, b.signals) and a.metrics == b.metrics
    assert a.x.shape == (15, 1001) and a.u.shape == (3, 1001)
    assert a.signal_names == ("z_d", "theta_d", "psi_d", "r_d", "sigma_psi")
    assert a.unit("z") == "m" and a.unit("delta_s_c") == "rad" and a.unit("sigma_psi") == "rad/s"
    assert set(a.metrics) == {"heading", "depth"}
    assert set(a.metrics["depth"]) == {
        "settling_time",
        "overshoot",
        "iae",
        "max_abs_fin",
        "fin_total_variation",
        "saturation_time",
        "final_value",
    }
    # Not settled after 20 s of a 200 s dive.
    assert a.metrics["depth"]["settling_time"] == math.inf
    # Decimation keeps the metrics.
    c = _fly(t_final=20.0, record_every=7)
    assert c.metrics == a.metrics and c.t[-1] == 20.0


def test_defaults_are_the_published_gains():
    g = fv.BaselineAutopilot.defaults()
    assert g == {
        "wn_d_z": 0.02,
        "kp_z": 0.1,
        "t_z": 100.0,
        "kp_theta": 5.0,
        "kd_theta": 2.0,
        "ki_theta": 0.3,
        "k_w": 5.0,
        "wn_d": 0.1,
        "zeta_d": 1.0,
        "r_max": math.radians(5.0),
        "lam": 0.1,
        "phi_b": 0.1,
        "k_d": 0.5,
        "k_sigma": 0.05,
        "k_nomoto": 0.25,
        "t_nomoto": 1.0,
    }
    assert set(fv.GAIN_UNITS) == set(g)
    assert fv.BaselineAutopilot(k_w=0.0).gains["k_w"] == 0.0
    assert repr(fv.BaselineAutopilot(kp_z=0.2)) == "BaselineAutopilot(kp_z=0.2)"


@pytest.mark.parametrize(
    ("gains", "field"),
    [
        ({"kp_theta": -1.0}, "kp_theta"),
        ({"t_z": 0.0}, "t_z"),
        ({"phi_b": -0.1}, "phi_b"),
        ({"k_nomoto": 0.0}, "k_nomoto"),
        ({"k_sigma": float("nan")}, "k_sigma"),
        ({"lam": "fast"}, "lam"),
        ({"k_d": True}, "k_d"),
        ({"kp": 1.0}, "kp"),
    ],
)
def test_bad_gains_are_config_errors_naming_the_gain(gains, field):
    with pytest.raises(frsmc.ConfigError) as info:
        fv.BaselineAutopilot(**gains)
    assert info.value.field == field
    assert str(info.value).startswith(field + ":")


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"rpm": 2000.0}, "rpm"),
        ({"z_ref": -5.0}, "z_ref"),
        ({"psi_ref": float("inf")}, "psi_ref"),
        ({"dt": 0.015}, "dt"),
        ({"stepping": "reference", "dt": 0.01}, "dt"),
        ({"stepping": "euler"}, "stepping"),
        ({"t_final": 10.01}, "t_final"),
        ({"sample_time": 0.0}, "sample_time"),
        ({"record_every": 0}, "record_every"),
        ({"x0": [0.0] * 3}, "x0"),
    ],
)
def test_bad_run_settings_are_config_errors_naming_the_field(kwargs, field):
    args = {"t_final": 10.0, **kwargs}
    with pytest.raises(frsmc.ConfigError) as info:
        _fly(**args)
    assert info.value.field == field, str(info.value)
    with pytest.raises(frsmc.ConfigError):
        fv.fly(_vehicle(), "pid", z_ref=1.0, psi_ref=0.0, rpm=1000.0, t_final=1.0)


def test_pitching_over_is_a_divergence_error():
    ap = fv.BaselineAutopilot(kp_theta=0.0, kd_theta=0.0, ki_theta=0.0, k_w=0.0)
    x0 = np.zeros(15)
    x0[[6, 10]] = [2.0, 4.0]
    auv = fv.Remus100(r_g=[0.0, 0.0, 1e-4])
    with pytest.raises(frsmc.DivergenceError) as info:
        fv.fly(auv, ap, z_ref=30.0, psi_ref=0.0, rpm=1525.0, t_final=200.0, x0=x0)
    assert 0.0 < info.value.t < 200.0
    assert "90 deg" in str(info.value)


def test_the_docs_section_numbers_hold():
    import re

    text = (Path(__file__).resolve().parent.parent / "docs" / "vehicles.md").read_text()
    section = text.split("## The conventional baseline autopilot", 1)[1].split("\n## ", 1)[0]
    (block,) = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    ns: dict = {"fv": fv, "math": math}
    exec(compile(block, "vehicles.md", "exec"), ns)
    m = ns["flight"].metrics
    assert round(m["depth"]["final_value"], 2) == 29.73 and m["depth"]["overshoot"] == 0.0
    assert round(m["depth"]["max_abs_fin"], 3) == 0.158
    assert round(math.degrees(m["depth"]["max_abs_fin"]), 2) == 9.05
    assert round(m["heading"]["final_value"], 5) == 0.87265
    assert round(math.degrees(m["heading"]["final_value"]), 3) == 49.999
    assert round(m["heading"]["settling_time"], 1) == 83.1
    assert "within 4.3e-14 of each signal's peak" in section
