"""The paper's runs are unchanged by the restructuring: the metrics, step count and final state
of every run of ``frsmc reproduce`` equal those recorded from the tree before it
(``tests/data/reproduce_metrics.json``, written with the runs' ``repr`` floats).

Bit for bit on the machine that recorded them; elsewhere to 1e-7 relative (1e-12 absolute). The
surfaces come from ``numpy.linalg`` (the root-locus steps' eigenvalues and solves), and OpenBLAS
picks its kernels by CPU and version, so the last bits of ``g`` and ``lambda`` move between
machines (seen: the steering runs' metrics differ from the 11th digit on a newer numpy on
another CPU, and the fixed-gain sgn law's chattering control energy by 5e-8 relative). The
core's own golden runs (``crates/frsmc-core/tests/golden.rs``) take the surface as given and
stay bit for bit everywhere."""

from __future__ import annotations

import json
import math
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
def test_run_equals_the_recorded_one(label: str) -> None:
    r = frsmc.simulate(TASKS[label])
    want = RECORDED[label]
    assert r.steps == want["steps"]
    # The metrics newer than the fixture (issue 11's) are not in it.
    got = {k: r.metrics()[k] for k in want["metrics"]}
    for k, v in want["metrics"].items():
        assert _same(got[k], v), (k, got[k], v)
    for i, (a, b) in enumerate(zip(r.x[:, -1].tolist(), want["final_state"], strict=True)):
        assert _same(a, b), (i, a, b)


def _same(a: float, b: float) -> bool:
    """Equal to 1e-7 relative (1e-12 absolute for values at round-off, such as a final error
    of 2.5e-14), or both the same non-finite value."""
    if not (math.isfinite(a) and math.isfinite(b)):
        return a == b or (math.isnan(a) and math.isnan(b))
    return math.isclose(a, b, rel_tol=1e-7, abs_tol=1e-12)
