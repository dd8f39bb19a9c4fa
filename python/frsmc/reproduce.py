"""``frsmc reproduce``, kept importable here for compatibility: it lives in
:mod:`frsmc.paper.reproduce`."""

from __future__ import annotations

import warnings

from .paper.reproduce import COMPARISON_ETA, FIGURES, SIGN_GAIN, comparison_tasks, reproduce

__all__ = ["reproduce", "comparison_tasks", "FIGURES", "COMPARISON_ETA", "SIGN_GAIN"]

warnings.warn(
    "frsmc.reproduce is deprecated and goes in the next release: "
    "import frsmc.paper.reproduce instead",
    DeprecationWarning,
    stacklevel=2,
)
