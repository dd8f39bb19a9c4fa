"""The diving block with heave (issue 21): the (w, q, theta, z) block against plain finite
differences of the nonlinear model and the linearised kinematics, its surface's poles, the
feasibility check on it, the schedule on it, and the autopilot flying it."""

from __future__ import annotations

import dataclasses
import math
import warnings

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest
from frsmc.vehicles.design_autopilot import depth_block_design
from frsmc.vehicles.linearize import DIVING_BLOCKS, linearize

HEAVE = "w-q-theta-z"


def _lin(speed: float) -> fv.Linearization:
    return linearize(fv.Remus100(), fv.Remus100().trim(speed=speed))


@pytest.mark.parametrize("speed", [0.5, 1.0, 2.0])
def test_the_block_equals_plain_central_differences_of_the_nonlinear_model(speed: float) -> None:
    # An oracle apart from linearize's Richardson table: one central difference at one step
    # (h = 1e-6; its error ~ h^2 times the third derivative, far below the tolerance).
    v = fv.Remus100()
    tr = v.trim(speed=speed)
    lin = linearize(v, tr)
    block = lin.diving(block=HEAVE)
    names = v.state_names
    idx = [names.index(s) for s in DIVING_BLOCKS[HEAVE]]
    x0 = np.array(tr.state, dtype=float)
    u0 = np.array(tr.command, dtype=float)
    h = 1e-6
    a = np.zeros((4, 4))
    for j, k in enumerate(idx):
        xp, xm = x0.copy(), x0.copy()
        xp[k] += h
        xm[k] -= h
        f = v.rhs(np.array([xp, xm]), np.array([u0, u0]))
        a[:, j] = ((f[0] - f[1]) / (2 * h))[idx]
    k = names.index("delta_s")
    xp, xm = x0.copy(), x0.copy()
    xp[k] += h
    xm[k] -= h
    f = v.rhs(np.array([xp, xm]), np.array([u0, u0]))
    b = ((f[0] - f[1]) / (2 * h))[idx]
    scale = np.max(np.abs(a))
    np.testing.assert_allclose(block.A, a, rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(block.b, b, rtol=0, atol=1e-6 * np.max(np.abs(b)))
    # z' = -u sin(theta) + v cos(theta) sin(phi) + w cos(theta) cos(phi) (Fossen's kinematics;
    # the trim's roll is small, not zero), linearised by hand
    u, v_, w, th, ph = (x0[names.index(s)] for s in ("u", "v", "w", "theta", "phi"))
    np.testing.assert_allclose(block.A[3, 0], math.cos(th) * math.cos(ph), rtol=1e-9)
    dz_dth = -u * math.cos(th) - v_ * math.sin(th) * math.sin(ph) - w * math.sin(th) * math.cos(ph)
    np.testing.assert_allclose(block.A[3, 2], dz_dth, rtol=1e-9)
    # the heave force of the stern plane: what the (q, theta, z) block leaves out
    assert block.b[0] < 0.0 and abs(block.b[0]) > 0.1 * abs(block.b[1])
    np.testing.assert_array_equal(lin.diving().A, block.A[1:, 1:])


def test_an_unknown_block_is_named() -> None:
    with pytest.raises(frsmc.ConfigError, match="block") as e:
        _lin(1.0).diving(block="w-theta")
    assert e.value.field == "block"
    with pytest.raises(frsmc.ConfigError, match="block"):
        fv.ChannelDesign(zeta=0.9, wn=0.5, block="qz")
    with pytest.raises(frsmc.ConfigError) as e2:
        fv.design_autopilot(heading=fv.ChannelDesign(zeta=0.9, wn=0.5, block=HEAVE))
    assert e2.value.field == "heading.block"


@pytest.mark.parametrize("speed", [0.5, 2.55])
def test_the_surface_places_the_pitch_poles_and_the_heave_pole(speed: float) -> None:
    v = fv.Remus100()
    tr = v.trim(rpm=1525.0) if speed == 2.55 else v.trim(speed=speed)
    lin = linearize(v, tr)
    d = fv.ChannelDesign(zeta=0.9, wn=0.5, block=HEAVE)
    block, surface = depth_block_design(lin, d)
    pitch = frsmc.root_locus_design(lin.diving(), zeta=0.9, wn=0.5)
    want = np.sort_complex(np.concatenate([pitch.poles, [block.A[0, 0]]]))
    # the sliding motion's poles, from A_eq (eq. 8) computed here, not the design's record
    a_eq = frsmc.design.a_eq_matrix(block.A, block.b, block.c, surface.g, surface.lam)
    got = np.linalg.eigvals(a_eq)
    got = np.sort_complex(got[np.abs(got) > 1e-9])  # eq. 8's extra root at the origin
    np.testing.assert_allclose(got, want, rtol=1e-7, atol=1e-9)
    assert abs(float(surface.g @ block.b) - 1.0) < 1e-12
    # the block's z output has a zero in the right half-plane: why Step 1 cannot cancel it
    num = np.poly(block.A - np.outer(block.b, block.c)) - np.poly(block.A)
    zeros = np.roots(num[np.flatnonzero(np.abs(num) > 1e-12 * np.abs(num).max())[0] :])
    assert np.max(zeros.real) > 0.5


def _check(speed: float, block: str | None) -> fv.Feasibility:
    rpm = fv.Remus100().trim(speed=speed).rpm
    m = dataclasses.replace(fv.REFERENCE_MANOEUVRE, rpm=rpm)
    return fv.feasibility(manoeuvre=m, depth=dataclasses.replace(fv.DEPTH_DESIGN, block=block))


def test_the_feasibility_check_reads_the_channel_s_block() -> None:
    # the steady descent on the (w, q, theta, z) block is the whole linearisation's (the
    # surge coupling vanishes at the trim): the check says the same of either design
    for speed in (0.5, 1.0, 2.0):
        heave, paper = _check(speed, HEAVE).depth, _check(speed, None).depth
        assert heave.rate_per_fin == pytest.approx(paper.rate_per_fin, rel=1e-9)
        assert heave.pitch_needed == pytest.approx(paper.pitch_needed, rel=1e-9)
    # by hand at 0.5 m/s: w' = q' = 0, z' = 1 m/s on the block's numbers
    block = _lin(0.5).diving(block=HEAVE)
    a, b = block.A, block.b
    m = np.array([[a[0, 0], a[0, 2], b[0]], [a[1, 0], a[1, 2], b[1]], [a[3, 0], a[3, 2], 0.0]])
    fin_per_rate = abs(np.linalg.solve(m, [0.0, 0.0, 1.0])[2])
    f = _check(0.5, HEAVE)
    assert f.depth.rate_per_fin == pytest.approx(1.0 / fin_per_rate, rel=1e-12)
    assert f.depth.rate_per_fin == pytest.approx(0.02048, rel=1e-3)  # m/s per rad of fin
    # half the stern plane's travel holds 2.7 mm/s of descent: 30 m in over 3 hours
    assert f.depth.max_rate == pytest.approx(0.00268, rel=1e-2) and not f.flyable


def test_the_schedule_designs_on_the_channel_s_block() -> None:
    d = fv.ChannelDesign(zeta=0.9, wn=0.5, block=HEAVE)
    sched = fv.speed_schedule(depth=d, speeds=[0.5, 1.0, 1.5])
    assert sched.depth.states == DIVING_BLOCKS[HEAVE]
    assert sched.depth.g.shape == (3, 4) and sched.depth.A.shape == (3, 4, 4)
    _, fresh = depth_block_design(_lin(1.0), d)
    np.testing.assert_array_equal(sched.depth.g[1], fresh.g)
    assert "depth g[3]" in sched.table()
    # a schedule made on the other block is refused by the channel
    with pytest.raises(frsmc.ConfigError, match="schedule") as e:
        fv.design_autopilot(
            manoeuvre=fv.Manoeuvre(depth=5.0, heading=0.2, rpm=599.31, t_final=50.0),
            depth=d,
            schedule=fv.speed_schedule(speeds=[0.5, 1.0, 1.5]),
        )
    assert e.value.field == "schedule"


def test_the_autopilot_flies_the_heave_block_and_the_heading_channel_is_unchanged() -> None:
    m = fv.Manoeuvre(depth=5.0, heading=math.radians(20.0), rpm=1525.0, t_final=60.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        qtz = fv.design_autopilot(manoeuvre=m)
        wqtz = fv.design_autopilot(
            manoeuvre=m, depth=dataclasses.replace(fv.DEPTH_DESIGN, block=HEAVE)
        )
        a, b = frsmc.simulate(qtz), frsmc.simulate(wqtz)
    cfg = wqtz.to_config()
    depth, heading = cfg["channels"][1], cfg["channels"][0]
    names = fv.Remus100().state_names
    assert [names[k] for k in depth["states"]] == list(DIVING_BLOCKS[HEAVE])
    # the heading channel padded to the core's one size with a zero coefficient
    assert len(heading["states"]) == 4 and heading["surface"]["g"][3] == 0.0
    assert b.channel("depth").metrics["settling_time"] < 60.0
    # the heading loop sees the same dive to within the coupling: its own law is unchanged
    ha, hb = a.channel("heading").metrics, b.channel("heading").metrics
    assert hb["settling_time"] == pytest.approx(ha["settling_time"], abs=1.0)


def _fly(speed: float, depth: fv.ChannelDesign) -> tuple[dict, float]:
    v = fv.Remus100()
    rpm = 1525.0 if speed == 2.55 else v.trim(speed=speed).rpm
    m = dataclasses.replace(fv.REFERENCE_MANOEUVRE, rpm=rpm)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)  # shaped below 2.55 m/s
        s = fv.design_autopilot(manoeuvre=m, depth=depth)
        return frsmc.simulate(s).channel("depth").metrics, s.t_final


def test_the_envelope_design_meets_the_stern_plane_travel_target_at_1_m_s() -> None:
    # issue 21's target: the stern plane's travel at 1.0 m/s <= 3x its travel at 2.55 m/s
    # (the reference manoeuvre's set points); the paper's block misses it (5.1x, measured)
    env = fv.ENVELOPE_DEPTH_DESIGN
    slow, _ = _fly(1.0, env)
    top, _ = _fly(2.55, env)
    assert slow["fin_total_variation"] <= 3.0 * top["fin_total_variation"]
    paper, _ = _fly(1.0, fv.DEPTH_DESIGN)
    assert paper["fin_total_variation"] > 3.0 * top["fin_total_variation"]


def test_the_envelope_design_settles_at_0_75_m_s_without_the_stop() -> None:
    m, t_final = _fly(0.75, fv.ENVELOPE_DEPTH_DESIGN)
    assert math.isfinite(m["settling_time"])
    assert m["saturation_time"] <= 0.01 * t_final
    assert m["fin_total_variation"] < 2.0  # rad: the study's bound
    assert fv.ENVELOPE_DEPTH_DESIGN.gain.k_max * 0.1 / fv.ENVELOPE_DEPTH_DESIGN.switching.phi <= 0.5


def test_a_heave_block_scenario_survives_its_file_bit_for_bit() -> None:
    import tomllib
    from frsmc.vehicles.scenario_file import dumps_vehicle_scenario, vehicle_scenario_from_dict

    m = fv.Manoeuvre(depth=5.0, heading=0.3, rpm=1525.0, t_final=40.0)
    s = fv.design_autopilot(manoeuvre=m, depth=fv.ENVELOPE_DEPTH_DESIGN)
    back = vehicle_scenario_from_dict(tomllib.loads(dumps_vehicle_scenario(s)))
    assert back.to_config() == s.to_config()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)  # the gain at its clamp
        a, b = frsmc.simulate(s), frsmc.simulate(back)
    np.testing.assert_array_equal(a.channel("depth").u, b.channel("depth").u)


def test_a_scheduled_heave_channel_flies_beside_a_padded_scheduled_heading() -> None:
    m = fv.Manoeuvre(depth=5.0, heading=0.3, rpm=1525.0, t_final=60.0, start="trim")
    runs = {}
    for sched in (None, "speed"):
        s = fv.design_autopilot(manoeuvre=m, depth=fv.ENVELOPE_DEPTH_DESIGN, schedule=sched)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", frsmc.FrsmcWarning)  # the gain at its clamp
            runs[sched] = frsmc.simulate(s)
        if sched is not None:
            heading, depth = s.to_config()["channels"]
            assert np.shape(depth["law"]["schedule"]["a"]) == (9, 4, 4)
            assert np.shape(heading["law"]["schedule"]["a"]) == (9, 4, 4)
            assert all(g[3] == 0.0 for g in heading["law"]["schedule"]["g"])
    for ch in ("heading", "depth"):
        a, b = runs[None].channel(ch).metrics, runs["speed"].channel(ch).metrics
        # from the trim the measured speed stays near the top grid point: nearly the same run
        assert b["settling_time"] == pytest.approx(a["settling_time"], abs=0.1)
        assert b["fin_total_variation"] == pytest.approx(a["fin_total_variation"], rel=0.02)
