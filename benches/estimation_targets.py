#!/usr/bin/env python3
"""Issue 20's targets on the reference manoeuvre flown on what the REMUS 100 measures:
``design_autopilot(sensors=REMUS100_SENSORS, estimator="kalman", seed=s)`` over 20 seeds,
against the noise-free FRSMC run (``design_autopilot()``), each measure's median and worst.
Also the same design read raw (no filter); the baseline autopilot on the same instruments
through the same filter on the same blocks with the same seeds (the targets "<= the
baseline's" and "sooner than the baseline"), and the three settings of ``compare_autopilots``
(exact states, raw, Kalman) side by side; and the trade-off of fin travel against settling
as the boundary layer of the heading channel varies (``--tradeoff``, a figure).

Every measure is of the **true** states (the core's metrics of the plant's output and fin):
the fin's total variation (the servo's output), the saturation time, the 2 % settling time,
and the RMS of the true error from the set point after settling.

Usage::

    python3 benches/estimation_targets.py [--seeds 20] \
        [--tradeoff docs/figures/estimation_tradeoff.png]
    python3 benches/estimation_targets.py --steering docs/figures/steering_process_noise.png

``--steering`` is the paper's steering loop study instead (docs/estimation.md, "The paper's
loops on instruments"): its tracking claims on instruments against the filter's process
noise (factors of the default), with and without the disturbance state, seeds 1-5 and the
held-out seeds 6-10 (median, worst), and the figure.

Prints the Markdown table of docs/estimation.md.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import time
import warnings

import frsmc
import frsmc.vehicles as fv
import numpy as np
from frsmc.vehicles.design_autopilot import DEPTH_DESIGN, HEADING_DESIGN

NAMES = ("heading", "depth")


def settled_rms(r: object, name: str, settling: float) -> float:
    """RMS of the true output's error from its final set point from ``settling`` on."""
    ch = r.channel(name)  # type: ignore[attr-defined]
    t = np.asarray(r.t)  # type: ignore[attr-defined]
    e = np.asarray(ch.y) - np.asarray(ch.y_ref)[-1]
    keep = t >= settling
    return float(np.sqrt(np.mean(e[keep] ** 2))) if keep.any() else math.nan


#: Where "after settling" starts for the RMS error: the settling target, 1.5 times the
#: noise-free run's settling time (73.6 s heading, 82.3 s depth); the 2 % band of a 30 m
#: dive is 0.6 m wide, so the noise-free run's own error after its 2 % settling is 6 cm.
SETTLED_FROM: dict[str, float] = {}


def measures(scenario: object) -> tuple[dict[str, dict[str, float]], float]:
    t0 = time.perf_counter()
    r = frsmc.simulate(scenario)
    wall = time.perf_counter() - t0
    m = r.metrics()
    out = {}
    for n in NAMES:
        out[n] = {
            "tv": m[n]["fin_total_variation"],
            "sat": m[n]["saturation_time"],
            "settle": m[n]["settling_time"],
            "rms": settled_rms(r, n, SETTLED_FROM.get(n, m[n]["settling_time"])),
        }
    return out, wall


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--tradeoff", default=None)
    ap.add_argument("--steering", default=None)
    args = ap.parse_args()
    warnings.simplefilter("ignore", frsmc.FrsmcWarning)
    if args.steering:
        steering_study(args.steering)
        return

    free, _ = measures(fv.design_autopilot())
    SETTLED_FROM.update({n: 1.5 * free[n]["settle"] for n in NAMES})
    free, _ = measures(fv.design_autopilot())
    designed = fv.design_autopilot(sensors=fv.REMUS100_SENSORS, estimator="kalman")
    runs = []
    for seed in range(1, args.seeds + 1):
        runs.append(measures(designed.replace(seed=seed))[0])
    raw = [
        measures(
            designed.replace(
                seed=s,
                channels=[dataclasses.replace(c, estimator="raw") for c in designed.channels],
            )
        )[0]
        for s in range(1, 4)
    ]

    blocks = {c.name: c.plant for c in designed.channels}
    base = {
        est: [measures(baseline(est, seed, blocks))[0] for seed in range(1, args.seeds + 1)]
        for est in ("kalman", "raw")
    }
    base_free, _ = measures(baseline(None, None, blocks))

    def stat(key: str, n: str, worst=max) -> tuple[float, float]:
        v = [r[n][key] for r in runs]
        return float(np.median(v)), float(worst(v))

    print(
        f"{args.seeds} seeds; noise-free: "
        + ", ".join(
            f"{n} fin TV {free[n]['tv']:.4g} rad, settling {free[n]['settle']:.4g} s" for n in NAMES
        )
    )
    print()
    print("| measure | target | median | worst | met |")
    print("|---|---|---|---|---|")
    for n in NAMES:
        med, worst = stat("tv", n)
        print(
            f"| {n} fin total variation / noise-free | <= 30 | {med / free[n]['tv']:.3g} | "
            f"{worst / free[n]['tv']:.3g} | {'yes' if worst / free[n]['tv'] <= 30 else 'no'} |"
        )
    for n in NAMES:
        med, worst = stat("sat", n)
        print(
            f"| {n} fin saturation time (s) | <= 1 | {med:.3g} | {worst:.3g} | "
            f"{'yes' if worst <= 1 else 'no'} |"
        )
    for n in NAMES:
        med, worst = stat("settle", n)
        lim = 1.5 * free[n]["settle"]
        print(
            f"| {n} settling time (s) | <= {lim:.3g} | {med:.4g} | {worst:.4g} | "
            f"{'yes' if worst <= lim else 'no'} |"
        )
    for n, lim, unit, f in (("heading", 0.25, "deg", math.degrees), ("depth", 0.03, "m", float)):
        med, worst = stat("rms", n)
        print(
            f"| true {n} error after settling, RMS ({unit}) | <= {lim} | {f(med):.3g} | "
            f"{f(worst):.3g} | {'yes' if f(worst) <= lim else 'no'} |"
        )
    for n in NAMES:
        # per seed: FRSMC against the baseline on the same noise
        r = [f[n]["tv"] / b[n]["tv"] for f, b in zip(runs, base["kalman"], strict=True)]
        print(
            f"| {n} fin total variation / the baseline's (same suite, filter, seed) | <= 1 | "
            f"{np.median(r):.3g} | {max(r):.3g} | {'yes' if max(r) <= 1 else 'no'} |"
        )
    for n in NAMES:
        d = [f[n]["settle"] - b[n]["settle"] for f, b in zip(runs, base["kalman"], strict=True)]
        print(
            f"| {n} settling time - the baseline's (s) | < 0 | {np.median(d):.3g} | "
            f"{max(d):.3g} | {'yes' if max(d) < 0 else 'no'} |"
        )
    # Core run times (the native run of the configuration, unrecorded: what the filter
    # costs, not the Python around it): the fastest of 10 alternating runs each.
    plain = fv.design_autopilot().to_config(trajectory=False)
    sensed = designed.replace(seed=1).to_config(trajectory=False)
    t_plain, t_sensed = [], []
    for _ in range(10):
        for cfg, times in ((plain, t_plain), (sensed, t_sensed)):
            t0 = time.perf_counter()
            frsmc._frsmc.simulate(cfg)
            times.append(time.perf_counter() - t0)
    ratio = min(t_sensed) / min(t_plain)
    print(
        f"| core run time with the suite and filter / noise-free (best of 10) | <= 1.15 | "
        f"{ratio:.3g} | | {'yes' if ratio <= 1.15 else 'no'} |"
    )
    print()
    for n in NAMES:
        tv = [r[n]["tv"] / free[n]["tv"] for r in raw]
        print(f"raw readings, same design, 3 seeds: {n} fin TV {np.median(tv):.3g}x noise-free")

    print()
    print("The three settings (medians over the seeds; exact states: one run):")
    print()
    print(
        "| setting | autopilot | heading fin TV (rad) | heading settling (s) "
        "| depth fin TV (rad) | depth settling (s) |"
    )
    print("|---|---|---|---|---|---|")
    raw_frsmc = [
        measures(
            designed.replace(
                seed=s,
                channels=[dataclasses.replace(c, estimator="raw") for c in designed.channels],
            )
        )[0]
        for s in range(1, args.seeds + 1)
    ]
    rows = (
        ("exact states", "FRSMC", [free]),
        ("exact states", "baseline", [base_free]),
        ("suite, raw", "FRSMC", raw_frsmc),
        ("suite, raw", "baseline", base["raw"]),
        ("suite, Kalman", "FRSMC", runs),
        ("suite, Kalman", "baseline", base["kalman"]),
    )
    for setting, who, rs in rows:
        cells = [f"{np.median([r[n][k] for r in rs]):.3g}" for n in NAMES for k in ("tv", "settle")]
        print(f"| {setting} | {who} | " + " | ".join(cells) + " |")

    if args.tradeoff:
        tradeoff(args.tradeoff, free)


def baseline(estimator: str | None, seed: int | None, blocks: dict) -> object:
    """The baseline autopilot on the reference manoeuvre (``compare_autopilots``' run), on
    the suite through ``estimator`` on the FRSMC channels' ``blocks`` (None: exact states)."""
    from frsmc.vehicles.design_autopilot import REFERENCE_MANOEUVRE as m

    flying = m.vehicle(None)
    trim = fv.Remus100().trim(rpm=m.rpm)
    noise = (
        {}
        if estimator is None
        else {
            "sensors": fv.REMUS100_SENSORS,
            "estimator": estimator,
            "blocks": blocks,
            "seed": seed,
        }
    )
    return fv.baseline_scenario(
        flying, trim, depth=m.depth, heading=m.heading, t_final=m.t_final, x0=m.x0(trim),
        rpm=m.rpm, **noise,
    )  # fmt: skip


def tradeoff(path: str, free: dict[str, dict[str, float]]) -> None:
    """Fin travel against settling as the channels' bandwidth ``wn`` (the points) and the
    filter's bandwidth (the process noise, scaled: the curves) vary, seed 1."""
    import matplotlib

    matplotlib.use("Agg")
    import frsmc.estimators as est
    import matplotlib.pyplot as plt

    q_in, q_out = est.PROCESS_NOISE_INPUT, dict(est.PROCESS_NOISE_OUTPUT)
    bandwidths = (0.2, 0.3, 0.4, 0.5, 0.7)
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6))
    try:
        for scale in (0.01, 1.0, 100.0):
            est.PROCESS_NOISE_INPUT = q_in * scale
            est.PROCESS_NOISE_OUTPUT = {k: v * scale for k, v in q_out.items()}
            pts: dict[str, list[tuple[float, float]]] = {n: [] for n in NAMES}
            for wn in bandwidths:
                s = fv.design_autopilot(
                    heading=dataclasses.replace(HEADING_DESIGN, wn=wn),
                    depth=dataclasses.replace(DEPTH_DESIGN, wn=wn),
                    sensors=fv.REMUS100_SENSORS,
                    seed=1,
                )
                m, _ = measures(s)
                for n in NAMES:
                    pts[n].append((m[n]["settle"], m[n]["tv"] / free[n]["tv"]))
            for ax, n in zip(axes, NAMES, strict=True):
                ax.plot(*zip(*pts[n], strict=True), "o-", label=f"process noise x {scale:g}")
                for wn, p in zip(bandwidths, pts[n], strict=True):
                    ax.annotate(f"{wn:g}", p, textcoords="offset points", xytext=(3, 3), fontsize=7)
    finally:
        est.PROCESS_NOISE_INPUT, est.PROCESS_NOISE_OUTPUT = q_in, q_out
    for ax, n in zip(axes, NAMES, strict=True):
        ax.axhline(30.0, color="grey", lw=0.8, ls="--")
        ax.axvline(1.5 * free[n]["settle"], color="grey", lw=0.8, ls="--")
        ax.set_xlabel(f"{n} settling time (s)")
        ax.set_ylabel(f"{n} fin travel / noise-free")
        ax.set_yscale("log")
    axes[0].legend(fontsize=7)
    fig.suptitle(
        "REMUS100_SENSORS + Kalman: labels are wn (rad/s); dashed: the targets", fontsize=9
    )
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"trade-off figure: {path}")


#: The claims' measures of the steering study, with their bounds (docs/estimation.md).
STEERING_MEASURES = (
    ("turn", "|psi(35 s) - pi/2| (rad)", 0.0314),
    ("overshoot", "overshoot (rad)", 1e-3),
    ("final", "steady-state error (rad)", 1e-4),
    ("v", "v last 10 s / peak", 0.01),
    ("r", "r last 10 s / peak", 0.01),
    ("tv", "rudder travel / noise-free", 100.0),
)
#: The process noise on the block, as factors of ``default_process_noise``.
STEERING_FACTORS = (1e-6, 1e-4, 1e-2, 1.0, 100.0)


def steering_run(scenario: object, suite: object, est: object, seed: int, clean: float) -> dict:
    """The claims' measures of one noise-aware run of the paper's steering loop (true states)."""
    from frsmc.noise_aware import noise_aware_scenario

    r = frsmc.simulate(noise_aware_scenario(scenario, suite, est, seed=seed))
    m = r.metrics()
    tail = r.t >= r.t[-1] - 10.0
    return {
        "turn": abs(float(np.interp(35.0, r.t, r.y)) - math.pi / 2),
        "overshoot": m["overshoot"],
        "final": abs(m["final_error"]),
        "v": np.abs(r.x[0][tail]).max() / np.abs(r.x[0]).max(),
        "r": np.abs(r.x[1][tail]).max() / np.abs(r.x[1]).max(),
        "tv": m["total_variation"] / clean,
    }


def steering_study(path: str) -> None:
    """The paper's steering claims on instruments against the filter's process noise, with
    and without the disturbance state of ``frsmc.noise_aware.model_kalman``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from frsmc.estimators import default_process_noise
    from frsmc.noise_aware import model_kalman
    from frsmc.paper.digital_figures import paper_sensors
    from frsmc.paper.scenarios import paper_steering

    sc = paper_steering(eta=2.0)
    suite = paper_sensors("steering", sc.state_names)
    clean = frsmc.simulate(sc, sampled=True).metrics()["total_variation"]
    q0 = default_process_noise(sc.plant.b, sc.plant.c, "psi")
    g = model_kalman(sc, "kalman").disturbance
    series: dict[tuple[str, str], list[dict]] = {}
    for label, dist in (("no disturbance state", None), ("disturbance state", g)):
        for f in STEERING_FACTORS:
            est = frsmc.Kalman(process_noise=q0 * f, disturbance=dist)
            for seeds, name in ((range(1, 6), "1-5"), (range(6, 11), "6-10")):
                runs = [steering_run(sc, suite, est, s, clean) for s in seeds]
                series.setdefault((label, name), []).append(
                    {k: (np.median([r[k] for r in runs]), max(r[k] for r in runs)) for k in runs[0]}
                )
    print("| filter | factor | seeds | " + " | ".join(t for _, t, _ in STEERING_MEASURES) + " |")
    print("|---" * (3 + len(STEERING_MEASURES)) + "|")
    for (label, seeds), rows in series.items():
        for f, row in zip(STEERING_FACTORS, rows, strict=True):
            cells = [f"{row[k][0]:.2g} ({row[k][1]:.2g})" for k, _, _ in STEERING_MEASURES]
            print(f"| {label} | {f:g} | {seeds} | " + " | ".join(cells) + " |")
    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True)
    for ax, (k, title, bound) in zip(axes.flat, STEERING_MEASURES, strict=True):
        for (label, seeds), rows in series.items():
            style = "-" if seeds == "1-5" else ":"
            color = "tab:green" if label == "disturbance state" else "tab:orange"
            ax.plot(STEERING_FACTORS, [r[k][1] for r in rows], style, color=color, marker="o",
                    label=f"{label}, worst of seeds {seeds}")  # fmt: skip
        ax.axhline(bound, color="grey", lw=0.8, ls="--")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(title, fontsize=9)
    for ax in axes[1]:
        ax.set_xlabel("process noise / default")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(
        "Paper steering loop (eta = 2) on instruments, noise-aware: worst of 5 seeds; "
        "dashed: the claim's bound",
        fontsize=9,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"steering figure: {path}")


if __name__ == "__main__":
    main()
