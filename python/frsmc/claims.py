"""The paper's claims, kept importable here for compatibility: they live in
:mod:`frsmc.paper.claims`."""

from __future__ import annotations

import warnings

from .paper.claims import (
    DA11,
    DESIGN_ATOL,
    DESIGN_RTOL,
    ETAS,
    PAPER_DESIGN,
    Claim,
    PaperRuns,
    chatter_amplitude,
    check_claims,
    design_claims,
    design_table,
    diving_claims,
    paper_tasks,
    run_paper,
    run_tasks,
    steering_claims,
)

__all__ = [
    "Claim",
    "PaperRuns",
    "ETAS",
    "DA11",
    "DESIGN_RTOL",
    "DESIGN_ATOL",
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

warnings.warn(
    "frsmc.claims is deprecated and goes in the next release: import frsmc.paper.claims instead",
    DeprecationWarning,
    stacklevel=2,
)
