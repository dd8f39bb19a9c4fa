"""Draws the figures of docs/vehicles.md (and the README's vehicle section) from the REMUS 100
model: the turning circle and the 15/15 zigzag, and the heading design on the linearised
steering block. Usage: python scripts/vehicle_figures.py [--out docs/figures]"""

from __future__ import annotations

import argparse
import math
import warnings
from pathlib import Path

import frsmc
import frsmc.plot
import frsmc.vehicles as fv
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def manoeuvres(out: Path) -> dict:
    auv = fv.Remus100()
    circle = fv.turning_circle(auv, t_final=60.0)
    zz = fv.zigzag(auv, t_final=30.0)
    fig, ax = plt.subplots(2, 2, figsize=(10, 8))
    fv.plot_path(circle, ax=ax[0, 0], label="path")
    m = circle.metrics
    ax[0, 0].set_title(
        f"turning circle, rudder 15 deg, 1525 rpm: advance {m['advance']:.1f} m,\n"
        f"transfer {m['transfer']:.1f} m, tactical diameter {m['tactical_diameter']:.1f} m",
        fontsize="medium",
    )
    fv.plot_heading_rudder(circle, ax=ax[0, 1])
    ax[0, 1].set_title("turning circle: heading change and rudder", fontsize="medium")
    fv.plot_path(zz, ax=ax[1, 0])
    z = zz.metrics
    ax[1, 0].set_title("15/15 zigzag: path", fontsize="medium")
    fv.plot_heading_rudder(zz, ax=ax[1, 1])
    ax[1, 1].set_title(
        f"15/15 zigzag: overshoots {math.degrees(z['first_overshoot']):.2f} deg and "
        f"{math.degrees(z['second_overshoot']):.2f} deg",
        fontsize="medium",
    )
    fig.tight_layout()
    fig.savefig(out / "vehicle_manoeuvres.png", dpi=110)
    plt.close(fig)
    return {"circle": m, "zigzag": z}


def steering_design(out: Path) -> dict:
    auv = fv.Remus100()
    trim = auv.trim(rpm=1525)
    lin = fv.linearize(auv, trim)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        plant = lin.steering()
    design = frsmc.root_locus_design(plant.A, plant.b, plant.c, zeta=0.9, wn=0.5)
    scenario = frsmc.Scenario(
        plant=plant,
        design=design,
        reference=frsmc.RaisedSine(math.radians(25.0), 20.0),
        t_final=60.0,
        dt=0.001,
        max_abs_u=float(auv.limits[0]),
    )
    run = frsmc.simulate(scenario)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    frsmc.plot.plot_root_locus(design, ax=ax[0], title="steering block at 1525 rpm: root locus")
    ax[0].legend(loc="upper left", fontsize="x-small", framealpha=0.9)
    t = run.t
    ax[1].plot(t, np.degrees(run.y_ref), "k--", lw=1, label="reference psi_d")
    ax[1].plot(t, np.degrees(run.x[2]), label="heading psi (linear model)")
    ax[1].plot(t, np.degrees(run.u), label="rudder delta_r")
    ax[1].set_xlabel("time t (s)")
    ax[1].set_ylabel("angle (deg)")
    ax[1].grid(True, alpha=0.3)
    ax[1].legend(fontsize="small")
    ax[1].set_title("FRSMC on the linearised steering block: a 50 deg turn", fontsize="medium")
    fig.tight_layout()
    fig.savefig(out / "vehicle_steering_design.png", dpi=110)
    plt.close(fig)
    return {"poles": design.poles, "g": design.g, "metrics": run.metrics()}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", default="docs/figures")
    args = p.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print(manoeuvres(out))
    print(steering_design(out))


if __name__ == "__main__":
    main()
