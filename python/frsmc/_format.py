"""How values are written in frsmc's messages and tables: one formatter for numbers, complex
numbers and arrays, and one for a value quoted in an error message (bounded in length, so a
300-digit integer or a huge array does not flood the message)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["fmt_number", "fmt_value", "show"]

#: Longest quoted value in a message; beyond it the text is cut with "...".
_MAX_SHOWN = 80


def fmt_number(x: Any, digits: int = 6) -> str:
    """``x`` with ``digits`` significant digits; a complex number as ``a+bj`` (``a`` alone
    when its imaginary part is 0).

    Parameters
    ----------
    x : int, float or complex
        The number (numpy scalars too).
    digits : int
        Significant digits.

    Returns
    -------
    str
    """
    if isinstance(x, (complex, np.complexfloating)):
        z = complex(x)
        if z.imag == 0.0:
            return f"{z.real:.{digits}g}"
        sign = "+" if z.imag > 0 else "-"
        return f"{z.real:.{digits}g}{sign}{abs(z.imag):.{digits}g}j"
    if isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_)):
        return _int_text(int(x))
    return f"{float(x):.{digits}g}"


def fmt_value(v: Any, digits: int = 6) -> str:
    """Numbers, complex numbers, arrays and sequences of them as ``[a, b+cj, ...]``.

    Parameters
    ----------
    v : object
        A number, an ndarray, a list or tuple; anything else is written with ``str``.
    digits : int
        Significant digits of each number.

    Returns
    -------
    str
    """
    if isinstance(v, np.ndarray):
        if v.size == 0:
            return "[]"
        return "[" + ", ".join(fmt_number(x, digits) for x in v.reshape(-1)) + "]"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(fmt_value(x, digits) for x in v) + "]"
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v))
    if isinstance(v, (int, float, complex, np.number)):
        return fmt_number(v, digits)
    return str(v)


def _int_text(i: int) -> str:
    if abs(i) < 10**18:
        return str(i)
    # A 300-digit integer: its magnitude is what matters in a message.
    digits = len(str(abs(i)))
    return f"{'-' if i < 0 else ''}{str(abs(i))[0]}e+{digits - 1} (an integer of {digits} digits)"


def show(value: Any) -> str:
    """``value`` as quoted in an error message: its ``repr``, at most 80 characters.

    Parameters
    ----------
    value : object
        What the caller gave.

    Returns
    -------
    str
        ``repr(value)``; a huge integer in e-notation; a long text cut with ``...``.
    """
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) >= 10**18:
        return _int_text(value)
    if isinstance(value, float) and math.isfinite(value):
        return repr(value)
    try:
        text = repr(value)
    except Exception:  # noqa: BLE001 - a repr that fails must not hide the real error
        text = f"<{type(value).__name__} object>"
    text = " ".join(text.split())  # numpy's multi-line reprs on one line
    if len(text) > _MAX_SHOWN:
        text = text[: _MAX_SHOWN - 3] + "..."
    return text
