"""The paper's runs are unchanged by the restructuring: the metrics, step count and final state
of every run of ``frsmc reproduce`` equal those recorded from the tree before it, bit for bit
(``tests/data/reproduce_metrics.json``, written with the runs' ``repr`` floats)."""

from __future__ import annotations

import json
from pathlib import Path

import frsmc
import pytest
from frsmc.paper.claims import ETAS, paper_tasks
from frsmc.paper.reproduce import COMPARISON_ETA, comparison_tasks

RECORDED = json.loads(
    (Path(__file__).parent / "data" / "reproduce_metrics.json").read_text(encoding="utf-8")
)["runs"]
TASKS = {label: sc for _, _, label, sc in paper_tasks(ETAS) + comparison_tasks(COMPARISON_ETA)}


def test_the_same_runs_as_recorded() -> None:
    assert sorted(TASKS) == sorted(RECORDED)


@pytest.mark.parametrize("label", sorted(RECORDED))
def test_run_equals_the_recorded_one_bit_for_bit(label: str) -> None:
    r = frsmc.simulate(TASKS[label])
    want = RECORDED[label]
    assert r.steps == want["steps"]
    # The metrics newer than the fixture (issue 11's) are not in it.
    assert {k: r.metrics()[k] for k in want["metrics"]} == want["metrics"]
    assert r.x[:, -1].tolist() == want["final_state"]
