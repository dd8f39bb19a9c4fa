"""Draws docs/figures/nps_auv2_manoeuvre.png: the two-channel FRSMC autopilot
(frsmc.vehicles.design_autopilot: heading on the rudder, depth on the stern plane) flying the
NPS AUV II through frsmc.vehicles.NPS_AUV2_MANOEUVRE (from the trim at 1000 rpm, turn to
30 deg and dive to 10 m in a 0.2 m/s current towards 120 deg), and prints the metrics
docs/vehicles.md quotes. Usage: python scripts/nps_auv2_figure.py [--out docs/figures]"""

from __future__ import annotations

import argparse
from pathlib import Path

import frsmc
import frsmc.vehicles as fv
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "figures")
    args = parser.parse_args()
    m = fv.NPS_AUV2_MANOEUVRE
    scenario = fv.design_autopilot(fv.NpsAuv2(), manoeuvre=m, depth=fv.NPS_AUV2_DEPTH_DESIGN)
    run = frsmc.simulate(scenario)
    t, deg = run.t, np.degrees
    heading, depth = run.channel("heading"), run.channel("depth")
    trim = scenario.trim
    fig, ax = plt.subplots(2, 3, figsize=(13, 7.5))
    ax = ax.ravel()

    ax[0].plot(t, deg(run["psi"]), label="psi")
    ax[0].plot(t, deg(heading.y_ref + trim["psi"]), "--", label="reference model")
    ax[0].axhline(deg(m.heading), color="grey", lw=0.8)
    ax[0].set(xlabel="t (s)", ylabel="heading (deg)", title="heading (rudder)")

    ax[1].plot(t, run["z"], label="z")
    ax[1].plot(t, depth.y_ref + trim["z"], "--", label="reference model")
    ax[1].axhline(m.depth, color="grey", lw=0.8)
    ax[1].set(xlabel="t (s)", ylabel="depth z (m, down)", title="depth (stern plane)")
    ax[1].invert_yaxis()

    for name in ("delta_r", "delta_s", "delta_bp"):
        ax[2].plot(t, deg(run[name]), label=name)
    ax[2].axhline(20.0, color="grey", lw=0.8, ls=":")
    ax[2].axhline(-20.0, color="grey", lw=0.8, ls=":", label="stops (+-20 deg)")
    ax[2].set(xlabel="t (s)", ylabel="fin angle (deg)", title="fins (actual)")

    ax[3].plot(t, deg(run["theta"]), label="theta (pitch)")
    ax[3].plot(t, deg(run["phi"]), label="phi (roll)")
    ax[3].set(xlabel="t (s)", ylabel="angle (deg)", title="pitch and roll")

    ax[4].plot(t, run["u"], label="u")
    ax[4].axhline(trim.speed, color="grey", lw=0.8, label=f"trim {trim.speed:.3f} m/s")
    ax[4].set(xlabel="t (s)", ylabel="surge u (m/s)", title="speed (1000 rpm held)")

    ax[5].plot(run["y"], run["x"])
    ax[5].set(xlabel="east y (m)", ylabel="north x (m)", title="path (0.2 m/s current to 120 deg)")
    ax[5].set_aspect("equal", adjustable="datalim")

    for a in ax[:5]:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle("NPS AUV II, FRSMC autopilot (design_autopilot): 30 deg and 10 m from the trim")
    fig.tight_layout()
    fig.savefig(args.out / "nps_auv2_manoeuvre.png", dpi=80)
    for name, c in run.channels.items():
        keys = (
            "settling_time",
            "overshoot",
            "iae",
            "max_abs_fin",
            "saturation_time",
            "final_value",
        )
        print(name, {k: round(c.metrics[k], 4) for k in keys})


if __name__ == "__main__":
    main()
