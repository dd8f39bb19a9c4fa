"""Issue 21, item 5: the robustness study's success criteria, each on its own (finished,
settled, no fin pinned more than 10 % of the run, fin travel within its bound), success over
the feasible draws with the infeasible ones apart, and plots that show every run (the
unsettled ones marked, never dropped). On a result written by hand, so each criterion is
tripped by a run made to trip it; then on a small study."""

from __future__ import annotations

import json
import math

import frsmc
import frsmc.studies as studies
import frsmc.vehicles as fv
import matplotlib
import numpy as np
import pytest
from frsmc.vehicles.robustness import CRITERIA, FIN_TRAVEL_BOUND, PINNED_SHARE, RobustnessResult

matplotlib.use("Agg")
INF = math.inf


def _result() -> RobustnessResult:
    # run 0 clean; 1 unsettled (depth); 2 pinned 11 % of its 300 s; 3 fin travel 2.5 rad;
    # 4 diverged; 5 clean but an infeasible draw; 6 pinned exactly 10 % (allowed)
    n = 7
    length = np.array([200.0, 200.0, 300.0, 200.0, 200.0, 2500.0, 200.0])

    def channel(settle, sat, tv):
        return {
            "settling_time": np.array(settle, dtype=float),
            "saturation_time": np.array(sat, dtype=float),
            "fin_total_variation": np.array(tv, dtype=float),
        }

    nan = math.nan
    frsmc_m = {
        "heading": channel(
            [40, 40, 40, 40, nan, 40, 40], [0] * 4 + [nan, 0, 0], [0.1] * 4 + [nan, 0.1, 0.1]
        ),
        "depth": channel(
            [50, INF, 60, 50, nan, 900, 50],
            [0, 0, 33.0, 0, nan, 0, 20.0],
            [0.2, 0.3, 0.5, 2.5, nan, 0.4, 0.3],
        ),
    }
    base_m = {ch: {k: v.copy() for k, v in m.items()} for ch, m in frsmc_m.items()}
    base_m["depth"]["settling_time"][0] = INF
    errors = tuple(None if i != 4 else frsmc.DivergenceError("diverged") for i in range(n))
    return RobustnessResult(
        draws={
            "speed": np.array([2.5, 0.9, 1.2, 1.1, 2.0, 0.5, 1.8]),
            "current_speed": np.zeros(n),
            "current_direction": np.zeros(n),
        },
        metrics={"frsmc": frsmc_m, "baseline": base_m},
        errors={"frsmc": errors, "baseline": errors},
        seed=1,
        uncertainty=fv.VehicleUncertainty(speed=(0.5, 2.55)),
        units={"heading": "rad", "depth": "m"},
        run_length=length,
        feasible=np.array([True, True, True, True, True, False, True]),
    )


def test_each_criterion_is_tripped_by_its_own_run() -> None:
    r = _result()
    c = r.criteria("frsmc")
    assert tuple(c) == CRITERIA
    assert c["finished"].tolist() == [1, 1, 1, 1, 0, 1, 1]
    assert c["settled"].tolist() == [1, 0, 1, 1, 0, 1, 1]
    assert c["not_pinned"].tolist() == [1, 1, 0, 1, 0, 1, 1]  # 33 s of 300 s: 11 %
    assert 20.0 == PINNED_SHARE * 200.0  # run 6: exactly the bound passes
    assert c["fin_travel"].tolist() == [1, 1, 1, 0, 0, 1, 1]
    assert FIN_TRAVEL_BOUND == 2.0
    assert r.success("frsmc").tolist() == [1, 0, 0, 0, 0, 1, 1]
    assert r.success("baseline").tolist() == [0, 0, 0, 0, 0, 1, 1]


def test_success_is_over_the_feasible_draws_and_the_infeasible_are_apart() -> None:
    r = _result()
    assert r.success_rate == {"frsmc": pytest.approx(2 / 6), "baseline": pytest.approx(1 / 6)}
    t = r.criteria_table()["frsmc"]
    assert t["feasible"] == 6 and t["infeasible"] == 1
    assert t["settled"] == pytest.approx(4 / 6) and t["not_pinned"] == pytest.approx(4 / 6)
    assert t["fin_travel"] == pytest.approx(4 / 6) and t["infeasible_success"] == 1.0
    doc = json.loads(r.to_json())
    assert doc["criteria"]["frsmc"]["feasible"] == 6
    assert doc["autopilots"]["frsmc"]["criteria"]["not_pinned"][2] is False
    assert doc["run_length"][5] == 2500.0 and doc["feasible"][5] is False


def test_the_box_plots_mark_the_unsettled_runs() -> None:
    r = _result()
    fig = r.plot_metrics(("settling_time", "fin_total_variation"))
    texts = {ax.get_title(): [t.get_text() for t in ax.texts] for ax in fig.axes}
    # depth: frsmc run 1 unsettled; baseline runs 0 and 1 (the infeasible run 5 is apart)
    assert texts["depth: settling_time"] == ["1 unsettled", "2 unsettled"]
    assert texts["heading: settling_time"] == []
    assert "1 infeasible" in fig._suptitle.get_text()
    assert "did not finish: frsmc 1, baseline 1" in fig._suptitle.get_text()


def test_the_speed_band_and_fin_travel_plots() -> None:
    r = _result()
    fig = r.plot_speed_bands((0.5, 1.0, 1.5, 2.6))
    assert [ax.get_title() for ax in fig.axes] == ["settled", "not_pinned", "fin_travel", "success"]
    labels = [t.get_text() for t in fig.axes[3].get_xticklabels()]
    assert labels[0] == "0.5-1\nn=1\n+1 inf."
    heights = [p.get_height() for p in fig.axes[3].patches[:3]]  # frsmc's bars
    assert heights == [0.0, 0.0, pytest.approx(200 / 3)]  # bands 0.5-1, 1-1.5, 1.5-2.6
    with pytest.raises(frsmc.ConfigError) as info:
        r.plot_speed_bands((1.0, 0.5))
    assert info.value.field == "bands"
    ax = r.plot_fin_travel("depth")
    assert ax.get_yscale() == "log" and "bound 2 rad" in [
        t.get_text() for t in ax.get_legend().texts
    ]


def test_a_small_study_carries_each_runs_length_and_feasibility() -> None:
    m = fv.Manoeuvre(depth=3.0, heading=math.radians(10.0), rpm=1525.0, t_final=30.0)
    unc = fv.VehicleUncertainty(speed=(0.5, 2.5))
    study = studies.robustness_study(6, 7, manoeuvre=m, uncertainty=unc, workers=1)
    plan = studies.SpeedPlan(m)
    for i in range(6):
        draw = {k: float(v[i]) for k, v in study.draws.items()}
        assert study.run_length[i] == plan.run_length(draw)
        assert study.feasible[i] == plan.flyable(draw)
    slow = study.draws["speed"] < 1.0
    assert np.all(study.run_length[slow] > 30.0)  # lengthened where the fins need it
    assert set(study.criteria_table()) == {"frsmc", "baseline"}


def test_a_bad_fin_travel_bound_is_named() -> None:
    def run(vehicle, trim, draw):  # never called
        raise AssertionError

    with pytest.raises(frsmc.ConfigError) as info:
        fv.robustness(run, n=1, seed=0, fin_travel_bound=0.0)
    assert info.value.field == "fin_travel_bound"


def test_the_plan_checks_each_draw_in_its_current() -> None:
    """The study's check weighs the draw's current (measured), not its hull's perturbations;
    ``current=False`` is the still-water check at the draw's speed."""
    m = fv.Manoeuvre(depth=3.0, heading=math.radians(10.0), rpm=1525.0, t_final=30.0)
    wet, dry = studies.SpeedPlan(m), studies.SpeedPlan(m, current=False)
    draw = {k: 0.0 for k in fv.VehicleUncertainty().ranges()}
    draw |= {"speed": 0.8, "current_speed": 0.6, "current_direction": 0.0}  # following
    f = wet.check(draw)
    assert f.current_speed == 0.6 and dry.check(draw).current_speed == 0.0
    assert f.depth.rate_per_fin < dry.check(draw).depth.rate_per_fin
    assert wet.run_length(draw) == f.t_final > dry.run_length(draw)
    calm = draw | {"current_speed": 0.0}
    assert repr(wet.check(calm)) == repr(dry.check(calm))
    head = draw | {"current_speed": 1.0, "current_direction": math.pi, "speed": 0.7}
    assert not wet.flyable(head) and dry.flyable(head)
