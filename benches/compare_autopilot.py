#!/usr/bin/env python3
"""The 200 s reference manoeuvre with both autopilot channels: frsmc's core against a NumPy
implementation of the same vehicle and autopilot stepped at 50 Hz, in one process; and a
1000-run batch of the manoeuvre on 2 workers.

The NumPy side is ``compare_vehicle.py``'s REMUS 100 model (written the way the reference
implementation is) with the baseline autopilot written here from its equations (depth by
successive loop closure, heading by the integral SMC of Fossen 2021 eq. 16.479 with the
third-order reference model), stepped the reference's way: the autopilot from the state at
t_k, then forward Euler at 50 Hz. frsmc runs the same manoeuvre in its general simulator
(RK4 at 100 Hz, the autopilot at 50 Hz): with the baseline's two channels
(``fv.baseline_scenario``) and with two FRSMC channels (heading on ``lin.steering()``, depth
on ``lin.diving()``, surfaces by ``root_locus_design``), unrecorded (metrics only). Before
timing, the NumPy run is checked against ``fv.fly(stepping="reference")`` (the same
arithmetic: 1e-9) and against the channel run (RK4 vs Euler: centimetres); a disagreement
exits with status 1.

Usage::

    python3 benches/compare_autopilot.py [--repeats 3] [--t-final 200] [--batch 1000]

Prints a Markdown section to paste into ``benches/README.md``.
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import frsmc
import frsmc.vehicles as fv
import numpy as np
from frsmc import _frsmc

_SPEC = importlib.util.spec_from_file_location(
    "frsmc_bench_compare_vehicle", Path(__file__).with_name("compare_vehicle.py")
)
assert _SPEC is not None and _SPEC.loader is not None
cv = importlib.util.module_from_spec(_SPEC)
sys.modules[_SPEC.name] = cv
_SPEC.loader.exec_module(cv)

CURRENT = (0.5, math.radians(170.0))
Z_REF, PSI_REF, RPM, T = 30.0, math.radians(50.0), 1525.0, 0.02


def ssa(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


class NumpyAutopilot:
    """The baseline autopilot (published gains), one sample at a time."""

    def __init__(self, x0: np.ndarray) -> None:
        self.z_f, self.z_int, self.theta_int = x0[2], 0.0, 0.0
        self.psi_d, self.r_d, self.a_d, self.e_int = x0[5], x0[11], 0.0, 0.0

    def update(self, x: np.ndarray, dt: float) -> tuple[float, float]:
        # depth: low-pass demand, outer PI to pitch, inner PID on pitch with heave feedback
        a = math.exp(-dt * 0.02)
        self.z_f = a * self.z_f + (1 - a) * Z_REF
        e_z = x[2] - self.z_f
        theta_d = 0.1 * (e_z + self.z_int / 100.0)
        e_th = ssa(x[4] - theta_d)
        tau = -5.0 * e_th - 2.0 * x[10] - 0.3 * self.theta_int - 5.0 * x[8]
        self.z_int += dt * e_z
        self.theta_int += dt * e_th
        # heading: integral SMC of eq. (16.479) on the Nomoto model, K = 0.25, T = 1
        lam, phi_b, k_d, k_s, k_n, t_n = 0.1, 0.1, 0.5, 0.05, 0.25, 1.0
        e = ssa(x[5] - self.psi_d)
        e_r = x[11] - self.r_d
        r_r_dot = self.a_d - 2 * lam * e_r - lam**2 * e
        r_r = self.r_d - 2 * lam * e - lam**2 * self.e_int
        sigma = e_r + 2 * lam * e + lam**2 * self.e_int
        sat = sigma / phi_b if abs(sigma / phi_b) <= 1 else math.copysign(1.0, sigma)
        delta_r = (t_n * r_r_dot + r_r - k_d * sigma - k_s * sat) / k_n
        self.e_int += dt * e
        # the third-order reference model (wn 0.1, zeta 1, rate limit 5 deg/s), forward Euler
        wn, r_max = 0.1, math.radians(5.0)
        self.r_d = min(max(self.r_d, -r_max), r_max)
        jerk = wn**3 * (PSI_REF - self.psi_d) - 3 * wn**2 * self.r_d - 3 * wn * self.a_d
        self.psi_d, self.r_d, self.a_d = (
            self.psi_d + dt * self.r_d,
            self.r_d + dt * self.a_d,
            self.a_d + dt * jerk,
        )
        return delta_r, -tau


def numpy_manoeuvre(model: Any, t_final: float) -> np.ndarray:
    """The manoeuvre from rest, stepped as the reference does; the final state."""
    x = np.zeros(15)
    ap = NumpyAutopilot(x)
    lim = math.radians(15.0)
    eta, nu, act = x[0:6].copy(), x[6:12].copy(), x[12:15].copy()
    for _ in range(int(round(t_final / T))):
        x = np.concatenate([eta, nu, act])
        dr, ds = ap.update(x, T)
        u = (min(max(dr, -lim), lim), min(max(ds, -lim), lim), RPM)
        nd, sat = model.nu_dot(eta, nu, act)
        act_dot = np.array([(u[0] - sat[0]) / 0.1, (u[1] - sat[1]) / 0.1, (u[2] - sat[2]) / 1.0])
        nu = nu + T * nd
        act = sat + T * act_dot
        eta = eta + T * model.kinematics(eta, nu)
    return np.concatenate([eta, nu, act])


def vehicle() -> fv.Remus100:
    return fv.Remus100(current_speed=CURRENT[0], current_direction=CURRENT[1])


def baseline(t_final: float, auv: fv.Remus100 | None = None) -> fv.VehicleScenario:
    auv = auv or vehicle()
    return fv.baseline_scenario(
        auv,
        auv.trim(rpm=RPM),
        depth=Z_REF,
        heading=PSI_REF,
        t_final=t_final,
        x0=np.zeros(15),
        rpm=RPM,
    )


def frsmc_pair(t_final: float) -> fv.VehicleScenario:
    """Two FRSMC channels designed as in docs/vehicles.md, from the trim."""
    auv = vehicle()
    trim = auv.trim(rpm=RPM)
    lin = fv.linearize(auv, trim)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        steering = lin.steering()
    diving = lin.diving()
    heading = fv.VehicleChannel(
        steering,
        frsmc.root_locus_design(steering, zeta=0.9, wn=0.5),
        frsmc.RaisedSine(PSI_REF / 2, 25.0),
        sample_time=T,
    )
    depth = fv.VehicleChannel(
        diving,
        frsmc.root_locus_design(diving, zeta=0.9, wn=0.3),
        frsmc.RaisedSine(5.0, 40.0),
        sample_time=T,
    )
    return fv.VehicleScenario(auv, trim, [heading, depth], t_final=t_final)


def check(t_final: float) -> dict[str, float]:
    model = cv.NumpyRemus(*CURRENT)
    x_np = numpy_manoeuvre(model, t_final)
    ref = fv.fly(
        vehicle(), z_ref=Z_REF, psi_ref=PSI_REF, rpm=RPM, t_final=t_final, stepping="reference"
    )
    run = frsmc.simulate(baseline(t_final))
    return {
        "numpy_vs_fly_reference": float(np.max(np.abs(x_np[[2, 5]] - ref.x[[2, 5], -1]))),
        "numpy_vs_channels_depth_m": abs(x_np[2] - run["z"][-1]),
        "numpy_vs_channels_heading_rad": abs(x_np[5] - run["psi"][-1]),
    }


def cpu(fn: Any, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        c0 = time.process_time()
        fn()
        times.append(time.process_time() - c0)
    return sorted(times)[len(times) // 2]


def batch(n: int, workers: int, t_final: float) -> tuple[float, float, int]:
    rng = np.random.default_rng(12)
    runs = [
        baseline(
            t_final,
            fv.Remus100(
                current_speed=float(rng.uniform(0, 1)),
                current_direction=float(rng.uniform(0, 2 * math.pi)),
            ),
        )
        for _ in range(n)
    ]
    t0, c0 = time.perf_counter(), time.process_time()
    out = fv.simulate_vehicle_batch(runs, workers=workers)
    return time.perf_counter() - t0, time.process_time() - c0, int(out.ok.sum())


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--t-final", type=float, default=200.0)
    p.add_argument("--batch", type=int, default=1000, help="runs in the batch (0: skip)")
    p.add_argument("--workers", type=int, default=2)
    args = p.parse_args(argv)
    tf = args.t_final
    a = check(tf)
    model = cv.NumpyRemus(*CURRENT)
    c_np = cpu(lambda: numpy_manoeuvre(model, tf), max(1, args.repeats // 2))
    cfg_b = baseline(tf).to_config(trajectory=False)
    cfg_f = frsmc_pair(tf).to_config(trajectory=False)
    c_b = cpu(lambda: _frsmc.simulate(cfg_b), args.repeats)
    c_f = cpu(lambda: _frsmc.simulate(cfg_f), args.repeats)
    info = cv.machine()
    lines = [
        "| run | stepping | CPU time | NumPy / this |",
        "|---|---|---|---|",
        f"| NumPy model + baseline autopilot | Euler, 50 Hz | {c_np * 1e3:.0f} ms | 1 |",
        f"| frsmc, the two baseline channels | RK4 100 Hz, autopilot 50 Hz | {c_b * 1e3:.2f} ms | "
        f"**{c_np / c_b:.0f}x** |",
        f"| frsmc, two FRSMC channels | RK4 100 Hz, laws 50 Hz | {c_f * 1e3:.2f} ms | "
        f"**{c_np / c_f:.0f}x** |",
        "",
        f'Agreement first: NumPy vs `fly(stepping="reference")` {a["numpy_vs_fly_reference"]:.1e}'
        f" (depth, heading at the end); NumPy Euler vs the channel run's RK4 "
        f"{a['numpy_vs_channels_depth_m']:.1e} m, {a['numpy_vs_channels_heading_rad']:.1e} rad.",
    ]
    if args.batch:
        wall, cpu_s, ok = batch(args.batch, args.workers, tf)
        lines.append(
            f"Batch: {args.batch} baseline manoeuvres ({tf:g} s, current 0-1 m/s in any "
            f"direction) on {args.workers} workers: **{wall:.1f} s** wall, {cpu_s:.1f} s CPU "
            f"({cpu_s / args.batch * 1e3:.1f} ms a run), {ok} finished."
        )
    cmd = "python3 benches/compare_autopilot.py " + " ".join(
        argv if argv is not None else sys.argv[1:]
    )
    lines += [
        "",
        f"`{cmd}`; {info['date']}; {info['cpu']}, {info['nproc']} cores, load average "
        f"{info['load']}; Python {info['python']}, NumPy {info['numpy']}, frsmc {info['frsmc']}.",
    ]
    print("\n".join(lines))
    if (
        a["numpy_vs_fly_reference"] > 1e-9
        or a["numpy_vs_channels_depth_m"] > 0.05
        or a["numpy_vs_channels_heading_rad"] > 0.01
    ):
        print(f"DISAGREEMENT: {a}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
