"""The paper's two experiments (section IV) and what it claims about them (docs/paper.md,
"Claims"), at eta = 1, 2, 3 with the scenarios' documented defaults.

Reference numbers are those of an independent reference run (docs/paper.md, "Claims"; RK4,
h = 1 ms, T = 10 ms, Phi = 0.05, Vc = 0.5, the same tuner scalings): steering max |y - y_d|
about 0.019 rad; diving peak |theta| 0.107 / 0.053 / 0.035 rad at eta = 1 / 2 / 3.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from frsmc.paper import diving_matrix, paper_diving, paper_steering, steering_matrix

ETAS = (1.0, 2.0, 3.0)
DEPTH = 10.6  # m, eq. (25)
HEADING = math.pi / 2  # rad, eq. (19)


# --- the scenarios themselves ----------------------------------------------------------------


def test_design_is_made_on_the_nominal_model_only():
    s1, s2, s3 = (paper_steering(eta=e) for e in ETAS)
    np.testing.assert_array_equal(s1.plant.A, steering_matrix(1.0))
    np.testing.assert_array_equal(s3.plant.A, steering_matrix(3.0))
    for s in (s1, s3):
        np.testing.assert_array_equal(s.plant.A_nominal, steering_matrix(2.0))
        np.testing.assert_array_equal(s.design.g, s2.design.g)
        assert s.design.lam == s2.design.lam
    d = paper_diving(eta=3.0, da11=0.1)
    np.testing.assert_array_equal(d.plant.A, diving_matrix(3.0, 0.1))
    np.testing.assert_array_equal(d.plant.A_nominal, diving_matrix(2.0, 0.0))
    assert d.plant.A[0, 0] == pytest.approx(-0.6)


@pytest.mark.parametrize("make", [paper_steering, paper_diving])
def test_every_default_has_a_documented_source(make):
    s = make()
    for name in (
        "plant",
        "design",
        "reference",
        "disturbances",
        "tuner",
        "k0",
        "k_min",
        "k_max",
        "boundary_layer",
        "sample_time",
        "dt",
        "t_final",
    ):
        assert s.sources.get(name), f"{name}: no source given"


def test_references_continuous_by_default_and_literal_on_request(paper_run):
    # eq. (19) with pi/4 is continuous at t = 35 s; the printed 0.785 steps by 0.0008 rad.
    r = paper_run("steering", eta=2.0)
    assert r.y_ref[-1] == pytest.approx(HEADING, abs=1e-15)
    assert np.max(np.abs(np.diff(r.y_ref))) < 1e-4
    lit = paper_run("steering", eta=2.0, literal_reference=True)
    i35 = int(np.searchsorted(lit.t, 35.0))
    assert lit.y_ref[i35] == pytest.approx(1.57, abs=1e-12)
    assert lit.y_ref[i35 + 1] - lit.y_ref[i35] == pytest.approx(HEADING - 1.57, abs=1e-9)
    # eq. (25) with pi/85 is continuous; the printed pi/55 jumps from 4.55 m to 10.6 m at 85 s.
    d = paper_run("diving", eta=2.0)
    assert d.y_ref[-1] == pytest.approx(DEPTH, abs=1e-15)
    assert np.max(np.abs(np.diff(d.y_ref))) < 1e-3
    dl = paper_run("diving", eta=2.0, literal_reference=True)
    assert np.max(np.abs(np.diff(dl.y_ref))) > 5.0


# --- steering (section IV.1, Figs. 6-9) --------------------------------------------------------


@pytest.mark.parametrize("eta", ETAS)
def test_steering_tracks_without_overshoot(paper_run, eta):
    r = paper_run("steering", eta=eta)
    m = r.metrics()
    # no overshoot: the heading never passes pi/2 (measured: <= 1.4e-7 rad, at eta = 3)
    assert np.max(r.y) - HEADING < 1e-6
    assert m["overshoot"] < 1e-6
    # the turn is tracked closely (reference run: about 0.019 rad)
    assert np.max(np.abs(r.error)) < 0.03
    assert m["max_abs_error"] == pytest.approx(0.019, rel=0.05)
    # steady-state error near zero (measured: < 1e-10 rad)
    assert abs(m["final_error"]) < 1e-5
    assert abs(r.y[-1] - HEADING) < 1e-5


@pytest.mark.parametrize("eta", ETAS)
def test_steering_sway_and_yaw_settle(paper_run, eta):
    r = paper_run("steering", eta=eta)
    v, yaw_rate = r.x[0], r.x[1]
    assert np.max(np.abs(v)) > 0.1 and np.max(np.abs(yaw_rate)) > 0.03  # they do move
    # measured at t = 60 s: |v| <= 2e-5 m/s (eta = 1, the slowest), |r| ~ 1e-11 rad/s
    assert abs(v[-1]) < 1e-3 * np.max(np.abs(v))
    assert abs(v[-1]) < 1e-4
    assert abs(yaw_rate[-1]) < 1e-8


def test_steering_needs_more_rudder_at_higher_speed(paper_run):
    # measured max |delta_r|: 0.269, 0.525, 0.778 rad at eta = 1, 2, 3
    peaks = [paper_run("steering", eta=e).metrics()["max_abs_u"] for e in ETAS]
    assert peaks[0] < peaks[1] < peaks[2], peaks


# --- diving (section IV.2, Figs. 10-15) -----------------------------------------------------------

PITCH_REFERENCE = {1.0: 0.107, 2.0: 0.053, 3.0: 0.035}  # rad, docs/paper.md "Claims"


@pytest.mark.parametrize("eta", ETAS)
def test_diving_reaches_depth(paper_run, eta):
    r = paper_run("diving", eta=eta)
    m = r.metrics()
    # final error measured < 1e-8 m
    assert abs(m["final_error"]) < 1e-6
    assert abs(r.y[-1] - DEPTH) < 1e-6
    # smoothly: the depth overshoot stays under 1 % of the dive (measured 0.22 % at eta = 1)
    assert np.max(r.y) - DEPTH < 0.01 * DEPTH


@pytest.mark.parametrize("eta", ETAS)
def test_diving_peak_pitch(paper_run, eta):
    # paper: |theta| no more than about 0.105 rad (eta = 1) and 0.035 rad (eta = 3); the
    # kinematic estimate 0.196 / (1.832 eta) and the reference run give 0.107 / 0.053 / 0.035.
    r = paper_run("diving", eta=eta)
    peak = np.max(np.abs(r.x[1]))
    assert peak == pytest.approx(PITCH_REFERENCE[eta], rel=0.03)


@pytest.mark.parametrize("eta", ETAS)
def test_diving_pitch_rate_vanishes_after_the_dive(paper_run, eta):
    r = paper_run("diving", eta=eta)
    q = r.x[0]
    late = r.t >= 130.0  # the dive ends at 85 s, the disturbance pulse at 120 s
    assert np.max(np.abs(q[late])) < 1e-3 * np.max(np.abs(q))
    assert abs(q[-1]) < 1e-8


def test_diving_needs_less_stern_plane_at_higher_speed(paper_run):
    # During the dive and hold, before the disturbance pulse at 100 s (which needs about
    # 0.05 / 0.035 = 1.43 rad at every speed). Measured: 0.92, 0.46, 0.30 rad.
    peaks = []
    for e in ETAS:
        r = paper_run("diving", eta=e)
        peaks.append(np.max(np.abs(r.u[r.t < 100.0])))
    assert peaks[0] > peaks[1] > peaks[2], peaks


@pytest.mark.parametrize("eta", ETAS)
def test_diving_is_invariant_to_da11(paper_run, eta):
    # da11 enters along b (matched), so an ideal sliding mode (sigma == 0) would make the depth
    # exactly independent of it. With the boundary layer the mode is not ideal: inside
    # |sigma| < Phi the switching part is the finite linear feedback -(k/Phi) sigma, which only
    # attenuates the matched term instead of cancelling it, and the fuzzy gain k itself evolves
    # differently in the two runs. Measured max |z(-0.1) - z(+0.1)|: 4.4e-6, 5.2e-5, 8.5e-6 m
    # at eta = 1, 2, 3, against 1.2e-3 .. 2.1e-3 m for the nominal law alone (gain = 0).
    lo = paper_run("diving", eta=eta, da11=-0.1)
    hi = paper_run("diving", eta=eta, da11=0.1)
    diff = np.max(np.abs(lo.y - hi.y))
    assert diff < 1e-4
    lo0 = paper_run("diving", eta=eta, da11=-0.1, overrides={"gain": 0.0})
    hi0 = paper_run("diving", eta=eta, da11=0.1, overrides={"gain": 0.0})
    assert diff < 0.1 * np.max(np.abs(lo0.y - hi0.y))


@pytest.mark.parametrize("eta", ETAS)
def test_diving_rejects_the_bounded_disturbance(paper_run, eta):
    # d(t) enters along b as well. Measured max |z - z_undisturbed|: 3e-5, 8e-4, 7e-5 m
    # (largest at eta = 2, where the nominal plant kept sigma at 0 and k at 0 until the pulse),
    # against 0.15 .. 0.17 m for the nominal law alone.
    r = paper_run("diving", eta=eta)
    clean = paper_run("diving", eta=eta, disturbance=None)
    assert np.max(np.abs(r.y - clean.y)) < 2e-3
    assert np.max(np.abs(r.x[1] - clean.x[1])) < 1e-3
    r0 = paper_run("diving", eta=eta, overrides={"gain": 0.0})
    clean0 = paper_run("diving", eta=eta, disturbance=None, overrides={"gain": 0.0})
    assert np.max(np.abs(r.y - clean.y)) < 0.02 * np.max(np.abs(r0.y - clean0.y))


# --- chattering -----------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["steering", "diving"])
@pytest.mark.parametrize("eta", ETAS)
def test_boundary_layer_removes_chattering(paper_run, kind, eta):
    # Total variation of u: with the ideal sgn it is 77 .. 272000 rad (a factor 7 to 14000
    # above the boundary-layer law); with the boundary layer it is at most 4.8 times that of
    # the smooth nominal law alone (gain = 0), which cannot chatter.
    tv_bl = paper_run(kind, eta=eta).metrics()["total_variation"]
    tv_sign = paper_run(kind, eta=eta, overrides={"boundary_layer": None}).metrics()[
        "total_variation"
    ]
    tv_smooth = paper_run(kind, eta=eta, overrides={"gain": 0.0}).metrics()["total_variation"]
    assert tv_sign > 5.0 * tv_bl
    assert tv_bl < 10.0 * tv_smooth
