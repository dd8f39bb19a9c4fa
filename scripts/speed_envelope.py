"""The speed table of issue 21: the reference manoeuvre's set points flown by the two-channel
FRSMC autopilot (``design_autopilot``, designed at each speed's rpm, the reference shaped to
the fins there) on the REMUS 100 at 0.5, 0.75, 1.0, 1.5, 2.0 and 2.55 m/s, and the NPS AUV II
manoeuvre across its envelope; per run the feasibility check, the run length, both channels'
settling, fin travel and saturation time, and the run checks that fired.

    python scripts/speed_envelope.py [--json out.json] [--figures docs/figures]
    nice python scripts/speed_envelope.py --study 1000 --workers 2 --figures docs/figures
    python scripts/speed_envelope.py --depth envelope --study 1000 --still-water
    python scripts/speed_envelope.py --depth envelope --mechanism 8,64 --figures docs/figures
    python scripts/speed_envelope.py --depth envelope   # ENVELOPE_DEPTH_DESIGN (issue 21)

``--figures``: the schedule's coefficients against speed (``speed_schedule.png``); with
``--study N`` also the N-draw robustness study of ``studies.robustness_study`` (speeds
0.5-2.55 m/s, each draw checked, shaped and as long as needed in its current, or in still water
with ``--still-water``): its criteria table, the success per speed band
(``speed_envelope_bands.png``), the fin travel per speed (``speed_envelope_fin_travel.png``)
and the box plots (``speed_envelope_metrics.png``), and the failed feasible draws with their
parameters and failed criteria; outside CI, it takes minutes. ``--mechanism 8,64``: those
draws of the 1000-draw study flown with each check (``speed_envelope_current.png``).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import time
import warnings

import frsmc
import frsmc.vehicles as fv
import numpy as np
from frsmc.vehicles.feasibility import feasibility

REMUS_SPEEDS = (0.5, 0.75, 1.0, 1.5, 2.0, 2.55)
NPS_SPEEDS = (0.6, 0.9, 1.26, 1.6, 1.85)
#: The study's speed bands (m/s).
BANDS = (0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.56)


def _rpm(vehicle: fv.VehicleModel, speed: float) -> float:
    top = vehicle.trim(rpm=float(vehicle.limits[-1]))
    if speed >= top.speed - 1e-3:
        return float(vehicle.limits[-1])
    return float(vehicle.trim(speed=speed).rpm)


def fly(vehicle: fv.VehicleModel, manoeuvre: fv.Manoeuvre, speed: float, **design) -> dict:
    """One row of the table."""
    m = dataclasses.replace(manoeuvre, rpm=_rpm(vehicle, speed))
    f = feasibility(vehicle, m, **{k: v for k, v in design.items() if k in ("heading", "depth")})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", frsmc.FrsmcWarning)
        scenario = fv.design_autopilot(vehicle, manoeuvre=m, **design)
        t0 = time.perf_counter()
        run = frsmc.simulate(scenario)
        wall = time.perf_counter() - t0
    row = {
        "speed": speed,
        "rpm": m.rpm,
        "feasible": f.feasible,
        "t_final": scenario.t_final,
        "wall_s": wall,
        "depth_rate": f.depth.design.max_rate,
        "heading_rate": f.heading.design.max_rate,
        "warnings": [str(w.message) for w in caught],
    }
    for ch in ("heading", "depth"):
        mt = run.channel(ch).metrics
        row[ch] = {
            k: mt[k]
            for k in (
                "settling_time",
                "overshoot",
                "fin_total_variation",
                "max_abs_fin",
                "saturation_time",
                "final_value",
            )
        }
        row[ch]["pinned_share"] = mt["saturation_time"] / scenario.t_final
    row["checks"] = [w for w in row["warnings"] if "run check" in w]
    row["ok"] = all(
        math.isfinite(row[ch]["settling_time"]) and row[ch]["pinned_share"] <= 0.10
        for ch in ("heading", "depth")
    )
    return row


def table(rows: list[dict], title: str) -> str:
    out = [
        f"{title}",
        "| speed (m/s) | rpm | as asked | descent (m/s) | turn (rad/s) | run (s) "
        "| heading settles (s) | depth settles (s) | rudder travel (rad) | stern travel (rad) "
        "| pinned (% of run) | ok |",
        "|" + "---|" * 12,
    ]
    for r in rows:
        pinned = max(r["heading"]["pinned_share"], r["depth"]["pinned_share"]) * 100
        out.append(
            f"| {r['speed']:.3g} | {r['rpm']:.0f} | {'yes' if r['feasible'] else 'no'} | "
            f"{r['depth_rate']:.3g} | {r['heading_rate']:.3g} | {r['t_final']:.0f} | "
            f"{r['heading']['settling_time']:.1f} | {r['depth']['settling_time']:.1f} | "
            f"{r['heading']['fin_total_variation']:.3g} | "
            f"{r['depth']['fin_total_variation']:.3g} | "
            f"{pinned:.1f} | {'yes' if r['ok'] else 'NO'} |"
        )
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json")
    ap.add_argument("--figures")
    ap.add_argument("--study", type=int, default=0)
    ap.add_argument("--seed", type=int, default=2009)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument(
        "--block",
        choices=sorted(fv.DIVING_BLOCKS),
        default=None,
        help="the depth channel's diving block (default: the design's own)",
    )
    ap.add_argument(
        "--depth",
        choices=("default", "envelope"),
        default="default",
        help="the depth channel's design: DEPTH_DESIGN (NPS_AUV2_DEPTH_DESIGN), or "
        "ENVELOPE_DEPTH_DESIGN (its block and gain clamp on the NPS AUV II's design)",
    )
    ap.add_argument("--no-table", action="store_true", help="the study only")
    ap.add_argument(
        "--still-water",
        action="store_true",
        help="the study's check at each draw's speed in still water (current=False), not in "
        "the draw's current",
    )
    ap.add_argument(
        "--mechanism",
        help="draws of the 1000-draw study (e.g. 8,64) flown with the still-water check and "
        "with the check in their current: speed_envelope_current.png in --figures",
    )
    args = ap.parse_args()
    remus_depth = fv.DEPTH_DESIGN
    nps_depth = fv.NPS_AUV2_DEPTH_DESIGN
    if args.depth == "envelope":
        env = fv.ENVELOPE_DEPTH_DESIGN
        remus_depth = env
        nps_depth = dataclasses.replace(
            nps_depth,
            block=env.block,
            gain=dataclasses.replace(nps_depth.gain, k_max=env.gain.k_max),
        )
    if args.block is not None:
        remus_depth = dataclasses.replace(remus_depth, block=args.block)
        nps_depth = dataclasses.replace(nps_depth, block=args.block)
    if args.figures:
        import matplotlib

        matplotlib.use("Agg")
        from frsmc.vehicles.schedule import speed_schedule

        sched = speed_schedule(depth=remus_depth)
        print(sched.table())
        suffix = "" if args.depth == "default" and args.block is None else "_envelope"
        sched.plot().savefig(f"{args.figures}/speed_schedule{suffix}.png", dpi=90)
    if args.mechanism:
        mechanism(args, remus_depth)
    if args.study:
        study_run(args, remus_depth)
    if args.no_table:
        return
    remus = [fly(fv.Remus100(), fv.REFERENCE_MANOEUVRE, u, depth=remus_depth) for u in REMUS_SPEEDS]
    nps = [fly(fv.NpsAuv2(), fv.NPS_AUV2_MANOEUVRE, u, depth=nps_depth) for u in NPS_SPEEDS]
    print(table(remus, "REMUS 100, the reference manoeuvre's set points (30 m, 50 deg)"))
    print()
    print(table(nps, "NPS AUV II, its manoeuvre's set points (10 m, 30 deg)"))
    slow = next(r for r in remus if r["speed"] == 1.0)
    top = next(r for r in remus if r["speed"] == 2.55)
    ratio = slow["depth"]["fin_total_variation"] / top["depth"]["fin_total_variation"]
    print(f"\nstern-plane travel at 1.0 m/s / at 2.55 m/s: {ratio:.2f} (target <= 3)")
    for r in remus + nps:
        for w in r["checks"]:
            print(f"  {r['speed']} m/s: {w}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({"remus100": remus, "nps_auv2": nps}, fh, indent=1, default=str)


def mechanism(args: argparse.Namespace, depth: fv.ChannelDesign) -> None:
    """Draws of the 1000-draw study flown alone, designed by the still-water check (the study
    before issue 21's current check) and by the check in their current: depth, pitch and stern
    plane, and the surge through the water and over ground."""
    import matplotlib.pyplot as plt
    from frsmc.studies.robustness_study import STUDY_SPEEDS, SpeedFrsmcFactory, SpeedPlan

    unc = fv.VehicleUncertainty(speed=STUDY_SPEEDS)
    draws = unc.sample(args.seed, 1000)  # what monte_carlo draws for the study's seed
    ids = [int(i) for i in args.mechanism.split(",")]
    fig, axes = plt.subplots(3, 2 * len(ids), figsize=(4.0 * len(ids) * 2, 7.5), sharex="col")
    col = 0
    for i in ids:
        draw = {k: float(v[i]) for k, v in draws.items()}
        for wet in (False, True):
            plan = SpeedPlan(fv.REFERENCE_MANOEUVRE, fv.HEADING_DESIGN, depth, current=wet)
            f = plan.check(draw)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", frsmc.FrsmcWarning)
                run = frsmc.simulate(
                    fv.PerturbedFactory(
                        SpeedFrsmcFactory(plan), unc, fv.Remus100(), untrimmed=True
                    )(**draw)
                )
            t = run.t
            psi = run["psi"]
            u_c = draw["current_speed"] * np.cos(draw["current_direction"] - psi)
            d = run.channel("depth")
            ax = axes[:, col]
            ax[0].plot(t, run["z"], label="z")
            ax[0].plot(t, d.y_ref, "--", label="z reference")
            ax[0].invert_yaxis()
            ax[0].set_ylabel("depth (m)")
            ax[0].set_title(
                f"draw {i}: {draw['speed']:.2f} m/s, current {draw['current_speed']:.2f} m/s to "
                f"{math.degrees(draw['current_direction']):.0f} deg\n"
                + ("check in the current" if wet else "still-water check")
                + f": descent {f.depth.design.max_rate:.3g} m/s"
                + ("" if f.flyable else " (infeasible)"),
                fontsize=8,
            )
            ax[1].plot(t, np.degrees(run["delta_s"]), label="stern plane")
            ax[1].plot(t, np.degrees(run["theta"]), label="pitch")
            ax[1].axhline(15.0, color="k", lw=0.5, ls=":")
            ax[1].set_ylabel("deg")
            ax[2].plot(t, run["u"], label="surge over ground u")
            ax[2].plot(t, run["u"] - u_c, label="through the water u_r")
            ax[2].set_ylabel("m/s")
            ax[2].set_xlabel("t (s)")
            m = d.metrics
            ax[1].text(
                0.02, 0.04,
                f"at the stop {100 * m['saturation_time'] / t[-1]:.0f} % of the run, "
                f"travel {m['fin_total_variation']:.3g} rad",
                transform=ax[1].transAxes, fontsize=7,
            )  # fmt: skip
            for a in ax:
                a.legend(fontsize=7, loc="upper right")
                a.grid(alpha=0.3)
            col += 1
    fig.tight_layout()
    fig.savefig(f"{args.figures}/speed_envelope_current.png", dpi=80)


def study_run(args: argparse.Namespace, depth: fv.ChannelDesign) -> None:
    """The N-draw robustness study, its table and figures."""
    import frsmc.studies as studies

    t0 = time.perf_counter()
    study = studies.robustness_study(
        args.study, args.seed, workers=args.workers, depth=depth, current=not args.still_water
    )
    wall = time.perf_counter() - t0
    print(f"\nrobustness study: {args.study} draws, seed {args.seed}, {wall:.0f} s")
    table = study.criteria_table()
    print(json.dumps(table, indent=1))
    keep = study._feasible()
    speeds, ratio = study.draws["speed"], study.draws["current_speed"] / study.draws["speed"]
    for a in study.autopilots:
        tv = study.metrics[a]["depth"]["fin_total_variation"][keep]
        tv = tv[np.isfinite(tv)]
        print(
            f"{a}: p95 stern-plane travel {np.percentile(tv, 95):.3g} rad, median "
            f"{np.median(tv):.3g}"
        )
        ok = study.success(a)
        for lo, hi in zip(BANDS[:-1], BANDS[1:], strict=True):
            band = (speeds >= lo) & (speeds < hi)
            t = study.metrics[a]["depth"]["fin_total_variation"][band & keep]
            n_in, n_out = int((band & keep).sum()), int((band & ~keep).sum())
            print(
                f"  {lo}-{hi} m/s: {n_in} feasible ({n_out} infeasible), success "
                f"{100 * np.mean(ok[band & keep]):.1f} %, stern travel median "
                f"{np.median(t):.3g} (p95 {np.percentile(t, 95):.3g}) rad"
            )
        for lo, hi in ((0.0, 0.5), (0.5, 1.0), (1.0, np.inf)):
            band = (ratio >= lo) & (ratio < hi)
            print(
                f"  current / speed {lo}-{hi}: {int((band & keep).sum())} feasible, success "
                f"{100 * np.mean(ok[band & keep]):.1f} %; {int((band & ~keep).sum())} infeasible"
            )
        crit = study.criteria(a)
        print("  failed feasible draws (index, draw, failed criteria):")
        for i in np.flatnonzero(~ok & keep):
            draw = {k: round(float(v[i]), 3) for k, v in study.draws.items()}
            failed = [c for c, v in crit.items() if not v[i]]
            print(f"    {i} {draw} {failed}")
    if args.json:
        study.to_json(args.json.replace(".json", "_study.json"))
    if args.figures:
        study.plot_speed_bands(BANDS).savefig(f"{args.figures}/speed_envelope_bands.png", dpi=90)
        study.plot_fin_travel().figure.savefig(
            f"{args.figures}/speed_envelope_fin_travel.png", dpi=90
        )
        study.plot_metrics().savefig(f"{args.figures}/speed_envelope_metrics.png", dpi=80)


if __name__ == "__main__":
    main()
