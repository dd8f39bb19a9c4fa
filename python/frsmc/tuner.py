"""The fuzzy switching-gain tuner (paper Tables 1-2, Fig. 5, eqs. 14-17).

The rule base, sets and defuzzifiers are computed in the Rust core; this class holds a
configuration, validates it there, and evaluates it on numbers or numpy arrays.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from . import _coerce, _frsmc
from ._format import show
from ._pickle import reduce_frozen
from .errors import ConfigError

__all__ = ["FuzzyTuner", "PAPER_SET_NAMES"]

_DEFAULT = _frsmc.default_tuner_config()

#: Linguistic names of the paper's sets (Table 1), in the order of the default configuration.
PAPER_SET_NAMES = {
    "g": ("Z", "S", "M", "B"),
    "dg": ("FA", "SA", "ZM", "SL", "FL"),
    "dk": ("NB", "NM", "NS", "ZE", "PS", "PM", "PB"),
}


def _sets(v: Any, name: str) -> tuple[tuple[float, float, float], ...]:
    arr = _coerce.array(v, f"tuner.{name}", ndim=2)
    if arr.shape[1] != 3:
        raise ConfigError(
            f"tuner.{name}: expected triangles of shape (m, 3), got {arr.shape}",
            field=f"tuner.{name}",
        )
    return tuple(tuple(float(x) for x in row) for row in arr)  # type: ignore[misc]


def _rules(v: Any) -> tuple[tuple[int, ...], ...]:
    """Rule table as whole numbers >= 0; a fractional or negative index names its cell
    (``int()`` would truncate 1.5 to 1 silently, and the core cannot name a negative one)."""
    if isinstance(v, (str, bytes)):
        raise ConfigError(
            f"tuner.rules: expected rows of set indices, got {show(v)}", field="tuner.rules"
        )
    try:
        rows = [list(row) for row in v]
    except TypeError:
        raise ConfigError(
            f"tuner.rules: expected rows of set indices, got {show(v)}", field="tuner.rules"
        ) from None
    out = []
    for i, row in enumerate(rows):
        cells = []
        for j, r in enumerate(row):
            field = f"tuner.rules[{i}][{j}]"
            ok = False
            if isinstance(r, (bool, np.bool_)):
                ok = False
            elif isinstance(r, (int, np.integer)):
                ok = bool(0 <= r < 2**31)
            elif isinstance(r, (float, np.floating)):
                ok = bool(math.isfinite(r) and r == int(r) and 0 <= r < 2**31)
            if not ok:
                raise ConfigError(
                    f"{field}: must be the index (a whole number >= 0) of a DK set, got {show(r)}",
                    field=field,
                )
            cells.append(int(r))
        out.append(tuple(cells))
    return tuple(out)


def _input(v: Any, field: str) -> np.ndarray:
    """Numbers or an array of them; NaN refused (the rule base would read it as "no rule
    fires" and answer 0, a number for no input)."""
    if isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, (bool, np.bool_)):
        arr = np.asarray(float(v))
    else:
        arr = _coerce.array(v, field)
    if np.isnan(arr).any():
        raise ConfigError(f"{field}: must not be NaN, got {show(v)}", field=field)
    return arr


@dataclass(frozen=True)
class FuzzyTuner:
    """Fuzzy tuner of the switching gain k.

    Every parameter defaults to the paper's tuner: G sets Z, S, M, B on [0, 1]; DG sets FA,
    SA, ZM, SL, FL on [-1, 1]; DK sets NB..PB on [-1, 1]; Table 2 as ``rules``; and the
    scaling gains ``sigma_scale = 1``, ``dsigma_scale = 0.05``, ``dk_scale = 0.5``, which the
    paper does not give (``docs/paper.md``, "Open parameters"). The defaults are the core's
    (``frsmc._frsmc.default_tuner_config()``).

    Parameters
    ----------
    defuzzifier : {"center_average", "centroid"}
        ``"center_average"`` is eq. (16) as intended; ``"centroid"`` is the exact centroid of
        the max-aggregated, product-scaled output triangles (closed form).
    g_sets, dg_sets, dk_sets : sequence of (left, centre, right)
        Triangles of each variable.
    g_universe, dg_universe, dk_universe : (lo, hi)
        Universes; inputs outside saturate.
    rules : sequence of sequences of int
        ``rules[i][j]`` indexes the DK set concluded by (G is set i AND DG is set j).
    sigma_scale, dsigma_scale, dk_scale : float
        ``G = |sigma| / sigma_scale``, ``DG = delta|sigma| / dsigma_scale``,
        ``delta k = dk_scale * DK``.
    """

    defuzzifier: Literal["center_average", "centroid"] = "center_average"
    g_sets: Sequence[Sequence[float]] = field(default=tuple(map(tuple, _DEFAULT["g_sets"])))
    dg_sets: Sequence[Sequence[float]] = field(default=tuple(map(tuple, _DEFAULT["dg_sets"])))
    dk_sets: Sequence[Sequence[float]] = field(default=tuple(map(tuple, _DEFAULT["dk_sets"])))
    g_universe: tuple[float, float] = tuple(_DEFAULT["g_universe"])  # type: ignore[assignment]
    dg_universe: tuple[float, float] = tuple(_DEFAULT["dg_universe"])  # type: ignore[assignment]
    dk_universe: tuple[float, float] = tuple(_DEFAULT["dk_universe"])  # type: ignore[assignment]
    rules: Sequence[Sequence[int]] = field(default=tuple(map(tuple, _DEFAULT["rules"])))
    sigma_scale: float = _DEFAULT["sigma_scale"]
    dsigma_scale: float = _DEFAULT["dsigma_scale"]
    dk_scale: float = _DEFAULT["dk_scale"]

    def __post_init__(self) -> None:
        for name in ("g_sets", "dg_sets", "dk_sets"):
            object.__setattr__(self, name, _sets(getattr(self, name), name))
        for name in ("g_universe", "dg_universe", "dk_universe"):
            u = _coerce.array(getattr(self, name), f"tuner.{name}", ndim=1)
            object.__setattr__(self, name, tuple(float(x) for x in u))
        object.__setattr__(self, "rules", _rules(self.rules))
        for name in ("sigma_scale", "dsigma_scale", "dk_scale"):
            object.__setattr__(self, name, _coerce.real(getattr(self, name), f"tuner.{name}"))
        # The core validates everything and names the field.
        object.__setattr__(self, "_native", _frsmc.NativeTuner(self.to_config()))

    def __reduce__(self) -> tuple[Any, ...]:
        # The native tuner does not pickle: rebuild it from the fields (frsmc._pickle).
        return reduce_frozen(self)

    def to_config(self) -> dict[str, Any]:
        """The core's tuner schema.

        Returns
        -------
        dict
            Every field as plain lists and floats.
        """
        return {
            "g_sets": [list(t) for t in self.g_sets],
            "g_universe": list(self.g_universe),
            "dg_sets": [list(t) for t in self.dg_sets],
            "dg_universe": list(self.dg_universe),
            "dk_sets": [list(t) for t in self.dk_sets],
            "dk_universe": list(self.dk_universe),
            "rules": [list(r) for r in self.rules],
            "defuzzifier": self.defuzzifier,
            "sigma_scale": self.sigma_scale,
            "dsigma_scale": self.dsigma_scale,
            "dk_scale": self.dk_scale,
        }

    def evaluate(self, g: Any, dg: Any) -> Any:
        """Normalised ``DK`` for normalised inputs ``G`` and ``DG`` (saturated outside).

        Parameters
        ----------
        g, dg : float or array_like
            Normalised inputs; arrays broadcast. NaN is refused.

        Returns
        -------
        float or ndarray
            A float for scalars, else an ndarray of the broadcast shape.

        Raises
        ------
        ConfigError
            Not numbers, NaN, or shapes that do not broadcast.
        """
        g_arr = _input(g, "g")
        dg_arr = _input(dg, "dg")
        try:
            g_arr, dg_arr = np.broadcast_arrays(g_arr, dg_arr)
        except ValueError:
            raise ConfigError(
                f"dg: shape {np.shape(dg)} does not broadcast with g's shape {np.shape(g)}",
                field="dg",
            ) from None
        shape = g_arr.shape
        out = self._native.evaluate(  # type: ignore[attr-defined]
            np.ascontiguousarray(g_arr.reshape(-1)), np.ascontiguousarray(dg_arr.reshape(-1))
        )
        if shape == ():
            return float(out[0])
        return out.reshape(shape)

    def delta_k(self, abs_sigma: float, delta_abs_sigma: float) -> float:
        """The increment of eq. (17) in physical units.

        Parameters
        ----------
        abs_sigma : float
            ``|sigma(mT)|``.
        delta_abs_sigma : float
            ``|sigma(mT)| - |sigma((m-1)T)|``.

        Returns
        -------
        float
        """
        a = _coerce.real(abs_sigma, "abs_sigma")
        d = _coerce.real(delta_abs_sigma, "delta_abs_sigma")
        for name, v in (("abs_sigma", a), ("delta_abs_sigma", d)):
            if math.isnan(v):
                raise ConfigError(f"{name}: must not be NaN, got {v!r}", field=name)
        return float(self._native.delta_k(a, d))  # type: ignore[attr-defined]
