"""Tests for frsmc.paper.claims: the paper's claims (docs/paper.md, "Claims") as checks, and the
design table (docs/paper.md, "The design of section IV"). Each check is also shown to fail on
results that break it."""

from __future__ import annotations

import json

import frsmc
import frsmc.paper
import numpy as np
import pytest
from frsmc.paper import claims
from frsmc.paper.claims import Claim, PaperRuns


@pytest.fixture(scope="module")
def runs() -> PaperRuns:
    return claims.run_paper()


@pytest.fixture(scope="module")
def checked(runs) -> dict[str, Claim]:
    out = claims.check_claims(runs)
    names = [c.name for c in out]
    assert len(names) == len(set(names))
    return {c.name: c for c in out}


EXPECTED = {
    "design.steering_steps_1_6",
    "design.diving_steps_1_6",
    "steering.turn_in_35s",
    "steering.no_overshoot",
    "steering.steady_state_error",
    "steering.v_r_settle",
    "steering.more_rudder_at_speed",
    "diving.depth_10_6m",
    "diving.pitch_high_speed",
    "diving.pitch_low_speed",
    "diving.q_vanishes",
    "diving.less_stern_plane_at_speed",
    "diving.disturbance_rejection",
    "diving.da11_robustness",
    "diving.no_chattering",
}


def test_every_claim_is_checked(checked) -> None:
    assert set(checked) == EXPECTED


def test_every_claim_passes_for_the_paper_scenarios(checked) -> None:
    failed = {n: c.measured for n, c in checked.items() if not c.passed}
    assert not failed


def test_claims_are_json_with_the_four_fields(checked) -> None:
    for c in checked.values():
        d = json.loads(json.dumps(c.to_dict(), allow_nan=False))
        assert {"name", "paper", "measured", "passed"} <= set(d)
        assert isinstance(d["passed"], bool) and d["paper"] and d["criterion"]


def test_measured_values_are_the_reference_numbers(checked) -> None:
    """The reference run of docs/paper.md ("Claims"): pitch peaks 0.107 / 0.035 rad."""
    assert checked["diving.pitch_low_speed"].measured["peak_theta"] == pytest.approx(
        0.107, abs=2e-3
    )
    assert checked["diving.pitch_high_speed"].measured["peak_theta"] == pytest.approx(
        0.035, abs=1e-3
    )


def test_rudder_claim_fails_when_speeds_are_swapped(runs) -> None:
    swapped = {1.0: runs.steering[3.0], 2.0: runs.steering[2.0], 3.0: runs.steering[1.0]}
    out = {c.name: c for c in claims.steering_claims(swapped)}
    assert not out["steering.more_rudder_at_speed"].passed
    assert out["steering.no_overshoot"].passed


def test_steering_claims_fail_on_a_bad_controller() -> None:
    """A slow, underdamped design without the switching term: late, overshooting, unsettled."""
    bad = {
        eta: frsmc.simulate(frsmc.paper.paper_steering(eta=eta, wn=0.3, zeta=0.5, gain=0.0))
        for eta in (1.0, 3.0)
    }
    out = {c.name: c for c in claims.steering_claims(bad)}
    for name in ("turn_in_35s", "no_overshoot", "steady_state_error", "v_r_settle"):
        assert not out[f"steering.{name}"].passed, name


def test_chattering_claim_fails_for_the_ideal_sign_law(runs) -> None:
    sign_as_paper = PaperRuns(diving=runs.diving_sign)
    out = {c.name: c for c in claims.diving_claims(sign_as_paper)}
    assert not out["diving.no_chattering"].passed
    assert "diving.disturbance_rejection" not in out  # no undisturbed runs given


def test_disturbance_claim_fails_without_switching(runs) -> None:
    """With the nominal law alone (gain 0) a bigger pulse moves the depth."""
    from frsmc.signals import Pulse

    nominal = {
        2.0: frsmc.simulate(frsmc.paper.paper_diving(disturbance=Pulse(100, 120, 20.0), gain=0.0))
    }
    undisturbed = {2.0: frsmc.simulate(frsmc.paper.paper_diving(disturbance=None, gain=0.0))}
    out = {
        c.name: c
        for c in claims.diving_claims(PaperRuns(diving=nominal, diving_undisturbed=undisturbed))
    }
    assert not out["diving.disturbance_rejection"].passed


def test_chatter_amplitude() -> None:
    t = np.arange(0.0, 10.0, 1e-3)
    assert claims.chatter_amplitude(t, np.sin(t)) < 1e-3  # curvature bias w^2/24
    square = np.where(np.arange(t.size) % 2 == 0, 1.0, -1.0)
    assert claims.chatter_amplitude(t, square) == pytest.approx(1.0, rel=0.02)
    assert claims.chatter_amplitude(t, 0.3 * square + np.sin(t)) == pytest.approx(0.3, rel=0.05)


def test_design_table_agrees_with_the_paper() -> None:
    table = claims.design_table()
    for key in ("steering", "diving"):
        rows = {r["quantity"]: r for r in table[key]["rows"]}
        assert all(r["agrees"] for r in rows.values())
        assert rows["k (Step 4)"]["computed"] == pytest.approx(
            {"steering": 49.0, "diving": 1.14236}[key], abs=1e-4
        )
    json.dumps(table, allow_nan=False)


def test_design_claim_fails_for_another_design() -> None:
    other = frsmc.paper.paper_steering(wn=7.5).design
    table = claims.design_table(steering_design=other)
    out = {c.name: c for c in claims.design_claims(table)}
    assert not out["design.steering_steps_1_6"].passed
    assert "k (Step 4)" in out["design.steering_steps_1_6"].measured["disagreeing"]
    assert out["design.diving_steps_1_6"].passed


def test_run_tasks_reports_progress() -> None:
    seen = []

    def progress(items, total=None, desc=""):
        seen.append((total, desc))
        return items

    tasks = claims.paper_tasks(etas=(2.0,))
    runs = claims.run_tasks(tasks[:2], progress=progress)
    assert seen == [(2, "simulating")]
    assert set(runs.steering) == {2.0} and set(runs.diving) == {2.0}
