#!/usr/bin/env python3
"""frsmc against the tools a user would pick instead, in one process, on one scenario.

The scenario is the paper's steering case (eq. 1 at eta = 2 with the ocean current
Vc = 0.5, reference eq. 19, 60 s at h = 1 ms, fuzzy gain every T = 10 ms, boundary layer
Phi = 0.05): ``frsmc.paper.paper_steering()``. Every competitor runs the same controller
and tuner and is checked to compute the same trajectory as frsmc *before* it is timed; a
competitor that disagrees makes the script exit with status 1.

Competitors:

``numpy``
    The algorithm of ``crates/frsmc-core/src/sim.rs`` written again in plain NumPy/Python:
    RK4 on (x, z) with the law (eqs. 11-13, 18) evaluated in every stage, the centre-average
    fuzzy tuner (eqs. 14-17, Table 2) every T. Must agree with frsmc to ~1e-9 (the same
    algorithm; only the rounding of the matrix products may differ).
``scipy``
    ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-10, atol 1e-12) on the closed loop, restarted
    at every tuner sample with k held in between. Checked against frsmc at the sample instants
    to ~1e-6 (RK4 at 1 ms against a tight adaptive solver).
``control``
    python-control ``input_output_response`` of the closed loop as a nonlinear I/O system
    (``control.nlsys``), restarted at every tuner sample with k as a parameter. A shortened run,
    scaled per step.
``fuzzylite``
    The plain-Python loop with pyfuzzylite (GPL, benchmark-only: frsmc never imports it) as the
    tuner: a Takagi-Sugeno engine with the Table 2 rules, min AND, consequents the DK centres
    as constants, grouped by unbounded sum, weighted-average defuzzifier = the centre average of
    the fired rules. A shortened run, scaled per step.

Batch targets: 1000 steering runs (eta, current drawn uniformly) of 100 s at 1 ms with
``record="metrics"``, on 1 and 2 workers.

Usage::

    python3 benches/compare.py [--repeats 5] [--skip-batch] [--json out.json]

Needs ``benches/requirements-compare.txt``. Prints a Markdown report to paste into
``benches/README.md``.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import frsmc
import frsmc.paper
import numpy as np
from frsmc.paper import paper_steering
from frsmc.scenario import to_config

__all__ = [
    "Loop",
    "steering_scenario",
    "loop_from_scenario",
    "numpy_loop",
    "scipy_loop",
    "control_loop",
    "fuzzylite_tuner",
    "max_diff",
]


def steering_scenario(t_final: float = 60.0) -> frsmc.Scenario:
    """The benchmark scenario: ``paper_steering()`` (eta = 2, Vc = 0.5) of length ``t_final``."""
    return paper_steering(eta=2.0, current=0.5, t_final=t_final)


# ------------------------------------------------------------------ the algorithm, in Python


@dataclass
class Loop:
    """Everything the closed loop needs, read from frsmc's own configuration of the scenario
    (so both sides use the same numbers)."""

    A: np.ndarray
    b: np.ndarray
    c: np.ndarray
    g: np.ndarray
    lam: float
    g_a_nominal: np.ndarray  # (g^T A_o)^T for u_o, eq. (12)
    inv_gb: float  # 1 / (g^T b)
    x0: np.ndarray
    inv_phi: float
    k0: float
    k_min: float
    k_max: float
    tuner: dict[str, Any]
    ref: dict[str, Any]
    dist: list[dict[str, Any]]
    h: float
    sample_time: float
    steps: int
    sps: int

    # -- reference (eq. 19), the same expressions as reference.rs
    def reference(self, t: float) -> tuple[float, float]:
        r = self.ref
        ts = r["switch_time"] if r["switch_time"] is not None else r["duration"]
        if t <= ts:
            w = math.pi / r["duration"]
            arg = w * t + 1.5 * math.pi
            s, c = math.sin(arg), math.cos(arg)
            a = r["amplitude"]
            return r["offset"] + a * s + a, a * w * c
        hold = r["hold"] if r["hold"] is not None else r["offset"] + 2.0 * r["amplitude"]
        return hold, 0.0

    def sigma(self, x: np.ndarray, z: float) -> float:
        """eq. (5): sigma = g^T (x - x(0)) + lambda z, z the integral of y - y_d."""
        return float(self.g @ (x - self.x0)) + self.lam * z

    def law(self, x: np.ndarray, z: float, yd: float, k: float) -> tuple[float, float, float]:
        """(u, y, sigma): u = u_o + u_s, eqs. (11)-(13), (18) with sat(sigma / Phi)."""
        y = float(self.c @ x)
        sigma = self.sigma(x, z)
        u_nominal = -self.inv_gb * (float(self.g_a_nominal @ x) + self.lam * (y - yd))
        u_switch = -self.inv_gb * k * min(max(sigma * self.inv_phi, -1.0), 1.0)
        return u_nominal + u_switch, y, sigma

    def plant(self, x: np.ndarray, u: float, y: float, yd: float) -> tuple[np.ndarray, float]:
        """eq. (3a) with w(x) of eq. (1), and dz/dt = y - y_d."""
        dx = self.A @ x + self.b * u
        for d in self.dist:
            dx = dx + d["vector"] * (d["amplitude"] * math.sin(d["phase"] - x[d["state"]]))
        return dx, y - yd

    def rhs(self, t: float, x: np.ndarray, z: float, k: float) -> tuple[np.ndarray, float]:
        """The closed loop's right-hand side at time t with the gain k held."""
        yd, _ = self.reference(t)
        u, y, _ = self.law(x, z, yd, k)
        return self.plant(x, u, y, yd)

    def new_k(
        self, k: float, sigma: float, abs_prev: float, delta_k: Callable[..., float]
    ) -> float:
        """eq. (17): k(mT) = clamp(k((m-1)T) + dk(mT), k_min, k_max)."""
        return min(max(k + delta_k(abs(sigma), abs(sigma) - abs_prev), self.k_min), self.k_max)


def loop_from_scenario(s: frsmc.Scenario) -> Loop:
    """A :class:`Loop` from frsmc's configuration of ``s`` (continuous law, fuzzy gain,
    saturation switching, integral surface, no actuator limits: the benchmark's case)."""
    cfg = to_config(s, trajectory=False)
    law = cfg["law"]
    assert law["gain"]["type"] == "fuzzy" and law["switching"]["type"] == "saturation"
    assert not law["sampled"] and cfg["surface"]["kind"] == "integral"
    assert law["actuator"]["max_abs"] is None and law["actuator"]["max_rate"] is None
    assert law["gain"].get("dead_zone", 0.0) == 0.0  # the paper's eq. (17), no dead zone
    A = np.array(cfg["plant"]["a"])
    An = np.array(cfg["plant"]["a_nominal"])
    b = np.array(cfg["plant"]["b"])
    c = np.array(cfg["plant"]["c"])
    g = np.array(cfg["surface"]["g"])
    h = cfg["solver"]["dt"]
    plan = frsmc._frsmc.validate(cfg)
    dist = []
    for d in cfg["disturbances"]:
        assert d["type"] == "state_sine"
        dist.append({**d, "vector": np.array(d["vector"])})
    assert cfg["reference"]["type"] == "raised_sine"
    return Loop(
        A=A,
        b=b,
        c=c,
        g=g,
        lam=cfg["surface"]["lambda"],
        g_a_nominal=An.T @ g,
        inv_gb=1.0 / float(g @ b),
        x0=np.zeros(len(b)) if cfg["x0"] is None else np.array(cfg["x0"]),
        inv_phi=1.0 / law["switching"]["boundary_layer"],
        k0=law["gain"]["k0"],
        k_min=law["gain"]["k_min"],
        k_max=law["gain"]["k_max"],
        tuner=law["gain"]["tuner"],
        ref=cfg["reference"],
        dist=dist,
        h=h,
        sample_time=law["sample_time"],
        steps=plan["steps"],
        sps=plan["steps_per_sample"],
    )


def _membership(x: float, t: list[float]) -> float:
    a, c, b = t
    if x < a or x > b:
        return 0.0
    if x < c:
        return (x - a) / (c - a)
    if x > c:
        return (b - x) / (b - c)
    return 1.0


def python_tuner(cfg: dict[str, Any]) -> Callable[[float, float], float]:
    """delta k = dk_scale * DK(|sigma| / sigma_scale, delta|sigma| / dsigma_scale): the
    centre average of the fired rules of Table 2 with min AND (eqs. 14-16), in plain Python."""
    g_sets, dg_sets, rules = cfg["g_sets"], cfg["dg_sets"], cfg["rules"]
    centres = [t[1] for t in cfg["dk_sets"]]
    (g_lo, g_hi), (dg_lo, dg_hi) = cfg["g_universe"], cfg["dg_universe"]
    s_scale, ds_scale, dk_scale = cfg["sigma_scale"], cfg["dsigma_scale"], cfg["dk_scale"]
    assert cfg["defuzzifier"] == "center_average"

    def delta_k(abs_sigma: float, delta_abs_sigma: float) -> float:
        gv = min(max(abs_sigma / s_scale, g_lo), g_hi)
        dgv = min(max(delta_abs_sigma / ds_scale, dg_lo), dg_hi)
        mu_dg = [_membership(dgv, t) for t in dg_sets]
        num = den = 0.0
        for i, gt in enumerate(g_sets):
            mg = _membership(gv, gt)
            if mg == 0.0:
                continue
            for j, md in enumerate(mu_dg):
                w = min(mg, md)  # eq. (14)
                if w > 0.0:
                    num += w * centres[rules[i][j]]
                    den += w
        return dk_scale * (num / den if den > 0.0 else 0.0)

    return delta_k


def fuzzylite_tuner(cfg: dict[str, Any]) -> Callable[[float, float], float]:
    """The same tuner built with pyfuzzylite (imported here only; GPL, benchmark-only)."""
    import fuzzylite as fl

    def triangles(sets: list[list[float]], prefix: str) -> list[Any]:
        return [fl.Triangle(f"{prefix}{i}", *t) for i, t in enumerate(sets)]

    g_in = fl.InputVariable(
        name="G",
        minimum=cfg["g_universe"][0],
        maximum=cfg["g_universe"][1],
        lock_range=True,
        terms=triangles(cfg["g_sets"], "g"),
    )
    dg_in = fl.InputVariable(
        name="DG",
        minimum=cfg["dg_universe"][0],
        maximum=cfg["dg_universe"][1],
        lock_range=True,
        terms=triangles(cfg["dg_sets"], "d"),
    )
    dk_out = fl.OutputVariable(
        name="DK",
        minimum=cfg["dk_universe"][0],
        maximum=cfg["dk_universe"][1],
        lock_range=False,
        aggregation=fl.UnboundedSum(),
        defuzzifier=fl.WeightedAverage(),
        default_value=0.0,
        terms=[fl.Constant(f"k{m}", t[1]) for m, t in enumerate(cfg["dk_sets"])],
    )
    rules = [
        fl.Rule.create(f"if G is g{i} and DG is d{j} then DK is k{m}")
        for i, row in enumerate(cfg["rules"])
        for j, m in enumerate(row)
    ]
    engine = fl.Engine(
        name="frsmc_table2",
        input_variables=[g_in, dg_in],
        output_variables=[dk_out],
        rule_blocks=[
            fl.RuleBlock(
                name="table2",
                conjunction=fl.Minimum(),
                implication=fl.AlgebraicProduct(),
                activation=fl.General(),
                rules=rules,
            )
        ],
    )
    s_scale, ds_scale, dk_scale = cfg["sigma_scale"], cfg["dsigma_scale"], cfg["dk_scale"]

    def delta_k(abs_sigma: float, delta_abs_sigma: float) -> float:
        g_in.value = abs_sigma / s_scale
        dg_in.value = delta_abs_sigma / ds_scale
        engine.process()
        return dk_scale * float(np.asarray(dk_out.value).reshape(()))

    return delta_k


def numpy_loop(
    loop: Loop, delta_k: Callable[[float, float], float] | None = None
) -> dict[str, np.ndarray]:
    """The algorithm of sim.rs (``run_n``, continuous law, fuzzy gain) in NumPy/Python.

    Returns ``t``, ``x`` (n, steps + 1), ``u``, ``sigma``, ``k`` at every grid point."""
    if delta_k is None:
        delta_k = python_tuner(loop.tuner)
    h, steps, sps = loop.h, loop.steps, loop.sps
    n = len(loop.b)
    xs = np.empty((n, steps + 1))
    us = np.empty(steps + 1)
    sig = np.empty(steps + 1)
    ks = np.empty(steps + 1)
    x = loop.x0.copy()
    z = 0.0
    yd, _ = loop.reference(0.0)
    k = loop.k0
    abs_prev = 0.0
    hh, h6 = 0.5 * h, h / 6.0
    for step in range(steps + 1):
        if step % sps == 0:
            sigma = loop.sigma(x, z)
            if step > 0:
                k = loop.new_k(k, sigma, abs_prev, delta_k)
            abs_prev = abs(sigma)
        u, y, sigma = loop.law(x, z, yd, k)
        xs[:, step] = x
        us[step] = u
        sig[step] = sigma
        ks[step] = k
        if step == steps:
            break
        # RK4 with the law in every stage (integrator.rs); the times as sim.rs computes them
        d1, e1 = loop.plant(x, u, y, yd)
        t_mid = (step * h + (step + 1) * h) * 0.5
        t_end = (step + 1) * h
        yd_mid, _ = loop.reference(t_mid)
        yd_end, _ = loop.reference(t_end)
        xa, za = x + d1 * hh, z + e1 * hh
        ua, ya, _ = loop.law(xa, za, yd_mid, k)
        d2, e2 = loop.plant(xa, ua, ya, yd_mid)
        xb, zb = x + d2 * hh, z + e2 * hh
        ub, yb, _ = loop.law(xb, zb, yd_mid, k)
        d3, e3 = loop.plant(xb, ub, yb, yd_mid)
        xc, zc = x + d3 * h, z + e3 * h
        uc, yc, _ = loop.law(xc, zc, yd_end, k)
        d4, e4 = loop.plant(xc, uc, yc, yd_end)
        x = x + (d1 + (d2 + d3) * 2.0 + d4) * h6
        z = z + (e1 + (e2 + e3) * 2.0 + e4) * h6
        yd = yd_end
    return {"t": np.arange(steps + 1) * h, "x": xs, "u": us, "sigma": sig, "k": ks}


def _segments(loop: Loop, advance: Callable[[float, float, np.ndarray, float], np.ndarray]):
    """The loop restarted at every tuner sample: ``advance(t0, t1, xz, k)`` integrates the
    closed loop over one sample period with k held; k is updated at each sample (eq. 17)."""
    delta_k = python_tuner(loop.tuner)
    n = len(loop.b)
    samples = loop.steps // loop.sps
    xz = np.concatenate([loop.x0, [0.0]])
    k = loop.k0
    abs_prev = abs(loop.sigma(xz[:n], xz[n]))
    out_x = np.empty((n, samples + 1))
    out_k = np.empty(samples + 1)
    out_x[:, 0] = xz[:n]
    out_k[0] = k
    for m in range(samples):
        t0 = (m * loop.sps) * loop.h
        t1 = ((m + 1) * loop.sps) * loop.h
        xz = advance(t0, t1, xz, k)
        sigma = loop.sigma(xz[:n], xz[n])
        k = loop.new_k(k, sigma, abs_prev, delta_k)
        abs_prev = abs(sigma)
        out_x[:, m + 1] = xz[:n]
        out_k[m + 1] = k
    return {"t": np.arange(samples + 1) * loop.sample_time, "x": out_x, "k": out_k}


def scipy_loop(loop: Loop, method: str = "DOP853", rtol: float = 1e-10, atol: float = 1e-12):
    """``solve_ivp`` on the closed loop, restarted at every tuner sample."""
    from scipy.integrate import solve_ivp

    n = len(loop.b)

    def f(t: float, xz: np.ndarray, k: float) -> np.ndarray:
        dx, dz = loop.rhs(t, xz[:n], xz[n], k)
        return np.append(dx, dz)

    def advance(t0: float, t1: float, xz: np.ndarray, k: float) -> np.ndarray:
        sol = solve_ivp(f, (t0, t1), xz, method=method, rtol=rtol, atol=atol, args=(k,))
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed at t = {t0}: {sol.message}")
        return sol.y[:, -1]

    return _segments(loop, advance)


def control_loop(loop: Loop, method: str = "DOP853", rtol: float = 1e-10, atol: float = 1e-12):
    """python-control: the closed loop as a nonlinear I/O system (states v, r, psi and the
    error integral z), simulated by ``input_output_response`` between tuner samples."""
    import control as ct

    n = len(loop.b)

    def updfcn(t: float, xz: np.ndarray, u: np.ndarray, params: dict[str, float]) -> np.ndarray:
        dx, dz = loop.rhs(t, xz[:n], xz[n], params["k"])
        return np.append(dx, dz)

    sys_cl = ct.nlsys(
        updfcn,
        None,
        inputs=0,
        states=n + 1,
        outputs=n + 1,
        params={"k": loop.k0},
        name="frsmc_closed_loop",
    )

    def advance(t0: float, t1: float, xz: np.ndarray, k: float) -> np.ndarray:
        resp = ct.input_output_response(
            sys_cl,
            T=np.array([t0, t1]),
            X0=xz,
            params={"k": k},
            solve_ivp_method=method,
            solve_ivp_kwargs={"rtol": rtol, "atol": atol},
        )
        return np.asarray(resp.states)[:, -1]

    return _segments(loop, advance)


def max_diff(a: np.ndarray, b: np.ndarray) -> float:
    """max |a - b|."""
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))))


# ------------------------------------------------------------------ timing and the report


def median_time(fn: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    """Median wall time of ``fn()`` over ``repeats`` calls, and the last call's value."""
    secs, _, out = median_times(fn, repeats)
    return secs, out


def median_times(fn: Callable[[], Any], repeats: int) -> tuple[float, float, Any]:
    """Median wall time and median CPU time of this process (all its threads) of ``fn()``
    over ``repeats`` calls, and the last call's value. CPU / wall is the parallelism the run
    actually got: below the worker count when other processes share the cores."""
    walls, cpus = [], []
    out = None
    for _ in range(repeats):
        c0, t0 = time.process_time(), time.perf_counter()
        out = fn()
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    return statistics.median(walls), statistics.median(cpus), out


def _busy_cores(seconds: float) -> float:
    """Cores busy (all processes) over ``seconds``, from /proc/stat (the load average lags)."""

    def sample() -> tuple[int, int]:
        with open("/proc/stat", encoding="utf-8") as fh:
            v = [int(x) for x in fh.readline().split()[1:]]
        return sum(v), v[3] + v[4]  # total, idle + iowait

    t0, i0 = sample()
    time.sleep(seconds)
    t1, i1 = sample()
    cores = os.cpu_count() or 1
    return cores * (1.0 - (i1 - i0) / max(t1 - t0, 1))


def wait_quiet(limit: float, timeout: float) -> float:
    """Wait (up to ``timeout`` s) until the other processes keep fewer than ``limit`` cores
    busy (measured over 5 s windows); returns the last measurement."""
    end = time.monotonic() + timeout
    busy = _busy_cores(5.0)
    while busy >= limit and time.monotonic() < end:
        busy = _busy_cores(5.0)
    return busy


def machine() -> dict[str, str]:
    """nproc, CPU model, load average, versions and the date."""
    model = platform.processor() or "?"
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        nproc = subprocess.run(["nproc"], capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        nproc = str(os.cpu_count())
    versions = {"python": platform.python_version(), "numpy": np.__version__}
    for mod in ("scipy", "control", "fuzzylite"):
        try:
            versions[mod] = __import__(mod).__version__
        except ImportError:
            versions[mod] = "not installed"
    return {
        "date": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "nproc": nproc,
        "cpu": model,
        "load": " ".join(f"{v:.2f}" for v in os.getloadavg()),
        "frsmc": frsmc.__version__,
        **versions,
    }


def compare(
    repeats: int, short: float, fuzzy_short: float
) -> tuple[list[dict[str, Any]], list[str]]:
    """Check every competitor against frsmc, then time it. Returns (rows, failures)."""
    full = steering_scenario(60.0)
    steps_full = round(60.0 / full.dt)
    rows: list[dict[str, Any]] = []
    failures: list[str] = []

    def row(name: str, how: str, seconds: float, steps: int, agree: str) -> None:
        per_step = seconds / steps
        rows.append(
            {
                "name": name,
                "how": how,
                "simulated_s": steps * full.dt,
                "median_s": seconds,
                "ns_per_step": per_step * 1e9,
                "scaled_60s": per_step * steps_full,
                "agreement": agree,
            }
        )

    # frsmc itself (recording every step, as the competitors do)
    t_fr, ref = median_time(lambda: frsmc.simulate(full), max(8 * repeats, 40))
    row("frsmc.simulate", "Rust core, full trajectory", t_fr, steps_full, "reference")
    cfg = to_config(full, trajectory=False)
    t_core, out = median_time(lambda: frsmc._frsmc.simulate(cfg), max(8 * repeats, 40))
    same = out["metrics"] == ref.metrics()
    if not same:
        failures.append("frsmc without a trajectory gives other metrics")
    row(
        "frsmc core, metrics only",
        'as `simulate_batch(record="metrics")`: no trajectory kept',
        t_core,
        steps_full,
        "metrics identical" if same else "metrics differ",
    )

    # numpy: same algorithm -> near-identical numbers
    loop = loop_from_scenario(full)
    out = numpy_loop(loop)
    d = {key: max_diff(out[key], getattr(ref, key)) for key in ("x", "u", "sigma", "k")}
    worst = max(d.values())
    agree = f"max diff {worst:.1e} (x, u, sigma, k at every step)"
    if not worst < 1e-9:
        failures.append(f"numpy loop disagrees with frsmc: {d}")
    t_np, _ = median_time(lambda: numpy_loop(loop), max(1, min(repeats, 3)))
    row("NumPy/Python loop", "same algorithm, RK4 + law every stage", t_np, steps_full, agree)

    # scipy solve_ivp restarted at every sample (full run)
    sp = scipy_loop(loop)
    sps = loop.sps
    dx = max_diff(sp["x"], ref.x[:, ::sps])
    dk = max_diff(sp["k"], ref.k[::sps])
    agree = f"max diff x {dx:.1e}, k {dk:.1e} (every sample)"
    if not (dx < 1e-6 and dk < 1e-5):
        failures.append(f"scipy solve_ivp disagrees with frsmc: x {dx:.3e}, k {dk:.3e}")
    t_sp, _ = median_time(lambda: scipy_loop(loop), max(1, min(repeats, 3)))
    row("scipy solve_ivp", "DOP853 rtol 1e-10, restarted every T", t_sp, steps_full, agree)

    # python-control on a shortened run
    short_s = steering_scenario(short)
    loop_s = loop_from_scenario(short_s)
    steps_s = loop_s.steps
    ref_s = frsmc.simulate(short_s)
    pc = control_loop(loop_s)
    dx = max_diff(pc["x"], ref_s.x[:, ::sps])
    dk = max_diff(pc["k"], ref_s.k[::sps])
    agree = f"max diff x {dx:.1e}, k {dk:.1e} (every sample, {short:g} s)"
    if not (dx < 1e-6 and dk < 1e-5):
        failures.append(f"python-control disagrees with frsmc: x {dx:.3e}, k {dk:.3e}")
    t_pc, _ = median_time(lambda: control_loop(loop_s), max(1, min(repeats, 3)))
    row(
        "python-control input_output_response",
        f"nlsys, DOP853 rtol 1e-10, restarted every T; {short:g} s run, scaled",
        t_pc,
        steps_s,
        agree,
    )

    # the plain-Python loop with pyfuzzylite as the tuner, shortened
    try:
        fz_scn = steering_scenario(fuzzy_short)
        loop_f = loop_from_scenario(fz_scn)
        fz = fuzzylite_tuner(loop_f.tuner)
    except ImportError:
        rows.append({"name": "pyfuzzylite tuner", "how": "not installed", "agreement": "skipped"})
    else:
        ref_f = frsmc.simulate(fz_scn)
        out = numpy_loop(loop_f, fz)
        d = {key: max_diff(out[key], getattr(ref_f, key)) for key in ("x", "u", "sigma", "k")}
        worst = max(d.values())
        agree = f"max diff {worst:.1e} (every step, {fuzzy_short:g} s)"
        if not worst < 1e-9:
            failures.append(f"pyfuzzylite loop disagrees with frsmc: {d}")
        t_fz, _ = median_time(lambda: numpy_loop(loop_f, fz), max(1, min(repeats, 3)))
        row(
            "NumPy/Python loop + pyfuzzylite tuner",
            f"fuzzylite TSK engine every T; {fuzzy_short:g} s run, scaled",
            t_fz,
            loop_f.steps,
            agree,
        )
    for r in rows:
        if "scaled_60s" in r:
            r["ratio"] = r["scaled_60s"] / t_fr
    return rows, failures


def batch(repeats: int, n: int = 1000, t_final: float = 100.0) -> list[dict[str, Any]]:
    """1000 steering runs of 100 s at 1 ms, metrics only, on 1 and 2 workers."""
    rng = np.random.default_rng(2009)
    etas = rng.uniform(1.0, 3.0, n)
    currents = rng.uniform(0.0, 1.0, n)
    t0 = time.perf_counter()
    scenarios = [
        paper_steering(eta=float(e), current=float(c), t_final=t_final)
        for e, c in zip(etas, currents, strict=True)
    ]
    t_build = time.perf_counter() - t0
    rows = []
    reference = None
    for workers in (1, 2):
        busy0 = _busy_cores(3.0)  # other processes' use, this one idle
        secs, cpu, out = median_times(
            lambda w=workers: frsmc.simulate_batch(scenarios, workers=w), repeats
        )
        table = np.vstack([out.metrics[k] for k in out.metrics])
        if reference is None:
            reference = table
        same = bool(np.array_equal(table, reference))
        rows.append(
            {
                "workers": workers,
                "runs": n,
                "median_s": secs,
                "runs_per_s": n / secs,
                "ns_per_step": secs * workers / (n * round(t_final / 1e-3)) * 1e9,
                "failed": out.n_failed,
                "identical_to_1_worker": same,
                "cpu_s": cpu,
                "parallelism": cpu / secs,
                "others_busy_cores": busy0,
            }
        )
    rows[1]["speedup"] = rows[0]["median_s"] / rows[1]["median_s"]
    t0 = time.perf_counter()
    frsmc.monte_carlo(
        paper_steering,
        n=n,
        seed=2009,
        ranges={"eta": (1.0, 3.0), "current": (0.0, 1.0)},
        t_final=t_final,
        workers=2,
    )
    mc = time.perf_counter() - t0
    rows.append({"build_s": t_build, "monte_carlo_2w_s": mc})
    return rows


def markdown(
    info: dict[str, str],
    rows: list[dict[str, Any]],
    brows: list[dict[str, Any]] | None,
    argv: list[str],
) -> str:
    cmd = "python3 benches/compare.py " + " ".join(argv)
    lines = []
    if rows:
        lines += _compare_section(info, rows, cmd)
    if brows:
        lines += _batch_section(info, brows, cmd)
    return "\n".join(lines) + "\n"


def batch_sampled(n_sub: int = 100, k: int = 15, t_final: float = 100.0) -> dict[str, Any]:
    """``k`` rounds of an ``n_sub``-run batch (the first ``n_sub`` scenarios of :func:`batch`),
    1 and 2 workers alternating within each round so both see the same neighbours. On a shared
    machine the best round is the one least disturbed by other processes."""
    rng = np.random.default_rng(2009)
    etas = rng.uniform(1.0, 3.0, n_sub)
    currents = rng.uniform(0.0, 1.0, n_sub)
    scenarios = [
        paper_steering(eta=float(e), current=float(c), t_final=t_final)
        for e, c in zip(etas, currents, strict=True)
    ]
    walls: dict[int, list[float]] = {1: [], 2: []}
    cpus: dict[int, list[float]] = {1: [], 2: []}
    for _ in range(k):
        for w in (1, 2):
            secs, cpu, _ = median_times(lambda w=w: frsmc.simulate_batch(scenarios, workers=w), 1)
            walls[w].append(secs)
            cpus[w].append(cpu)
    best = {w: min(walls[w]) for w in walls}
    return {
        "runs": n_sub,
        "rounds": k,
        "best_s": best,
        "median_s": {w: statistics.median(walls[w]) for w in walls},
        "cpu_at_best_s": {w: cpus[w][walls[w].index(best[w])] for w in walls},
        "best_speedup": best[1] / best[2],
        "paired_speedups": sorted(a / b for a, b in zip(walls[1], walls[2], strict=True)),
        "scaled_1000_2w_s": best[2] * 1000 / n_sub,
    }


def _sampled_section(info: dict[str, str], r: dict[str, Any], cmd: str) -> list[str]:
    b, m, c = r["best_s"], r["median_s"], r["cpu_at_best_s"]
    ps = r["paired_speedups"]
    return [
        "",
        f"Best of {r['rounds']} rounds of {r['runs']}-run batches (same scenarios, 1 and 2 "
        f"workers alternating), `{cmd.strip()}` on {info['date']}:",
        "",
        "| workers | best wall (s) | median wall (s) | CPU at best (s) | CPU / wall at best |",
        "|---|---|---|---|---|",
        f"| 1 | {b[1]:.3f} | {m[1]:.3f} | {c[1]:.3f} | {c[1] / b[1]:.2f} |",
        f"| 2 | {b[2]:.3f} | {m[2]:.3f} | {c[2]:.3f} | {c[2] / b[2]:.2f} |",
        "",
        f"Best-round speed-up {r['best_speedup']:.2f}x; the speed-ups of the rounds (1-worker "
        f"time / 2-worker time of the same round) ranged {ps[0]:.2f}-{ps[-1]:.2f}x, median "
        f"{statistics.median(ps):.2f}x. Scaled to 1000 runs, the best 2-worker round is "
        f"{r['scaled_1000_2w_s']:.1f} s.",
    ]


def _ratio(x: float) -> str:
    return f"{x:,.0f}" if x >= 10 else f"{x:.2f}"


def _compare_section(info: dict[str, str], rows: list[dict[str, Any]], cmd: str) -> list[str]:
    lines = [
        "## frsmc against other tools",
        "",
        f"`{cmd.strip()}` on {info['date']}: {info['nproc']} x {info['cpu']}, load average "
        f"{info['load']} at the start; Python {info['python']}, NumPy {info['numpy']}, SciPy "
        f"{info['scipy']}, python-control {info['control']}, pyfuzzylite {info['fuzzylite']}, "
        f"frsmc {info['frsmc']}.",
        "",
        "The paper's steering scenario (eta = 2, current Vc = 0.5, 60 s at h = 1 ms, fuzzy gain "
        "every T = 10 ms). Each competitor was first checked to compute frsmc's trajectory "
        "(the script exits non-zero otherwise); shortened runs are scaled per step to 60 s.",
        "",
        "| tool | how | median (s) | ns/step | 60 s run (s) | x frsmc | agreement with frsmc |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if "median_s" not in r:
            lines.append(f"| {r['name']} | {r['how']} | | | | | {r['agreement']} |")
            continue
        lines.append(
            f"| {r['name']} | {r['how']} | {r['median_s']:.4g} | {r['ns_per_step']:,.0f} | "
            f"{r['scaled_60s']:.4g} | {_ratio(r['ratio'])} | {r['agreement']} |"
        )
    return [*lines, ""]


def _batch_section(info: dict[str, str], brows: list[dict[str, Any]], cmd: str) -> list[str]:
    b1, b2, extra = brows
    n = b1["runs"]
    lines = [
        "## Batch scaling",
        "",
        f"`{cmd.strip()}` on {info['date']}: {info['nproc']} x {info['cpu']}. {n} steering "
        "runs (eta uniform "
        "in [1, 3], Vc in [0, 1]) of 100 s at 1 ms, `frsmc.simulate_batch(..., "
        'record="metrics")` on pre-built scenarios (median of the repeats).',
        "",
        "| workers | median wall (s) | runs/s | ns/step per worker | CPU (s) | CPU / wall "
        "| cores busy before (others) | failed | same numbers as 1 worker |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in (b1, b2):
        lines.append(
            f"| {r['workers']} | {r['median_s']:.3f} | {r['runs_per_s']:.1f} | "
            f"{r['ns_per_step']:.0f} | {r['cpu_s']:.2f} | {r['parallelism']:.2f} | "
            f"{r['others_busy_cores']:.2f} | {r['failed']} | "
            f"{r['identical_to_1_worker']} |"
        )
    lines += [
        "",
        f"Speed-up 1 -> 2 workers: {b2['speedup']:.2f}x (target >= 1.7x); 2 workers: "
        f"{b2['median_s']:.2f} s (target < 10 s for 1000). Building the {n} scenarios in Python "
        f"(`paper_steering(...)`, which runs the root-locus design each time) took "
        f"{extra['build_s']:.2f} s; `frsmc.monte_carlo` end to end on 2 workers "
        f"(drawing, building, running): {extra['monte_carlo_2w_s']:.2f} s.",
        "",
        "CPU / wall below the worker count means the cores were shared with other processes "
        f"during the run. The 2-worker batch used {b2['cpu_s']:.1f} CPU-seconds: on two free "
        f"cores that would be about {b2['cpu_s'] / 2:.1f} s of wall time (derived from the CPU "
        "time, not measured).",
    ]
    if "busy_before_batch" in info:
        lines += [
            "",
            f"Other processes kept {info['busy_before_batch']} cores busy when the batch "
            f"measurement started (it waited up to {info['waited_up_to']} s for them to fall "
            "below 0.2).",
        ]
    return lines


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--repeats", type=int, default=5, help="timing repeats (median reported)")
    p.add_argument("--short", type=float, default=2.0, help="python-control run length (s)")
    p.add_argument("--fuzzy-short", type=float, default=10.0, help="pyfuzzylite run length (s)")
    p.add_argument("--skip-batch", action="store_true", help="no batch-scaling measurement")
    p.add_argument("--batch-repeats", type=int, default=3)
    p.add_argument("--batch-runs", type=int, default=1000)
    p.add_argument("--only-batch", action="store_true", help="skip the tool comparison")
    p.add_argument(
        "--sampled-rounds",
        type=int,
        default=0,
        metavar="K",
        help="also K alternating rounds of 100-run batches on 1 and 2 workers (best reported)",
    )
    p.add_argument(
        "--wait-quiet",
        type=float,
        default=0.0,
        metavar="S",
        help="before the batch, wait up to S s until other processes use < 0.2 cores",
    )
    p.add_argument("--json", help="also write the numbers here")
    args = p.parse_args(argv)

    info = machine()
    rows, failures = [], []
    if not args.only_batch:
        rows, failures = compare(args.repeats, args.short, args.fuzzy_short)
    if failures:
        for f in failures:
            print(f"DISAGREEMENT: {f}", file=sys.stderr)
        return 1
    brows = None
    if not args.skip_batch:
        if args.wait_quiet:
            busy = wait_quiet(0.2, args.wait_quiet)
            info["busy_before_batch"] = f"{busy:.2f}"
            info["waited_up_to"] = f"{args.wait_quiet:g}"
        brows = batch(args.batch_repeats, n=args.batch_runs)
    sampled = batch_sampled(k=args.sampled_rounds) if args.sampled_rounds else None
    text = markdown(info, rows, brows, argv)
    if sampled:
        text += (
            "\n".join(
                _sampled_section(info, sampled, "python3 benches/compare.py " + " ".join(argv))
            )
            + "\n"
        )
    print(text)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(
                {"machine": info, "compare": rows, "batch": brows, "sampled": sampled},
                fh,
                indent=2,
            )
    if brows and not all(r.get("identical_to_1_worker", True) for r in brows):
        print("DISAGREEMENT: the batch numbers depend on the worker count", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
