"""Coercion of user arrays at the API boundary: numpy float arrays with the field named on
failure. Values (NaN, sizes against the plant) are checked once, in the core."""

from __future__ import annotations

from typing import Any

import numpy as np

from .errors import ConfigError


def as_array(value: Any, field: str, *, ndim: int | None = None) -> np.ndarray:
    """``value`` as a float ndarray (a new copy), with ``ndim`` dimensions if given.

    Column and row vectors ``(n, 1)`` / ``(1, n)`` are accepted where ``ndim == 1``.
    """
    try:
        is_complex = np.iscomplexobj(value)
    except (TypeError, ValueError):  # ragged: reported below
        is_complex = False
    if is_complex:
        # np.array(..., dtype=float) would drop the imaginary part (with only a warning).
        raise ConfigError(f"{field}: expected real numbers, got complex {value!r}", field=field)
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ConfigError(
            f"{field}: expected an array of numbers, got {value!r} ({exc})", field=field
        ) from None
    if ndim == 1 and arr.ndim == 2 and 1 in arr.shape:
        arr = arr.reshape(-1)
    if ndim is not None and arr.ndim != ndim:
        raise ConfigError(f"{field}: expected a {ndim}-D array, got shape {arr.shape}", field=field)
    if arr.size == 0:
        raise ConfigError(
            f"{field}: expected a non-empty array, got shape {arr.shape}", field=field
        )
    return arr


def as_float(value: Any, field: str) -> float:
    """``value`` as a Python float, naming ``field`` when it is not a real number."""
    if isinstance(value, bool):
        raise ConfigError(f"{field}: expected a number, got {value!r}", field=field)
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{field}: expected a number, got {value!r}", field=field) from None


def state_space_parts(obj: Any) -> tuple[Any, Any, Any] | None:
    """(A, b, c) of a python-control ``StateSpace``-like object (duck-typed), else None."""
    if all(hasattr(obj, name) for name in ("A", "B", "C")) and not isinstance(obj, np.ndarray):
        B = np.asarray(obj.B, dtype=float)
        C = np.asarray(obj.C, dtype=float)
        if B.ndim != 2 or B.shape[1] != 1 or C.ndim != 2 or C.shape[0] != 1:
            raise ConfigError(
                f"A: a single-input single-output system is required, got B {B.shape} and "
                f"C {C.shape}",
                field="A",
            )
        D = np.asarray(getattr(obj, "D", 0.0), dtype=float)
        if np.any(D != 0.0):
            # eq. (3b) is y = c^T x; a feed-through would be dropped silently.
            raise ConfigError(f"A: the system's D must be zero, got {D.tolist()!r}", field="A")
        return obj.A, B[:, 0], C[0, :]
    return None
