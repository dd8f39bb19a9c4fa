"""Issue 21, item 2: feasibility before flight (``frsmc.vehicles.feasibility``): the check
against numbers computed by hand from the linearisation's entries, against the 6-DOF vehicle
flying the shaped descent, the reference manoeuvre untouched bit for bit, the warning's
numbers, the run-length rule and bad input."""

from __future__ import annotations

import dataclasses
import math
import warnings

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest
from frsmc.vehicles.feasibility import FIN_SHARE, feasibility

FIN = FIN_SHARE * math.radians(15.0)  # the REMUS fins' share: trim commands ~1e-20 rad
ONE = dataclasses.replace(fv.REFERENCE_MANOEUVRE, rpm=599.3104603120056)  # 1.0 m/s, still water


def test_the_check_at_1_m_s_against_hand_computed_numbers() -> None:
    f = feasibility(manoeuvre=ONE)
    assert f.speed == pytest.approx(1.0, abs=1e-9)
    # Heading, the (v, r) rows of the steering block (a_rv = 0): r / delta = b_r / |a_rr| with
    # b_r = 0.366135, a_rr = -1.0 -> 0.0479 rad/s on 0.1309 rad; the 0.02 rad/s asked is within.
    h = f.heading
    assert h.rate_per_fin == pytest.approx(0.366135, rel=1e-5)
    assert h.max_rate == pytest.approx(0.366135 * FIN, rel=1e-5)
    assert h.asked_rate == pytest.approx(0.02, rel=1e-12) and h.feasible
    assert h.design is fv.HEADING_DESIGN
    # Depth, the steady descent on the whole Jacobian at 1 m/s: q' = 0 gives
    # theta = -(0.512566 / 0.8167045) delta (u's 0.0576 entry: u stays 0), w' = 0 gives
    # w = -(0.0789857 / 0.6312561) delta, and z' = w - theta = 0.502478 delta.
    per_fin = 0.512566 / 0.8167045 - 0.0789857 / 0.6312561
    assert per_fin == pytest.approx(0.502478, abs=1e-6)
    d = f.depth
    assert d.rate_per_fin == pytest.approx(per_fin, rel=1e-4)
    assert d.max_rate == pytest.approx(per_fin * FIN, rel=1e-4)  # 0.06578 m/s
    assert d.fin_needed == pytest.approx(0.6 / per_fin, rel=1e-4)  # 1.194 rad: 4.6x the stop
    assert d.pitch_needed == pytest.approx(0.6 * (0.512566 / 0.8167045) / per_fin, rel=1e-4)
    assert not d.feasible and not f.feasible
    assert d.design.max_rate == pytest.approx(d.max_rate, rel=1e-12)
    # the (q, theta, z) block alone would promise U |b_q / a_q_theta| = 0.6276 per rad
    assert d.rate_per_fin < 0.81 * 1.0 * 0.512566 / 0.8167045


def test_the_shaped_descent_holds_the_predicted_stern_plane_on_the_6dof_vehicle() -> None:
    """Independent of the linear algebra: the vehicle itself, from its trim in still water,
    descending at the shaped rate, holds about the fin share the check allotted."""
    m = dataclasses.replace(ONE, current_speed=0.0, start="trim")
    with pytest.warns(frsmc.FrsmcWarning, match="feasibility"):
        s = fv.design_autopilot(manoeuvre=m)
    run = frsmc.simulate(s)
    rate = s.channels[1].reference.max_rate
    t, z, ds = run.t, run["z"], run["delta_s"]
    mid = (z > 10.0) & (z < 20.0)  # the steady part of the descent
    assert np.mean(np.diff(z[mid]) / np.diff(t[mid])) == pytest.approx(rate, rel=0.02)
    assert np.mean(ds[mid]) == pytest.approx(FIN, rel=0.10)
    assert run.channel("depth").metrics["saturation_time"] == 0.0


def test_the_reference_manoeuvre_is_flown_as_asked_bit_for_bit() -> None:
    f = feasibility()
    assert f.feasible and f.t_final == 200.0
    assert f.heading.design is fv.HEADING_DESIGN and f.depth.design is fv.DEPTH_DESIGN
    # the margins that keep it so: each asked rate well inside its fin's share
    assert f.depth.fin_needed < 0.5 * f.depth.fin and f.heading.fin_needed < 0.1 * f.heading.fin
    with warnings.catch_warnings():
        warnings.simplefilter("error", frsmc.FrsmcWarning)
        shaped = frsmc.simulate(fv.design_autopilot())
    plain = frsmc.simulate(fv.design_autopilot(shape=False))
    assert np.array_equal(shaped.x, plain.x) and np.array_equal(shaped.u, plain.u)
    for ch in ("heading", "depth"):
        assert shaped.channel(ch).metrics == plain.channel(ch).metrics


def test_an_unflyable_dive_warns_with_the_numbers_and_is_lengthened() -> None:
    m = dataclasses.replace(fv.REFERENCE_MANOEUVRE, rpm=1000.0)
    f = feasibility(manoeuvre=m)
    with pytest.warns(frsmc.FrsmcWarning) as caught:
        s = fv.design_autopilot(manoeuvre=m)
    text = " ".join(str(w.message) for w in caught)
    assert "depth: the descent rate asked, 0.6 m/s" in text
    assert f"holds {f.depth.max_rate:.4g} m/s" in text and f"{s.t_final:.5g} s" in text
    # the rule: the manoeuvre's 200 s plus the extra time the shaped reference takes to 98 %
    assert s.t_final == pytest.approx(200.0 + f.depth.arrival - f.depth.asked_arrival)
    assert f.depth.arrival > f.depth.asked_arrival > 0.0
    ref = s.channels[1].reference
    assert ref.max_rate == f.depth.design.max_rate < 0.6 and ref.t_final == s.t_final
    run = frsmc.simulate(s)  # the 1000 rpm run: 16.6 rad and the stop, before
    d = run.channel("depth").metrics
    assert math.isfinite(d["settling_time"]) and d["saturation_time"] < 0.01 * s.t_final
    assert d["fin_total_variation"] < 1.0


def test_the_nps_auv2_check_keeps_its_sway_yaw_coupling() -> None:
    nps = fv.NpsAuv2()
    f = feasibility(nps, fv.NPS_AUV2_MANOEUVRE, depth=fv.NPS_AUV2_DEPTH_DESIGN)
    lin = fv.linearize(nps, nps.trim(rpm=1000.0))
    s = lin.steering(warn=False)
    a, b = s.A, s.b.ravel()
    # Cramer on the (v, r) rows: r / delta = (a_rv b_v - a_vv b_r) / (a_vv a_rr - a_vr a_rv)
    r = (a[1, 0] * b[0] - a[0, 0] * b[1]) / (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0])
    assert f.heading.rate_per_fin == pytest.approx(abs(r), rel=1e-10)
    assert f.heading.fin == pytest.approx(FIN_SHARE * math.radians(20.0), rel=1e-9)


@pytest.mark.parametrize("bad", [0.0, -0.5, 1.5, float("nan")])
def test_a_bad_fin_share_is_named(bad: float) -> None:
    with pytest.raises(frsmc.ConfigError) as info:
        feasibility(fin_share=bad)
    assert info.value.field == "fin_share"


def test_an_rpm_with_no_trim_is_named() -> None:
    m = dataclasses.replace(fv.REFERENCE_MANOEUVRE, rpm=2000.0)
    with pytest.raises(frsmc.ConfigError, match="2000") as info:
        feasibility(manoeuvre=m)
    assert info.value.field == "rpm"


# Issue 21, item 2, in a current: ONE (1.0 m/s, 599.3 rpm), no turn, in a following current.
FOLLOWING = dataclasses.replace(
    ONE, heading=0.0, current_speed=0.5, current_direction=0.0, start="trim"
)


def test_the_check_in_a_following_current_against_hand_computed_numbers() -> None:
    """The current is an input of the check: at 599.3 rpm in a 0.5 m/s current along the
    course, the propeller (its advance speed is the speed over ground) gives u = 1.2570 m/s
    over ground, u_r = 0.7570 m/s through the water. The fin's pitch moment goes with u_r^2,
    and pitch turns into descent with the surge over ground (this model's current enters the
    body axes through the heading only): z' = w - u theta."""
    still = feasibility(manoeuvre=FOLLOWING)
    wet = feasibility(manoeuvre=FOLLOWING, current=True)
    u = fv.Remus100(current_speed=0.5).trim(rpm=ONE.rpm).speed
    assert u == pytest.approx(1.257017, abs=1e-6)
    u_r = u - 0.5
    b_q = 0.512566 * u_r**2  # the still-water entry at 1 m/s, scaled by lift ~ u_r^2
    assert b_q == pytest.approx(0.2937387, rel=1e-5)
    # q' = 0: theta = -(b_q / 0.8167045) delta (a_q_theta, the restoring W z_G, is the same at
    # any speed); w' = 0: w = -(0.0789857 u_r^2 / 0.4900207) delta (a_w_w = -0.4900207 there)
    per_fin = u * b_q / 0.8167045 - 0.0789857 * u_r**2 / 0.4900207
    assert per_fin == pytest.approx(0.359730, abs=2e-6)
    d = wet.depth
    assert d.rate_per_fin == pytest.approx(per_fin, rel=1e-4)  # 0.72x still water's 0.5025
    assert still.depth.rate_per_fin == pytest.approx(0.502478, rel=1e-4)
    assert d.max_rate == pytest.approx(per_fin * FIN, rel=1e-4)  # 0.0471 m/s, not 0.0658
    assert d.design.max_rate == pytest.approx(d.max_rate, rel=1e-12)
    assert wet.t_final > still.t_final > FOLLOWING.t_final
    assert wet.current_speed == 0.5 and not wet.current_limit and wet.flyable
    assert "in the 0.5 m/s current towards 0 deg" in wet.message()


def test_the_check_weighs_both_headings_and_the_worse_capacity() -> None:
    turning = dataclasses.replace(FOLLOWING, heading=math.radians(90.0))
    wet = feasibility(manoeuvre=turning, current=True)
    ahead = feasibility(manoeuvre=FOLLOWING, current=True)
    across = feasibility(
        manoeuvre=dataclasses.replace(FOLLOWING, current_direction=math.radians(-90.0)),
        current=True,
    )
    worse = min(ahead.depth.rate_per_fin, across.depth.rate_per_fin)
    assert wet.depth.rate_per_fin == pytest.approx(worse, rel=1e-12)
    assert wet.heading.rate_per_fin <= feasibility(manoeuvre=turning).heading.rate_per_fin


def test_without_the_current_the_check_is_the_still_water_one() -> None:
    # (repr: the heading's pitch_needed is NaN, which == would call different)
    still = feasibility(manoeuvre=FOLLOWING)
    assert repr(feasibility(manoeuvre=FOLLOWING, current=False)) == repr(still)
    calm = dataclasses.replace(FOLLOWING, current_speed=0.0)
    assert repr(feasibility(manoeuvre=calm, current=True)) == repr(feasibility(manoeuvre=calm))
    assert still.current_speed == 0.0 and not still.current_limit


def test_a_current_with_no_trim_is_not_flyable() -> None:
    # 0.7 m/s (its still-water rpm) in a 1 m/s current towards 30 deg: no straight-and-level
    # trim (the solve ends with the stern plane at -0.31 rad, beyond its stop), though the
    # still-water check flies it in 1823 s
    m = dataclasses.replace(
        FOLLOWING, rpm=fv.Remus100().trim(speed=0.7).rpm, current_speed=1.0,
        current_direction=math.radians(30.0),
    )  # fmt: skip
    f = feasibility(manoeuvre=m, current=True)
    assert f.current_limit == "no straight-and-level trim at heading 0 deg" and not f.flyable
    assert feasibility(manoeuvre=m).flyable


@pytest.mark.parametrize("bad", [1, "yes", None])
def test_a_bad_current_flag_is_named(bad: object) -> None:
    with pytest.raises(frsmc.ConfigError) as info:
        feasibility(current=bad)  # type: ignore[arg-type]
    assert info.value.field == "current"


def test_a_head_current_that_reverses_the_stern_plane_is_not_flyable() -> None:
    """0.7 m/s (its rpm) into a 1 m/s head current: 0.095 m/s over ground. Steady, the stern
    plane's pitch gives u |b_q / a_q_theta| of descent per radian and its own heave force
    |b_w / a_w_w| of climb (q' = w' = 0 on the Jacobian's rows): here the climb wins, so a
    fin that dives the vehicle in still water climbs it, and no autopilot on it can dive."""
    m = dataclasses.replace(
        FOLLOWING, rpm=fv.Remus100().trim(speed=0.7).rpm, current_direction=math.pi,
        current_speed=1.0,
    )  # fmt: skip
    wet = fv.Remus100(current_speed=1.0, current_direction=math.pi)
    trim = wet.trim(rpm=m.rpm)
    lin = fv.linearize(wet, trim)
    n = list(lin.state_names)
    a = np.asarray(lin.A)
    w, q, th, ds = (n.index(k) for k in ("w", "q", "theta", "delta_s"))
    u = trim.speed
    assert 0.0 < u < 0.1
    descent = u * abs(a[q, ds] / a[q, th])
    climb = abs(a[w, ds] / a[w, w])
    assert climb > descent  # the reversal, by hand
    f = feasibility(manoeuvre=m, current=True)
    assert not f.flyable and "acts the other way" in f.current_limit
    assert "not flyable in the current" in f.message()
