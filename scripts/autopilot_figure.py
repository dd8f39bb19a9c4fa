"""Draws docs/figures/vehicle_autopilot.png and vehicle_autopilot_path.png: the two-channel
FRSMC autopilot (frsmc.vehicles.design_autopilot, the defaults) against the baseline autopilot
on the reference manoeuvre of the REMUS 100 (30 m, 50 deg, 1525 rpm, 0.5 m/s current towards
170 deg, 200 s, from rest), and prints the metrics tables docs/vehicles.md quotes, from rest
and from the trim.
Usage: python scripts/autopilot_figure.py [--out docs/figures]"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import frsmc.studies as studies
import frsmc.vehicles as fv
import matplotlib

matplotlib.use("Agg")


def table(c: studies.AutopilotComparison) -> str:
    lines = ["| channel | metric | unit | FRSMC | baseline |", "|---|---|---|---|---|"]
    lines += [f"| {ch} | `{m}` | {u} | {f} | {b} |" for ch, m, u, f, b in c.table()]
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("docs/figures"))
    args = ap.parse_args()
    rest = studies.compare_autopilots()
    studies.plot_comparison(rest).savefig(args.out / "vehicle_autopilot.png", dpi=80)
    studies.plot_comparison_path(rest).savefig(args.out / "vehicle_autopilot_path.png", dpi=80)
    trim = studies.compare_autopilots(dataclasses.replace(fv.REFERENCE_MANOEUVRE, start="trim"))
    for name, c in (("from rest", rest), ("from the trim", trim)):
        print(f"\n{name}: goal {c.goal()}\n")
        print(table(c))


if __name__ == "__main__":
    main()
