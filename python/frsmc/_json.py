"""numpy, complex and non-finite values as JSON-ready Python objects (one converter for the
design's ``to_dict`` and the reproduction report)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np


def json_value(v: Any, *, real_if_real: bool = False) -> Any:
    """``v`` with arrays as lists, complex numbers as ``[re, im]`` and NaN/inf as None.

    With ``real_if_real``, a complex number whose imaginary part is 0 becomes a plain float.
    """

    def conv(x: Any) -> Any:
        if isinstance(x, Mapping):
            return {str(k): conv(y) for k, y in x.items()}
        if isinstance(x, np.ndarray):
            return conv(x[()]) if x.ndim == 0 else [conv(y) for y in x]
        if isinstance(x, (list, tuple)):
            return [conv(y) for y in x]
        if isinstance(x, (complex, np.complexfloating)):
            c = complex(x)
            if real_if_real and c.imag == 0:
                return conv(c.real)
            return [conv(c.real), conv(c.imag)]
        if isinstance(x, (bool, np.bool_)):
            return bool(x)
        if isinstance(x, (int, np.integer)):
            return int(x)
        if isinstance(x, (float, np.floating)):
            f = float(x)
            return f if math.isfinite(f) else None
        return x

    return conv(v)


def json_text(doc: Any, *, indent: int | None = 2) -> str:
    """``doc`` as JSON text, ending in a newline: the one writer of every JSON file frsmc
    writes (``metrics.json``, ``sweep.json``, ``report.json``), so NaN and inf are always
    ``null`` and never the bare ``NaN`` that JSON does not have."""
    import json

    return json.dumps(json_value(doc), indent=indent, allow_nan=False) + "\n"
