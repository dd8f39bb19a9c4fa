"""``frsmc reproduce``: the paper's Figures 6-14, the root loci of both designs, a comparison
the paper argues but does not draw, the vehicle section (the two-channel FRSMC autopilot
against the baseline on the REMUS 100, ``vehicle.json``), and the acceptance report
(``report.json``, ``report.md``) with every claim of the paper checked (``docs/paper.md``,
"Claims").
"""

from __future__ import annotations

import platform
import re
import warnings
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from .._coerce import count
from .._files import figure_bytes, refuse_existing, write_bytes, write_text
from .._frsmc import __version__
from .._json import json_text
from ..design import classic_surface
from ..errors import ConfigError, FrsmcWarning
from .claims import ETAS, Claim, check_claims, design_table, paper_tasks, run_tasks
from .figures import CONTROLLERS, FIGURES, SIGN_GAIN, figure_tasks
from .report import comparison_description, comparison_table, report_markdown
from .scenarios import paper_diving, paper_steering
from .vehicle_section import vehicle_comparison, vehicle_figure_tasks, vehicle_report

__all__ = [
    "reproduce",
    "comparison_tasks",
    "FIGURES",
    "COMPARISON_ETA",
    "SIGN_GAIN",
    "DPI_RANGE",
    "check_dpi",
]

#: Speed ratio of the comparison (the largest model error, eta = 3 against the nominal 2).
COMPARISON_ETA = 3.0

#: The resolutions accepted for PNG figures (beyond 1200 dpi a figure needs gigabytes).
DPI_RANGE = (10, 1200)


def check_dpi(dpi: Any) -> int:
    """``dpi`` if it is a whole number in :data:`DPI_RANGE`.

    Parameters
    ----------
    dpi : int
        A figure resolution.

    Returns
    -------
    int

    Raises
    ------
    ConfigError
        Outside the range, or not a whole number.
    """
    lo, hi = DPI_RANGE
    value = count(dpi, "dpi", minimum=lo)
    if value > hi:
        raise ConfigError(
            f"dpi: must be at most {hi} (a figure at {value} dpi needs gigabytes), got {value}",
            field="dpi",
        )
    return value


def _identity(iterable: Iterable[Any], **_: Any) -> Iterable[Any]:
    return iterable


# ---------------------------------------------------------------- runs


def comparison_tasks(eta: float = COMPARISON_ETA) -> list[tuple[str, Any, str, Any]]:
    """The comparison runs (steering, with and without the current), as claims tasks.

    FRSMC is the paper's controller. The classic surface ``sigma = g^T x`` of eq. (4) places
    the dominant pair (its third pole is at the origin) and keeps the same fuzzy tuner,
    boundary layer and gain clamp. The fixed-gain SMC keeps FRSMC's integral surface with
    ``k = SIGN_GAIN`` and the ideal ``sgn`` (no boundary layer).

    Parameters
    ----------
    eta : float
        The speed ratio of the true plant.

    Returns
    -------
    list of tuple
        ``(group, key, label, scenario)`` as :func:`frsmc.paper.claims.paper_tasks`.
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
        for name, sc in zip(CONTROLLERS, variants, strict=True):
            label = f"{name}{tag}"
            tasks.append(("extra", label, f"comparison: {label}", sc.replace(name=label)))
    return tasks


def reproduce(
    out_dir: str | Path = "frsmc-reproduce",
    *,
    fmt: str = "png",
    dpi: int = 110,
    progress: Callable[..., Iterable[Any]] | None = None,
    figures: Sequence[str] | None = None,
    force: bool = False,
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
        Only these figure stems (of :data:`frsmc.paper.figures.FIGURES`); all by default.
        The report and its claims are always complete.
    force : bool
        Replace files that exist; without it an existing output file is an error, raised
        before anything runs. Either way a file is created new, never written through a
        link (``frsmc._files``).

    Returns
    -------
    dict
        The report: ``claims`` (list of ``{"name", "paper", "measured", "passed",
        "criterion"}``), ``design``, ``comparison``, ``vehicle`` (the REMUS 100 autopilots,
        also written as ``vehicle.json``), ``figures``, ``meta``.

    Raises
    ------
    ConfigError
        A bad ``fmt``, ``dpi`` or figure name, or an output file that exists without
        ``force``.
    """
    if fmt not in ("png", "pdf"):
        raise ConfigError(f"format: expected 'png' or 'pdf', got {fmt!r}", field="format")
    check_dpi(dpi)
    wanted = list(FIGURES) if figures is None else list(figures)
    unknown = [f for f in wanted if f not in FIGURES]
    if unknown:
        raise ConfigError(
            f"figures: unknown figure {unknown[0]!r}; known: {', '.join(FIGURES)}", field="figures"
        )
    out = Path(out_dir)
    # every output checked before the runs (minutes of them), not when it is written
    names = [f"{stem}.{fmt}" for stem in wanted] + ["vehicle.json", "report.json", "report.md"]
    refuse_existing([out / n for n in names], force)
    out.mkdir(parents=True, exist_ok=True)
    wrap = progress or _identity

    comparison = comparison_tasks(COMPARISON_ETA)
    with warnings.catch_warnings():
        # The comparison's classic surface is drawn *because* it fails the run checks (its
        # gain pinned at k_max, never settled): report.md says so; a warning would not.
        pattern = re.escape(f"run check: {CONTROLLERS[1]}")
        warnings.filterwarnings("ignore", message=pattern, category=FrsmcWarning)
        runs = run_tasks(paper_tasks(ETAS) + comparison, progress=wrap)
    claims: list[Claim] = check_claims(runs)

    # The vehicle section: the reference manoeuvre by both autopilots (two runs, ~2 s).
    vehicle = vehicle_comparison()
    write_text(out / "vehicle.json", json_text(vehicle.to_dict()), force)

    drawn = []
    tasks_all = figure_tasks(runs, COMPARISON_ETA) + vehicle_figure_tasks(vehicle)
    jobs = [(stem, make) for stem, make in tasks_all if stem in wanted]
    for stem, make in wrap(jobs, total=len(jobs), desc="figures"):
        fig = make()
        write_bytes(out / f"{stem}.{fmt}", figure_bytes(fig, fmt, dpi), force)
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
            "description": comparison_description(runs),
            "rows": comparison_table(runs),
        },
        "vehicle": vehicle_report(vehicle),
        "figures": drawn,
        "meta": {
            "frsmc_version": __version__,
            "python": platform.python_version(),
            "format": fmt,
            "etas": list(ETAS),
            "sources": sources,
        },
    }
    write_text(out / "report.json", json_text(report), force)
    write_text(out / "report.md", report_markdown(report, fmt), force)
    return report
