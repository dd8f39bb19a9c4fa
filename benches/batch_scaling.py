"""Scaling of a batch of reference manoeuvres from 1 to 2 workers (issue 22).

``n`` ``frsmc.vehicles.design_autopilot()`` manoeuvres, each in its own current (0-1 m/s in
any direction, as ``compare_autopilot.py`` draws them), metrics only, run by
``frsmc.simulate_batch`` on 1 and on 2 workers, alternating, ``--repeats`` rounds; and the
same configurations run by the native batch alone (``frsmc._frsmc.simulate_batch`` on 1
worker, the configurations built beforehand), so that what ``simulate_batch`` adds in Python
per run (building each configuration, the pre-run check, chunking, collecting) is the
difference; and the native batch with its lanes off (``FRSMC_LANES=0``: every run alone),
whose CPU time against the lanes' is what the lanes of four save. Wall-clock ratios measured
in one process; no thresholds.

    python3 benches/batch_scaling.py [--n 1000] [--repeats 2]
"""

from __future__ import annotations

import argparse
import math
import os
import time

import frsmc
import frsmc.vehicles as fv
import numpy as np
from frsmc import _frsmc


def scenarios(n: int) -> list[fv.VehicleScenario]:
    rng = np.random.default_rng(12)
    base = fv.design_autopilot()
    return [
        base.replace(
            vehicle=fv.Remus100(
                current_speed=float(rng.uniform(0, 1)),
                current_direction=float(rng.uniform(0, 2 * math.pi)),
            )
        )
        for _ in range(n)
    ]


def scalar(configs: list[dict]) -> None:
    """The native batch with every run alone (its lanes off)."""
    os.environ["FRSMC_LANES"] = "0"
    try:
        _frsmc.simulate_batch(configs, 1)
    finally:
        del os.environ["FRSMC_LANES"]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--n", type=int, default=1000)
    p.add_argument("--repeats", type=int, default=2)
    args = p.parse_args()
    runs = scenarios(args.n)
    configs = [s.to_config(trajectory=False) for s in runs]
    best: dict[str, float] = {}
    cpu_best: dict[str, float] = {}
    for r in range(args.repeats):
        for label, fn in (
            ("simulate_batch, 1 worker", lambda: frsmc.simulate_batch(runs, workers=1)),
            ("simulate_batch, 2 workers", lambda: frsmc.simulate_batch(runs, workers=2)),
            ("native batch alone, 1 worker", lambda: _frsmc.simulate_batch(configs, 1)),
            ("native batch alone, 1 worker, lanes off", lambda: scalar(configs)),
        ):
            t0, c0 = time.perf_counter(), time.process_time()
            fn()
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            best[label] = min(best.get(label, math.inf), wall)
            cpu_best[label] = min(cpu_best.get(label, math.inf), cpu)
            # CPU / wall says how many cores the batch got (a shared machine gives less)
            print(
                f"round {r + 1}: {label}: {wall:.2f} s, CPU / wall {cpu / wall:.2f} "
                f"(load {os.getloadavg()[0]:.1f})"
            )
    # The serial part of simulate_batch, timed alone: each scenario's configuration built in
    # Python and read by the core (under the GIL, in the calling thread), its check on the
    # batch's threads (`prepare_batch`, the GIL released). CPU time, as the native batch's
    # below: on a shared machine the wall clock is the load's. `thread_time` is the calling
    # thread's alone: what no second worker can share.
    c0, m0 = time.process_time(), time.thread_time()
    again = [s.to_config(trajectory=False) for s in runs]
    c1 = time.process_time()
    for first in range(0, len(again), 32):
        _frsmc.prepare_batch(again[first : first + 32], 2)
    c2, m2 = time.process_time(), time.thread_time()
    _frsmc.simulate_batch(configs, 1)
    c3 = time.process_time()
    serial, core = (m2 - m0) / args.n, (c3 - c2) / args.n
    print(
        f"CPU per run: to_config {(c1 - c0) / args.n * 1e3:.3f} ms, prepare_batch (read and check) "
        f"{(c2 - c1) / args.n * 1e3:.3f} ms, of which in the calling thread "
        f"{serial * 1e3 - (c1 - c0) / args.n * 1e3:.3f} ms; "
        f"the native batch's run {core * 1e3:.2f} ms: "
        f"serial part (the calling thread) {serial / core:.1%} of the run"
    )
    w1, w2 = best["simulate_batch, 1 worker"], best["simulate_batch, 2 workers"]
    native = best["native batch alone, 1 worker"]
    per_run = native / args.n
    py = (w1 - native) / args.n
    print(f"scaling 1 -> 2 workers: {w1:.2f} / {w2:.2f} = {w1 / w2:.2f}x (best of {args.repeats})")
    print(
        f"per run: native {per_run * 1e3:.2f} ms, Python side of simulate_batch "
        f"{py * 1e3:.3f} ms = {py / per_run:.1%} of it"
    )
    lanes = cpu_best["native batch alone, 1 worker"]
    alone = cpu_best["native batch alone, 1 worker, lanes off"]
    print(
        f"native batch, 1 worker, CPU per run: in lanes {lanes / args.n * 1e3:.2f} ms, every run "
        f"alone {alone / args.n * 1e3:.2f} ms: lanes / alone = {lanes / alone:.3f} "
        f"(best of {args.repeats})"
    )


if __name__ == "__main__":
    main()
