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
import dataclasses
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
_SPEC2 = importlib.util.spec_from_file_location(
    "frsmc_bench_compare", Path(__file__).with_name("compare.py")
)
assert _SPEC2 is not None and _SPEC2.loader is not None
cmp = importlib.util.module_from_spec(_SPEC2)
sys.modules[_SPEC2.name] = cmp
_SPEC2.loader.exec_module(cmp)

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


def _expm(a: np.ndarray) -> np.ndarray:
    """exp(a) by scaling and squaring with a Taylor series (NumPy only; small matrices)."""
    norm = max(1.0, float(np.max(np.sum(np.abs(a), axis=1))))
    j = max(0, int(math.ceil(math.log2(norm))) + 1)
    b = a / 2.0**j
    out, term = np.eye(a.shape[0]), np.eye(a.shape[0])
    for i in range(1, 20):
        term = term @ b / i
        out = out + term
    for _ in range(j):
        out = out @ out
    return out


class NumpyFrsmcChannel:
    """One digital FRSMC channel (docs/digital.md; crates/frsmc-core/src/model/digital.rs),
    from frsmc's configuration of it, one sample at a time: sigma of eq. (5) with the error
    integral accumulated at the samples, the fuzzy gain of eq. (17) updated from |sigma| and
    its change (eqs. 14-16, centre average), u_k putting the nominal sigma_{k+1} on the exact
    T-sample of sigma' = -k sat(sigma / Phi), the command limit and conditional integration
    against windup."""

    def __init__(self, ch: dict[str, Any], x0_dev: np.ndarray) -> None:
        law = ch["law"]
        assert law["sampled"] and law["gain"]["type"] == "fuzzy"
        assert law["switching"]["type"] == "saturation" and "anti_windup" not in law
        self.input, self.states = ch["input"], list(ch["states"])
        a = np.array(ch["nominal"]["a"])
        b = np.array(ch["nominal"]["b"])
        self.c = np.array(ch["nominal"]["c"])
        self.g = np.array(ch["surface"]["g"])
        self.lam = ch["surface"]["lambda"]
        self.T = law["sample_time"]
        n = len(b)
        aug = np.zeros((n + 1, n + 1))
        aug[:n, :n], aug[:n, n] = a * self.T, b * self.T
        e = _expm(aug)
        phi, gamma = e[:n, :n], e[:n, n]
        self.g_phi_i = (phi - np.eye(n)).T @ self.g
        self.inv_g_gamma = 1.0 / float(self.g @ gamma)
        self.windup_direction = -self.lam / float(self.g @ b)
        self.phi_b = law["switching"]["boundary_layer"]
        gain = law["gain"]
        self.delta_k = cmp.python_tuner(gain["tuner"])
        self.k, self.k_min, self.k_max = gain["k0"], gain["k_min"], gain["k_max"]
        self.dead_zone = gain.get("dead_zone", 0.0)
        self.max_abs = law["actuator"].get("max_abs", math.inf)
        ref = ch["reference"]
        # a reference model travels as its parameters: its table is the core's integration
        self.ref = (
            np.array(ref["y"])
            if ref["type"] == "table"
            else _frsmc.reference_model_trajectory(ref)[1]
        )
        self.x0 = x0_dev[self.states]
        self.z = self.dz = self.abs_prev = 0.0
        self.limited = False

    def reaching_target(self, sigma: float) -> float:
        k, t = self.k, self.T
        if k <= 0.0:
            return sigma
        a, s = abs(sigma), (-1.0 if sigma < 0.0 else 1.0)
        phi = max(self.phi_b, 2.0 * k * t)
        if a > phi:
            t_layer = (a - phi) / k
            return s * (a - k * t) if t_layer >= t else s * phi * math.exp(-k / phi * (t - t_layer))
        return sigma * math.exp(-k / phi * t)

    def sample(self, x_dev: np.ndarray, m: int) -> float:
        """u (deviation from the trim command) at sample m from the deviation state."""
        self.z += self.dz
        xs = x_dev[self.states]
        yd = self.ref[min(m, self.ref.size - 1)]
        y = float(self.c @ xs)
        sigma = float(self.g @ (xs - self.x0)) + self.lam * self.z
        # eq. (17) held inside the dead zone (docs/guide/method.md, eq. 17')
        if m > 0 and not self.limited and abs(sigma) >= self.dead_zone:
            dk = self.delta_k(abs(sigma), abs(sigma) - self.abs_prev)
            self.k = min(max(self.k + dk, self.k_min), self.k_max)
        self.abs_prev = abs(sigma)
        drift = float(self.g_phi_i @ xs) + self.lam * self.T * (y - yd)
        u_cmd = -self.inv_g_gamma * drift + self.inv_g_gamma * (self.reaching_target(sigma) - sigma)
        u = min(max(u_cmd, -self.max_abs), self.max_abs)
        self.limited = u != u_cmd
        e = y - yd
        held = self.limited and (u_cmd - u) * self.windup_direction * e > 0.0
        self.dz = 0.0 if held else self.T * e
        return u


def numpy_frsmc(model: Any, cfg: dict[str, Any], t_final: float, rk4: bool) -> np.ndarray:
    """The design_autopilot run in NumPy: the channels at 50 Hz on the vehicle, stepped the
    reference's way (the law from the state at t_k, forward Euler at 50 Hz) or, for the
    check, as frsmc steps it (RK4 at 100 Hz, the command held between samples). The final
    state (absolute)."""
    trim_x = np.array(cfg["plant"]["trim"]["state"])
    trim_u = np.array(cfg["plant"]["trim"]["command"])
    x = trim_x + np.array(cfg["x0"])
    chans = [NumpyFrsmcChannel(ch, x - trim_x) for ch in cfg["channels"]]
    lim = math.radians(15.0)
    u = trim_u + np.array(cfg["inputs"])
    h = cfg["solver"]["dt"] if rk4 else chans[0].T
    per = int(round(chans[0].T / h))
    for step in range(int(round(t_final / h))):
        if step % per == 0:
            for ch in chans:
                u[ch.input] = trim_u[ch.input] + ch.sample(x - trim_x, step // per)
        ua = np.array([min(max(u[0], -lim), lim), min(max(u[1], -lim), lim), u[2]])
        if rk4:
            k1 = model.deriv(x, ua)
            k2 = model.deriv(x + 0.5 * h * k1, ua)
            k3 = model.deriv(x + 0.5 * h * k2, ua)
            k4 = model.deriv(x + h * k3, ua)
            x = x + h / 6.0 * (k1 + 2.0 * (k2 + k3) + k4)
        else:
            eta, nu, act = x[0:6], x[6:12], x[12:15]
            nd, sat = model.nu_dot(eta, nu, act)
            act_dot = np.array([(ua[0] - sat[0]) / 0.1, (ua[1] - sat[1]) / 0.1, ua[2] - sat[2]])
            nu2 = nu + h * nd
            x = np.concatenate([eta + h * model.kinematics(eta, nu2), nu2, sat + h * act_dot])
    return x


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


def designed(t_final: float, auv: fv.Remus100 | None = None) -> fv.VehicleScenario:
    """The two-channel FRSMC autopilot of ``fv.design_autopilot`` (digital law, T = 0.02 s)
    on the reference manoeuvre, ``t_final`` long, in ``auv``'s current (default 0.5 m/s
    towards 170 deg)."""
    m = fv.REFERENCE_MANOEUVRE
    if auv is not None:
        m = dataclasses.replace(
            m, current_speed=auv.current_speed, current_direction=auv.current_direction
        )
    return fv.design_autopilot(manoeuvre=dataclasses.replace(m, t_final=t_final))


def check_designed(t_final: float, short: float = 20.0) -> dict[str, float]:
    """The NumPy digital FRSMC autopilot against frsmc's: RK4 at 100 Hz over ``short`` s (the
    same arithmetic up to the deviation coordinates: 1e-9), and Euler at 50 Hz over the
    whole run (centimetres)."""
    model = cv.NumpyRemus(*CURRENT)
    short = min(short, t_final)
    sc = designed(short)
    x_np = numpy_frsmc(model, sc.to_config(), short, rk4=True)
    run = frsmc.simulate(sc)
    scale = np.maximum(np.abs(run.x).max(axis=1), 1e-3)
    full = designed(t_final)
    x_eu = numpy_frsmc(model, full.to_config(), t_final, rk4=False)
    r_full = frsmc.simulate(full)
    return {
        "rk4_rel": float(np.max(np.abs(x_np - run.x[:, -1]) / scale)),
        "euler_depth_m": abs(x_eu[2] - r_full["z"][-1]),
        "euler_heading_rad": abs(x_eu[5] - r_full["psi"][-1]),
    }


def batch_designed(n: int, workers: int, t_final: float) -> tuple[float, float, int, float]:
    """n design_autopilot manoeuvres in currents of 0-1 m/s in any direction, metrics only;
    the scenarios built before the clock starts (their build time returned last)."""
    rng = np.random.default_rng(12)
    b0 = time.perf_counter()
    base = designed(t_final)
    runs = [
        base.replace(
            vehicle=fv.Remus100(
                current_speed=float(rng.uniform(0, 1)),
                current_direction=float(rng.uniform(0, 2 * math.pi)),
            )
        )
        for _ in range(n)
    ]
    build = time.perf_counter() - b0
    t0, c0 = time.perf_counter(), time.process_time()
    out = frsmc.simulate_batch(runs, workers=workers)
    return time.perf_counter() - t0, time.process_time() - c0, int(out.ok.sum()), build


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
    out = frsmc.simulate_batch(runs, workers=workers)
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
    d = check_designed(tf)
    sc_d = designed(tf)
    cfg_d = sc_d.to_config(trajectory=False)
    c_dnp = cpu(
        lambda: numpy_frsmc(model, sc_d.to_config(), tf, rk4=False), max(1, args.repeats // 2)
    )
    c_d = cpu(lambda: _frsmc.simulate(cfg_d), args.repeats)
    info = cv.machine()
    lines = [
        "| run | stepping | CPU time | NumPy / this |",
        "|---|---|---|---|",
        f"| NumPy model + baseline autopilot | Euler, 50 Hz | {c_np * 1e3:.0f} ms | 1 |",
        f"| frsmc, the two baseline channels | RK4 100 Hz, autopilot 50 Hz | {c_b * 1e3:.2f} ms | "
        f"**{c_np / c_b:.0f}x** |",
        f"| frsmc, two FRSMC channels (laws unsampled) | RK4 100 Hz, laws in every stage | "
        f"{c_f * 1e3:.2f} ms | **{c_np / c_f:.0f}x** |",
        f"| NumPy model + `design_autopilot`'s digital FRSMC law | Euler, 50 Hz | "
        f"{c_dnp * 1e3:.0f} ms | 1 |",
        f"| frsmc, `fv.design_autopilot()` (digital law, T = 0.02 s) | RK4 100 Hz, laws 50 Hz | "
        f"{c_d * 1e3:.2f} ms | **{c_dnp / c_d:.0f}x** |",
        "",
        f"Agreement of the digital FRSMC autopilot first: NumPy RK4 at 100 Hz vs frsmc over 20 s "
        f"{d['rk4_rel']:.1e} of each state's peak (final state); NumPy Euler at 50 Hz vs frsmc's "
        f"RK4 over {tf:g} s {d['euler_depth_m']:.1e} m, {d['euler_heading_rad']:.1e} rad.",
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
    if args.batch:
        wall, cpu_s, ok, build = batch_designed(args.batch, args.workers, tf)
        lines.append(
            f"Batch: {args.batch} `design_autopilot` manoeuvres ({tf:g} s, current 0-1 m/s in "
            f"any direction) on {args.workers} workers: **{wall:.1f} s** wall, {cpu_s:.1f} s "
            f"CPU ({cpu_s / args.batch * 1e3:.1f} ms a run), {ok} finished (scenarios built "
            f"beforehand in {build:.1f} s)."
        )
        # Issue 22's Monte Carlo target: the batch against the reference simulator's own loop
        # (the NumPy model stepped its way with its autopilots, timed above) run as many times.
        lines.append(
            f"Monte Carlo against the reference simulator's loop x {args.batch} "
            f"({c_np * 1e3:.0f} ms a manoeuvre): **{c_np * args.batch / wall:.0f}x** "
            f"(issue 22's target >= 300x)."
        )
        # The same in CPU time, the batch's spread over its workers: what a machine that gives
        # the batch its cores would show (on a shared one the wall clock is the load's).
        lines.append(
            f"The same in CPU time (the reference loop's CPU x {args.batch} against the batch's "
            f"CPU / {args.workers} workers): **{c_np * args.batch / (cpu_s / args.workers):.0f}x**."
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
        or d["rk4_rel"] > 1e-8
        or d["euler_depth_m"] > 0.1
        or d["euler_heading_rad"] > 0.01
    ):
        print(f"DISAGREEMENT: {a} {d}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
