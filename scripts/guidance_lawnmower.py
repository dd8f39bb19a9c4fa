"""Draws docs/figures/guidance_lawnmower.png: the REMUS 100 flying a lawnmower survey (4 legs of
200 m, 50 m apart, at 20 m depth) in a 0.5 m/s current across the legs, with LOS, ILOS, ALOS
(lookahead 20 m, ALOS gain 0.001 as MSS's SIMremus100.m) and the DVL-fed ALOS, on its two FRSMC
channels (frsmc.vehicles.design_autopilot with a frsmc.guidance.Mission) and on the baseline
autopilot (frsmc.guidance.baseline_mission), and a current sweep of every law on the FRSMC
channels (speed 0-1 m/s, any direction), and ALOS and the DVL-fed ALOS on what the vehicle
measures (frsmc.vehicles.REMUS100_SENSORS through the channels' Kalman filters, 5 seeds); prints
the tables docs/guidance.md quotes.
Usage: python scripts/guidance_lawnmower.py [--out docs/figures] [--draws 100] [--smoke]
[--sensors] (--smoke: two short runs, no figure; --sensors: only the instrumented rows)."""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
import warnings
from pathlib import Path

import frsmc
import frsmc.vehicles as fv
import matplotlib
import numpy as np
from frsmc import guidance as fg

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
LAWN = fg.lawnmower(origin=(0.0, 0.0), leg_length=200.0, spacing=50.0, legs=4, depth=20.0)
SURVEY = (0, 2, 4, 6)  # the survey legs; 1, 3, 5 cross between them
LAWS = {"LOS": fg.LOS(), "ILOS": fg.ILOS(), "ALOS": fg.ALOS(), "ALOS-DVL": fg.ALOS(crab="dvl")}
AUTOPILOTS = {"FRSMC": fv.design_autopilot, "baseline": fg.baseline_mission}


def fly(
    law: object,
    speed: float,
    direction: float,
    t_final: float = 520.0,
    autopilot: str = "FRSMC",
    quiet: bool = False,
    seed: int | None = None,
    gain: object = None,
) -> frsmc.vehicles.VehicleResult:
    """One mission; ``quiet``: without the run checks' warnings (the sweep counts the
    missions completed itself); ``seed``: on REMUS100_SENSORS through Kalman filters;
    ``gain``: the heading channel's switching gain in place of its design's."""
    mission = fg.Mission(
        LAWN, guidance=law, current_speed=speed, current_direction=direction,
        t_final=t_final, metrics_from=80.0,
    )  # fmt: skip
    if seed is not None:
        with warnings.catch_warnings():  # the noise-aware design's trial runs warn
            warnings.simplefilter("ignore", frsmc.FrsmcWarning)
            scenario = fv.design_autopilot(
                manoeuvre=mission, sensors=fv.REMUS100_SENSORS, estimator="kalman", seed=seed
            )
        if gain is not None:
            heading = dataclasses.replace(scenario.channels[0], gain=gain)
            scenario = scenario.replace(channels=(heading, *scenario.channels[1:]))
    elif autopilot == "FRSMC":
        scenario = fv.design_autopilot(manoeuvre=mission)
    else:
        scenario = fg.baseline_mission(mission)
    with warnings.catch_warnings():
        if quiet:
            warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        return frsmc.simulate(scenario)


def survey_rms(run: frsmc.vehicles.VehicleResult) -> float:
    """RMS cross-track error on the survey legs, from 80 m along each to its end (the core's
    per-leg metrics, pooled)."""
    assert run.guidance is not None
    legs = run.guidance.metrics["legs"]
    n = sum(legs[k]["samples"] for k in SURVEY)
    if n == 0:
        return math.nan
    return math.sqrt(sum(legs[k]["cross_track_rms"] ** 2 * legs[k]["samples"] for k in SURVEY) / n)


def instrumented(seeds: range = range(1, 6)) -> None:
    """ALOS and the DVL-fed ALOS on the FRSMC channels designed for and flown on
    REMUS100_SENSORS (Kalman filters; the DVL-fed ALOS reads the DVL's v), over ``seeds``:
    median and worst survey RMS, and the heading fin's travel (the noise-aware design's rule 4
    for a mission's heading channel); then the same with the heading channel's switching-gain
    clamp of the noise-free design (``"k_max"``, 50)."""
    print("| FRSMC on REMUS100_SENSORS, Kalman | heading gain | crab from | survey RMS median "
          "(m) | worst (m) | survey max worst (m) | rudder travel (rad) | completed |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|")
    plain_gain = (
        fv.design_autopilot(manoeuvre=fg.Mission(LAWN, guidance=fg.ALOS())).channels[0].gain
    )
    for name, gain in (("ALOS", "noise-aware"), ("ALOS-DVL", "noise-aware"), ("ALOS-DVL", "k_max")):
        rms, mx, travel, done, source = [], [], [], 0, ""
        for seed in seeds:
            run = fly(LAWS[name], 0.5, math.pi / 2, t_final=700.0, quiet=True, seed=seed,
                      gain=plain_gain if gain == "k_max" else None)  # fmt: skip
            g = run.guidance
            assert g is not None
            rms.append(survey_rms(run))
            mx.append(max(g.metrics["legs"][k]["cross_track_max"] for k in SURVEY))
            travel.append(run.metrics()["heading"]["fin_total_variation"])
            done += g.status == "completed"
            source = g.crab_source
        print(f"| {name} | {gain} | {source} | {np.median(rms):.2f} | {max(rms):.2f} | "
              f"{max(mx):.2f} | {np.median(travel):.1f} | {done}/{len(seeds)} |")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "figures")
    parser.add_argument("--draws", type=int, default=100)
    parser.add_argument("--smoke", action="store_true")
    parser.add_argument("--sensors", action="store_true")
    args = parser.parse_args()
    if args.sensors:
        instrumented()
        return
    if args.smoke:
        for name in ("LOS", "ALOS"):
            run = fly(LAWS[name], 0.5, math.pi / 2, t_final=60.0, quiet=True)
            assert run.guidance is not None
            print(f"{name}: {run.guidance.status}, {len(run.t)} samples")
        return
    runs: dict[tuple[str, str], frsmc.vehicles.VehicleResult] = {}
    print("| autopilot | law | survey RMS (m) | survey max (m) | offset removed | status | legs "
          "| wall (s) |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|")
    for ap in AUTOPILOTS:
        los = math.nan
        for name, law in LAWS.items():
            t0 = time.perf_counter()
            run = fly(law, 0.5, math.pi / 2, autopilot=ap)
            wall = time.perf_counter() - t0
            g = run.guidance
            assert g is not None
            legs = g.metrics["legs"]
            runs[ap, name] = run
            rms = survey_rms(run)
            los = rms if name == "LOS" else los
            removed = "" if name == "LOS" else f"{100 * (1 - rms / los):.0f} %"
            mx = max(legs[k]["cross_track_max"] for k in SURVEY)
            done = g.metrics["legs_completed"]
            print(f"| {ap} | {name} | {rms:.2f} | {mx:.2f} | {removed} | {g.status} at "
                  f"{g.status_time:.1f} s | {done}/7 | {wall:.2f} |")  # fmt: skip
    print(f"LOS's expected offset lookahead * tan(asin(0.5 / U)), U = 2.55 m/s: "
          f"{20 * math.tan(math.asin(0.5 / 2.55)):.2f} m")  # fmt: skip
    instrumented()

    rng = np.random.default_rng(24)
    speeds = rng.uniform(0.0, 1.0, args.draws)
    directions = rng.uniform(0.0, 2 * math.pi, args.draws)
    sweep: dict[str, list[tuple[bool, float]]] = {name: [] for name in LAWS}
    print("| law (FRSMC channels) | completed | survey RMS median (m) | 90th pct (m) | max (m) |")
    print("|---|---|---|---|---|")
    for name, law in LAWS.items():
        for v, d in zip(speeds, directions, strict=True):
            run = fly(law, float(v), float(d), t_final=700.0, quiet=True)
            assert run.guidance is not None
            sweep[name].append((run.guidance.status == "completed", survey_rms(run)))
        rms_all = np.array([r for _, r in sweep[name]])
        done = sum(c for c, _ in sweep[name])
        print(f"| {name} | {done}/{args.draws} | {np.median(rms_all):.2f} | "
              f"{np.percentile(rms_all, 90):.2f} | {rms_all.max():.2f} |")  # fmt: skip

    fig, ax = plt.subplots(2, 2, figsize=(12, 10), layout="constrained")
    a = ax[0, 0]
    p = LAWN.points
    a.plot(p[:, 1], p[:, 0], "k--", lw=0.8, label="legs")
    a.plot(p[:, 1], p[:, 0], "ks", ms=4)
    for name in LAWS:
        run = runs["FRSMC", name]
        a.plot(run["y"], run["x"], lw=1.0, label=name)
    a.set_aspect("equal", adjustable="datalim")
    a.set_xlabel("east y (m)")
    a.set_ylabel("north x (m)")
    a.set_title("REMUS 100, FRSMC channels, 0.5 m/s current towards east")
    a.legend(loc="lower right")
    for axis, ap in ((ax[0, 1], "FRSMC"), (ax[1, 0], "baseline")):
        for name in LAWS:
            run = runs[ap, name]
            g = run.guidance
            assert g is not None
            axis.plot(run.t, g.cross, lw=0.9, label=f"{name} ({survey_rms(run):.2f} m)")
        axis.set_ylim(-8, 8)
        axis.axhline(0.0, color="0.6", lw=0.5)
        axis.set_xlabel("t (s)")
        axis.set_ylabel("cross-track error y_e (m)")
        axis.set_title(f"{ap} autopilot: cross-track error\n(turns clipped; legend: survey RMS)")
        axis.legend(loc="lower right", fontsize=8)
    d = ax[1, 1]
    data = [[r for _, r in sweep[name]] for name in LAWS]
    d.boxplot(data, tick_labels=list(LAWS))
    for i, name in enumerate(LAWS, start=1):
        done = sum(c for c, _ in sweep[name])
        d.annotate(f"{done}/{args.draws}", (i, max(data[i - 1])), textcoords="offset points",
                   xytext=(0, 6), ha="center", fontsize=8)  # fmt: skip
    d.set_yscale("log")
    d.set_ylabel("survey RMS cross-track (m)")
    d.set_title(f"current sweep, FRSMC channels: {args.draws} draws,\n0-1 m/s, any direction "
                "(missions completed above each box)")  # fmt: skip
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "guidance_lawnmower.png"
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
