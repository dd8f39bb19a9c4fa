"""The paper as an application of frsmc: Kuo, Huang & Yu (2009), section IV.

The library (:mod:`frsmc`) knows plants, surfaces, laws and runs; this subpackage knows the
paper: its two scenarios (:func:`paper_steering`, :func:`paper_diving`, with the speed ratio
``eta``, the uncertain ``da11`` and the current ``Vc``), the claims it makes and how they are
checked (:mod:`frsmc.paper.claims`), its figures (:mod:`frsmc.paper.figures`), the report
(:mod:`frsmc.paper.report`), ``frsmc reproduce`` (:mod:`frsmc.paper.reproduce`) and the data
of the robustness sweeps (:mod:`frsmc.paper.presets`). ``docs/paper.md`` describes the
method, the paper's errata and open parameters, and how frsmc resolves each.
"""

from __future__ import annotations

from . import claims, figures, presets, report, reproduce, scenarios
from .scenarios import (
    FIG14_PULSE,
    NO_DISTURBANCE,
    diving_matrix,
    eq19_reference,
    eq25_reference,
    paper_diving,
    paper_steering,
    steering_matrix,
)

__all__ = [
    "claims",
    "figures",
    "presets",
    "report",
    "reproduce",
    "scenarios",
    "paper_steering",
    "paper_diving",
    "steering_matrix",
    "diving_matrix",
    "eq19_reference",
    "eq25_reference",
    "FIG14_PULSE",
    "NO_DISTURBANCE",
]
