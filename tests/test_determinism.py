"""Determinism and memory (issue 6).

- The same inputs give bit-identical results: across repeated runs, across worker counts of
  ``simulate_batch``, and from concurrent Python threads (the GIL is released during a run, so
  threads really run at the same time in the core).
- A long run with decimation keeps memory proportional to the recorded samples, not the steps,
  and the native plan (``frsmc._frsmc.validate``) says so before the run.
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor

import frsmc
import numpy as np
import pytest
from frsmc.paper import paper_diving, paper_steering
from frsmc.scenario import to_config

ARRAYS = ("t", "x", "y", "y_ref", "u", "u_nominal", "u_switch", "sigma", "k")


def assert_identical(a: frsmc.SimulationResult, b: frsmc.SimulationResult) -> None:
    """Every array equal element for element, every metric equal bit for bit."""
    for name in ARRAYS:
        x, y = getattr(a, name), getattr(b, name)
        assert x.shape == y.shape, name
        assert np.array_equal(x, y), name
    ma, mb = a.metrics(), b.metrics()
    assert ma.keys() == mb.keys()
    assert {k: float(v).hex() for k, v in ma.items()} == {k: float(v).hex() for k, v in mb.items()}
    assert a.steps == b.steps


@pytest.fixture(scope="module")
def family() -> list[frsmc.Scenario]:
    """Runs that differ in plant, surface, disturbance and law: the paper's two loops at several
    speeds, a fixed-gain sign law and a sampled law with actuator limits."""
    return [
        paper_steering(eta=1.0, t_final=6.0),
        paper_steering(eta=3.0, t_final=6.0),
        paper_steering(eta=2.0, t_final=6.0, gain=2.0, boundary_layer=None),
        paper_diving(eta=1.0, t_final=6.0),
        paper_diving(eta=3.0, da11=0.1, t_final=6.0, sampled=True, max_abs_u=0.3),
        paper_diving(eta=2.0, t_final=6.0, tuner=frsmc.FuzzyTuner(defuzzifier="centroid")),
    ]


@pytest.fixture(scope="module")
def serial(family) -> list[frsmc.SimulationResult]:
    return [frsmc.simulate(s) for s in family]


def test_repeated_runs_are_bit_identical(family, serial):
    for s, first in zip(family, serial, strict=True):
        assert_identical(first, frsmc.simulate(s))


def test_the_runs_differ(serial):
    """The family is not one run six times (which would make the other tests weaker)."""
    finals = {float(r.x[:, -1].sum()).hex() for r in serial}
    assert len(finals) == len(serial)


@pytest.mark.parametrize("workers", [1, 2, 4])
def test_batch_equals_serial_for_any_worker_count(family, serial, workers):
    out = frsmc.simulate_batch(family, workers=workers, record="full")
    assert out.ok.all()
    for r, s in zip(out.results, serial, strict=True):
        assert_identical(r, s)
    # record="metrics" keeps the same numbers without the trajectories.
    m = frsmc.simulate_batch(family, workers=workers)
    assert m.results is None
    for name, values in m.metrics.items():
        assert [float(v).hex() for v in values] == [float(r.metrics()[name]).hex() for r in serial]


def test_batch_chunking_does_not_change_the_numbers(family, serial):
    out = frsmc.simulate_batch(family, workers=2, record="full", chunk_size=4)
    for r, s in zip(out.results, serial, strict=True):
        assert_identical(r, s)


def test_concurrent_simulate_from_python_threads_equals_serial(family, serial):
    jobs = family * 2
    with ThreadPoolExecutor(max_workers=4) as pool:
        results = list(pool.map(frsmc.simulate, jobs))
    for r, s in zip(results, serial * 2, strict=True):
        assert_identical(r, s)


def test_concurrent_batches_from_python_threads_equal_serial(family, serial):
    with ThreadPoolExecutor(max_workers=4) as pool:
        futures = [
            pool.submit(frsmc.simulate_batch, family, workers=w, record="full")
            for w in (1, 2, 3, 4)
        ]
        outs = [f.result() for f in futures]
    for out in outs:
        for r, s in zip(out.results, serial, strict=True):
            assert_identical(r, s)


def test_more_workers_than_runs_is_harmless(family, serial):
    """A worker count far above the number of runs neither changes the numbers nor starts
    that many threads (which would take minutes)."""
    out = frsmc.simulate_batch(family[:2], workers=100_000, record="full")
    for r, s in zip(out.results, serial[:2], strict=True):
        assert_identical(r, s)


# ------------------------------------------------------------------ memory of long runs


def test_long_decimated_run_keeps_memory_proportional_to_the_samples():
    """2000 s at 1 ms is 2e6 steps; recording every 1000th keeps 2001 samples, and the arrays
    hold exactly those (8 bytes each), not the steps."""
    s = paper_diving(eta=2.0, t_final=2000.0, dt=1e-3, record_every=1000)
    plan = frsmc._frsmc.validate(to_config(s))
    assert plan["steps"] == 2_000_000
    assert plan["samples"] == 2001
    r = frsmc.simulate(s)
    assert r.steps == 2_000_000
    assert r.t.shape == (2001,) and r.x.shape == (3, 2001)
    for name in ARRAYS:
        a = getattr(r, name)
        assert a.shape[-1] == 2001, name
        assert a.nbytes == 8 * 2001 * (3 if name == "x" else 1), name
    # The samples are the grid points 0, 1000, 2000, ... steps: t = 0, 1, 2, ... s.
    assert np.array_equal(r.t, np.arange(2001) * 1000 * 1e-3)
    assert all(not math.isnan(v) for v in r.metrics().values())
    # Without a trajectory nothing is recorded at all.
    assert frsmc._frsmc.validate(to_config(s, trajectory=False))["samples"] == 0


def test_decimation_keeps_exactly_the_undecimated_samples_and_the_metrics():
    """The decimated record is the full record sliced (bit for bit), and the metrics, computed
    on every step, do not depend on the decimation."""
    s = paper_steering(t_final=12.0)
    full = frsmc.simulate(s)
    dec = frsmc.simulate(s, record_every=7)
    assert len(dec) == 12_000 // 7 + 1
    for name in ARRAYS:
        assert np.array_equal(getattr(dec, name), getattr(full, name)[..., ::7]), name
    assert {k: float(v).hex() for k, v in dec.metrics().items()} == {
        k: float(v).hex() for k, v in full.metrics().items()
    }
