"""The digital FRSMC law (issue 11, docs/digital.md) against a NumPy/SciPy re-implementation:
the zero-order-hold matrices from ``scipy.linalg.expm``, the first command, and sigma at the
samples following the exact-sample reaching law on the nominal plant."""

from __future__ import annotations

import frsmc
import numpy as np
import pytest
from frsmc import ConfigError
from frsmc.paper import paper_steering
from scipy.linalg import expm

T = 0.05


def zoh(a: np.ndarray, b: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
    n = len(b)
    m = np.zeros((n + 1, n + 1))
    m[:n, :n], m[:n, n] = a * t, b * t
    e = expm(m)
    return e[:n, :n], e[:n, n]


def target(sigma: float, k: float, t: float, phi: float) -> float:
    """sigma after t under sigma' = -k sat(sigma / phi_T), phi_T = max(phi, 2 k t)."""
    phi = max(phi, 2.0 * k * t)
    a, s = abs(sigma), np.sign(sigma)
    if a > phi:
        t_layer = (a - phi) / k
        if t_layer >= t:
            return s * (a - k * t)
        return s * phi * np.exp(-k / phi * (t - t_layer))
    return sigma * np.exp(-k / phi * t)


def test_zoh_matrices_agree_with_the_series_definition() -> None:
    # The oracle itself: Gamma = int_0^T e^{A s} ds b by quadrature.
    s = paper_steering(eta=2.0)
    a, b = np.asarray(s.plant.A_nominal), np.asarray(s.plant.b)
    phi, gamma = zoh(a, b, T)
    grid = np.linspace(0.0, T, 2001)
    vals = np.array([expm(a * x) @ b for x in grid])
    quad = ((vals[1:] + vals[:-1]) * 0.5 * np.diff(grid)[:, None]).sum(axis=0)
    np.testing.assert_allclose(gamma, quad, rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(phi, expm(a * T), rtol=1e-14)


def test_first_command_is_the_numpy_digital_law() -> None:
    s = paper_steering(eta=2.0)
    x0 = np.array([0.05, -0.02, 0.1])
    r = frsmc.simulate(
        s, sampled=True, sample_time=T, gain=frsmc.FixedGain(2.0), x0=x0, t_final=1.0
    )
    a, b, c = np.asarray(s.plant.A_nominal), np.asarray(s.plant.b), np.asarray(s.plant.c)
    g, lam = np.asarray(s.design.g), float(s.design.lam)
    phi, gamma = zoh(a, b, T)
    e0 = c @ x0 - r.y_ref[0]
    # sigma(0) = 0 (eq. 5 is zero at x0): only the equivalent part acts.
    u0 = -(g @ (phi - np.eye(3)) @ x0 + lam * T * e0) / (g @ gamma)
    assert r.u[0] == pytest.approx(u0, rel=1e-12)
    steps = round(T / s.dt)
    assert np.all(r.u[:steps] == r.u[0])  # held for T


def test_sigma_follows_the_reaching_law_at_the_samples_on_the_nominal_plant() -> None:
    s = paper_steering(eta=2.0)
    k, phi = 3.0, float(s.switching.phi)
    nominal = frsmc.Plant(s.plant.A_nominal, s.plant.b, s.plant.c)
    kick = frsmc.ProfileDisturbance([0.0, 0.2, 0.0], frsmc.Pulse(0.0, 0.5, 1.0))
    r = frsmc.simulate(
        s.replace(plant=nominal, disturbances=(kick,)),
        sampled=True,
        sample_time=T,
        gain=frsmc.FixedGain(k),
        t_final=3.0,
    )
    steps = round(T / s.dt)
    sig = r.sigma[::steps]
    start = round(0.6 / T)  # after the kick, the plant is the nominal model
    checked = 0
    for m in range(start, len(sig) - 1):
        assert sig[m + 1] == pytest.approx(target(sig[m], k, T, phi), abs=1e-9)
        checked += abs(sig[m]) > 1e-6
    assert checked > 5  # sigma was away from zero, so the law was exercised
    assert abs(sig[start]) > phi  # and outside the layer at first


def test_digital_law_tracks_at_20_hz_where_the_held_law_breaks() -> None:
    s = paper_steering(eta=3.0)
    cont = frsmc.simulate(s).metrics()
    dig = frsmc.simulate(s, sampled=True, sample_time=T).metrics()
    held = frsmc.simulate(s, sampled=True, sample_time=T, discretization="held").metrics()
    assert dig["max_abs_error"] <= 1.5 * cont["max_abs_error"]
    assert dig["max_abs_u"] <= 1.2 * cont["max_abs_u"]
    assert dig["total_variation"] <= 3.0 * cont["total_variation"]
    assert held["total_variation"] > 1e3 * cont["total_variation"]


def test_sample_time_not_a_multiple_of_dt_names_the_field() -> None:
    with pytest.raises(ConfigError) as info:
        frsmc.simulate(paper_steering(eta=2.0), sampled=True, sample_time=0.0105, t_final=1.0)
    assert info.value.field == "sample_time"
