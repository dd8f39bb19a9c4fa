"""The paper's claims (``docs/paper.md``, "Claims") as checks over simulation results, and
the design table (paper vs computed, ``docs/paper.md``, "The design of section IV").

Each claim is a :class:`Claim` with the paper's words, the criterion used to decide it (the
paper states its claims in words; the numbers of each criterion are ours and are printed
with it), what was measured and whether it passed. A claim that fails is reported as
failed, never dropped.

Typical use::

    runs = run_paper()            # the ~17 runs the claims need (a few seconds)
    claims = check_claims(runs)   # list of Claim
    table = design_table()        # paper vs computed Steps 1-6
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._json import json_value
from ..design import RootLocusSteps, SurfaceDesign
from ..result import SimulationResult
from ..scenario import Scenario
from ..simulate import simulate
from .scenarios import paper_diving, paper_steering

__all__ = [
    "Claim",
    "PaperRuns",
    "ETAS",
    "paper_tasks",
    "run_paper",
    "run_tasks",
    "check_claims",
    "steering_claims",
    "diving_claims",
    "design_claims",
    "design_table",
    "chatter_amplitude",
    "PAPER_DESIGN",
]

#: Speed ratios of the paper's figures.
ETAS = (1.0, 2.0, 3.0)
#: da11 values of the robustness check (|da11| <= 0.1, section II).
DA11 = (-0.1, 0.1)


@dataclass(frozen=True)
class Claim:
    """One claim of the paper, checked.

    Attributes
    ----------
    name : str
        Short identifier (``"diving.pitch_high_speed"``).
    paper : str
        What the paper says (quoted or closely paraphrased, with the figure).
    criterion : str
        How it was decided (our numbers).
    measured : object
        What was measured (JSON-ready: numbers, lists, dicts of numbers).
    passed : bool
        Whether the criterion holds.
    """

    name: str
    paper: str
    criterion: str
    measured: Any
    passed: bool

    def to_dict(self) -> dict[str, Any]:
        """``{"name", "paper", "measured", "passed", "criterion"}`` (JSON-ready)."""
        return {
            "name": self.name,
            "paper": self.paper,
            "measured": _plain(self.measured),
            "passed": bool(self.passed),
            "criterion": self.criterion,
        }


@dataclass
class PaperRuns:
    """The results the claims are checked on, keyed by the varied parameter.

    Attributes
    ----------
    steering : dict of float to SimulationResult
        Steering with the current, by eta (Figs. 6-9).
    diving : dict of float to SimulationResult
        Diving with the bounded disturbance d(t), by eta (Figs. 10-14).
    diving_undisturbed : dict of float to SimulationResult
        Diving without d(t), by eta.
    diving_da11 : dict of float to SimulationResult
        Diving at eta = 2 with d(t), by da11.
    diving_sign : dict of float to SimulationResult
        Diving with the ideal sgn (no boundary layer), by eta.
    extra : dict of str to SimulationResult
        Any further runs (the comparison of :mod:`frsmc.paper.reproduce`).
    """

    steering: dict[float, SimulationResult] = field(default_factory=dict)
    diving: dict[float, SimulationResult] = field(default_factory=dict)
    diving_undisturbed: dict[float, SimulationResult] = field(default_factory=dict)
    diving_da11: dict[float, SimulationResult] = field(default_factory=dict)
    diving_sign: dict[float, SimulationResult] = field(default_factory=dict)
    extra: dict[str, SimulationResult] = field(default_factory=dict)


Task = tuple[str, Any, str, Scenario]


def paper_tasks(etas: Sequence[float] = ETAS) -> list[Task]:
    """The runs the claims need, as ``(group, key, label, scenario)``.

    ``group`` is a :class:`PaperRuns` attribute and ``key`` the entry in it.

    Parameters
    ----------
    etas : sequence of float
        Speed ratios (the paper's 1, 2, 3).

    Returns
    -------
    list of tuple
    """
    tasks: list[Task] = []
    for eta in etas:
        tasks.append(("steering", eta, f"steering eta={eta:g}", paper_steering(eta=eta)))
    for eta in etas:
        tasks.append(("diving", eta, f"diving eta={eta:g}", paper_diving(eta=eta)))
    for eta in etas:
        sc = paper_diving(eta=eta, disturbance=None, name=f"diving eta={eta:g}, no d(t)")
        tasks.append(("diving_undisturbed", eta, sc.name, sc))
    for da11 in DA11:
        sc = paper_diving(eta=2.0, da11=da11, name=f"diving eta=2, da11={da11:+g}")
        tasks.append(("diving_da11", da11, sc.name, sc))
    for eta in etas:
        sc = paper_diving(eta=eta, boundary_layer=None, name=f"diving eta={eta:g}, sgn")
        tasks.append(("diving_sign", eta, sc.name, sc))
    return tasks


def _identity(iterable: Iterable[Any], **_: Any) -> Iterable[Any]:
    return iterable


def run_tasks(
    tasks: Sequence[Task],
    *,
    runs: PaperRuns | None = None,
    progress: Callable[..., Iterable[Any]] | None = None,
) -> PaperRuns:
    """Run ``(group, key, label, scenario)`` tasks into a :class:`PaperRuns`.

    Parameters
    ----------
    tasks : sequence of tuple
        As :func:`paper_tasks` makes them.
    runs : PaperRuns, optional
        Add to these (a new one when omitted).
    progress : callable, optional
        ``progress(iterable, total=..., desc=...)`` wrapping the task list (``tqdm.tqdm``
        has this signature); called once.

    Returns
    -------
    PaperRuns
    """
    runs = runs if runs is not None else PaperRuns()
    wrap = progress or _identity
    for group, key, _label, scenario in wrap(tasks, total=len(tasks), desc="simulating"):
        getattr(runs, group)[key] = simulate(scenario)
    return runs


def run_paper(
    *, etas: Sequence[float] = ETAS, progress: Callable[..., Iterable[Any]] | None = None
) -> PaperRuns:
    """Run every scenario the claims need (:func:`paper_tasks`).

    Parameters
    ----------
    etas : sequence of float
        Speed ratios (the paper's 1, 2, 3).
    progress : callable, optional
        See :func:`run_tasks`.
    """
    return run_tasks(paper_tasks(etas), progress=progress)


# ---------------------------------------------------------------- measures


def chatter_amplitude(t: Any, u: Any, window: float = 0.1) -> float:
    """How much ``u`` chatters: the 95th percentile of ``|u - its moving average|``.

    The moving average is centred, over ``window`` seconds. A smooth control gives a value
    near 0 whatever its size; a sign-switching one about its switching amplitude. The 95th
    percentile ignores the few samples next to genuine steps (a disturbance switching on).

    Parameters
    ----------
    t, u : array_like (N,)
        Times (uniform) and the control signal.
    window : float
        Averaging window (s).

    Returns
    -------
    float
        In the units of ``u``.
    """
    t = np.asarray(t, dtype=float)
    u = np.asarray(u, dtype=float)
    if t.size < 3:
        return 0.0
    dt = float(t[1] - t[0])
    n = max(1, int(round(window / dt))) | 1  # odd, so the average is centred
    pad = n // 2
    padded = np.pad(u, pad, mode="edge")
    avg = np.convolve(padded, np.ones(n) / n, mode="valid")
    return float(np.percentile(np.abs(u - avg), 95))


def _at(result: SimulationResult, t: float, values: np.ndarray) -> float:
    i = int(np.clip(np.searchsorted(result.t, t), 0, len(result) - 1))
    return float(values[i])


def _by_eta(values: Mapping[float, Any]) -> dict[str, Any]:
    return {f"eta={k:g}": v for k, v in values.items()}


def _strictly(values: Sequence[float], increasing: bool) -> bool:
    pairs = zip(values[:-1], values[1:], strict=True)
    return all((b > a) if increasing else (b < a) for a, b in pairs)


# ---------------------------------------------------------------- steering


def steering_claims(results: Mapping[float, SimulationResult]) -> list[Claim]:
    """Claims about Figs. 6-9 (steering with the current), checked on runs by eta.

    Parameters
    ----------
    results : mapping of float to SimulationResult
        Steering runs of eq. (1) tracking eq. (19), keyed by eta (ascending eta is taken as
        ascending speed).
    """
    etas = sorted(results)
    out: list[Claim] = []
    travel = math.pi / 2

    at35 = {e: _at(results[e], 35.0, results[e].y) for e in etas}
    tol = 0.02 * travel
    out.append(
        Claim(
            "steering.turn_in_35s",
            "Fig. 6: 'It takes only 35 seconds to turn the heading angle psi from 0 to "
            "1.57 rad', at every speed and under the ocean current",
            f"|psi(35 s) - pi/2| <= 2 % of the travel ({tol:.4f} rad) for every eta",
            _by_eta({e: {"psi_35s": v, "error": v - travel} for e, v in at35.items()}),
            all(abs(v - travel) <= tol for v in at35.values()),
        )
    )
    over = {e: results[e].metrics()["overshoot"] for e in etas}
    out.append(
        Claim(
            "steering.no_overshoot",
            "Fig. 6: '... without any output overshoot'",
            "overshoot of psi beyond pi/2 <= 1e-3 rad for every eta",
            _by_eta(over),
            all(v <= 1e-3 for v in over.values()),
        )
    )
    final = {e: abs(results[e].metrics()["final_error"]) for e in etas}
    out.append(
        Claim(
            "steering.steady_state_error",
            "Fig. 6: 'the steady-state error is near zero'",
            "|psi - psi_d| at the end of the run <= 1e-4 rad for every eta",
            _by_eta(final),
            all(v <= 1e-4 for v in final.values()),
        )
    )
    settle: dict[float, dict[str, float]] = {}
    ok = True
    for e in etas:
        r = results[e]
        tail = r.t >= r.t[-1] - 10.0
        entry = {}
        for name, row in (("v", 0), ("r", 1)):
            peak = float(np.max(np.abs(r.x[row])))
            late = float(np.max(np.abs(r.x[row][tail])))
            entry[f"{name}_peak"] = peak
            entry[f"{name}_last_10s"] = late
            ok = ok and late <= max(0.01 * peak, 1e-9)
        settle[e] = entry
    out.append(
        Claim(
            "steering.v_r_settle",
            "Figs. 7-8: 'the sway velocity and the yaw angular velocity are asymptotically "
            "stable no matter when the underwater vehicle is running at low or high speed'",
            "max |v| and max |r| over the last 10 s <= 1 % of their peaks, for every eta",
            _by_eta(settle),
            ok,
        )
    )
    rudder = [results[e].metrics()["max_abs_u"] for e in etas]
    out.append(
        Claim(
            "steering.more_rudder_at_speed",
            "Fig. 9: 'more control effort is needed for the underwater vehicle traveling at "
            "high speed'",
            "peak |delta_r| strictly increases with eta",
            _by_eta(dict(zip(etas, rudder, strict=True))),
            _strictly(rudder, increasing=True),
        )
    )
    return out


# ---------------------------------------------------------------- diving


def _disturbance_start(result: SimulationResult) -> float:
    starts = []
    for d in result.scenario.disturbances:
        prof = getattr(d, "profile", None)
        if prof is not None and hasattr(prof, "start"):
            starts.append(float(prof.start))
    return min(starts) if starts else float(result.t[-1])


def diving_claims(runs: PaperRuns) -> list[Claim]:
    """Claims about Figs. 10-14 (diving), checked on :class:`PaperRuns`.

    Parameters
    ----------
    runs : PaperRuns
        Needs ``diving`` by eta; ``diving_undisturbed``, ``diving_da11`` and ``diving_sign``
        for the disturbance, robustness and chattering claims (skipped when empty).
    """
    res = runs.diving
    etas = sorted(res)
    out: list[Claim] = []
    depth = 10.6

    final = {e: float(res[e].y[-1]) for e in etas}
    over = {e: res[e].metrics()["overshoot"] for e in etas}
    out.append(
        Claim(
            "diving.depth_10_6m",
            "Fig. 10: 'the underwater vehicle diving 10.6 m ... dive smoothly'",
            "final depth within 0.01 m of 10.6 m and overshoot <= 1 % of the travel "
            "(0.106 m), for every eta",
            _by_eta({e: {"final_z": final[e], "overshoot": over[e]} for e in etas}),
            all(abs(final[e] - depth) <= 0.01 and over[e] <= 0.106 for e in etas),
        )
    )
    pitch = {e: float(np.max(np.abs(res[e].x[1]))) for e in etas}
    for eta, bound, tag, speed in (
        (max(etas), 0.035, "high", "a high"),
        (min(etas), 0.105, "low", "a low"),
    ):
        limit = bound * 1.05
        out.append(
            Claim(
                f"diving.pitch_{tag}_speed",
                f"Fig. 11: 'the underwater vehicle is tilted no more than {bound} rad' at "
                f"{speed} speed (eta = {eta:g})",
                f"peak |theta| at eta = {eta:g} <= {bound} rad + 5 % ({limit:.4g} rad): the "
                "paper's number is read off its figure ('no more than about')",
                {"peak_theta": pitch[eta], "paper": bound, "excess": pitch[eta] / bound - 1.0},
                pitch[eta] <= limit,
            )
        )
    q_tail = {}
    for e in etas:
        r = res[e]
        tail = r.t >= r.t[-1] - 20.0
        q_tail[e] = {
            "q_peak": float(np.max(np.abs(r.x[0]))),
            "q_last_20s": float(np.max(np.abs(r.x[0][tail]))),
        }
    out.append(
        Claim(
            "diving.q_vanishes",
            "Fig. 12: 'the pitch angular velocity ... tends to vanish after the diving task "
            "is completed'",
            "max |q| over the last 20 s <= 1e-4 rad/s (and <= 1 % of its peak), for every eta",
            _by_eta(q_tail),
            all(v["q_last_20s"] <= min(1e-4, 0.01 * v["q_peak"]) for v in q_tail.values()),
        )
    )
    stern = []
    for e in etas:
        r = res[e]
        before = r.t < _disturbance_start(r)
        stern.append(float(np.max(np.abs(r.u[before]))))
    out.append(
        Claim(
            "diving.less_stern_plane_at_speed",
            "Fig. 13: 'The control input, stern plane deflection, needs less effort when "
            "traveling at a high speed'",
            "peak |delta_s| during the dive (before d(t) starts) strictly decreases with eta",
            _by_eta(dict(zip(etas, stern, strict=True))),
            _strictly(stern, increasing=False),
        )
    )
    if runs.diving_undisturbed:
        diffs = {}
        ok = True
        for e in etas:
            if e not in runs.diving_undisturbed:
                continue
            a, b = res[e], runs.diving_undisturbed[e]
            dz = float(np.max(np.abs(a.y - b.y)))
            dth = float(np.max(np.abs(a.x[1] - b.x[1])))
            diffs[e] = {"max_depth_change": dz, "max_pitch_change": dth}
            ok = ok and dz <= 0.01 and dth <= 0.002
        out.append(
            Claim(
                "diving.disturbance_rejection",
                "Fig. 14: 'The heave position performance and the pitch angle are robust "
                "against the external disturbance'",
                "with vs without d(t): max |z change| <= 0.01 m and max |theta change| "
                "<= 0.002 rad, for every eta",
                _by_eta(diffs),
                ok,
            )
        )
    if len(runs.diving_da11) >= 2:
        keys = sorted(runs.diving_da11)
        lo, hi = runs.diving_da11[keys[0]], runs.diving_da11[keys[-1]]
        dz = float(np.max(np.abs(lo.y - hi.y)))
        dth = float(np.max(np.abs(lo.x[1] - hi.x[1])))
        out.append(
            Claim(
                "diving.da11_robustness",
                "Section II and Fig. 10: the uncertain |da11| <= 0.1 of eq. (2); 'the FRSMC "
                "controller allows the underwater vehicle to dive smoothly and possess strong "
                "stability and robustness' (da11 enters along b, so a sliding mode is "
                "invariant to it: docs/paper.md, 'Matched and unmatched uncertainty')",
                f"da11 = {keys[0]:+g} vs {keys[-1]:+g} at eta = 2: max |z change| <= 1e-3 m "
                "and max |theta change| <= 1e-3 rad",
                {"max_depth_change": dz, "max_pitch_change": dth},
                dz <= 1e-3 and dth <= 1e-3,
            )
        )
    chatter = {}
    ok = True
    for e in etas:
        r = res[e]
        c = chatter_amplitude(r.t, r.u)
        peak = float(np.max(np.abs(r.u)))
        entry = {"chatter_amplitude": c, "peak_delta_s": peak}
        if e in runs.diving_sign:
            s = runs.diving_sign[e]
            entry["chatter_amplitude_sgn"] = chatter_amplitude(s.t, s.u)
            entry["total_variation_sgn"] = s.metrics()["total_variation"]
        entry["total_variation"] = r.metrics()["total_variation"]
        chatter[e] = entry
        ok = ok and c <= 0.01 * peak
    out.append(
        Claim(
            "diving.no_chattering",
            "Section IV.2: 'applying the boundary layer technique, the system chattering "
            "problem is greatly eliminated'",
            "chatter amplitude of delta_s (95th percentile of |delta_s - its 0.1 s moving "
            "average|) <= 1 % of peak |delta_s|, for every eta; the ideal sgn law's amplitude "
            "is given for comparison",
            _by_eta(chatter),
            ok,
        )
    )
    return out


# ---------------------------------------------------------------- design table

#: The paper's design values (section IV): quantity -> value (complex pairs as complex).
PAPER_DESIGN: dict[str, dict[str, Any]] = {
    "steering": {
        "G_p numerator": [-0.15, -0.15 * 0.62],
        "G_p denominator": [1.0, 1.62, 0.6632, 0.0],
        "cancelled zero (Step 1)": [-0.62],
        "dominant poles (Step 2)": [complex(-6.65, 2.18), complex(-6.65, -2.18)],
        "p1 (Step 3)": 13.3,
        "k (Step 4)": 48.9,
        "k_hat (Step 4)": -326.0,
        "p_bar (Step 5)": [8.25, 13.9, 1.0],
        "g (Step 5)": [0.0, -6.66, -88.7],
        "lambda (Step 6)": -326.0,
        "u_o gains on x (eq. 22)": [-0.66, 81.5, 0.0],
        "u_o gain on y - y_d (eq. 22)": 326.0,
    },
    "diving": {
        "G_p numerator": [-0.12824],
        "G_p denominator": [1.0, 0.7, 0.3, 0.0],
        "dominant poles (Step 2)": [complex(-0.45, 0.217), complex(-0.45, -0.217)],
        "far pole p2 (Step 2)": 4.5,
        "p1 (Step 3)": 0.96,
        "k (Step 4)": 1.14,
        "k_hat (Step 4)": -8.89,
        "p_bar (Step 5)": [4.32, 5.46, 1.0],
        "g (Step 5)": [28.6, 156.0, -34.0],
        "lambda (Step 6)": -8.89,
        "u_o gains on x (eq. 26)": [-136.0, -116.0, 0.0],
        "u_o gain on y - y_d (eq. 26)": 8.89,
    },
}

#: Agreement tolerance of the design table: the paper rounds to 2-3 significant figures, and
#: its diving p1 = 0.96 (computed 0.9694) propagates about 1 % into p_bar.
DESIGN_RTOL = 0.015
DESIGN_ATOL = 0.005


#: How each quantity of :data:`PAPER_DESIGN` is read off a design: its typed fields.
_QUANTITIES: dict[str, Callable[[SurfaceDesign, RootLocusSteps], Any]] = {
    "G_p numerator": lambda d, s: np.asarray(d.z_poly),
    "G_p denominator": lambda d, s: np.real(np.poly(d.A)),
    "cancelled zero (Step 1)": lambda d, s: np.asarray(d.zeros),
    "dominant poles (Step 2)": lambda d, s: s.dominant_poles,
    "far pole p2 (Step 2)": lambda d, s: float(s.far_poles[0]),
    "p1 (Step 3)": lambda d, s: s.p1,
    "k (Step 4)": lambda d, s: s.k,
    "k_hat (Step 4)": lambda d, s: s.k_hat,
    "p_bar (Step 5)": lambda d, s: s.p_bar,
    "g (Step 5)": lambda d, s: np.asarray(d.g),
    "lambda (Step 6)": lambda d, s: float(d.lam),
    "u_o gains on x (eq. 22)": lambda d, s: np.asarray(d.u_gains),
    "u_o gain on y - y_d (eq. 22)": lambda d, s: float(d.u_error_gain),
    "u_o gains on x (eq. 26)": lambda d, s: np.asarray(d.u_gains),
    "u_o gain on y - y_d (eq. 26)": lambda d, s: float(d.u_error_gain),
}


def _computed(design: SurfaceDesign, quantity: str) -> Any:
    if not isinstance(design.steps, RootLocusSteps):
        raise TypeError(f"the design table needs a root-locus design, got {design.method!r}")
    return _QUANTITIES[quantity](design, design.steps)


def _agrees(paper: Any, computed: Any) -> tuple[bool, float]:
    p = np.atleast_1d(np.asarray(paper, dtype=complex))
    c = np.atleast_1d(np.asarray(computed, dtype=complex))
    if p.shape != c.shape:
        return False, math.inf
    worst = 0.0
    ok = True
    for part in (np.real, np.imag):
        pp, cc = part(p), part(c)
        diff = np.abs(cc - pp)
        ok = ok and bool(np.all(diff <= DESIGN_RTOL * np.abs(pp) + DESIGN_ATOL))
        rel = np.where(np.abs(pp) > 0, diff / np.where(np.abs(pp) > 0, np.abs(pp), 1.0), 0.0)
        worst = max(worst, float(np.max(rel, initial=0.0)))
    return ok, worst


def design_table(steering_design: Any = None, diving_design: Any = None) -> dict[str, Any]:
    """Paper vs computed values of Steps 1-6 for both designs (``docs/paper.md``).

    Parameters
    ----------
    steering_design, diving_design : SurfaceDesign, optional
        Defaults: the designs of :func:`frsmc.paper.paper_steering` and
        :func:`frsmc.paper.paper_diving`.

    Returns
    -------
    dict
        ``{"steering": {"spec", "rows"}, "diving": {...}, "tolerance": str}``; each row is
        ``{"quantity", "paper", "computed", "max_rel_diff", "agrees"}`` (JSON-ready).
    """
    designs = {
        "steering": steering_design or paper_steering().design,
        "diving": diving_design or paper_diving().design,
    }
    specs = {
        "steering": "zeta = 0.95, wn = 7 (eta = 2)",
        "diving": "zeta = 0.9, wn = 0.5 (eta = 2)",
    }
    out: dict[str, Any] = {
        "tolerance": f"|computed - paper| <= {DESIGN_RTOL:g} |paper| + {DESIGN_ATOL:g} "
        "(the paper rounds to 2-3 significant figures)",
    }
    for key, design in designs.items():
        rows = []
        for quantity, paper in PAPER_DESIGN[key].items():
            computed = _computed(design, quantity)
            ok, worst = _agrees(paper, computed)
            rows.append(
                {
                    "quantity": quantity,
                    "paper": _plain(paper),
                    "computed": _plain(computed),
                    "max_rel_diff": worst,
                    "agrees": ok,
                }
            )
        out[key] = {"spec": specs[key], "rows": rows}
    return out


def design_claims(table: Mapping[str, Any] | None = None) -> list[Claim]:
    """One claim per design: every computed Step 1-6 value agrees with the paper's.

    Parameters
    ----------
    table : mapping, optional
        From :func:`design_table` (computed when omitted).
    """
    table = table if table is not None else design_table()
    out = []
    for key, eq in (("steering", "eqs. (20)-(22)"), ("diving", "eqs. (24)-(26)")):
        rows = table[key]["rows"]
        bad = [r["quantity"] for r in rows if not r["agrees"]]
        worst = max(r["max_rel_diff"] for r in rows)
        out.append(
            Claim(
                f"design.{key}_steps_1_6",
                f"Section IV: the {key} design of Steps 1-6, {eq} ({table[key]['spec']})",
                f"every quantity of the design table within {table['tolerance']}",
                {"max_rel_diff": worst, "disagreeing": bad, "quantities": len(rows)},
                not bad,
            )
        )
    return out


def check_claims(runs: PaperRuns, *, with_design: bool = True) -> list[Claim]:
    """All claims: design (optional), steering, diving.

    Parameters
    ----------
    runs : PaperRuns
        From :func:`run_paper`.
    with_design : bool
        Include the two design-table claims.

    Returns
    -------
    list of Claim
    """
    claims: list[Claim] = design_claims() if with_design else []
    if runs.steering:
        claims += steering_claims(runs.steering)
    if runs.diving:
        claims += diving_claims(runs)
    return claims


# ---------------------------------------------------------------- JSON


def _plain(v: Any) -> Any:
    return json_value(v, real_if_real=True)
