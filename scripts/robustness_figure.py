"""The robustness figure of docs/vehicles.md ("Robustness"): a two-channel FRSMC autopilot
designed at the nominal 1525 rpm trim of the REMUS 100 (as in docs/vehicles.md) flying the
reference manoeuvre's set points (dive 30 m, turn 50 deg) on perturbed vehicles
(``fv.VehicleUncertainty()``: current 0-1 m/s any direction, mass and added mass +-10 %, CG
height +-25 %, fin lift +-20 %, trim speed 1.0-2.5 m/s).

    .venv/bin/python scripts/robustness_figure.py [--n 200] [--seed 2009] [--out docs/figures]

Writes ``robustness_metrics.png`` and ``robustness_polar.png`` (and the study's JSON with
``--json PATH``).
"""

from __future__ import annotations

import argparse
import functools
import math
import time
import warnings
from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import frsmc  # noqa: E402
import frsmc.vehicles as fv  # noqa: E402

DEG = math.pi / 180.0


@functools.lru_cache(maxsize=1)
def _channels() -> tuple[fv.VehicleChannel, fv.VehicleChannel]:
    auv = fv.Remus100()
    lin = fv.linearize(auv, auv.trim(rpm=1525.0))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        steering, diving = lin.steering(), lin.diving()
        heading = frsmc.root_locus_design(steering, zeta=0.9, wn=0.5)
        depth = frsmc.root_locus_design(diving, zeta=0.9, wn=0.3)
    return (
        fv.VehicleChannel(steering, heading, frsmc.RaisedSine(25 * DEG, 25.0)),  # 50 deg in 25 s
        fv.VehicleChannel(
            diving, depth, frsmc.RaisedSine(15.0, 60.0), gain=frsmc.FixedGain(0.05)
        ),  # 30 m in 60 s
    )


def frsmc_run(vehicle: fv.Remus100, trim: fv.Trim, draw: Mapping[str, float]) -> fv.VehicleScenario:
    """The nominal design flying the perturbed vehicle from its trim, 200 s."""
    return fv.VehicleScenario(vehicle, trim, list(_channels()), t_final=200.0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--seed", type=int, default=2009)
    ap.add_argument("--out", type=Path, default=Path("docs/figures"))
    ap.add_argument("--json", type=Path, default=None, help="also write the study as JSON")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    res = fv.robustness(frsmc_run, n=args.n, seed=args.seed)
    print(f"{args.n} runs in {time.perf_counter() - t0:.1f} s; success {res.success_rate}")
    s = res.summary()
    for a, channels in s.items():
        for ch, metrics in channels.items():
            for m in fv.ROBUSTNESS_METRICS:
                v = metrics[m]
                print(
                    f"{a:8s} {ch:8s} {m:16s} median {v['median']:.4g}  p5 {v['p5']:.4g}  "
                    f"p95 {v['p95']:.4g}  (n {v['n']:.0f})"
                )
    fig = res.plot_metrics()
    fig.savefig(args.out / "robustness_metrics.png", dpi=110)
    ax = res.plot_heading_polar()
    ax.figure.tight_layout()
    ax.figure.savefig(args.out / "robustness_polar.png", dpi=110)
    if args.json is not None:
        res.to_json(args.json)


if __name__ == "__main__":
    main()
