"""Draws docs/figures/vehicle_closed_loop.png: the heading channel designed on the linearised
steering block (root_locus_design, zeta = 0.9, wn = 0.5) flying the 6-DOF REMUS 100 at 1525 rpm
through a smooth 50 deg turn (raised sine over 25 s), against what the linear design predicts
on its block alone. Prints the figures docs/vehicles.md quotes.
Usage: python scripts/closed_loop_figure.py [--out docs/figures]"""

from __future__ import annotations

import argparse
import math
import warnings
from pathlib import Path

import frsmc
import frsmc.vehicles as fv
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def heading_run() -> tuple[fv.VehicleResult, frsmc.SimulationResult]:
    auv = fv.Remus100()
    trim = auv.trim(rpm=1525)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        steering = fv.linearize(auv, trim).steering()
        design = frsmc.root_locus_design(steering, zeta=0.9, wn=0.5)
    channel = fv.VehicleChannel(steering, design, frsmc.RaisedSine(math.radians(25.0), 25.0))
    scenario = fv.VehicleScenario(auv, trim, [channel], t_final=60.0)
    return frsmc.simulate(scenario), fv.linear_prediction(scenario)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("docs/figures"))
    args = ap.parse_args()
    run, lin = heading_run()
    h = run.channel("heading")
    deg = np.degrees
    m = h.metrics
    fig, ax = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    ax[0].plot(run.t, deg(h.y), label="psi, 6-DOF vehicle")
    ax[0].plot(lin.t, deg(lin.y), "--", label="psi, linear block (the design's prediction)")
    ax[0].plot(run.t, deg(h.y_ref), ":", color="k", label="psi_d")
    ax[0].set_ylabel("heading change (deg)")
    ax[0].set_title(
        f"heading channel on the REMUS 100 at 1525 rpm: peak error {deg(m['max_abs_error']):.2f} "
        f"deg, overshoot {deg(m['overshoot']):.3f} deg;\nlargest gap to the linear prediction "
        f"{deg(np.max(np.abs(lin.y - h.y))):.2f} deg",
        fontsize="medium",
    )
    ax[0].legend(fontsize="small")
    ax[1].plot(run.t, deg(run["delta_r_c"]), label="rudder command delta_r_c")
    ax[1].plot(run.t, deg(run["delta_r"]), "--", label="rudder angle delta_r (servo, 0.1 s lag)")
    ax[1].plot(lin.t, deg(lin.u), ":", label="rudder, linear block")
    ax[1].set_ylabel("rudder (deg)")
    ax[1].legend(fontsize="small")
    ax[2].plot(run.t, h.sigma, label="sigma (rad)")
    ax[2].set_ylabel("sigma")
    right = ax[2].twinx()
    right.plot(run.t, h.k, color="C3", label="k (fuzzy gain)")
    right.set_ylabel("k")
    ax[2].legend(loc="upper left", fontsize="small")
    right.legend(loc="upper right", fontsize="small")
    ax[2].set_xlabel("t (s)")
    fig.tight_layout()
    args.out.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out / "vehicle_closed_loop.png", dpi=110)
    plt.close(fig)
    print(
        {
            "max_abs_error_deg": deg(m["max_abs_error"]),
            "overshoot_deg": deg(m["overshoot"]),
            "settling_time_s": m["settling_time"],
            "fin_peak_deg": deg(np.max(np.abs(run["delta_r"]))),
            "command_peak_deg": deg(np.max(np.abs(run["delta_r_c"]))),
            "linear_max_abs_error_deg": deg(lin.metrics()["max_abs_error"]),
            "linear_overshoot_deg": deg(lin.metrics()["overshoot"]),
            "gap_to_linear_deg": deg(np.max(np.abs(lin.y - h.y))),
            "k_max": float(np.max(h.k)),
            "depth_change_m": float(run["z"][-1] - run["z"][0]),
            "roll_peak_deg": deg(np.max(np.abs(run["phi"]))),
        }
    )


if __name__ == "__main__":
    main()
