"""The one coercion layer of frsmc: user values at the API boundary become Python floats, ints,
bools or float ndarrays, or a :class:`frsmc.ConfigError` (or the ``error`` class given, e.g.
:class:`frsmc.DesignError`) naming the field and showing the value.

Only types and shapes are checked here. Values (NaN, ranges, sizes against the plant) are the
core's to check, once, when a run is configured; the design functions, which compute in
numpy, ask for ``finite=True``.

Refused everywhere: ``bool`` and ``numpy.bool_`` where a number is expected (``True`` is not
a gain), strings (``"1.5"`` is not a number here, whatever ``float()`` thinks), complex
numbers (``float(np.complex128(1+2j))`` would drop the imaginary part), and objects numpy can
only hold as ``dtype=object``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ._format import show
from .errors import ConfigError

__all__ = ["real", "flag", "count", "array", "vector", "state_space_parts", "is_state_space"]

_REAL_TYPES = (int, float, np.integer, np.floating)
_BOOL_TYPES = (bool, np.bool_)


def real(
    value: Any, field: str, *, error: type[ConfigError] = ConfigError, finite: bool = False
) -> float:
    """``value`` as a Python float.

    Parameters
    ----------
    value : object
        An int, float, numpy real scalar or 0-d real array.
    field : str
        The name of the field, for the message.
    error : type
        The exception class raised (a :class:`ConfigError`).
    finite : bool
        Also refuse NaN and +-inf.

    Returns
    -------
    float

    Raises
    ------
    ConfigError
        Anything else (or an integer too large for a float).
    """
    if isinstance(value, np.ndarray) and value.shape == () and value.dtype.kind in "iuf":
        value = value[()]
    if isinstance(value, _BOOL_TYPES) or not isinstance(value, _REAL_TYPES):
        raise error(f"{field}: expected a real number, got {show(value)}", field=field)
    try:
        out = float(value)
    except OverflowError:
        raise error(
            f"{field}: {show(value)} is beyond the largest float (about 1.8e308)", field=field
        ) from None
    if finite and not math.isfinite(out):
        raise error(f"{field}: must be finite, got {out!r}", field=field)
    return out


def flag(value: Any, field: str, *, error: type[ConfigError] = ConfigError) -> bool:
    """``value`` as a bool: only ``True``/``False`` (or numpy's), never a string or a number.

    Parameters
    ----------
    value : object
        The flag.
    field : str
        The name of the field.
    error : type
        The exception class raised.

    Returns
    -------
    bool
    """
    if not isinstance(value, _BOOL_TYPES):
        # bool("False") is True: a string here is always a mistake.
        raise error(f"{field}: expected True or False, got {show(value)}", field=field)
    return bool(value)


def count(
    value: Any, field: str, *, minimum: int = 1, error: type[ConfigError] = ConfigError
) -> int:
    """``value`` as a whole number ``>= minimum`` (``int()`` would truncate 1.5 silently).

    Parameters
    ----------
    value : object
        An int or numpy integer.
    field : str
        The name of the field.
    minimum : int
        The smallest value allowed.
    error : type
        The exception class raised.

    Returns
    -------
    int
    """
    if isinstance(value, _BOOL_TYPES) or not isinstance(value, (int, np.integer)):
        raise error(
            f"{field}: expected a whole number >= {minimum}, got {show(value)}", field=field
        )
    if value < minimum:
        raise error(f"{field}: must be >= {minimum}, got {show(int(value))}", field=field)
    return int(value)


def array(
    value: Any,
    field: str,
    *,
    ndim: int | None = None,
    error: type[ConfigError] = ConfigError,
    finite: bool = False,
) -> np.ndarray:
    """``value`` as a new float ndarray, with ``ndim`` dimensions if given.

    Column and row vectors ``(n, 1)`` / ``(1, n)`` are accepted where ``ndim == 1``.

    Parameters
    ----------
    value : array_like
        Real numbers (nested lists, an ndarray, ...).
    field : str
        The name of the field.
    ndim : int, optional
        The number of dimensions required.
    error : type
        The exception class raised.
    finite : bool
        Also refuse NaN and +-inf.

    Returns
    -------
    ndarray
        A float64 copy, non-empty.
    """
    if isinstance(value, (str, bytes)):
        raise error(f"{field}: expected an array of numbers, got {show(value)}", field=field)
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError, RecursionError, OverflowError) as exc:  # ragged, too deep
        raise error(
            f"{field}: expected an array of numbers, got {show(value)} ({show(str(exc))})",
            field=field,
        ) from None
    kind = raw.dtype.kind
    if kind == "c":
        raise error(f"{field}: expected real numbers, got complex {show(value)}", field=field)
    if kind == "O":
        # Python ints beyond int64, Fractions, Nones, ragged rows: only plain reals are
        # converted, each named if it is not one.
        flat = list(raw.reshape(-1)) if raw.ndim else [raw[()]]
        for i, x in enumerate(flat):
            real(x, f"{field}[{i}]" if raw.ndim else field, error=error)
        raw = np.array(flat, dtype=float).reshape(raw.shape)
    elif kind not in "iuf":  # strings, bools, datetimes
        raise error(
            f"{field}: expected an array of numbers, got {show(value)} (dtype {raw.dtype})",
            field=field,
        )
    arr = np.array(raw, dtype=float)
    if ndim == 1 and arr.ndim == 2 and 1 in arr.shape:
        arr = arr.reshape(-1)
    if ndim is not None and arr.ndim != ndim:
        raise error(f"{field}: expected a {ndim}-D array, got shape {arr.shape}", field=field)
    if arr.size == 0:
        raise error(f"{field}: expected a non-empty array, got shape {arr.shape}", field=field)
    if finite and not np.all(np.isfinite(arr)):
        raise error(f"{field}: must be finite (no NaN or inf), got {show(arr)}", field=field)
    return arr


def vector(
    value: Any,
    field: str,
    n: int,
    *,
    error: type[ConfigError] = ConfigError,
    finite: bool = False,
) -> np.ndarray:
    """``value`` as a float vector of length ``n`` (``(n,)``, ``(n, 1)`` or ``(1, n)``).

    Parameters
    ----------
    value : array_like
        The vector.
    field : str
        The name of the field.
    n : int
        The length required.
    error : type
        The exception class raised.
    finite : bool
        Also refuse NaN and +-inf.

    Returns
    -------
    ndarray (n,)
    """
    arr = array(value, field, error=error, finite=finite)
    if arr.shape not in ((n,), (n, 1), (1, n)):
        raise error(
            f"{field}: expected shape ({n},), ({n}, 1) or (1, {n}), got {arr.shape}", field=field
        )
    return arr.reshape(n)


def is_state_space(obj: Any) -> bool:
    """Whether ``obj`` looks like a python-control ``StateSpace`` (``A``, ``B``, ``C``).

    Parameters
    ----------
    obj : object
        Anything.

    Returns
    -------
    bool
    """
    return not isinstance(obj, np.ndarray) and all(hasattr(obj, a) for a in ("A", "B", "C"))


def state_space_parts(
    obj: Any, *, error: type[ConfigError] = ConfigError
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A, b, c)`` of a single-input single-output state-space object with ``D = 0``.

    The one reader of python-control ``StateSpace`` objects (duck-typed); its parts are named
    ``A.A``, ``A.B``, ``A.C``, ``A.D`` in messages (the object is passed as ``A``).

    Parameters
    ----------
    obj : StateSpace-like
        Has ``A``, ``B``, ``C`` and optionally ``D``.
    error : type
        The exception class raised.

    Returns
    -------
    A, b, c : ndarray
        ``(n, n)``, ``(n,)``, ``(n,)``.
    """
    A = array(obj.A, "A.A", ndim=2, error=error)
    B = array(obj.B, "A.B", ndim=2, error=error)
    C = array(obj.C, "A.C", ndim=2, error=error)
    if B.shape[1] != 1:
        raise error(
            f"A.B: a single-input system is required (one column), got shape {B.shape}",
            field="A.B",
        )
    if C.shape[0] != 1:
        raise error(
            f"A.C: a single-output system is required (one row), got shape {C.shape}",
            field="A.C",
        )
    D = getattr(obj, "D", None)
    if D is not None:
        Dm = np.asarray(array(D, "A.D", error=error) if np.size(D) else np.zeros(1))
        if np.any(Dm != 0.0):
            # eq. (3b) is y = c^T x; a feed-through would be dropped silently.
            raise error(
                f"A.D: must be zero (y = c^T x, eq. 3b), got {show(Dm.tolist())}", field="A.D"
            )
    return A, B[:, 0], C[0, :]
