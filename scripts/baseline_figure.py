"""Draws docs/figures/vehicle_baseline.png: the reference manoeuvre of Fossen's Python Vehicle
Simulator (dive to 30 m and turn to 50 deg at 1525 rpm in a 0.5 m/s current towards 170 deg,
200 s) flown by frsmc's baseline autopilot on the REMUS 100 (RK4 at 100 Hz, autopilot at
50 Hz), with the reference implementation's own run (tests/data/remus100_reference.json, 1 Hz)
as markers. Usage: python scripts/baseline_figure.py [--out docs/figures]"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import frsmc.vehicles as fv
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data" / "remus100_reference.json"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "figures")
    args = parser.parse_args()
    ref = json.loads(DATA.read_text())["autopilot_manoeuvre"]["series"]
    auv = fv.Remus100(current_speed=0.5, current_direction=math.radians(170.0))
    run = fv.fly(
        auv,
        fv.BaselineAutopilot(),
        z_ref=30.0,
        psi_ref=math.radians(50.0),
        rpm=1525.0,
        t_final=200.0,
        dt=0.01,
    )
    t, deg = run.t, np.degrees
    mk = dict(ls="none", marker="o", ms=3, mfc="none", color="k", label="reference (1 Hz)")
    fig = plt.figure(figsize=(13, 8.5))
    ax = [fig.add_subplot(2, 3, i + 1) for i in range(5)]
    ax.append(fig.add_subplot(2, 3, 6, projection="3d"))

    ax[0].plot(t, run["z"], label="z")
    ax[0].plot(t, run["z_d"], "--", label="z_d (filtered demand)")
    ax[0].plot(ref["t"][::5], ref["z"][::5], **mk)
    ax[0].axhline(30.0, color="grey", lw=0.8)
    ax[0].set(xlabel="t (s)", ylabel="depth z (m, down)", title="depth")
    ax[0].invert_yaxis()

    ax[1].plot(t, deg(run["psi"]), label="psi")
    ax[1].plot(t, deg(run["psi_d"]), "--", label="psi_d (reference model)")
    ax[1].plot(ref["t"][::5], deg(ref["psi"][::5]), **mk)
    ax[1].set(xlabel="t (s)", ylabel="heading (deg)", title="heading")

    ax[2].plot(t, deg(run["theta"]), label="theta")
    ax[2].plot(t, deg(run["theta_d"]), "--", label="theta_d (outer loop)")
    ax[2].plot(t, deg(run["phi"]), label="phi (roll)")
    ax[2].plot(ref["t"][::5], deg(ref["theta"][::5]), **mk)
    ax[2].set(xlabel="t (s)", ylabel="angle (deg)", title="pitch and roll", xlim=(0, 80))

    ax[3].plot(t, deg(run["delta_s_c"]), lw=0.8, label="stern plane, command")
    ax[3].plot(t, deg(run["delta_s"]), label="stern plane, actual")
    ax[3].plot(t, deg(run["delta_r_c"]), lw=0.8, label="rudder, command")
    ax[3].plot(t, deg(run["delta_r"]), label="rudder, actual")
    ax[3].plot(ref["t"], deg(ref["delta_s"]), **mk)
    ax[3].set(xlabel="t (s)", ylabel="fin angle (deg)", title="fins", xlim=(0, 40))

    ax[4].plot(t, run["n"], label="n (actual)")
    ax[4].plot(ref["t"], ref["n"], **mk)
    ax[4].set(xlabel="t (s)", ylabel="propeller (rpm)", title="propeller", xlim=(0, 20))

    ax[5].plot(run["x"], run["y"], run["z"])
    ax[5].set(xlabel="x north (m)", ylabel="y east (m)", zlabel="z down (m)", title="path")
    ax[5].invert_zaxis()
    for a in ax[:5]:
        a.grid(alpha=0.3)
        a.legend(fontsize="small")
    m = run.metrics
    fig.suptitle(
        "Baseline autopilot (Fossen 2021) on the REMUS 100: 30 m, 50 deg, 1525 rpm, 0.5 m/s "
        f"current towards 170 deg\nend {m['depth']['final_value']:.2f} m, "
        f"{math.degrees(m['heading']['final_value']):.3f} deg; settled (2 %) at "
        f"{m['depth']['settling_time']:.1f} s / {m['heading']['settling_time']:.1f} s; "
        f"peak stern plane {math.degrees(m['depth']['max_abs_fin']):.2f} deg; no overshoot",
        fontsize="medium",
    )
    fig.tight_layout()
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "vehicle_baseline.png"
    fig.savefig(path, dpi=90)
    print(path)


if __name__ == "__main__":
    main()
