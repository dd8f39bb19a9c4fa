#!/usr/bin/env python3
"""The 2-hour survey of issue 24: a mission flown in the core against a NumPy guidance-plus-
vehicle loop at the same rates and step, and the guidance's share of a step.

1. **Core**: the REMUS 100 on its two FRSMC channels (``design_autopilot``: 50 Hz digital laws,
   RK4 h = 0.01 s) flying a lawnmower of 1000 m legs (longer than 2 hours at 2.55 m/s) with
   LOS, lookahead 20 m, in a 0.5 m/s current across the legs, for 7200 s = 720 000 steps.
2. **NumPy**: the same vehicle (``tests/vehicle_oracle.py``, the tests' independent NumPy
   REMUS 100 derivative), RK4 at h = 0.01 s, with the same LOS (eq. 12.55 cross-track error,
   ``psi_d = pi_p - atan(y_e / Delta)``, the normal-plane switch, the rate-limited heading
   command) and a simple heading and depth law (PD on the rudder, P-on-pitch on the stern
   plane) at 50 Hz, written in this script. A NumPy step costs ~1 ms, so it flies
   ``--numpy-seconds`` (default 20 s) of the survey and the ratio is of the cost per step
   (the loop does the same work at every step).
3. **The guidance's share**: the reference manoeuvre (``REFERENCE_MANOEUVRE``, 200 s) on the
   FRSMC channels, against the same channels for 200 s with the guidance generating their
   references (a one-leg mission, same rates): the best of ``--repeats`` of each.

Usage::

    python3 benches/guidance_survey.py [--t-final 7200] [--numpy-seconds 20] [--repeats 3]
    python3 benches/guidance_survey.py --smoke    # a few seconds of each, no table

Prints a Markdown section to paste into ``benches/README.md``.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
import os
import platform
import sys
import time
import warnings
from pathlib import Path

import frsmc
import numpy as np
from frsmc import guidance as fg
from frsmc import vehicles as fv

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
import vehicle_oracle  # noqa: E402  (the tests' NumPy REMUS 100)

H, SAMPLE, LOOKAHEAD = 0.01, 0.02, 20.0
CURRENT = (0.5, math.pi / 2)


def survey(t_final: float) -> fg.Mission:
    """A lawnmower longer than ``t_final`` at 2.55 m/s: 1000 m legs, 50 m apart."""
    legs = max(2, math.ceil(t_final * 2.6 / 1050.0) + 1)
    path = fg.lawnmower(leg_length=1000.0, spacing=50.0, legs=legs, depth=20.0)
    return fg.Mission(path, guidance=fg.LOS(lookahead=LOOKAHEAD), t_final=t_final,
                      current_speed=CURRENT[0], current_direction=CURRENT[1])  # fmt: skip


def core_seconds(scenario: object, repeats: int) -> tuple[float, object]:
    """Best wall time of ``repeats`` runs of ``scenario`` in the core, and the last run."""
    best, run = math.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", frsmc.FrsmcWarning)
            run = frsmc.simulate(scenario)  # type: ignore[arg-type]
        best = min(best, time.perf_counter() - t0)
    return best, run


def numpy_loop(mission: fg.Mission, t_final: float) -> tuple[float, int, np.ndarray]:
    """The NumPy guidance-plus-vehicle loop: wall time, steps and the final state."""
    model = vehicle_oracle.Model(*CURRENT)
    trim = fv.Remus100(current_speed=CURRENT[0], current_direction=CURRENT[1]).trim(rpm=1525.0)
    names = list(fv.Remus100().state_names)
    ix = {n: names.index(n) for n in ("x", "y", "z", "theta", "psi", "q", "r")}
    x = np.array(trim.state, dtype=float)
    x[ix["x"]], x[ix["y"]], x[ix["z"]], x[ix["psi"]] = 0.0, 0.0, 20.0, mission.heading
    u = np.array(trim.command, dtype=float)
    pts = mission.waypoints.points
    leg, psi_cmd = 0, mission.heading
    every = round(SAMPLE / H)
    steps = round(t_final / H)
    t0 = time.perf_counter()
    for k in range(steps):
        if k % every == 0:
            # LOS on the active leg (Fossen 2021, eqs. 12.54-12.55, 12.78), normal-plane switch
            (n0, e0, _), (n1, e1, _) = pts[leg], pts[leg + 1]
            pi_p = math.atan2(e1 - e0, n1 - n0)
            dn, de = x[ix["x"]] - n0, x[ix["y"]] - e0
            along = dn * math.cos(pi_p) + de * math.sin(pi_p)
            cross = -dn * math.sin(pi_p) + de * math.cos(pi_p)
            if math.hypot(n1 - n0, e1 - e0) - along <= 5.0 and leg + 2 < len(pts):
                leg += 1
            psi_los = pi_p - math.atan(cross / LOOKAHEAD)
            err = (psi_los - psi_cmd + math.pi) % (2 * math.pi) - math.pi
            psi_cmd += SAMPLE * max(-math.radians(5.0), min(math.radians(5.0), err))
            e_psi = (x[ix["psi"]] - psi_cmd + math.pi) % (2 * math.pi) - math.pi
            u[0] = float(np.clip(-2.0 * e_psi - 1.0 * x[ix["r"]], -0.26, 0.26))
            theta_d = float(np.clip(0.1 * (x[ix["z"]] - 20.0), -0.3, 0.3))
            # a positive stern plane pitches the REMUS 100 nose down (q' < 0)
            u[1] = float(np.clip(2.0 * (x[ix["theta"]] - theta_d) + 1.0 * x[ix["q"]], -0.26, 0.26))
        k1 = model.rhs(x, u)
        k2 = model.rhs(x + 0.5 * H * k1, u)
        k3 = model.rhs(x + 0.5 * H * k2, u)
        k4 = model.rhs(x + H * k3, u)
        x = x + (H / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
    return time.perf_counter() - t0, steps, x


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--t-final", type=float, default=7200.0)
    parser.add_argument("--numpy-seconds", type=float, default=20.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--smoke", action="store_true")
    args = parser.parse_args()
    if args.smoke:
        args.t_final, args.numpy_seconds, args.repeats = 20.0, 0.5, 1

    mission = survey(args.t_final)
    scenario = fv.design_autopilot(manoeuvre=mission, record_every=100)
    core_s, run = core_seconds(scenario, args.repeats)
    g = run.guidance  # type: ignore[attr-defined]
    core_steps = int(run.steps)  # type: ignore[attr-defined]
    np_s, np_steps, x_end = numpy_loop(mission, args.numpy_seconds)
    # The NumPy loop must fly the survey too (on the first leg, near its line, at depth):
    # a timing of a loop that went astray would compare nothing.
    names = list(fv.Remus100().state_names)
    off_line, depth = abs(x_end[names.index("y")]), x_end[names.index("z")]
    if not (np.isfinite(x_end).all() and off_line < 10.0 and abs(depth - 20.0) < 2.0):
        print(f"the NumPy loop went astray: east {off_line}, depth {depth}", file=sys.stderr)
        return 1
    core_step = core_s / core_steps
    np_step = np_s / np_steps

    # the guidance's share: the reference manoeuvre with and without a guidance layer
    ref_t = 20.0 if args.smoke else fv.REFERENCE_MANOEUVRE.t_final
    manoeuvre = fv.REFERENCE_MANOEUVRE
    plain = fv.design_autopilot(manoeuvre=manoeuvre).replace(t_final=ref_t)
    leg = fg.Mission(fg.Waypoints([(0.0, 0.0, 30.0), (2000.0, 0.0, 30.0)]), t_final=ref_t,
                     current_speed=manoeuvre.current_speed,
                     current_direction=manoeuvre.current_direction)  # fmt: skip
    guided = fv.design_autopilot(manoeuvre=leg)
    plain_s, plain_run = core_seconds(plain, args.repeats)
    guided_s, guided_run = core_seconds(guided, args.repeats)
    plain_step = plain_s / int(plain_run.steps)  # type: ignore[attr-defined]
    guided_step = guided_s / int(guided_run.steps)  # type: ignore[attr-defined]

    if args.smoke:
        print(f"smoke: core {core_steps} steps, numpy {np_steps} steps, "
              f"reference {int(plain_run.steps)} / {int(guided_run.steps)} steps")  # type: ignore[attr-defined]  # fmt: skip
        return 0
    load = os.getloadavg()
    print("### The 2-hour survey (issue 24)\n")
    print(f"- command: `python3 benches/guidance_survey.py --t-final {args.t_final:g} "
          f"--numpy-seconds {args.numpy_seconds:g} --repeats {args.repeats}`")  # fmt: skip
    print(f"- date: {_dt.datetime.now(_dt.UTC):%a %b %d %H:%M:%S UTC %Y}")
    print(f"- machine: {os.cpu_count()} cores, {platform.processor() or platform.machine()}, "
          f"Python {platform.python_version()}, numpy {np.__version__}")  # fmt: skip
    print(f"- load average at the end (1, 5, 15 min): {load[0]:.2f}, {load[1]:.2f}, "
          f"{load[2]:.2f}\n")  # fmt: skip
    print("| run | steps | wall (s) | per step (us) |")
    print("|---|---|---|---|")
    print(f"| core, {args.t_final:g} s survey (LOS, 50 Hz laws, RK4 h = 0.01) | {core_steps} | "
          f"{core_s:.3f} | {1e6 * core_step:.3f} |")  # fmt: skip
    print(f"| NumPy guidance + vehicle loop, {args.numpy_seconds:g} s of it | {np_steps} | "
          f"{np_s:.3f} | {1e6 * np_step:.1f} |")  # fmt: skip
    print(f"| core, reference manoeuvre {ref_t:g} s, no guidance | {int(plain_run.steps)} | "  # type: ignore[attr-defined]
          f"{plain_s:.4f} | {1e6 * plain_step:.3f} |")  # fmt: skip
    print(f"| core, same channels {ref_t:g} s, guidance on | {int(guided_run.steps)} | "  # type: ignore[attr-defined]
          f"{guided_s:.4f} | {1e6 * guided_step:.3f} |")  # fmt: skip
    print(f"\ncore / NumPy per step: {np_step / core_step:.0f}x (target >= 100x); "
          f"mission status at {args.t_final:g} s: {g.status}, "
          f"{g.metrics['legs_completed']} legs; guidance adds "
          f"{100 * (guided_step / plain_step - 1):+.1f} % to a step (target <= 10 %)")  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
