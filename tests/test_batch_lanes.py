"""The batch in lanes of four (issue 22, item 4): REMUS 100 runs of one structure step their
plants together, and each run's result is bit for bit its result alone, wherever it falls (in
a lane with three others, at the start or the end of a chunk, a chunk's remainder run alone),
on 1 or 2 workers, on a process pool and on Dask; a run that diverges or ends early leaves its
lane without touching the others. ``frsmc._frsmc.lane_steps()`` shows that lanes were used."""

from __future__ import annotations

import math
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

import frsmc
import numpy as np
import pytest
from frsmc.errors import DivergenceError
from lanes_scenarios import mixed, remus

NAMES = list(frsmc._frsmc.metric_names())
MC = {"ranges": {"current": (0.0, 1.0), "wn": (0.4, 0.6), "t_final": (2.0, 5.0)}, "seed": 5}


def _alone(runs):
    out = []
    for s in runs:
        try:
            out.append(frsmc.simulate(s))
        except DivergenceError as e:
            out.append(e)
    return out


@pytest.fixture(scope="module")
def runs():
    return mixed()


@pytest.fixture(scope="module")
def alone(runs):
    out = _alone(runs)
    # the set really has a run that diverges among the others
    assert [isinstance(r, DivergenceError) for r in out].count(True) == 1
    return out


def _same_as_alone(batch: frsmc.BatchResult, alone) -> None:
    for i, ref in enumerate(alone):
        if isinstance(ref, DivergenceError):
            assert not batch.ok[i]
            e = batch.errors[i]
            assert type(e) is type(ref) and (e.t, e.state, str(e)) == (ref.t, ref.state, str(ref))
            continue
        assert batch.ok[i]
        channels = ref.metrics()
        assert set(channels) == set(batch.metrics) == {"heading", "depth"}
        for channel, metrics in channels.items():
            for name, value in metrics.items():
                got = batch.metrics[channel][name][i]
                # the same bits: equal, the same sign of zero, or both the same infinity
                assert math.copysign(1.0, got) == math.copysign(1.0, value), (i, name)
                assert got == value, (i, channel, name, got, value)


@pytest.mark.parametrize("workers", [1, 2])
@pytest.mark.parametrize("chunk_size", [None, 9, 5, 4, 3])
def test_each_run_in_lanes_is_its_run_alone(runs, alone, workers, chunk_size):
    before = frsmc._frsmc.lane_steps()
    out = frsmc.simulate_batch(runs, workers=workers, chunk_size=chunk_size)
    _same_as_alone(out, alone)
    if chunk_size in (9, 5, 4):
        # a chunk of 4 or more of one structure runs in lanes (the longest of four: 600 steps)
        assert frsmc._frsmc.lane_steps() - before >= 400


def test_full_records_in_lanes_are_the_runs_alone(runs, alone):
    before = frsmc._frsmc.lane_steps()
    out = frsmc.simulate_batch(runs, workers=2, chunk_size=9, record="full")
    assert frsmc._frsmc.lane_steps() - before >= 1000  # both groups of four in lanes
    assert out.results is not None
    for ref, got in zip(alone, out.results, strict=True):
        if isinstance(ref, DivergenceError):
            assert got is None
            continue
        for name in ("t", "x", "y", "u", "sigma", "k"):
            a, b = np.asarray(getattr(ref, name)), np.asarray(getattr(got, name))
            assert a.tobytes() == b.tobytes(), name


def test_lanes_can_be_turned_off(runs, alone, monkeypatch):
    monkeypatch.setenv("FRSMC_LANES", "0")
    before = frsmc._frsmc.lane_steps()
    out = frsmc.simulate_batch(runs, workers=2, chunk_size=9)
    assert frsmc._frsmc.lane_steps() == before
    _same_as_alone(out, alone)


@pytest.fixture(scope="module")
def local():
    out = frsmc.monte_carlo(remus, 12, keep_scenarios=True, chunk_size=12, **MC)
    # the draws' durations differ: the lanes end at different steps
    assert len(set(out.parameters["t_final"].tolist())) == 12
    return out


def test_monte_carlo_in_lanes_is_each_draw_alone(local):
    _same_as_alone(local, _alone(local.scenarios))
    before = frsmc._frsmc.lane_steps()
    again = frsmc.monte_carlo(remus, 12, workers=1, chunk_size=6, **MC)
    assert frsmc._frsmc.lane_steps() > before
    _same_as_alone(again, _alone(local.scenarios))


def test_monte_carlo_on_a_process_pool_is_each_draw_alone(local):
    # spawn: the parent has the core's threads, which fork would copy half-alive
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        out = frsmc.monte_carlo(remus, 12, executor=pool, chunk_size=5, **MC)
    _same_as_alone(out, _alone(local.scenarios))


def test_monte_carlo_on_dask_is_each_draw_alone(local):
    if not os.environ.get("CI"):
        pytest.importorskip("distributed")
    from frsmc import executors

    with executors.local_cluster(2) as client:
        client.wait_for_workers(2)
        out = frsmc.monte_carlo(remus, 12, executor=client, chunk_size=4, workers=2, **MC)
    _same_as_alone(out, _alone(local.scenarios))
