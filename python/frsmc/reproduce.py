"""``frsmc reproduce``: the paper's Figures 6-14, the root loci of both designs, a comparison
the paper argues but does not draw, and the acceptance report (``report.json``,
``report.md``) with every claim of paper-notes section 6 checked.

Figures are drawn on :class:`matplotlib.figure.Figure` objects directly (no pyplot, no
global state, no display needed).
"""

from __future__ import annotations

import json
import math
import platform
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import __version__
from .claims import (
    ETAS,
    Claim,
    PaperRuns,
    chattering_index,
    check_claims,
    design_table,
    paper_tasks,
    run_tasks,
)
from .design import classic_surface
from .errors import ConfigError
from .plot import (
    decimate,
    plot_bars,
    plot_family,
    plot_profile,
    plot_root_locus,
    signal_values,
)
from .scenarios import paper_diving, paper_steering

__all__ = ["reproduce", "comparison_tasks", "FIGURES", "COMPARISON_ETA", "SIGN_GAIN"]

#: Figure stems written by :func:`reproduce`, in order.
FIGURES = (
    "fig06_steering_heading",
    "fig07_steering_sway_velocity",
    "fig08_steering_yaw_rate",
    "fig09_steering_rudder",
    "fig10_diving_depth",
    "fig11_diving_pitch",
    "fig12_diving_pitch_rate",
    "fig13_diving_stern_plane",
    "fig14_diving_disturbance",
    "root_locus_steering",
    "root_locus_diving",
    "comparison_steering",
)

#: Speed ratio of the comparison (the largest model error, eta = 3 against the nominal 2).
COMPARISON_ETA = 3.0
#: The fixed switching gain of the sign-switching SMC in the comparison. With the integral
#: surface g = [0, -6.67, -88.7], |g^T (dA x + w)| stays below about 0.9 over eta in [1, 3]
#: and Vc = 0.5 along the paper's turn, so k = 1 dominates it (eq. 13's condition).
SIGN_GAIN = 1.0

_ETA_STYLES = (
    {"color": "tab:blue"},
    {"color": "tab:orange", "linestyle": "--"},
    {"color": "tab:green", "linestyle": "-."},
)
_CONTROLLERS = ("FRSMC", "classic surface (eq. 4)", "fixed-gain sgn SMC")
_CONTROLLER_COLORS = ("tab:blue", "tab:red", "tab:gray")


def _identity(iterable: Iterable[Any], **_: Any) -> Iterable[Any]:
    return iterable


# ---------------------------------------------------------------- runs


def comparison_tasks(eta: float = COMPARISON_ETA) -> list[tuple[str, Any, str, Any]]:
    """The comparison runs (steering, with and without the current), as claims tasks.

    FRSMC is the paper's controller. The classic surface ``sigma = g^T x`` of eq. (4) places
    the dominant pair (its third pole is at the origin) and keeps the same fuzzy tuner,
    boundary layer and gain clamp. The fixed-gain SMC keeps FRSMC's integral surface with
    ``k = SIGN_GAIN`` and the ideal ``sgn`` (no boundary layer).
    """
    tasks = []
    for current, tag in ((0.5, ""), (0.0, ", no current")):
        base = paper_steering(eta=eta, current=current)
        dominant = [p for p in base.design.poles if abs(p.imag) > 0]
        classic = classic_surface(base.plant.A_nominal, base.plant.b, poles=dominant)
        variants = (
            base,
            base.replace(design=classic),
            base.replace(gain=SIGN_GAIN, boundary_layer=None),
        )
        for name, sc in zip(_CONTROLLERS, variants, strict=True):
            label = f"{name}{tag}"
            tasks.append(("extra", label, f"comparison: {label}", sc.replace(name=label)))
    return tasks


# ---------------------------------------------------------------- figure helpers


def _figure(rows: int = 1, cols: int = 1, *, height: float = 4.2, width: float = 8.0) -> Any:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    return fig, axes


def _eta_labels(results: Mapping[float, Any], what: str = "") -> list[str]:
    return [f"eta = {e:g}{what}" for e in sorted(results)]


def _family(results: Mapping[float, Any]) -> list[Any]:
    return [results[e] for e in sorted(results)]


def _fig_family(
    results: Mapping[float, Any], signal: str, title: str, *, reference: bool = False
) -> Any:
    fig, axes = _figure()
    plot_family(
        _family(results),
        signal,
        axes[0, 0],
        labels=_eta_labels(results),
        reference=reference,
        title=title,
        styles=_ETA_STYLES,
    )
    return fig


def _steering_title(fig_no: int, what: str) -> str:
    return f"Fig. {fig_no}: {what} in steering (eta = 1, 2, 3; current Vc = 0.5)"


def _diving_title(fig_no: int, what: str) -> str:
    return f"Fig. {fig_no}: {what} in diving (eta = 1, 2, 3; d(t) on 100-120 s)"


def _fig06(runs: PaperRuns) -> Any:
    fig, axes = _figure(2, 1, height=3.6)
    res = runs.steering
    plot_family(
        _family(res),
        "psi",
        axes[0, 0],
        labels=_eta_labels(res),
        reference=True,
        title=_steering_title(6, "heading angle psi"),
        styles=_ETA_STYLES,
    )
    plot_family(
        _family(res),
        "error",
        axes[1, 0],
        labels=_eta_labels(res),
        title="tracking error psi - psi_d (the curves above are indistinguishable)",
        styles=_ETA_STYLES,
    )
    return fig


def _fig10(runs: PaperRuns) -> Any:
    fig, axes = _figure(2, 1, height=3.6)
    res = runs.diving
    plot_family(
        _family(res),
        "z",
        axes[0, 0],
        labels=_eta_labels(res),
        reference=True,
        title=_diving_title(10, "heave position (depth) z"),
        styles=_ETA_STYLES,
    )
    axes[0, 0].invert_yaxis()
    axes[0, 0].set_ylabel("z (m), positive down")
    plot_family(
        _family(res),
        "error",
        axes[1, 0],
        labels=_eta_labels(res),
        title="depth tracking error z - z_d",
        styles=_ETA_STYLES,
    )
    return fig


def _fig11(runs: PaperRuns) -> Any:
    fig, axes = _figure()
    ax = axes[0, 0]
    res = runs.diving
    plot_family(
        _family(res),
        "theta",
        ax,
        labels=_eta_labels(res),
        title=_diving_title(11, "pitch angle theta"),
        styles=_ETA_STYLES,
    )
    for bound, eta, color in ((0.035, 3, "tab:green"), (0.105, 1, "tab:blue")):
        ax.axhline(-bound, color=color, linewidth=0.8, linestyle=":")
        ax.axhline(bound, color=color, linewidth=0.8, linestyle=":")
        ax.annotate(
            f"paper: |theta| <= {bound} rad (eta = {eta})",
            (ax.get_xlim()[1], -bound),
            ha="right",
            va="bottom",
            fontsize="small",
            color=color,
        )
    ax.legend()
    return fig


def _fig14(runs: PaperRuns) -> Any:
    fig, axes = _figure(4, 1, height=2.6)
    res = runs.diving
    first = res[sorted(res)[0]]
    profile = next(d.profile for d in first.scenario.disturbances if hasattr(d, "profile"))
    ax = axes[0, 0]
    plot_profile(profile, first.t, ax, label="d(t)", color="black")
    ax.set_title("Fig. 14: the bounded external disturbance d(t) (entering as [0.05, 0, 0] d)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    etas = sorted(res)
    ax = axes[1, 0]
    for e, st in zip(etas, _ETA_STYLES, strict=False):
        ax.plot(*decimate(res[e].t, res[e].u), label=f"eta = {e:g}, with d(t)", **st)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("delta_s (rad)")
    ax.set_title("stern plane delta_s: the disturbance-rejection effort")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    for ax, signal, unit, name in (
        (axes[2, 0], "z", "m", "depth change z(with d) - z(without d)"),
        (axes[3, 0], "theta", "rad", "pitch change theta(with d) - theta(without d)"),
    ):
        for e, st in zip(etas, _ETA_STYLES, strict=False):
            if e not in runs.diving_undisturbed:
                continue
            diff = signal_values(res[e], signal) - signal_values(runs.diving_undisturbed[e], signal)
            ax.plot(*decimate(res[e].t, diff), label=f"eta = {e:g}", **st)
        ax.set_xlabel("time t (s)")
        ax.set_ylabel(f"change ({unit})")
        ax.set_title(name)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    return fig


def _zoom_window(design: Any) -> tuple[str, complex, float] | None:
    """A zoomed second panel on the dominant poles when other poles lie far away (diving's
    far pole at -4.5 against |s_d| = 0.5); None when one panel shows everything."""
    dom = np.asarray(next(st.value for st in design.steps if st.name.startswith("dominant")))
    sd = complex(dom[0])
    radius = abs(sd)
    extent = float(np.max(np.abs(np.roots(design.p_hat))))
    if extent > 4.0 * radius:
        return "zoom on the dominant poles s_d1, s_d2", complex(sd.real, 0.0), 2.2 * radius
    return None


def _fig_root_locus(design: Any, label: str, eq: str) -> Any:
    zoom = _zoom_window(design)
    fig, axes = _figure(1, 2 if zoom else 1, height=5.2, width=13.0 if zoom else 8.0)
    fig.suptitle(f"Root locus of G(s) = k_hat z(s) / p_hat(s), {eq}: the {label} design (eta = 2)")
    plot_root_locus(design, axes[0, 0], title="0 <= K <= 4 k, with the design's choices marked")
    if zoom:
        title, centre, half = zoom
        ax = axes[0, 1]
        plot_root_locus(design, ax, title=title)
        ax.set_xlim(centre.real - half, centre.real + half)
        ax.set_ylim(-half, half)
        legend = ax.get_legend()
        if legend is not None:
            legend.remove()
    return fig


def _comparison_figure(runs: PaperRuns, eta: float) -> Any:
    fig, axes = _figure(3, 2, height=3.5, width=13.0)
    with_c = [runs.extra[n] for n in _CONTROLLERS]
    without = [runs.extra[f"{n}, no current"] for n in _CONTROLLERS]
    for ax, group, tag in (
        (axes[0, 0], with_c, "with the current"),
        (axes[0, 1], without, "no current"),
    ):
        for res, color, name in zip(group, _CONTROLLER_COLORS, _CONTROLLERS, strict=True):
            ax.semilogy(
                *decimate(res.t, np.abs(res.error) + 1e-12), color=color, label=name, linewidth=1.2
            )
        ax.set_xlabel("time t (s)")
        ax.set_ylabel("|psi - psi_d| (rad)")
        ax.set_title(f"tracking error, steering eta = {eta:g}, {tag}")
        ax.grid(True, alpha=0.3, which="both")
        ax.legend(fontsize="small")
    ax = axes[1, 0]
    lim = 0.0
    for res, color, name in zip(with_c, _CONTROLLER_COLORS, _CONTROLLERS, strict=True):
        peak = float(np.max(np.abs(res.u)))
        label = name
        if name.startswith("classic"):
            label = f"{name} (peak {peak:.3g} rad, leaves the axes)"
        else:
            lim = max(lim, peak)
        ax.plot(*decimate(res.t, res.u), color=color, label=label, linewidth=0.8, alpha=0.9)
    ax.set_ylim(-1.3 * lim, 1.3 * lim)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("delta_r (rad)")
    ax.set_title("rudder delta_r, with the current")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="lower right")
    ax = axes[1, 1]
    for res, color, name in zip(with_c, _CONTROLLER_COLORS, _CONTROLLERS, strict=True):
        if name.startswith("classic"):
            continue
        m = (res.t >= 20.0) & (res.t <= 20.5)
        ax.plot(res.t[m], res.u[m], color=color, label=name, linewidth=1.0, marker=".", ms=2)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("delta_r (rad)")
    ax.set_title("rudder zoom 20-20.5 s: boundary layer vs ideal sgn (chattering)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    tv = {
        n.replace(" (eq. 4)", "\n(eq. 4)"): r.metrics()["total_variation"]
        for n, r in zip(_CONTROLLERS, with_c, strict=True)
    }
    plot_bars(
        tv,
        axes[2, 0],
        ylabel="total variation of delta_r (rad)",
        colors=_CONTROLLER_COLORS,
        title="chattering: total variation sum |delta_r(t_i) - delta_r(t_i-1)|, with current",
    )
    err = {
        n.replace(" (eq. 4)", "\n(eq. 4)"): r.metrics()["max_abs_error"]
        for n, r in zip(_CONTROLLERS, with_c, strict=True)
    }
    plot_bars(
        err,
        axes[2, 1],
        ylabel="max |psi - psi_d| (rad)",
        colors=_CONTROLLER_COLORS,
        title="tracking: peak heading error, with current",
    )
    fig.suptitle(
        f"Not in the paper: FRSMC vs the classic surface of eq. (4) vs a fixed-gain "
        f"(k = {SIGN_GAIN:g}) sign-switching SMC, steering at eta = {eta:g}"
    )
    return fig


def _figure_tasks(runs: PaperRuns, eta: float) -> list[tuple[str, Callable[[], Any]]]:
    st = paper_steering().design
    dv = paper_diving().design
    return [
        ("fig06_steering_heading", lambda: _fig06(runs)),
        (
            "fig07_steering_sway_velocity",
            lambda: _fig_family(runs.steering, "v", _steering_title(7, "sway velocity v")),
        ),
        (
            "fig08_steering_yaw_rate",
            lambda: _fig_family(runs.steering, "r", _steering_title(8, "yaw angular velocity r")),
        ),
        (
            "fig09_steering_rudder",
            lambda: _fig_family(runs.steering, "u", _steering_title(9, "control input delta_r")),
        ),
        ("fig10_diving_depth", lambda: _fig10(runs)),
        ("fig11_diving_pitch", lambda: _fig11(runs)),
        (
            "fig12_diving_pitch_rate",
            lambda: _fig_family(runs.diving, "q", _diving_title(12, "pitch angular velocity q")),
        ),
        (
            "fig13_diving_stern_plane",
            lambda: _fig_family(runs.diving, "u", _diving_title(13, "control input delta_s")),
        ),
        ("fig14_diving_disturbance", lambda: _fig14(runs)),
        ("root_locus_steering", lambda: _fig_root_locus(st, "steering", "eq. (20)")),
        (
            "root_locus_diving",
            lambda: _fig_root_locus(dv, "diving", "eq. (9) for the diving plant"),
        ),
        ("comparison_steering", lambda: _comparison_figure(runs, eta)),
    ]


# ---------------------------------------------------------------- report


def _comparison_table(runs: PaperRuns) -> list[dict[str, Any]]:
    rows = []
    for tag, suffix in (("with current", ""), ("no current", ", no current")):
        for name in _CONTROLLERS:
            res = runs.extra[f"{name}{suffix}"]
            m = res.metrics()
            rows.append(
                {
                    "controller": name,
                    "case": tag,
                    "max_abs_error": m["max_abs_error"],
                    "iae": m["iae"],
                    "final_error": m["final_error"],
                    "max_abs_u": m["max_abs_u"],
                    "total_variation": m["total_variation"],
                    "chattering_index": chattering_index(res.t, res.u),
                }
            )
    return rows


def _comparison_description(runs: PaperRuns) -> str:
    """What the comparison compares, with the projections that explain its outcome."""
    frsmc_sc = runs.extra[_CONTROLLERS[0]].scenario
    classic_sc = runs.extra[_CONTROLLERS[1]].scenario
    current = next(d for d in frsmc_sc.disturbances if hasattr(d, "amplitude"))
    w = np.asarray(current.vector) * current.amplitude  # w / cos(psi), eq. (1)
    dA = frsmc_sc.plant.A - frsmc_sc.plant.A_nominal
    proj = {}
    for tag, sc in (("integral", frsmc_sc), ("classic", classic_sc)):
        g = np.asarray(sc.design.g)
        proj[tag] = (abs(float(g @ w)), float(np.linalg.norm(g @ dA)))
    return (
        "FRSMC is the paper's controller (integral surface of eq. 5, fuzzy gain, boundary "
        "layer Phi = 0.05, k clamped to [0, 50]). The classic surface sigma = g^T x of eq. (4) "
        "places the same dominant pair (its third sliding pole is at the origin) and keeps "
        "the same tuner, boundary layer and clamp. Both have g^T b = 1, but the classic g is "
        "much larger: the current's projection |g^T w| / cos(psi) is "
        f"{proj['classic'][0]:.3g} for the classic surface against {proj['integral'][0]:.3g} "
        f"for the integral one, and the model error's |g^T dA| is {proj['classic'][1]:.3g} "
        f"against {proj['integral'][1]:.3g}; with k <= 50 the classic sliding mode is lost. "
        f"The fixed-gain SMC keeps the integral surface with k = {SIGN_GAIN:g} and the ideal "
        "sgn: it tracks as well as FRSMC but chatters. The law is evaluated at every RK4 "
        "stage and delta_r is recorded at the grid points, so once the sgn law switches "
        "within every step its recorded delta_r can sit on one side (the flat stretches after "
        "about 39 s): its recorded total variation understates its chattering. The chattering "
        "index is the 95th percentile of |delta_r - its 0.1 s moving average|."
    )


def _fmt(v: Any) -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        if v == 0.0:
            return "0"
        if not math.isfinite(v):
            return str(v)
        return f"{v:.4g}"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, Mapping):
        return "; ".join(f"{k}: {_fmt(x)}" for k, x in v.items())
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return str(v)


def _fmt_design(quantity: str, v: Any) -> str:
    """Design values for the report table; poles (JSON ``[re, im]`` pairs) as ``a+bj``."""
    if "poles" in quantity and isinstance(v, list):
        out = []
        for p in v:
            if isinstance(p, list) and len(p) == 2:
                out.append(f"{p[0]:.4g}{'+' if p[1] >= 0 else '-'}{abs(p[1]):.4g}j")
            else:
                out.append(_fmt(p))
        return "[" + ", ".join(out) + "]"
    return _fmt(v)


def _md_escape(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _report_md(report: Mapping[str, Any], fmt: str) -> str:
    claims = report["claims"]
    passed = sum(c["passed"] for c in claims)
    lines = [
        "# FRSMC reproduction report",
        "",
        "Kuo, Huang & Yu (2009), *FRSMC design for the steering control and diving control of "
        "underwater vehicles*, J. Marine Science and Technology 17(1).",
        "",
        f"Written by `frsmc reproduce` (frsmc {report['meta']['frsmc_version']}, Python "
        f"{report['meta']['python']}). **{passed} claims passed, {len(claims) - passed} "
        "failed.**",
        "",
        "## Claims",
        "",
        "The paper states its claims in words; each criterion's numbers are ours.",
        "",
        "| claim | paper | criterion | measured | passed |",
        "|---|---|---|---|---|",
    ]
    for c in claims:
        lines.append(
            f"| `{c['name']}` | {_md_escape(c['paper'])} | {_md_escape(c['criterion'])} | "
            f"{_md_escape(_fmt(c['measured']))} | {'PASS' if c['passed'] else '**FAIL**'} |"
        )
    lines += ["", "## Design (Steps 1-6): paper vs computed", ""]
    design = report["design"]
    lines.append(f"Agreement: {design['tolerance']}.")
    for key in ("steering", "diving"):
        lines += [
            "",
            f"### {key.capitalize()}, {design[key]['spec']}",
            "",
            "| quantity | paper | computed | max rel. diff | agrees |",
            "|---|---|---|---|---|",
        ]
        for r in design[key]["rows"]:
            lines.append(
                f"| {r['quantity']} | {_md_escape(_fmt_design(r['quantity'], r['paper']))} | "
                f"{_md_escape(_fmt_design(r['quantity'], r['computed']))} | "
                f"{r['max_rel_diff']:.2%} | "
                f"{'yes' if r['agrees'] else '**no**'} |"
            )
    comp = report["comparison"]
    lines += [
        "",
        f"## Comparison (not in the paper): steering at eta = {comp['eta']:g}",
        "",
        comp["description"],
        "",
        "| controller | case | max abs error (rad) | IAE (rad s) | final error (rad) | "
        "peak abs delta_r (rad) | total variation (rad) | chattering index (rad) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in comp["rows"]:
        lines.append(
            f"| {r['controller']} | {r['case']} | {_fmt(r['max_abs_error'])} | {_fmt(r['iae'])} | "
            f"{_fmt(r['final_error'])} | {_fmt(r['max_abs_u'])} | {_fmt(r['total_variation'])} | "
            f"{_fmt(r['chattering_index'])} |"
        )
    lines += ["", "## Parameters the paper does not give (our choices)", ""]
    for key, text in report["meta"]["sources"].items():
        lines.append(f"- **{key}**: {text}")
    lines += ["", "## Figures", ""]
    for stem in report["figures"]:
        file = f"{stem}.{fmt}"
        lines.append(f"![{stem}]({file})" if fmt == "png" else f"- [{stem}]({file})")
        lines.append("")
    return "\n".join(lines) + "\n"


def reproduce(
    out_dir: str | Path = "frsmc-reproduce",
    *,
    fmt: str = "png",
    dpi: int = 110,
    progress: Callable[..., Iterable[Any]] | None = None,
    figures: Sequence[str] | None = None,
) -> dict[str, Any]:
    """Run the paper's experiments, draw the figures and write the report.

    Parameters
    ----------
    out_dir : str or Path
        Output folder (created if needed).
    fmt : {"png", "pdf"}
        Figure format.
    dpi : int
        Resolution of PNG figures.
    progress : callable, optional
        ``progress(iterable, total=..., desc=...)`` (``tqdm.tqdm``'s signature), wrapped
        around the simulations and around the figures.
    figures : sequence of str, optional
        Only these figure stems (of :data:`FIGURES`); all by default. The report and its
        claims are always complete.

    Returns
    -------
    dict
        The report: ``claims`` (list of ``{"name", "paper", "measured", "passed",
        "criterion"}``), ``design``, ``comparison``, ``figures``, ``meta``.

    Raises
    ------
    ConfigError
        A bad ``fmt``, ``dpi`` or figure name.
    """
    if fmt not in ("png", "pdf"):
        raise ConfigError(f"format: expected 'png' or 'pdf', got {fmt!r}", field="format")
    if isinstance(dpi, bool) or not isinstance(dpi, int) or dpi < 10:
        raise ConfigError(f"dpi: expected a whole number >= 10, got {dpi!r}", field="dpi")
    wanted = list(FIGURES) if figures is None else list(figures)
    unknown = [f for f in wanted if f not in FIGURES]
    if unknown:
        raise ConfigError(
            f"figures: unknown figure {unknown[0]!r}; known: {', '.join(FIGURES)}", field="figures"
        )
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    wrap = progress or _identity

    tasks = paper_tasks(ETAS) + comparison_tasks(COMPARISON_ETA)
    runs = run_tasks(tasks, progress=wrap)
    claims: list[Claim] = check_claims(runs)

    drawn = []
    jobs = [(stem, make) for stem, make in _figure_tasks(runs, COMPARISON_ETA) if stem in wanted]
    for stem, make in wrap(jobs, total=len(jobs), desc="figures"):
        fig = make()
        fig.savefig(out / f"{stem}.{fmt}", dpi=dpi)
        drawn.append(stem)

    sources: dict[str, str] = {}
    steer_src, dive_src = paper_steering().sources, paper_diving().sources
    for key in dict.fromkeys([*steer_src, *dive_src]):
        a, b = steer_src.get(key), dive_src.get(key)
        if a == b:
            sources[key] = str(a)
        else:
            if a is not None:
                sources[f"steering {key}"] = a
            if b is not None:
                sources[f"diving {key}"] = b
    report = {
        "claims": [c.to_dict() for c in claims],
        "design": design_table(),
        "comparison": {
            "eta": COMPARISON_ETA,
            "description": _comparison_description(runs),
            "rows": _comparison_table(runs),
        },
        "figures": drawn,
        "meta": {
            "frsmc_version": __version__,
            "python": platform.python_version(),
            "format": fmt,
            "etas": list(ETAS),
            "sources": sources,
        },
    }
    (out / "report.json").write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    (out / "report.md").write_text(_report_md(report, fmt), encoding="utf-8")
    return report
