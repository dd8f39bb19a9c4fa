"""The acceptance report of the reproduction: the comparison table and its explanation, and
``report.md`` written from the report's JSON.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from .claims import PaperRuns, chatter_amplitude
from .figures import CAPTIONS, CONTROLLERS, SIGN_GAIN
from .vehicle_section import vehicle_markdown

__all__ = ["comparison_table", "comparison_description", "report_markdown"]


def comparison_table(runs: PaperRuns) -> list[dict[str, Any]]:
    """The comparison's metrics, one row per controller and case.

    Parameters
    ----------
    runs : PaperRuns
        With the comparison runs in ``extra``.

    Returns
    -------
    list of dict
    """
    rows = []
    for tag, suffix in (("with current", ""), ("no current", ", no current")):
        for name in CONTROLLERS:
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
                    "chatter_amplitude": chatter_amplitude(res.t, res.u),
                }
            )
    return rows


def comparison_description(runs: PaperRuns) -> str:
    """What the comparison compares, with the projections that explain its outcome.

    Parameters
    ----------
    runs : PaperRuns
        With the comparison runs in ``extra``.

    Returns
    -------
    str
    """
    frsmc_sc = runs.extra[CONTROLLERS[0]].scenario
    classic_sc = runs.extra[CONTROLLERS[1]].scenario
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
        "about 39 s): its recorded total variation understates its chattering. The chatter "
        "amplitude is the 95th percentile of |delta_r - its 0.1 s moving average| (not the "
        "chattering_index metric, total variation per second)."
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


def report_markdown(report: Mapping[str, Any], fmt: str) -> str:
    """``report.md`` from the report's JSON.

    Parameters
    ----------
    report : mapping
        As :func:`frsmc.paper.reproduce` returns it.
    fmt : {"png", "pdf"}
        The figures' format (PNG figures are shown inline).

    Returns
    -------
    str
    """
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
        "peak abs delta_r (rad) | total variation (rad) | chatter amplitude (rad) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in comp["rows"]:
        lines.append(
            f"| {r['controller']} | {r['case']} | {_fmt(r['max_abs_error'])} | {_fmt(r['iae'])} | "
            f"{_fmt(r['final_error'])} | {_fmt(r['max_abs_u'])} | {_fmt(r['total_variation'])} | "
            f"{_fmt(r['chatter_amplitude'])} |"
        )
    if "vehicle" in report:
        lines += vehicle_markdown(report["vehicle"])
    lines += ["", "## Parameters the paper does not give (our choices)", ""]
    for key, text in report["meta"]["sources"].items():
        lines.append(f"- **{key}**: {text}")
    lines += ["", "## Figures", ""]
    for stem in report["figures"]:
        file = f"{stem}.{fmt}"
        lines.append(f"![{stem}]({file})" if fmt == "png" else f"- [{stem}]({file})")
        if stem in CAPTIONS:
            lines += ["", f"*{_md_escape(CAPTIONS[stem])}*"]
        lines.append("")
    return "\n".join(lines) + "\n"
