"""Batches beyond this process: a real Dask LocalCluster of 2 worker processes (1 thread
each) and a ProcessPoolExecutor give the numbers of the in-process run bit for bit, with
diverged runs reported in place; Ctrl-C cancels the cluster's work; a lost worker's chunk is
rerun by Dask; a missing Dask says which extra to install.

Runs are a second or less of simulated time, so that the whole file takes a few seconds.
No wall-clock thresholds: waits on the cluster are bounded only as a guard against a hang.
"""

from __future__ import annotations

import _thread
import argparse
import gc
import multiprocessing
import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import frsmc
import numpy as np
import pytest
from diverging import steering_any_eta
from frsmc import executors, sweep
from frsmc.errors import DivergenceError
from frsmc.paper import paper_steering

# CI installs the dask extra (scripts/env.sh): there these tests must run, not skip.
if os.environ.get("CI"):
    import distributed
else:
    distributed = pytest.importorskip("distributed")

NAMES = list(frsmc._frsmc.metric_names())
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
# eta << 0 diverges within 1 s (eq. (1) with negative damping): failed runs among the others
MC = {"ranges": {"eta": (-80.0, 3.0), "current": (0.0, 1.0)}, "seed": 11, "t_final": 1.0}
N = 24
HANG_GUARD = 60.0  # s; a cluster that has not settled by then is broken, not slow


def _table(result: frsmc.BatchResult) -> np.ndarray:
    return np.vstack([result.metrics[n] for n in NAMES])


def _same_batch(a: frsmc.BatchResult, b: frsmc.BatchResult) -> None:
    assert np.array_equal(_table(a), _table(b), equal_nan=True)
    assert a.ok.tolist() == b.ok.tolist()
    for x, y in zip(a.errors, b.errors, strict=True):
        assert type(x) is type(y)
        if isinstance(x, DivergenceError):
            assert (x.t, x.state, str(x)) == (y.t, y.state, str(y))
    for k in a.parameters:
        assert np.array_equal(a.parameters[k], b.parameters[k])


@pytest.fixture(scope="module")
def client():
    with executors.local_cluster(2) as c:
        c.wait_for_workers(2)
        yield c


@pytest.fixture(scope="module")
def local() -> frsmc.BatchResult:
    out = frsmc.monte_carlo(steering_any_eta, N, **MC)
    assert 0 < out.n_failed < N  # the sweep really has diverged runs inside its chunks
    return out


@pytest.fixture(scope="module")
def pool():
    # spawn: the parent has Dask's and the core's threads, which fork would copy half-alive
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as p:
        yield p


def _wait_until(predicate, what: str) -> None:
    deadline = time.monotonic() + HANG_GUARD
    while not predicate():
        if time.monotonic() > deadline:
            pytest.fail(f"the cluster did not settle: {what}")
        time.sleep(0.05)


# ---------------------------------------------------------------- same numbers everywhere


@pytest.mark.parametrize("chunk_size", [None, 1, 5])
def test_dask_client_gives_the_local_numbers(client, local, chunk_size):
    out = frsmc.monte_carlo(steering_any_eta, N, executor=client, chunk_size=chunk_size, **MC)
    _same_batch(local, out)
    failed = np.flatnonzero(~out.ok)
    assert all(isinstance(out.errors[i], DivergenceError) for i in failed)
    assert np.isnan(out.metrics["iae"][failed]).all()
    assert (out.parameters["eta"][failed] < 0.0).all()


def test_dask_executor_interface_gives_the_local_numbers(client, local):
    out = frsmc.monte_carlo(steering_any_eta, N, executor=client.get_executor(), chunk_size=4, **MC)
    _same_batch(local, out)


def test_process_pool_gives_the_local_numbers(pool, local):
    for chunk_size in (None, 7):
        _same_batch(
            local,
            frsmc.monte_carlo(steering_any_eta, N, executor=pool, chunk_size=chunk_size, **MC),
        )


def test_more_core_threads_per_chunk_same_numbers(client, local):
    out = frsmc.monte_carlo(steering_any_eta, N, executor=client, workers=2, chunk_size=6, **MC)
    _same_batch(local, out)


def test_simulate_batch_full_series_through_dask(client):
    runs = [steering_any_eta(e, t_final=1.0) for e in (1.0, -80.0, 2.0, 3.0, -70.0)]
    out = frsmc.simulate_batch(runs, executor=client, record="full", chunk_size=2)
    assert out.ok.tolist() == [True, False, True, True, False]  # diverged runs in place
    assert out.scenarios == tuple(runs)
    assert out.results is not None
    for i, s in enumerate(runs):
        if out.ok[i]:
            ref = frsmc.simulate(s)
            got = out.results[i]
            assert got is not None and got.scenario is runs[i]
            assert np.array_equal(got.x, ref.x) and np.array_equal(got.u, ref.u)
            assert got.metrics() == ref.metrics()
        else:
            assert out.results[i] is None and isinstance(out.errors[i], DivergenceError)


def test_keep_scenarios_ships_them_back(client):
    out = frsmc.monte_carlo(
        paper_steering, 4, ranges={"eta": (1, 3)}, seed=1, t_final=0.2, executor=client,
        keep_scenarios=True, chunk_size=3,
    )  # fmt: skip
    assert out.scenarios is not None and len(out.scenarios) == 4
    for e, s in zip(out.parameters["eta"], out.scenarios, strict=True):
        assert s.name == paper_steering(eta=float(e)).name


def test_a_scenario_file_sweep_through_dask(client):
    f = sweep.ScenarioFileFactory.from_file(EXAMPLES / "auv_yaw_with_rudder_servo.toml")
    kw = {"ranges": {"plant.A[0][0]": (-0.9, -0.7), "controller.boundary_layer": (0.02, 0.1)}}
    kw.update(seed=5, t_final=0.5)
    _same_batch(frsmc.monte_carlo(f, 6, **kw), frsmc.monte_carlo(f, 6, executor=client, **kw))


def test_a_closure_factory_ships_through_dask(client, local):
    # Dask pickles with cloudpickle: a lambda is fine there (a process pool refuses it).
    out = frsmc.monte_carlo(lambda **kw: steering_any_eta(**kw), N, executor=client, **MC)
    _same_batch(local, out)


def test_a_bad_draw_on_a_worker_raises_naming_the_run(client):
    # every draw is bad: whichever chunk reports first names its run and that run's draw
    with pytest.raises(frsmc.ConfigError) as info:
        frsmc.monte_carlo(
            paper_steering, 6, ranges={"wn": (-5.0, -4.0)}, seed=0, t_final=0.5, executor=client
        )
    wn = np.random.default_rng(0).uniform(-5.0, -4.0, 6)
    i = int(str(info.value).split()[1])
    assert str(info.value).startswith(
        f"run {i} (paper_steering at {{'wn': {float(wn[i])!r}}}): wn:"
    )
    assert info.value.field == "wn"


# ---------------------------------------------------------------- cancellation


def _cluster_idle(client) -> bool:
    # Futures of an earlier test can still be held by a traceback in a reference cycle (a
    # test that expected an exception); the scheduler keeps their tasks until they are freed.
    gc.collect()
    tasks = client.run_on_scheduler(lambda dask_scheduler: len(dask_scheduler.tasks))
    busy = client.run(lambda dask_worker: dask_worker.state.executing_count)
    return tasks == 0 and not any(busy.values())


def test_ctrl_c_cancels_the_cluster_work(client):
    _wait_until(lambda: _cluster_idle(client), "idle before the test")
    chunks = 40

    def interrupt(done, total):
        _thread.interrupt_main()  # what Ctrl-C does: KeyboardInterrupt in the main thread

    with distributed.get_task_stream(client) as stream, pytest.raises(KeyboardInterrupt):
        frsmc.monte_carlo(
            paper_steering, chunks * 2, ranges={"eta": (1, 3)}, seed=0, t_final=1.0,
            executor=client, chunk_size=2, progress=interrupt,
        )  # fmt: skip
    # nothing of the sweep is left on the scheduler or running on a worker ...
    _wait_until(lambda: _cluster_idle(client), "tasks left after Ctrl-C")
    # ... and most of it never ran
    assert 1 <= len(stream.data) < chunks


def test_ctrl_c_cancels_a_process_pool_backlog(pool):
    def interrupt(done, total):
        _thread.interrupt_main()

    with pytest.raises(KeyboardInterrupt):
        frsmc.monte_carlo(
            paper_steering, 200, ranges={"eta": (1, 3)}, seed=0, t_final=0.5, executor=pool,
            chunk_size=2, progress=interrupt,
        )  # fmt: skip
    # the pool is still usable, and its queue empty: a new sweep runs at once
    out = frsmc.monte_carlo(paper_steering, 2, seed=0, t_final=0.1, executor=pool)
    assert out.ok.all()


def test_ctrl_c_in_frsmc_sweep_exits_130_and_closes_its_cluster(tmp_path):
    # the same as SIGINT from a terminal, through the command line on --dask-local
    code = (
        "import sys, frsmc.batch as b, frsmc.cli as cli\n"
        "real = b._Collector.add\n"
        "def add(self, out, runs):\n"
        "    real(self, out, runs)\n"
        "    print('started', flush=True)\n"
        "b._Collector.add = add\n"
        f"sys.exit(cli.main(['sweep', '-n', '400', '--t-final', '5', '--dask-local', '2',"
        f" '--chunk-size', '1', '--quiet', '--out', {str(tmp_path / 'out')!r}]))\n"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "started"
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=HANG_GUARD)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1] == "frsmc sweep: interrupted"
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()


SIGINT_SCRIPT = """
import sys, frsmc
from frsmc.paper import paper_steering
from frsmc.executors import local_cluster
def started(done, total):
    if done == 1:
        print("started", flush=True)
with local_cluster(2) as client:
    try:
        frsmc.monte_carlo(paper_steering, 400, ranges={"eta": (1, 3)}, seed=0, t_final=5.0,
                          executor=client, chunk_size=1, progress=started)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(130)
print("finished", flush=True)
"""


def test_real_sigint_stops_a_dask_sweep_and_closes_the_cluster():
    proc = subprocess.Popen(
        [sys.executable, "-c", SIGINT_SCRIPT],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        assert proc.stdout.readline().strip() == "started"
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=HANG_GUARD)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, err
    assert out.strip() == "interrupted"


# ---------------------------------------------------------------- missing Dask


def test_missing_dask_names_the_extra(monkeypatch, tmp_path, capsys):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    with pytest.raises(executors.MissingDaskError) as info:
        with executors.local_cluster(2):
            pass
    assert isinstance(info.value, ImportError)
    assert "pip install 'frsmc[dask]'" in str(info.value)
    with pytest.raises(ImportError, match=r"frsmc\[dask\]"):
        with executors.connect("tcp://127.0.0.1:8786"):
            pass
    parser = argparse.ArgumentParser(prog="frsmc")
    sweep.add_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["sweep", "-n", "2", "--dask-local", "2", "--out", str(tmp_path)])
    assert sweep.run(args) == 2
    assert "frsmc[dask]" in capsys.readouterr().err


def test_frsmc_does_not_import_dask_until_used():
    code = "import sys, frsmc, frsmc.batch, frsmc.sweep; print('distributed' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_sweep_on_a_local_cluster(tmp_path):
    parser = argparse.ArgumentParser(prog="frsmc")
    sweep.add_parser(parser.add_subparsers(dest="command"))
    argv = ["sweep", "-n", "6", "--t-final", "0.5", "--quiet", "--seed", "3"]
    a = parser.parse_args([*argv, "--dask-local", "2", "--chunk-size", "2", "--out",
                           str(tmp_path / "a")])  # fmt: skip
    b = parser.parse_args([*argv, "--out", str(tmp_path / "b")])
    assert sweep.run(a) == 0 and sweep.run(b) == 0
    assert (tmp_path / "a" / "sweep.csv").read_text() == (tmp_path / "b" / "sweep.csv").read_text()


def test_sweep_on_a_scheduler_address(client, tmp_path):
    parser = argparse.ArgumentParser(prog="frsmc")
    sweep.add_parser(parser.add_subparsers(dest="command"))
    argv = ["sweep", "-n", "5", "--t-final", "0.5", "--quiet", "--seed", "4"]
    a = parser.parse_args([*argv, "--scheduler", client.scheduler.address, "--out",
                           str(tmp_path / "a")])  # fmt: skip
    b = parser.parse_args([*argv, "--out", str(tmp_path / "b")])
    assert sweep.run(a) == 0 and sweep.run(b) == 0
    assert (tmp_path / "a" / "sweep.csv").read_text() == (tmp_path / "b" / "sweep.csv").read_text()
    assert len(client.nthreads()) == 2  # the cluster outlives the sweep's client


# ---------------------------------------------------------------- lost workers


def test_a_lost_dask_worker_chunk_is_rerun(client, local):
    pids = client.run(os.getpid)
    killed: list[tuple[str, tuple]] = []

    def kill_one(done, total):
        # a worker process dies with a chunk on it (its nanny starts a new one)
        if not killed:
            for worker, tasks in client.processing().items():
                if tasks and worker in pids:
                    os.kill(pids[worker], signal.SIGKILL)
                    killed.append((worker, tasks))
                    break

    out = frsmc.monte_carlo(
        steering_any_eta, N, executor=client, chunk_size=1, progress=kill_one, **MC
    )
    assert killed, "no worker had a chunk to lose when the sweep ran"
    _same_batch(local, out)
    client.wait_for_workers(2, timeout=HANG_GUARD)


def test_a_lost_process_pool_worker_breaks_the_pool():
    # concurrent.futures cannot rerun a dead process's work: the pool is broken, and the
    # sweep raises BrokenProcessPool after cancelling the rest (docs/distributed.md).
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(2, mp_context=ctx) as pool:
        killed = []

        def kill_one(done, total):
            if not killed:
                killed.append(next(iter(pool._processes)))  # noqa: SLF001 - the test's victim
                os.kill(killed[0], signal.SIGKILL)

        with pytest.raises(BrokenProcessPool):
            frsmc.monte_carlo(
                paper_steering, 40, ranges={"eta": (1, 3)}, seed=0, t_final=1.0,
                executor=pool, chunk_size=1, progress=kill_one,
            )  # fmt: skip
