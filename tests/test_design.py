"""Tests for frsmc.design (paper section III.1, Steps 1-6, and section IV).

Reference values: an independent computation of Steps 1-6 in exact arithmetic (to ~1e-3
relative; ``docs/paper.md``, "The design of section IV") and the paper's printed values (to
0.5 %).
python-control (``control``) is used only as an independent oracle.
"""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from frsmc.design import (
    DesignStep,
    SurfaceDesign,
    ackermann_gain,
    classic_surface,
    place_surface,
    root_locus_design,
)
from frsmc.errors import ConfigError, DesignError

# --- the paper's plants at the nominal eta = 2 (eqs. 1-3, 23) --------------

A_STEER = np.array([[-0.54, 0.8, 0.0], [-0.1, -1.08, 0.0], [0.0, 1.0, 0.0]])
B_STEER = np.array([0.12, -0.15, 0.0])
A_DIVE = np.array([[-0.7, -0.3, 0.0], [1.0, 0.0, 0.0], [0.0, -3.664, 0.0]])
B_DIVE = np.array([0.035, 0.0, 0.0])
C_OUT = np.array([0.0, 0.0, 1.0])


@pytest.fixture(scope="module")
def steer() -> SurfaceDesign:
    return root_locus_design(A_STEER, B_STEER, C_OUT, zeta=0.95, wn=7.0)


@pytest.fixture(scope="module")
def dive() -> SurfaceDesign:
    return root_locus_design(A_DIVE, B_DIVE, C_OUT, zeta=0.9, wn=0.5)


def match_poles(actual, expected, rtol: float) -> None:
    """Assert the two multisets of poles agree (greedy nearest matching)."""
    actual = list(np.asarray(actual, dtype=complex))
    expected = np.asarray(expected, dtype=complex)
    assert len(actual) == len(expected), (actual, expected)
    for p in expected:
        dist = [abs(q - p) for q in actual]
        j = int(np.argmin(dist))
        assert dist[j] <= rtol * max(1.0, abs(p)), (p, actual)
        actual.pop(j)


def paper_close(ours: float, printed: float, rel: float = 0.005) -> bool:
    return abs(ours - printed) <= rel * abs(printed)


# --- paper design tables -----------------------------------------------------


def test_steering_against_independent_values(steer):
    d = steer
    assert d.method == "root_locus" and d.kind == "integral"
    np.testing.assert_allclose(d.z_poly, [-0.15, -0.093], rtol=1e-12)
    np.testing.assert_allclose(d.zeros, [-0.62], rtol=1e-12)
    np.testing.assert_allclose(d.steps.p_cancel, [0.62], rtol=1e-12)
    assert d.steps.far_poles.size == 0  # n - l = 2
    sd = d.steps.dominant_poles
    np.testing.assert_allclose(sd, [-6.65 + 2.18575j, -6.65 - 2.18575j], rtol=1e-5)
    assert d.steps.p1 == pytest.approx(13.3, rel=1e-3)
    assert d.steps.k == pytest.approx(49.0, rel=1e-3)
    assert d.k_hat == pytest.approx(-326.667, rel=1e-3)
    assert d.steps.k_hat == pytest.approx(-326.667, rel=1e-3)
    np.testing.assert_allclose(d.steps.p_bar, [8.246, 13.92, 1], rtol=1e-3)
    np.testing.assert_allclose(d.p_hat, [1, 13.92, 8.246, 0], rtol=1e-3, atol=1e-12)
    np.testing.assert_allclose(d.g, [0, -6.6667, -88.667], rtol=1e-3, atol=1e-9)
    assert d.lam == pytest.approx(-326.667, rel=1e-3)
    assert d.gb == pytest.approx(1.0, rel=1e-12)
    match_poles(d.poles, [-0.62, -6.65 + 2.1857j, -6.65 - 2.1857j], 1e-3)
    np.testing.assert_allclose(d.u_gains, [-0.667, 81.47, 0], rtol=1e-3, atol=1e-9)
    assert d.u_error_gain == pytest.approx(326.667, rel=1e-3)


def test_diving_against_independent_values(dive):
    d = dive
    np.testing.assert_allclose(d.z_poly, [-0.12824], rtol=1e-12)
    assert d.zeros.size == 0
    assert d.steps.p_cancel.size == 0
    np.testing.assert_allclose(d.steps.far_poles, [4.5], rtol=1e-12)
    sd = d.steps.dominant_poles
    np.testing.assert_allclose(sd, [-0.45 + 0.2179j, -0.45 - 0.2179j], rtol=1e-4)
    assert d.steps.p1 == pytest.approx(0.96944, rel=1e-4)
    assert d.steps.k == pytest.approx(1.1424, rel=1e-3)
    assert d.k_hat == pytest.approx(-8.9080, rel=1e-3)
    np.testing.assert_allclose(d.steps.p_bar, [4.3625, 5.4694, 1], rtol=1e-4)
    np.testing.assert_allclose(d.g, [28.571, 156.27, -34.018], rtol=1e-3)
    assert d.lam == pytest.approx(-8.9080, rel=1e-3)
    assert d.gb == pytest.approx(1.0, rel=1e-12)
    match_poles(d.poles, [-4.5694, -0.45 + 0.2179j, -0.45 - 0.2179j], 1e-4)
    np.testing.assert_allclose(d.u_gains, [-136.27, -116.07, 0], rtol=1e-3, atol=1e-9)
    assert d.u_error_gain == pytest.approx(8.908, rel=1e-3)


def test_steering_against_paper_printed_values(steer):
    d = steer
    sd = d.steps.dominant_poles[0]
    assert paper_close(sd.real, -6.65) and paper_close(sd.imag, 2.18)
    assert paper_close(d.steps.p_cancel[0].real, 0.62)  # p2 = 0.62
    assert paper_close(d.steps.p1, 13.3)
    assert paper_close(d.steps.k, 48.9)
    assert paper_close(d.k_hat, -326)
    for ours, printed in zip(d.steps.p_bar, [8.25, 13.9, 1], strict=True):
        assert paper_close(ours, printed)
    for ours, printed in zip(d.g[1:], [-6.66, -88.7], strict=True):
        assert paper_close(ours, printed)
    assert abs(d.g[0]) < 1e-9  # printed 0
    assert paper_close(d.lam, -326)
    # eq. (22): the paper truncates -0.6667 to -0.66 (1 % off); check that
    # reading explicitly and the other gains to 0.5 %.
    assert math.trunc(d.u_gains[0] * 100) / 100 == -0.66
    assert paper_close(d.u_gains[1], 81.5)
    assert abs(d.u_gains[2]) < 1e-9
    assert paper_close(d.u_error_gain, 326)


def test_diving_against_paper_printed_values(dive):
    d = dive
    sd = d.steps.dominant_poles[0]
    assert paper_close(sd.real, -0.45) and paper_close(sd.imag, 0.217)
    assert paper_close(d.steps.far_poles[0], 4.5)
    p1 = d.steps.p1
    # Step 3 prints 0.96: 0.96944 truncated (1 % off as a rounding).
    assert math.trunc(p1 * 100) / 100 == 0.96
    k = d.steps.k
    assert paper_close(k, 1.14)
    # Step 4's "(s + 0.92)" is a typo: it would give k = 1.05, not 1.14.
    sd1 = complex(-0.45, 0.5 * math.sqrt(1 - 0.81))
    k_typo = abs(sd1 * (sd1 + 4.5) * (sd1 + 0.92))
    assert not paper_close(k_typo, 1.14, rel=0.05)
    assert paper_close(d.k_hat, -8.89)
    # Step 5 prints p_bar = [4.32, 5.46, 1]: 4.32 = 4.5 * 0.96 carries the
    # truncated p1; 5.46 is within 0.5 %.
    p_bar = d.steps.p_bar
    assert 4.5 * (math.trunc(p1 * 100) / 100) == pytest.approx(4.32, abs=1e-12)
    assert paper_close(p_bar[1], 5.46) and p_bar[2] == 1.0
    for ours, printed in zip(d.g, [28.6, 156, -34.0], strict=True):
        assert paper_close(ours, printed)
    assert paper_close(d.lam, -8.89)
    # eq. (26)
    assert paper_close(d.u_gains[0], -136) and paper_close(d.u_gains[1], -116)
    assert abs(d.u_gains[2]) < 1e-9
    assert paper_close(d.u_error_gain, 8.89)


# --- internal consistency ----------------------------------------------------


@pytest.mark.parametrize("which", ["steer", "dive"])
def test_eig_a_eq_equals_design_poles(which, request):
    d = request.getfixturevalue(which)
    A, b, c = d.A, d.b, d.c
    a_eq = A - np.outer(b, d.g @ A + d.lam * c) / (d.g @ b)  # eq. (8)
    np.testing.assert_allclose(a_eq, d.a_eq, rtol=1e-14, atol=1e-14)
    match_poles(np.linalg.eigvals(a_eq), d.poles, 1e-9)
    assert np.all(d.poles.real < 0)
    # sorted: real part descending, then imaginary part descending
    keys = [(-p.real, -p.imag) for p in d.poles]
    assert keys == sorted(keys)


@pytest.mark.parametrize("which", ["steer", "dive"])
def test_root_locus_and_place_agree(which, request):
    d = request.getfixturevalue(which)
    p = place_surface(d.A, d.b, d.c, d.poles)
    assert p.method == "place" and p.kind == "integral"
    np.testing.assert_allclose(p.g, d.g, rtol=1e-9, atol=1e-9 * np.abs(d.g).max())
    assert p.lam == pytest.approx(d.lam, rel=1e-9)
    assert p.k_hat == pytest.approx(d.k_hat, rel=1e-9)
    np.testing.assert_allclose(p.p_hat, d.p_hat, rtol=1e-9, atol=1e-12)
    match_poles(np.linalg.eigvals(p.a_eq), d.poles, 1e-9)


@pytest.mark.parametrize("which", ["steer", "dive"])
def test_root_locus_g_is_classic_surface_for_p_hat(which, request):
    # Section III.1: p_hat(s) is the closed-loop polynomial of the classic
    # SMC (eq. 4); its nonzero roots as classic poles give the same g.
    d = request.getfixturevalue(which)
    q_roots = np.roots(d.p_hat[:-1])
    cl = classic_surface(d.A, d.b, q_roots)
    np.testing.assert_allclose(cl.g, d.g, rtol=1e-9, atol=1e-9 * np.abs(d.g).max())


@pytest.mark.parametrize("which", ["steer", "dive"])
def test_open_loop_g_closes_to_sliding_poles(which, request):
    d = request.getfixturevalue(which)
    num, den = d.G_open_loop()
    np.testing.assert_allclose(den, d.p_hat)
    np.testing.assert_allclose(num, d.k_hat * d.z_poly)
    match_poles(np.roots(np.polyadd(den, num)), d.poles, 1e-9)
    # the characteristic polynomial of A_eq is p_hat + k_hat z (eq. 9)
    np.testing.assert_allclose(np.poly(d.a_eq), np.polyadd(den, num), rtol=1e-9, atol=1e-9)


def test_u_gains_match_eq_12(dive):
    d = dive
    x = np.array([0.3, -0.2, 1.5])
    y, yd = float(C_OUT @ x), 2.0
    u_direct = -(d.g @ (A_DIVE @ x) + d.lam * (y - yd)) / (d.g @ B_DIVE)
    assert d.u_gains @ x + d.u_error_gain * (y - yd) == pytest.approx(u_direct)


def test_a_eq_for_other_plant_matrix(dive):
    d = dive
    np.testing.assert_array_equal(d.A_eq(), d.a_eq)
    a1 = A_DIVE.copy()
    a1[2, 1] = -1.832  # eta = 1
    got = d.A_eq(a1)
    want = a1 - np.outer(B_DIVE, d.g @ a1 + d.lam * C_OUT)
    np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-14)
    assert not np.allclose(got, d.a_eq)
    with pytest.raises(DesignError, match="A"):
        d.A_eq(np.eye(2))


def test_far_poles_spread_for_high_relative_degree():
    # 5th-order integrator chain with no zeros: n - l = 5, three far poles.
    n = 5
    A = np.diag(np.ones(n - 1), 1)
    b = np.zeros(n)
    b[-1] = 2.0
    c = np.zeros(n)
    c[0] = 1.0
    d = root_locus_design(A, b, c, zeta=0.7, wn=1.0, far_factor=10.0)
    np.testing.assert_allclose(d.steps.far_poles, 7.0 * np.array([1, 1.1, 1.2]))
    match_poles(np.linalg.eigvals(d.a_eq), d.poles, 1e-8)
    assert np.all(d.poles.real < 0)
    sd = complex(-0.7, math.sqrt(1 - 0.49))
    match_poles(d.poles[np.abs(d.poles.imag) > 0][:2], [sd, sd.conjugate()], 1e-9)
    assert d.k_hat == pytest.approx(d.steps.k / 2.0)


def test_stored_steps_and_table(steer):
    names = [s.name for s in steer.steps]
    for key in (
        "poles cancelling",
        "far poles",
        "dominant poles",
        "p1",
        "k (magnitude",
        "k_hat",
        "p_bar",
        "g",
        "lambda",
    ):
        assert any(n.startswith(key) for n in names), key
    assert all(isinstance(s, DesignStep) for s in steer.steps)
    assert [s.step for s in steer.steps] == sorted(s.step for s in steer.steps)
    text = steer.table()
    assert "p1 (angle condition)" in text and "13.3" in text and "-326.667" in text
    assert str(steer).startswith("SurfaceDesign(method='root_locus'")
    assert text in str(steer)


def test_design_is_frozen(steer):
    with pytest.raises(dataclasses.FrozenInstanceError):
        steer.lam = 0.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        steer.g[0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        steer.steps[0].value = 0  # type: ignore[misc]


def test_to_dict_is_strict_json(steer):
    for d in (steer, classic_surface(A_DIVE, B_DIVE, [-1.0, -2.0])):
        out = json.loads(json.dumps(d.to_dict(), allow_nan=False))
        assert out["method"] == d.method
        assert out["g"] == pytest.approx(list(d.g))
        assert all(len(p) == 2 for p in out["poles"])
        got = np.array([complex(*p) for p in out["poles"]])
        np.testing.assert_allclose(got, d.poles)
        assert isinstance(out["steps"], list) and out["steps"][0]["step"] == 1
    assert steer.to_dict()["k_hat"] == pytest.approx(-326.667, rel=1e-3)
    assert classic_surface(A_DIVE, B_DIVE, [-1.0, -2.0]).to_dict()["k_hat"] is None


@pytest.mark.parametrize(
    "shape", [lambda v: v, lambda v: v.reshape(-1, 1), lambda v: v.reshape(1, -1)]
)
def test_vector_shapes_and_lists_accepted(shape, steer):
    d = root_locus_design(A_STEER.tolist(), shape(B_STEER), shape(C_OUT), zeta=0.95, wn=7)
    np.testing.assert_allclose(d.g, steer.g, rtol=1e-14, atol=1e-14)
    assert d.lam == steer.lam


def test_python_control_statespace_accepted(steer):
    import control

    sys = control.ss(A_STEER, B_STEER.reshape(-1, 1), C_OUT.reshape(1, -1), 0)
    d = root_locus_design(sys, zeta=0.95, wn=7.0)
    np.testing.assert_allclose(d.g, steer.g, rtol=1e-12, atol=1e-12)
    assert d.lam == pytest.approx(steer.lam, rel=1e-12)
    p = place_surface(sys, poles=steer.poles)
    np.testing.assert_allclose(p.g, steer.g, rtol=1e-9, atol=1e-9)
    cl = classic_surface(sys, poles=[-1.0, -2.0])
    match_poles(cl.poles, [0.0, -1.0, -2.0], 1e-9)
    with pytest.raises(DesignError, match="b"):
        root_locus_design(sys, B_STEER, zeta=0.95, wn=7.0)
    mimo = control.ss(A_STEER, np.eye(3)[:, :2], C_OUT.reshape(1, -1), 0)
    with pytest.raises(DesignError, match=r"A\.B"):
        root_locus_design(mimo, zeta=0.95, wn=7.0)
    with_d = control.ss(A_STEER, B_STEER.reshape(-1, 1), C_OUT.reshape(1, -1), 1.0)
    with pytest.raises(DesignError, match=r"A\.D"):
        root_locus_design(with_d, zeta=0.95, wn=7.0)


# --- classic surface ----------------------------------------------------------


def test_classic_surface_one_pole_at_origin():
    poles = [-0.5 + 0.3j, -0.5 - 0.3j]
    cl = classic_surface(A_STEER, B_STEER, poles)
    assert cl.kind == "classic" and cl.method == "classic"
    assert cl.lam == 0.0 and math.isnan(cl.k_hat) and cl.c is None
    assert cl.gb == pytest.approx(1.0, rel=1e-12)
    a_hat = A_STEER - np.outer(B_STEER, cl.g @ A_STEER) / (cl.g @ B_STEER)  # eq. 4
    np.testing.assert_allclose(a_hat, cl.a_eq, atol=1e-14)
    eig = np.linalg.eigvals(a_hat)
    match_poles(eig, [0.0, *poles], 1e-9)
    assert np.sum(np.abs(eig) < 1e-9) == 1
    assert cl.poles[0] == 0.0  # real part descending
    np.testing.assert_allclose(cl.p_hat, np.real(np.poly([0.0, *poles])), atol=1e-12)
    np.testing.assert_allclose(cl.u_gains, -(cl.g @ A_STEER))
    with pytest.raises(DesignError, match="kind"):
        cl.G_open_loop()


# --- random plants (orders 3..6) ---------------------------------------------


def _random_plant(rng: np.random.Generator, n: int):
    """Controllable plant with relative degree >= 2 and LHP zeros.

    Built in controllable canonical form from random zeros and poles, then
    moved to random coordinates by a well-conditioned similarity transform.
    """
    n_zeros = int(rng.integers(0, n - 1))  # l <= n - 2
    zeros = []
    while len(zeros) < n_zeros:
        if n_zeros - len(zeros) >= 2 and rng.random() < 0.5:
            z = complex(-rng.uniform(0.2, 3.0), rng.uniform(0.1, 2.0))
            zeros += [z, z.conjugate()]
        else:
            zeros.append(-rng.uniform(0.2, 3.0))
    open_poles = []
    while len(open_poles) < n:
        if n - len(open_poles) >= 2 and rng.random() < 0.5:
            p = complex(rng.uniform(-2.0, 0.5), rng.uniform(0.1, 2.0))
            open_poles += [p, p.conjugate()]
        else:
            open_poles.append(rng.uniform(-2.0, 0.5))
    den = np.real(np.poly(open_poles))
    gain = rng.choice([-1.0, 1.0]) * rng.uniform(0.1, 5.0)
    num = gain * np.real(np.poly(zeros)) if zeros else np.array([gain])
    a_c = np.diag(np.ones(n - 1), 1)
    a_c[-1, :] = -den[1:][::-1]
    b_c = np.zeros(n)
    b_c[-1] = 1.0
    c_c = np.zeros(n)
    c_c[: num.size] = num[::-1]
    q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    t = q @ np.diag(np.exp(rng.uniform(-0.5, 0.5, n)))
    t_inv = np.linalg.inv(t)
    return t @ a_c @ t_inv, t @ b_c, c_c @ t_inv, np.array(zeros, dtype=complex)


CASES = [(n, seed) for n in range(3, 7) for seed in range(5)]


@pytest.mark.parametrize(("n", "seed"), CASES)
def test_random_plants_root_locus(n, seed):
    rng = np.random.default_rng(1000 * n + seed)
    A, b, c, zeros = _random_plant(rng, n)
    zeta = float(rng.uniform(0.4, 0.95))
    wn = float(rng.uniform(0.5, 3.0))
    d = root_locus_design(A, b, c, zeta=zeta, wn=wn)
    if zeros.size:
        match_poles(d.zeros, zeros, 1e-6)
    else:
        assert d.zeros.size == 0
    sd = complex(-zeta * wn, wn * math.sqrt(1 - zeta**2))
    expected_known = [*zeros, sd, sd.conjugate()]
    # the design poles contain the cancelled zeros and the dominant pair
    rest = list(d.poles)
    for p in expected_known:
        j = int(np.argmin([abs(q - p) for q in rest]))
        assert abs(rest[j] - p) <= 1e-6 * max(1.0, abs(p))
        rest.pop(j)
    assert np.all(d.poles.real < 0)
    match_poles(np.linalg.eigvals(d.a_eq), d.poles, 1e-6)
    assert d.gb == pytest.approx(1.0, rel=1e-9)
    assert d.lam == pytest.approx(d.k_hat, rel=1e-9)
    # the general route gives the same surface
    p = place_surface(A, b, c, d.poles)
    scale = np.abs(d.g).max()
    np.testing.assert_allclose(p.g, d.g, rtol=1e-7, atol=1e-7 * scale)
    assert p.lam == pytest.approx(d.lam, rel=1e-7)


@pytest.mark.parametrize(("n", "seed"), CASES)
def test_random_plants_place_and_acker_oracle(n, seed):
    import control

    rng = np.random.default_rng(2000 * n + seed)
    A, b, c, _zeros = _random_plant(rng, n)
    poles = []
    while len(poles) < n:
        if n - len(poles) >= 2:
            s = complex(-rng.uniform(0.3, 4.0), rng.uniform(0.1, 3.0))
            poles += [s, s.conjugate()]
        else:
            poles.append(-rng.uniform(0.3, 4.0))
    k_ours = ackermann_gain(A, b, poles)
    k_ref = np.asarray(control.acker(A, b.reshape(-1, 1), poles)).reshape(-1)
    np.testing.assert_allclose(k_ours, k_ref, rtol=1e-7, atol=1e-7 * np.abs(k_ref).max())
    match_poles(np.linalg.eigvals(A - np.outer(b, k_ours)), poles, 1e-6)
    d = place_surface(A, b, c, poles)
    match_poles(np.linalg.eigvals(d.a_eq), poles, 1e-6)
    match_poles(d.poles, poles, 1e-12)
    assert d.gb == pytest.approx(1.0, rel=1e-9)
    # g^T A + lambda c^T = K, so A_eq = A - b K (eq. 8)
    np.testing.assert_allclose(
        d.g @ A + d.lam * c, k_ours, rtol=1e-7, atol=1e-7 * np.abs(k_ours).max()
    )
    np.testing.assert_allclose(d.steps.K, k_ours, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("n", [3, 4, 5, 6])
def test_random_plants_classic(n):
    rng = np.random.default_rng(77 + n)
    A, b, _c, _z = _random_plant(rng, n)
    poles = list(-rng.uniform(0.3, 4.0, n - 1))
    cl = classic_surface(A, b, poles)
    eig = np.linalg.eigvals(cl.a_eq)
    match_poles(eig, [0.0, *poles], 1e-6)
    assert np.sum(np.abs(eig) < 1e-6) == 1


# --- refusals -----------------------------------------------------------------


def _canon(num, den):
    """Controllable canonical realisation of num(s)/den(s) (den monic)."""
    den = np.asarray(den, float)
    num = np.asarray(num, float)
    n = den.size - 1
    A = np.diag(np.ones(n - 1), 1)
    A[-1, :] = -den[1:][::-1]
    b = np.zeros(n)
    b[-1] = 1.0
    c = np.zeros(n)
    c[: num.size] = num[::-1]
    return A, b, c


def _refused(field: str, func, *args, **kwargs) -> str:
    with pytest.raises(DesignError) as info:
        func(*args, **kwargs)
    assert isinstance(info.value, ValueError)
    assert isinstance(info.value, ConfigError)
    msg = str(info.value)
    assert field in msg, msg
    return msg


def test_refuses_rhp_zero():
    A, b, c = _canon([1.0, -0.5], np.poly([0.0, -1.0, -2.0]))  # zero at +0.5
    msg = _refused("plant", root_locus_design, A, b, c, zeta=0.7, wn=1.0)
    assert "zero at 0.5" in msg and "right half-plane" in msg


def test_refuses_zero_at_origin():
    A, b, c = _canon([1.0, 0.0], np.poly([-1.0, -2.0, -3.0]))  # zero at 0
    msg = _refused("plant", root_locus_design, A, b, c, zeta=0.7, wn=1.0)
    assert "zero at" in msg and "right half-plane" in msg
    # place_surface: the [A^T c; b^T 0] system is singular
    msg = _refused("plant", place_surface, A, b, c, [-1.0, -2.0, -3.0])
    assert "singular" in msg and "origin" in msg


def test_refuses_relative_degree_one():
    c = np.array([0.0, 1.0, 1.0])  # y = r + psi: c^T b = -0.15 != 0
    msg = _refused("plant", root_locus_design, A_STEER, B_STEER, c, zeta=0.9, wn=1)
    assert "relative degree" in msg and "prefiltering" in msg
    assert "place_surface" in msg
    # the general route still works
    d = place_surface(A_STEER, B_STEER, c, [-1.0, -2.0, -3.0])
    match_poles(np.linalg.eigvals(d.a_eq), [-1.0, -2.0, -3.0], 1e-9)


def test_refuses_uncontrollable():
    A = np.diag([-1.0, -1.0, -2.0])
    b = np.array([1.0, 1.0, 1.0])
    c = np.array([1.0, 0.0, 0.0])
    for func, args, kw in (
        (root_locus_design, (A, b, c), {"zeta": 0.7, "wn": 1.0}),
        (place_surface, (A, b, c, [-1, -2, -3]), {}),
        (classic_surface, (A, b, [-1, -2]), {}),
    ):
        msg = _refused("(A, b)", func, *args, **kw)
        assert "not controllable" in msg
    # scale-aware: a badly scaled but controllable plant is accepted
    A2 = A_DIVE * np.array([1.0, 1e-3, 1e3])
    root_locus_design(A2, B_DIVE * 1e-4, C_OUT, zeta=0.9, wn=0.5)


@pytest.mark.parametrize("zeta", [1.2, 1.0, 0.0, -0.5, float("nan"), "x", True])
def test_refuses_bad_zeta(zeta):
    msg = _refused("zeta", root_locus_design, A_STEER, B_STEER, C_OUT, zeta=zeta, wn=7)
    assert "zeta:" in msg


def test_zeta_message_format():
    msg = _refused("zeta", root_locus_design, A_STEER, B_STEER, C_OUT, zeta=1.2, wn=7)
    assert msg == "zeta: must lie in (0, 1), got 1.2"
    with pytest.raises(DesignError) as info:
        root_locus_design(A_STEER, B_STEER, C_OUT, zeta=0.9, wn=-1.0)
    assert info.value.field == "wn"


@pytest.mark.parametrize("wn", [0.0, -1.0, float("inf"), float("nan")])
def test_refuses_bad_wn(wn):
    _refused("wn", root_locus_design, A_STEER, B_STEER, C_OUT, zeta=0.9, wn=wn)


@pytest.mark.parametrize("ff", [0.5, float("inf"), float("nan")])
def test_refuses_bad_far_factor(ff):
    kw = {"zeta": 0.9, "wn": 0.5, "far_factor": ff}
    _refused("far_factor", root_locus_design, A_DIVE, B_DIVE, C_OUT, **kw)


def test_refuses_unstable_or_degenerate_far_factor():
    # n - l = 3: far_factor in [1, 2) makes the third pole unstable, and
    # far_factor = 2 puts p1 at infinity (angle condition degenerate).
    kw = {"zeta": 0.9, "wn": 0.5}
    msg = _refused("far_factor", root_locus_design, A_DIVE, B_DIVE, C_OUT, far_factor=1.5, **kw)
    assert "unstable" in msg
    msg = _refused("far_factor", root_locus_design, A_DIVE, B_DIVE, C_OUT, far_factor=2.0, **kw)
    assert "no finite p1" in msg
    d = root_locus_design(A_DIVE, B_DIVE, C_OUT, far_factor=3.0, **kw)
    assert np.all(d.poles.real < 0)


def test_refuses_nan_and_bad_dtype():
    bad = A_STEER.copy()
    bad[0, 0] = np.nan
    _refused("A", root_locus_design, bad, B_STEER, C_OUT, zeta=0.9, wn=1)
    _refused("A", place_surface, bad, B_STEER, C_OUT, [-1, -2, -3])
    b_inf = B_STEER.copy()
    b_inf[1] = np.inf
    _refused("b", root_locus_design, A_STEER, b_inf, C_OUT, zeta=0.9, wn=1)
    _refused("A", root_locus_design, [["a", "b"], ["c", "d"]], [1, 0], [0, 1], zeta=0.9, wn=1)
    _refused("b", root_locus_design, A_STEER, B_STEER * 1j, C_OUT, zeta=0.9, wn=1)
    _refused("c", root_locus_design, A_STEER, B_STEER, [0, None, 1], zeta=0.9, wn=1)
    _refused("poles", place_surface, A_STEER, B_STEER, C_OUT, [-1, -2, float("nan")])
    _refused("poles", place_surface, A_STEER, B_STEER, C_OUT, ["a", "b", "c"])


def test_refuses_wrong_shapes():
    _refused("A", root_locus_design, np.ones((3, 2)), B_STEER, C_OUT, zeta=0.9, wn=1)
    _refused("A", root_locus_design, np.ones(3), B_STEER, C_OUT, zeta=0.9, wn=1)
    msg = _refused("b", root_locus_design, A_STEER, [1.0, 2.0], C_OUT, zeta=0.9, wn=1)
    assert "(3,)" in msg and "(2,)" in msg
    _refused("c", root_locus_design, A_STEER, B_STEER, np.ones((3, 3)), zeta=0.9, wn=1)
    _refused("b", place_surface, A_STEER, np.ones((2, 3)), C_OUT, [-1, -2, -3])
    _refused("b", classic_surface, A_STEER, None, [-1, -2])
    _refused("c", root_locus_design, A_STEER, B_STEER, np.zeros(3), zeta=0.9, wn=1)
    _refused("b", root_locus_design, A_STEER, np.zeros(3), C_OUT, zeta=0.9, wn=1)


def test_refuses_wrong_pole_count():
    msg = _refused("poles", place_surface, A_STEER, B_STEER, C_OUT, [-1.0, -2.0])
    assert "exactly 3" in msg
    msg = _refused("poles", classic_surface, A_STEER, B_STEER, [-1.0, -2.0, -3.0])
    assert "exactly 2" in msg
    _refused("poles", ackermann_gain, A_STEER, B_STEER, [-1.0])
    _refused("poles", place_surface, A_STEER, B_STEER, C_OUT, np.ones((3, 3)))
    _refused("poles", place_surface, A_STEER, B_STEER, C_OUT, None)


@pytest.mark.parametrize(
    "poles",
    [
        [-1 + 1j, -1 - 2j, -3.0],
        [-1 + 1j, -2.0, -3.0],
        [-1 + 1j, -1 + 1j, -3.0],
    ],
)
def test_refuses_non_conjugate_poles(poles):
    msg = _refused("poles", place_surface, A_STEER, B_STEER, C_OUT, poles)
    assert "conjugate" in msg


def test_non_conjugate_poles_classic():
    msg = _refused("poles", classic_surface, A_STEER, B_STEER, [-1 + 1j, -2.0])
    assert "conjugate" in msg


def test_place_accepts_any_conjugate_set():
    # RHP and repeated poles are the caller's choice; the placement holds.
    d = place_surface(A_STEER, B_STEER, C_OUT, [0.5, -2.0, -2.0])
    np.testing.assert_allclose(np.poly(d.a_eq), np.poly([0.5, -2.0, -2.0]), rtol=1e-8, atol=1e-8)
    d = place_surface(A_STEER, B_STEER, C_OUT, [-1 + 1e-13j, -1 - 1e-13j, -3])
    assert np.all(d.poles.imag == 0.0)
