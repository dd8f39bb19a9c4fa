#!/usr/bin/env python3
"""frsmc's REMUS 100 against a straightforward NumPy implementation of the same model, in one
process.

The NumPy model is written the way the public reference implementation is (Fossen's Python
Vehicle Simulator, ``remus100.py``): 6x6 matrices built per call (``m2c`` Coriolis matrices,
a diagonal damping matrix, the restoring vector), ``numpy.linalg``-free products with a
precomputed ``M^-1``, and stepped the way the reference steps it: forward Euler at 50 Hz,
velocities and actuators first, then positions and angles with the new velocities. frsmc
runs RK4 at 100 Hz in the Rust core with every state recorded. Both fly the same 200 s:
from a straight run at 1525 rpm, rudder 10 deg, stern plane -2 deg, in a 0.5 m/s current
towards 170 deg. Before timing, the NumPy derivative is checked against frsmc's (1e-10
relative) and the Euler trajectory against frsmc's RK4 one (to Euler's accuracy); a
disagreement makes the script exit with status 1.

Usage::

    python3 benches/compare_vehicle.py [--repeats 3] [--t-final 200]

Prints a Markdown section to paste into ``benches/README.md``.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
import os
import platform
import statistics
import subprocess
import sys
import time
from typing import Any

import frsmc
import numpy as np
from frsmc.vehicles import Remus100, run_open_loop

CURRENT = (0.5, math.radians(170.0))
COMMAND = np.array([math.radians(10.0), math.radians(-2.0), 1525.0])


def smtrx(a: np.ndarray) -> np.ndarray:
    return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])


def m2c(m: np.ndarray, nu: np.ndarray) -> np.ndarray:
    m = 0.5 * (m + m.T)
    d1 = m[0:3, 0:3] @ nu[0:3] + m[0:3, 3:6] @ nu[3:6]
    d2 = m[3:6, 0:3] @ nu[0:3] + m[3:6, 3:6] @ nu[3:6]
    c = np.zeros((6, 6))
    c[0:3, 3:6] = -smtrx(d1)
    c[3:6, 0:3] = -smtrx(d1)
    c[3:6, 3:6] = -smtrx(d2)
    return c


class NumpyRemus:
    """The REMUS 100 (Fossen 2021, section 8.4.2) in NumPy, as the reference writes it."""

    def __init__(self, vc: float, beta_c: float) -> None:
        self.vc, self.beta_c = vc, beta_c
        self.rho, g, length, diam = 1026.0, 9.81, 1.6, 0.19
        self.L, self.diam = length, diam
        a, b = length / 2, diam / 2
        self.S = 0.7 * length * diam
        self.CD_0 = 0.42 * math.pi * b**2 / self.S
        m = 4 / 3 * math.pi * self.rho * a * b**2
        ix, iy = 2 / 5 * m * b**2, 1 / 5 * m * (a**2 + b**2)
        self.r_bg, self.r_bb = np.array([0, 0, 0.02]), np.zeros(3)
        h = np.eye(6)
        h[0:3, 3:6] = smtrx(self.r_bg).T
        self.MRB = h.T @ np.diag([m, m, m, ix, iy, iy]) @ h
        self.W = self.B = m * g
        e = math.sqrt(1 - (b / a) ** 2)
        lg = math.log((1 + e) / (1 - e))
        a0 = 2 * (1 - e**2) / e**3 * (0.5 * lg - e)
        b0 = 1 / e**2 - (1 - e**2) / (2 * e**3) * lg
        kp = e**4 * (b0 - a0) / ((2 - e**2) * (2 * e**2 - (2 - e**2) * (b0 - a0)))
        self.MA = np.diag(
            [m * a0 / (2 - a0), m * b0 / (2 - b0), m * b0 / (2 - b0), 0.3 * ix, kp * iy, kp * iy]
        )
        self.M = self.MRB + self.MA
        self.Minv = np.linalg.inv(self.M)
        self.w_roll = math.sqrt(self.W * 0.02 / self.M[3, 3])
        self.w_pitch = math.sqrt(self.W * 0.02 / self.M[4, 4])
        hx = np.array([0.4929, 0.4933, 0.5585])
        hy = np.array([1.2786, 1.2108, 1.0836])
        self.cd2d = float(np.interp(0.5, hx, hy))
        self.dmax, self.nmax = math.radians(15.0), 1525.0
        self.A_fin = 2 * 0.00665

    def nu_dot(self, eta: np.ndarray, nu: np.ndarray, act: np.ndarray) -> np.ndarray:
        uc = self.vc * math.cos(self.beta_c - eta[5])
        vcb = self.vc * math.sin(self.beta_c - eta[5])
        nu_c = np.array([uc, vcb, 0, 0, 0, 0])
        dnu_c = np.array([nu[5] * vcb, -nu[5] * uc, 0, 0, 0, 0])
        nr = nu - nu_c
        alpha = math.atan2(nr[2], nr[0])
        U = math.sqrt(nu[0] ** 2 + nu[1] ** 2 + nu[2] ** 2)
        Ur = math.sqrt(nr[0] ** 2 + nr[1] ** 2 + nr[2] ** 2)
        dr, ds, n = act
        if abs(dr) >= self.dmax:
            dr = np.sign(dr) * self.dmax
        if abs(ds) >= self.dmax:
            ds = np.sign(ds) * self.dmax
        if abs(n) >= self.nmax:
            n = np.sign(n) * self.nmax
        D, nps, va = 0.14, n / 60, 0.944 * U
        if nps > 0:
            xp = (
                self.rho
                * D**4
                * (0.4566 * abs(nps) * nps + (0.1798 - 0.4566) / 0.6632 * (va / D) * abs(nps))
            )
            kq = (
                self.rho
                * D**5
                * (0.07 * abs(nps) * nps + (0.0312 - 0.07) / 0.6632 * (va / D) * abs(nps))
            )
        else:
            xp = self.rho * D**4 * 0.4566 * abs(nps) * nps
            kq = self.rho * D**5 * 0.07 * abs(nps) * nps
        ca = m2c(self.MA, nr)
        for i, j in ((4, 0), (0, 4), (4, 2), (2, 4), (5, 0), (0, 5), (5, 1), (1, 5)):
            ca[i][j] = 0
        c = m2c(self.MRB, nr) + ca
        M = self.M
        dmat = np.diag(
            [
                M[0][0] / 20 * math.exp(-3 * Ur),
                M[1][1] / 20 * math.exp(-3 * Ur),
                M[2][2] / 20,
                M[3][3] * 2 * 0.3 * self.w_roll,
                M[4][4] * 2 * 0.8 * self.w_pitch,
                M[5][5] / 1,
            ]
        )
        ar = self.diam**2 / self.S
        cl = math.pi * ar / (1 + math.sqrt(1 + (ar / 2) ** 2)) * alpha
        cd = self.CD_0 + cl**2 / (math.pi * 0.7 * ar)
        fd = 0.5 * self.rho * Ur**2 * self.S * cd
        fl = 0.5 * self.rho * Ur**2 * self.S * cl
        ca_, sa_ = math.cos(alpha), math.sin(alpha)
        tau_ld = np.array([ca_ * -fd - sa_ * -fl, 0, sa_ * -fd + ca_ * -fl, 0, 0, 0])
        yh = nh = 0.0
        dx = self.L / 20
        xl = -self.L / 2
        for _ in range(21):
            ucf = abs(nr[1] + xl * nr[5]) * (nr[1] + xl * nr[5])
            yh -= 0.5 * self.rho * self.diam * self.cd2d * ucf * dx
            nh -= 0.5 * self.rho * self.diam * self.cd2d * xl * ucf * dx
            xl += dx
        tau_cf = np.array([0, yh, 0, 0, 0, nh])
        sth, cth, sph, cph = math.sin(eta[4]), math.cos(eta[4]), math.sin(eta[3]), math.cos(eta[3])
        W, B, rg, rb = self.W, self.B, self.r_bg, self.r_bb
        g = np.array(
            [
                (W - B) * sth,
                -(W - B) * cth * sph,
                -(W - B) * cth * cph,
                -(rg[1] * W - rb[1] * B) * cth * cph + (rg[2] * W - rb[2] * B) * cth * sph,
                (rg[2] * W - rb[2] * B) * sth + (rg[0] * W - rb[0] * B) * cth * cph,
                -(rg[0] * W - rb[0] * B) * cth * sph - (rg[1] * W - rb[1] * B) * sth,
            ]
        )
        urh2, urv2 = nr[0] ** 2 + nr[1] ** 2, nr[0] ** 2 + nr[2] ** 2
        xr = -0.5 * self.rho * urh2 * self.A_fin * 0.5 * dr**2
        xs = -0.5 * self.rho * urv2 * self.A_fin * 0.7 * ds**2
        yr = -0.5 * self.rho * urh2 * self.A_fin * 0.5 * dr
        zs = -0.5 * self.rho * urv2 * self.A_fin * 0.7 * ds
        tau = np.array(
            [0.9 * xp + xr + xs, yr, zs, kq / 10, -(-self.L / 2) * zs, (-self.L / 2) * yr]
        )
        return dnu_c + self.Minv @ (tau + tau_ld + tau_cf - (c + dmat) @ nr - g), np.array(
            [dr, ds, n]
        )

    def kinematics(self, eta: np.ndarray, nu: np.ndarray) -> np.ndarray:
        phi, th, psi = eta[3:6]
        cph, sph, cth, sth, cps, sps = (
            math.cos(phi),
            math.sin(phi),
            math.cos(th),
            math.sin(th),
            math.cos(psi),
            math.sin(psi),
        )
        R = np.array(
            [
                [cps * cth, -sps * cph + cps * sth * sph, sps * sph + cps * cph * sth],
                [sps * cth, cps * cph + sph * sth * sps, -cps * sph + sth * sps * cph],
                [-sth, cth * sph, cth * cph],
            ]
        )
        T = np.array(
            [[1, sph * sth / cth, cph * sth / cth], [0, cph, -sph], [0, sph / cth, cph / cth]]
        )
        return np.concatenate([R @ nu[0:3], T @ nu[3:6]])

    def deriv(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """The 15-state derivative (for the check against frsmc)."""
        nd, act = self.nu_dot(x[0:6], x[6:12], x[12:15])
        return np.concatenate(
            [
                self.kinematics(x[0:6], x[6:12]),
                nd,
                [(u[0] - act[0]) / 0.1, (u[1] - act[1]) / 0.1, (u[2] - act[2]) / 1.0],
            ]
        )

    def euler_run(
        self, x0: np.ndarray, u: np.ndarray, t_final: float, dt: float = 0.02
    ) -> np.ndarray:
        """The reference's stepping: nu and the actuators by forward Euler, then eta with the
        new nu. Returns the states (15, N + 1)."""
        steps = int(round(t_final / dt))
        eta, nu, act = x0[0:6].copy(), x0[6:12].copy(), x0[12:15].copy()
        out = np.empty((15, steps + 1))
        out[:, 0] = x0
        for k in range(steps):
            nd, sat = self.nu_dot(eta, nu, act)
            act_dot = np.array(
                [(u[0] - sat[0]) / 0.1, (u[1] - sat[1]) / 0.1, (u[2] - sat[2]) / 1.0]
            )
            nu = nu + dt * nd
            act = act + dt * act_dot
            eta = eta + dt * self.kinematics(eta, nu)
            out[0:6, k + 1], out[6:12, k + 1], out[12:15, k + 1] = eta, nu, act
        return out


def start_state(vehicle: Remus100) -> np.ndarray:
    return np.array(vehicle.trim(rpm=1525.0, heading=0.0, depth=10.0).state)


def check(vehicle: Remus100, model: NumpyRemus, t_final: float) -> dict[str, float]:
    """The NumPy model against frsmc: the derivative at random states, and the Euler run
    against frsmc's RK4 run."""
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(50):
        x = rng.uniform(-1, 1, 15) * np.array(
            [10, 10, 10, 0.3, 0.5, 3, 1, 0.3, 0.3, 0.3, 0.3, 0.3, 0.4, 0.4, 2000]
        )
        x[6] += 1.5
        u = rng.uniform(-1, 1, 3) * np.array([0.3, 0.3, 1600])
        want = vehicle.rhs(x, u)
        got = model.deriv(x, u)
        worst = max(worst, float(np.max(np.abs(got - want) / np.maximum(np.abs(want), 1e-9))))
    x0 = start_state(vehicle)
    euler = model.euler_run(x0, COMMAND, t_final)
    rk4 = run_open_loop(
        vehicle, t_final, x0=x0, delta_r=COMMAND[0], delta_s=COMMAND[1], n=COMMAND[2], dt=0.01
    )
    # Euler at 20 ms against RK4 at 10 ms: the positions and heading differ by Euler's O(h)
    # error, a few cm and mrad over tens of seconds.
    diff_pos = float(np.max(np.abs(euler[0:3] - rk4.x[0:3, ::2])))
    diff_psi = float(np.max(np.abs(euler[5] - rk4.x[5, ::2])))
    return {"derivative_rel": worst, "path_m": diff_pos, "heading_rad": diff_psi}


def median_time(fn: Any, repeats: int) -> tuple[float, float]:
    """Median wall time and median CPU time of this process over ``repeats`` calls. On a
    shared machine the CPU time is the steadier figure: it leaves out the time the process
    waited for a core."""
    walls, cpus = [], []
    for _ in range(repeats):
        c0, t0 = time.process_time(), time.perf_counter()
        fn()
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    return statistics.median(walls), statistics.median(cpus)


def machine() -> dict[str, str]:
    """CPU model (lscpu), cores, load average, versions, date."""
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        cpu = next(
            (ln.split(":", 1)[1].strip() for ln in out.splitlines() if ln.startswith("Model name")),
            "?",
        )
    except (OSError, subprocess.CalledProcessError, StopIteration):
        cpu = platform.processor() or "?"
    return {
        "date": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "cpu": cpu,
        "nproc": str(os.cpu_count()),
        "load": " ".join(f"{v:.2f}" for v in os.getloadavg()),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "frsmc": frsmc.__version__,
    }


def compare(t_final: float, repeats: int) -> dict[str, Any]:
    vehicle = Remus100(current_speed=CURRENT[0], current_direction=CURRENT[1])
    model = NumpyRemus(*CURRENT)
    agreement = check(vehicle, model, min(t_final, 20.0))
    x0 = start_state(vehicle)

    def numpy_run():
        return model.euler_run(x0, COMMAND, t_final, dt=0.02)

    def frsmc_run():
        return run_open_loop(
            vehicle, t_final, x0=x0, delta_r=COMMAND[0], delta_s=COMMAND[1], n=COMMAND[2], dt=0.01
        )

    w_np, c_np = median_time(numpy_run, max(1, repeats // 2))
    w_fr, c_fr = median_time(frsmc_run, repeats)
    steps_np, steps_fr = round(t_final / 0.02), round(t_final / 0.01)
    return {
        "t_final": t_final,
        "numpy_s": w_np,
        "frsmc_s": w_fr,
        "numpy_cpu_s": c_np,
        "frsmc_cpu_s": c_fr,
        "numpy_us_per_step": c_np / steps_np * 1e6,
        "frsmc_us_per_step": c_fr / steps_fr * 1e6,
        "speedup": w_np / w_fr,
        "speedup_cpu": c_np / max(c_fr, 1e-9),
        "agreement": agreement,
    }


def markdown(r: dict[str, Any], info: dict[str, str], cmd: str) -> str:
    a = r["agreement"]
    return "\n".join(
        [
            "| run | integrator | steps | wall time | CPU time | CPU per step |",
            "|---|---|---|---|---|---|",
            f"| NumPy (reference style) | forward Euler, 50 Hz | {round(r['t_final'] / 0.02)} | "
            f"{r['numpy_s'] * 1e3:.1f} ms | {r['numpy_cpu_s'] * 1e3:.1f} ms | "
            f"{r['numpy_us_per_step']:.1f} us |",
            f"| frsmc (Rust core) | RK4, 100 Hz | {round(r['t_final'] / 0.01)} | "
            f"{r['frsmc_s'] * 1e3:.2f} ms | {r['frsmc_cpu_s'] * 1e3:.2f} ms | "
            f"{r['frsmc_us_per_step']:.2f} us |",
            "",
            f"frsmc is **{r['speedup_cpu']:.0f}x** faster in CPU time ({r['speedup']:.0f}x in wall "
            f"time) for the {r['t_final']:g} s manoeuvre, with four derivative evaluations per "
            "step at twice the rate. Agreement checked first: derivative "
            f"{a['derivative_rel']:.1e} relative, Euler-vs-RK4 paths within {a['path_m']:.3f} m "
            f"and {a['heading_rad']:.4f} rad over 20 s.",
            "",
            f"`{cmd}`; {info['date']}; {info['cpu']}, {info['nproc']} cores, load average "
            f"{info['load']}; Python {info['python']}, NumPy {info['numpy']}, "
            f"frsmc {info['frsmc']}.",
        ]
    )


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--repeats", type=int, default=3, help="timing repeats (median reported)")
    p.add_argument("--t-final", type=float, default=200.0, help="manoeuvre length (s)")
    args = p.parse_args(argv)
    r = compare(args.t_final, args.repeats)
    a = r["agreement"]
    print(
        markdown(
            r, machine(), "python3 benches/compare_vehicle.py " + " ".join(argv or sys.argv[1:])
        )
    )
    if a["derivative_rel"] > 1e-10 or a["path_m"] > 0.5 or a["heading_rad"] > 0.05:
        print(f"DISAGREEMENT: {a}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
