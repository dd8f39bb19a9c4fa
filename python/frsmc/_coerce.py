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

__all__ = [
    "real",
    "flag",
    "count",
    "array",
    "vector",
    "state_space_parts",
    "transfer_function_parts",
    "is_state_space",
    "is_transfer_function",
    "interval",
]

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


def positive(value: Any, field: str) -> float:
    """``value`` as a finite Python float > 0 (a length, a gain, a time).

    Parameters
    ----------
    value : object
        As for :func:`real`.
    field : str
        The name of the field, for the message.

    Returns
    -------
    float

    Raises
    ------
    ConfigError
        Not a finite real number, or not > 0.
    """
    v = real(value, field, finite=True)
    if not v > 0.0:
        raise ConfigError(f"{field}: must be > 0, got {value!r}", field=field)
    return v


def interval(value: Any, field: str) -> tuple[float, float]:
    """``value`` as a finite range ``(lo, hi)`` with ``lo <= hi`` and a finite width (the range
    a uniform draw is made from: :func:`frsmc.monte_carlo`'s ``ranges`` and the vehicle
    uncertainties).

    Parameters
    ----------
    value : object
        Two numbers.
    field : str
        The name of the field, for the message.

    Returns
    -------
    tuple of float

    Raises
    ------
    ConfigError
        Not two numbers, not finite, ``lo > hi``, or ``hi - lo`` overflows a float.
    """
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ConfigError(
            f"{field}: expected a range (lo, hi) of two numbers, got {value!r}", field=field
        ) from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
        raise ConfigError(f"{field}: expected finite lo <= hi, got ({lo!r}, {hi!r})", field=field)
    if not math.isfinite(hi - lo):
        # A uniform draw needs its width as a float (NumPy raises OverflowError otherwise).
        raise ConfigError(
            f"{field}: the width hi - lo overflows a float, got ({lo!r}, {hi!r})", field=field
        )
    return lo, hi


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


def is_transfer_function(obj: Any) -> bool:
    """Whether ``obj`` looks like a python-control ``TransferFunction`` (``num``, ``den``).

    Parameters
    ----------
    obj : object
        Anything.

    Returns
    -------
    bool
    """
    return not isinstance(obj, np.ndarray) and all(hasattr(obj, a) for a in ("num", "den"))


def is_state_space(obj: Any) -> bool:
    """Whether ``obj`` is a python-control system: a ``StateSpace`` (``A``, ``B``, ``C``) or a
    ``TransferFunction`` (``num``, ``den``), duck-typed so that python-control is not imported.

    Parameters
    ----------
    obj : object
        Anything.

    Returns
    -------
    bool
    """
    if isinstance(obj, np.ndarray):
        return False
    return all(hasattr(obj, a) for a in ("A", "B", "C")) or is_transfer_function(obj)


def _check_continuous(obj: Any, field: str, error: type[ConfigError]) -> None:
    # python-control's dt: 0 continuous, True or a positive period discrete, None unspecified
    # (taken as continuous, python-control's own default for a system built without dt).
    dt = getattr(obj, "dt", None)
    if dt is None or (not isinstance(dt, _BOOL_TYPES) and dt == 0):
        return
    raise error(
        f"{field}.dt: frsmc simulates continuous-time plants (x' = A x + b u, eq. 3); "
        f"got a discrete-time system with dt = {show(dt)}. Give the continuous-time model "
        "(dt = 0).",
        field=f"{field}.dt",
    )


def _siso_coefficients(value: Any, field: str, error: type[ConfigError]) -> np.ndarray:
    """The one polynomial of a SISO ``num`` / ``den`` (python-control nests them as
    ``[[array]]``, one per output and input)."""
    v = value
    for _ in range(2):
        if isinstance(v, (list, tuple)) and v and isinstance(v[0], (list, tuple, np.ndarray)):
            if len(v) != 1:
                raise error(
                    f"{field}: a single-input single-output system is required, got "
                    f"{len(v)} rows of polynomials",
                    field=field,
                )
            v = v[0]
    p = array(v, field, ndim=1, error=error, finite=True)
    nz = np.flatnonzero(p)
    if nz.size == 0:
        raise error(
            f"{field}: must not be the zero polynomial, got {show(p.tolist())}", field=field
        )
    return p[nz[0] :]


def transfer_function_parts(
    obj: Any, *, field: str = "A", error: type[ConfigError] = ConfigError
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A, b, c)`` of a strictly proper SISO transfer function, in controllable canonical
    (phase-variable) form.

    ``G(s) = (n_{m} s^m + ... + n_0) / (s^n + a_{n-1} s^{n-1} + ... + a_0)`` (denominator
    made monic) becomes ``x = (z, z', ..., z^{(n-1)})`` with ``A`` the companion matrix whose
    last row is ``(-a_0, ..., -a_{n-1})``, ``b = e_n`` and the output ``y = c^T x`` with
    ``c = (n_0, ..., n_{n-1})``. The realisation is minimal (controllable and observable)
    exactly when numerator and denominator have no common root, which is required: a
    cancelled pole would be an unobservable state the design cannot see (call
    ``control.minreal`` first).

    Parameters
    ----------
    obj : TransferFunction-like
        Has ``num`` and ``den`` (python-control's nesting or plain coefficient lists, highest
        power first) and optionally ``dt``.
    field : str
        How the caller named the object, for messages (``A``, ``plant``, ``A_nominal``).
    error : type
        The exception class raised.

    Returns
    -------
    A, b, c : ndarray
        ``(n, n)``, ``(n,)``, ``(n,)``.

    Raises
    ------
    ConfigError
        A discrete-time, MIMO, improper or non-strictly-proper system, or a common root of
        numerator and denominator.
    """
    _check_continuous(obj, field, error)
    num = _siso_coefficients(obj.num, f"{field}.num", error)
    den = _siso_coefficients(obj.den, f"{field}.den", error)
    n = den.size - 1
    if n < 1:
        raise error(
            f"{field}.den: must have degree >= 1, got {show(den.tolist())}", field=f"{field}.den"
        )
    if num.size > n:
        # eq. (3b) is y = c^T x: no feed-through, so G must be strictly proper.
        raise error(
            f"{field}: the transfer function must be strictly proper (deg num < deg den, "
            f"y = c^T x, eq. 3b), got deg num = {num.size - 1}, deg den = {n}",
            field=field,
        )
    lead = den[0]
    a = den[1:] / lead
    nm = num / lead
    zeros, poles = np.roots(nm), np.roots(den)
    scale = max(1.0, float(np.max(np.abs(poles))))
    for z in zeros:
        if np.min(np.abs(poles - z)) <= 1e-8 * scale:
            raise error(
                f"{field}: numerator and denominator share the root {show(complex(z))}, so "
                "the realisation would not be minimal; cancel it first (control.minreal)",
                field=field,
            )
    A = np.zeros((n, n))
    A[:-1, 1:] = np.eye(n - 1)
    A[-1, :] = -a[::-1]
    b = np.zeros(n)
    b[-1] = 1.0
    c = np.zeros(n)
    c[: nm.size] = nm[::-1]
    return A, b, c


def state_space_parts(
    obj: Any, *, error: type[ConfigError] = ConfigError, field: str = "A"
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A, b, c)`` of a continuous-time single-input single-output system with ``D = 0``.

    The one reader of python-control systems (duck-typed): a ``StateSpace``, whose parts are
    named ``A.A``, ``A.B``, ``A.C``, ``A.D`` in messages (the object is passed as ``A``; the
    prefix is ``field``), or a ``TransferFunction`` (:func:`transfer_function_parts`).

    Parameters
    ----------
    obj : StateSpace-like or TransferFunction-like
        Has ``A``, ``B``, ``C`` and optionally ``D`` and ``dt``; or ``num`` and ``den``.
    error : type
        The exception class raised.
    field : str
        How the caller named the object.

    Returns
    -------
    A, b, c : ndarray
        ``(n, n)``, ``(n,)``, ``(n,)``.

    Raises
    ------
    ConfigError
        A discrete-time system (``dt`` not 0 or None), more than one input or output, or a
        feed-through ``D``.
    """
    if not all(hasattr(obj, a) for a in ("A", "B", "C")):
        return transfer_function_parts(obj, field=field, error=error)
    _check_continuous(obj, field, error)
    A = array(obj.A, f"{field}.A", ndim=2, error=error)
    B = array(obj.B, f"{field}.B", ndim=2, error=error)
    C = array(obj.C, f"{field}.C", ndim=2, error=error)
    if B.shape[1] != 1:
        raise error(
            f"{field}.B: a single-input system is required (one column), got shape {B.shape}",
            field=f"{field}.B",
        )
    if C.shape[0] != 1:
        raise error(
            f"{field}.C: a single-output system is required (one row), got shape {C.shape}",
            field=f"{field}.C",
        )
    D = getattr(obj, "D", None)
    if D is not None:
        Dm = np.asarray(array(D, f"{field}.D", error=error) if np.size(D) else np.zeros(1))
        if np.any(Dm != 0.0):
            # eq. (3b) is y = c^T x; a feed-through would be dropped silently.
            raise error(
                f"{field}.D: must be zero (y = c^T x, eq. 3b), got {show(Dm.tolist())}",
                field=f"{field}.D",
            )
    return A, B[:, 0], C[0, :]
