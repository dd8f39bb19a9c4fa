#!/usr/bin/env python3
"""In-process threads against a Dask LocalCluster of 2 worker processes, and the figures of
the scaling model in ``docs/distributed.md``.

The work is a Monte Carlo of the paper's steering scenario (eq. 1 with eta in [1, 3] and the
current Vc in [0, 1], reference eq. 19, h = 1 ms, metrics only), ``frsmc.monte_carlo`` with
``executor=None`` (2 threads) and with ``executor=client``. Every cluster result is checked
bit for bit against the in-process one before its time is reported.

Measured:

``headline``
    ``--runs`` runs (10 000) at the default chunk size: local wall time, cluster wall time
    with the cluster already running (as with ``--scheduler``) and with its start and close
    (as ``frsmc sweep --dask-local 2``); overhead = cluster / local - 1.
``chunks``
    ``--scan-runs`` runs (1 000) at each chunk size of ``--chunk-sizes``: where the
    overhead of small chunks and the imbalance of large ones meet.
``model``
    Per-chunk cost on the cluster: ``--tiny`` chunks of one 10-step run (the scheduler and
    transfer cost of a chunk, nothing to compute), and the compute time of one run on a
    worker (from the headline: 2 workers x wall / runs).

Usage::

    python3 benches/distributed.py [--runs 10000] [--t-final 60] [--json out.json]
    python3 benches/distributed.py --ctrl-c-only 5     # Ctrl-C latency of a local sweep

Prints a Markdown report to paste into ``benches/README.md``.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

# This file is named distributed.py, and Python puts its folder first on sys.path: without
# this, ``import distributed`` inside Dask would import this script instead of Dask.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

import frsmc  # noqa: E402
import numpy as np  # noqa: E402
from frsmc.executors import local_cluster  # noqa: E402
from frsmc.paper import paper_steering  # noqa: E402

RANGES = {"eta": (1.0, 3.0), "current": (0.0, 1.0)}


def _same(a: frsmc.BatchResult, b: frsmc.BatchResult) -> bool:
    return all(np.array_equal(a.metrics[k], b.metrics[k], equal_nan=True) for k in a.metrics)


def _mc(n: int, t_final: float, seed: int = 2009, **kw: Any) -> tuple[float, frsmc.BatchResult]:
    t0 = time.perf_counter()
    out = frsmc.monte_carlo(paper_steering, n, ranges=RANGES, seed=seed, t_final=t_final, **kw)
    return time.perf_counter() - t0, out


def _pair(n: int, t_final: float, seed: int, client: Any, cluster_first: bool, **kw: Any):
    """One round: the same draws in process and on the cluster, back to back (alternating
    which goes first), so that a load that drifts over minutes hits both alike."""
    order = ("cluster", "local") if cluster_first else ("local", "cluster")
    times, outs = {}, {}
    for where in order:
        extra = {"executor": client, **kw} if where == "cluster" else {"workers": kw.get("w")}
        extra.pop("w", None)
        times[where], outs[where] = _mc(n, t_final, seed, **extra)
    if not _same(outs["local"], outs["cluster"]):
        raise SystemExit(f"seed {seed}: cluster results differ from the local ones")
    return times["local"], times["cluster"]


def _load() -> str:
    return " ".join(f"{v:.2f}" for v in os.getloadavg())


_CTRL_C_CHILD = r"""
import sys, time, frsmc
from frsmc.paper import paper_steering
def started(done, total):
    if not getattr(started, "said", False):
        started.said = True
        print("started", flush=True)
try:
    frsmc.monte_carlo(paper_steering, 100000, ranges={"eta": (1, 3)}, seed=0, progress=started)
except KeyboardInterrupt:
    print(repr(time.time()), flush=True)
"""


def ctrl_c_latency(tries: int) -> list[float]:
    """Seconds from SIGINT to ``KeyboardInterrupt`` in a child running a long local sweep."""
    import signal

    out = []
    for i in range(tries):
        p = subprocess.Popen(
            [sys.executable, "-c", _CTRL_C_CHILD], stdout=subprocess.PIPE, text=True
        )
        assert p.stdout is not None
        if p.stdout.readline().strip() != "started":
            raise RuntimeError("the child sweep did not start")
        time.sleep(0.5 + 0.13 * i)  # not in step with the chunks
        sent = time.time()
        p.send_signal(signal.SIGINT)
        caught = float(p.stdout.readline())
        p.wait()
        out.append(caught - sent)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=10_000)
    ap.add_argument("--rounds", type=int, default=10, help="alternating local/cluster rounds")
    ap.add_argument("--scan-runs", type=int, default=1000)
    ap.add_argument("--t-final", type=float, default=60.0)
    ap.add_argument("--chunk-sizes", type=int, nargs="+", default=[1, 4, 16, 32, 128])
    ap.add_argument("--tiny", type=int, default=400)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", default=None)
    ap.add_argument(
        "--ctrl-c-only",
        type=int,
        metavar="TRIES",
        default=None,
        help="only measure the Ctrl-C latency of a local sweep, TRIES times",
    )
    args = ap.parse_args(argv)
    if args.ctrl_c_only is not None:
        lat = ctrl_c_latency(args.ctrl_c_only)
        print(
            f"Ctrl-C to KeyboardInterrupt (s), load {_load()}: "
            + " ".join(f"{x:.3f}" for x in lat)
            + f"; max {max(lat):.3f}"
        )
        return 0
    w = args.workers
    report: dict[str, Any] = {
        "date": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime()),
        "machine": f"{os.cpu_count()} cores, {platform.processor() or platform.machine()}",
        "python": sys.version.split()[0],
        "command": "python3 benches/distributed.py " + " ".join(argv or sys.argv[1:]),
        "chunk_size_default": frsmc.batch.DEFAULT_CHUNK_SIZE,
    }
    try:
        cpu = subprocess.run(
            ["sh", "-c", "grep -m1 'model name' /proc/cpuinfo | cut -d: -f2"],
            capture_output=True,
            text=True,
            check=False,
        ).stdout.strip()
        if cpu:
            report["machine"] = f"{os.cpu_count()} cores, {cpu}"
    except OSError:
        pass

    report["load_before"] = _load()
    t_start = time.perf_counter()
    with local_cluster(w) as client:
        client.wait_for_workers(w)
        started = time.perf_counter() - t_start
        # one small sweep first: the workers import frsmc and build the design cache
        _mc(4 * w, 0.01, executor=client)
        rounds = []
        per = args.runs // args.rounds
        for r in range(args.rounds):
            rounds.append(_pair(per, args.t_final, 2009 + r, client, r % 2 == 1, w=w))
        local_s = sum(a for a, _ in rounds)
        cluster_s = sum(b for _, b in rounds)
        ratios = sorted(b / a - 1 for a, b in rounds)
        scan = []
        for i, k in enumerate(args.chunk_sizes):
            a, b = _pair(args.scan_runs, args.t_final, 7 + i, client, i % 2 == 1, w=w,
                         chunk_size=k)  # fmt: skip
            scan.append({"chunk_size": k, "s": b, "local_s": a, "overhead": b / a - 1})
        # per-chunk cost: chunks with (almost) nothing to compute
        t0 = time.perf_counter()
        frsmc.monte_carlo(
            paper_steering, args.tiny, seed=0, t_final=0.01, executor=client, chunk_size=1
        )
        tiny_s = time.perf_counter() - t0
        t_close = time.perf_counter()
    closed = time.perf_counter() - t_close
    # the same chunks on one worker: if the cost halves with two, it is the workers' (and
    # scales out), not the scheduler's (which would bound the whole cluster)
    with local_cluster(1) as client:
        client.wait_for_workers(1)
        _mc(4, 0.01, executor=client)
        t0 = time.perf_counter()
        frsmc.monte_carlo(
            paper_steering, args.tiny, seed=0, t_final=0.01, executor=client, chunk_size=1
        )
        tiny1_s = time.perf_counter() - t0
    report["load_after"] = _load()
    run_s = w * local_s / (per * args.rounds)  # one run's compute time on one core
    report.update(
        {
            "local_s": local_s,
            "cluster_s": cluster_s,
            "cluster_start_s": started,
            "cluster_close_s": closed,
            "overhead_running": cluster_s / local_s - 1,
            "rounds": rounds,
            "overhead_round_median": ratios[len(ratios) // 2],
            "overhead_round_range": [ratios[0], ratios[-1]],
            "overhead_with_start": (cluster_s + started + closed) / local_s - 1,
            "scan_runs": args.scan_runs,
            "scan": scan,
            "chunk_cost_s": tiny_s / args.tiny,
            "chunk_cost_1_worker_s": tiny1_s / args.tiny,
            "chunk_cost_per_worker_s": w * tiny_s / args.tiny,
            "run_s": run_s,
            "chunks_per_s_per_worker": 1.0 / (frsmc.batch.DEFAULT_CHUNK_SIZE * run_s),
        }
    )
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(report, fh, indent=2)
    print(markdown(report, args))
    return 0


def markdown(r: dict[str, Any], args: argparse.Namespace) -> str:
    with_start = r["cluster_s"] + r["cluster_start_s"] + r["cluster_close_s"]
    lines = [
        f"- date: {r['date']}; machine: {r['machine']}; Python {r['python']}",
        f"- command: `{r['command']}`",
        f"- load average (1, 5, 15 min) before: {r['load_before']}, after: {r['load_after']}",
        "",
        f"{args.runs} steering runs of {args.t_final:g} s (metrics only), "
        f"chunk size {r['chunk_size_default']}, in {args.rounds} rounds alternating in-process "
        "and cluster runs of the same draws:",
        "",
        "| where | wall (s) | overhead vs local |",
        "|---|---|---|",
        f"| in-process, {args.workers} threads | {r['local_s']:.2f} | |",
        f"| LocalCluster, {args.workers} processes, already running | {r['cluster_s']:.2f} | "
        f"{100 * r['overhead_running']:+.1f} % (rounds: median "
        f"{100 * r['overhead_round_median']:+.1f} %, {100 * r['overhead_round_range'][0]:+.1f} "
        f"to {100 * r['overhead_round_range'][1]:+.1f} %) |",
        f"| the same with its start ({r['cluster_start_s']:.2f} s) and close "
        f"({r['cluster_close_s']:.2f} s) | {with_start:.2f} | "
        f"{100 * r['overhead_with_start']:+.1f} % |",
        "",
        f"Chunk size against overhead ({r['scan_runs']} runs, each size paired with an "
        "in-process run of the same draws):",
        "",
        "| chunk size | chunks | cluster (s) | in-process (s) | overhead vs local |",
        "|---|---|---|---|---|",
    ]
    for row in r["scan"]:
        chunks = -(-r["scan_runs"] // row["chunk_size"])
        lines.append(
            f"| {row['chunk_size']} | {chunks} | {row['s']:.2f} | {row['local_s']:.2f} | "
            f"{100 * row['overhead']:+.1f} % |"
        )
    lines += [
        "",
        f"Scaling model: one run = {1e3 * r['run_s']:.1f} ms on one core (building it "
        "included); a chunk of one 10-step run, i.e. the cost of a chunk itself: "
        f"{1e3 * r['chunk_cost_1_worker_s']:.2f} ms of wall time each on 1 worker, "
        f"{1e3 * r['chunk_cost_s']:.2f} ms on {args.workers} "
        f"({1e3 * r['chunk_cost_per_worker_s']:.2f} ms per worker slot); at chunk size "
        f"{r['chunk_size_default']} a worker does {r['chunks_per_s_per_worker']:.2f} chunks/s.",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
