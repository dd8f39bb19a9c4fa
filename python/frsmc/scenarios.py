"""The paper's scenarios, kept importable here for compatibility: they live in
:mod:`frsmc.paper.scenarios` (the library itself knows nothing of eta or da11)."""

from __future__ import annotations

import warnings

from .paper.scenarios import (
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
    "paper_steering",
    "paper_diving",
    "steering_matrix",
    "diving_matrix",
    "eq19_reference",
    "eq25_reference",
    "NO_DISTURBANCE",
    "FIG14_PULSE",
]

warnings.warn(
    "frsmc.scenarios is deprecated and goes in the next release: import frsmc.paper instead",
    DeprecationWarning,
    stacklevel=2,
)
