"""The switching part of the control law as values, mirroring the core's enums: how the gain k
is set (:class:`FixedGain`, :class:`BoundGain`, :class:`FuzzyGain`) and the switching
function s(sigma) (:class:`Sign`, :class:`BoundaryLayer`), in
``u_s = -|g^T b|^-1 k sgn(g^T b) s(sigma)`` (eqs. 13 and 18).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

from ._format import show
from ._parts import Part
from .errors import ConfigError
from .tuner import FuzzyTuner

__all__ = [
    "FixedGain",
    "BoundGain",
    "FuzzyGain",
    "Gain",
    "Sign",
    "BoundaryLayer",
    "Switching",
    "GAINS",
    "SWITCHINGS",
    "as_gain",
    "as_switching",
]


@dataclass(frozen=True)
class FixedGain(Part):
    """A constant switching gain k (``0.0`` leaves the nominal law of eq. (12) alone).

    Parameters
    ----------
    k : float
        The gain, ``>= 0``.
    """

    core_type: ClassVar[str] = "fixed"
    field_prefix: ClassVar[str] = "gain"

    k: float


@dataclass(frozen=True)
class BoundGain(Part):
    """The bound-based gain of eq. (13): ``k = sum_i alpha_i |x_i| + alpha_w + alpha_0``.

    Parameters
    ----------
    alpha : sequence of float (n,)
        ``alpha_i >= sup |(g^T delta A)_i|``.
    alpha_w : float
        ``alpha_w >= sup |g^T w|``.
    alpha_0 : float
        Reaching margin, ``>= 0``.
    """

    core_type: ClassVar[str] = "bound"
    field_prefix: ClassVar[str] = "gain"

    alpha: Sequence[float]
    alpha_w: float = 0.0
    alpha_0: float = 0.0


@dataclass(frozen=True)
class FuzzyGain(Part):
    """The fuzzy-tuned gain of eq. (17): ``k(mT) = clamp(k((m-1)T) + delta k, k_min, k_max)``,
    not applied while ``|sigma(mT)| < dead_zone``.

    The paper sets no initial value, no bounds and no dead zone; see ``docs/paper.md`` ("Open
    parameters") and ``docs/guide/method.md`` ("The gain's dead zone").

    Parameters
    ----------
    tuner : FuzzyTuner
        The tuner giving delta k (the paper's Tables 1-2 by default).
    k0 : float
        k at t = 0.
    k_min, k_max : float
        The clamp.
    dead_zone : float
        The adaptation dead zone, in sigma's units, ``>= 0``: the gain is held while
        ``|sigma| < dead_zone``, so a steady sigma inside the boundary layer (a steady current
        met by the switching part) stops its growth. ``0.0``, the paper's law: always tuned.
    """

    core_type: ClassVar[str] = "fuzzy"
    field_prefix: ClassVar[str] = "gain"

    tuner: FuzzyTuner = field(default_factory=FuzzyTuner)
    k0: float = 0.0
    k_min: float = 0.0
    k_max: float = 50.0
    dead_zone: float = 0.0


Gain = FixedGain | BoundGain | FuzzyGain
#: The gain variants, in the core's order.
GAINS = (FixedGain, BoundGain, FuzzyGain)


@dataclass(frozen=True)
class Sign(Part):
    """The ideal switching function ``sgn(sigma)`` of eqs. (13) and (18) (sgn(0) = 0)."""

    core_type: ClassVar[str] = "sign"
    field_prefix: ClassVar[str] = "switching"


@dataclass(frozen=True)
class BoundaryLayer(Part):
    """``sat(sigma / phi)``: the boundary layer against chattering.

    Parameters
    ----------
    phi : float
        The layer's width, ``> 0``.
    """

    core_type: ClassVar[str] = "saturation"
    field_prefix: ClassVar[str] = "switching"

    phi: float = field(metadata={"core": "boundary_layer"})


Switching = Sign | BoundaryLayer
#: The switching-function variants, in the core's order.
SWITCHINGS = (Sign, BoundaryLayer)

# The old flat keywords of the fuzzy gain (``Scenario(k_max=...)``), still accepted.
FUZZY_KEYWORDS = ("tuner", "k0", "k_min", "k_max")


def as_gain(value: Any) -> Gain:
    """A gain variant from what the caller gave (a number is a :class:`FixedGain`, None the
    default :class:`FuzzyGain`).

    Parameters
    ----------
    value : Gain, float or None
        The gain.

    Returns
    -------
    Gain

    Raises
    ------
    ConfigError
        Anything else.
    """
    if isinstance(value, GAINS):
        return value
    if value is None:
        return FuzzyGain()
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return FixedGain(value)
    import numpy as np

    if isinstance(value, (np.integer, np.floating)):
        return FixedGain(value)  # type: ignore[arg-type]
    raise ConfigError(
        f"gain: expected FixedGain(k), BoundGain(alpha, ...), FuzzyGain(...) or a number, "
        f"got {show(value)}",
        field="gain",
    )


def as_switching(value: Any) -> Switching:
    """A switching function from what the caller gave (the old ``boundary_layer=`` spelling:
    None is :class:`Sign`, a number a :class:`BoundaryLayer`).

    Parameters
    ----------
    value : Switching, float or None
        The switching function or the boundary layer's width.

    Returns
    -------
    Switching
    """
    if isinstance(value, SWITCHINGS):
        return value
    if value is None:
        return Sign()
    return BoundaryLayer(value)


def with_fuzzy_keywords(gain: Gain, keywords: dict[str, Any]) -> Gain:
    """``gain`` with the old flat keywords (``tuner=``, ``k0=``, ``k_min=``, ``k_max=``)
    applied; refused, with the new spelling, when the gain is not fuzzy (they would be
    ignored)."""
    if "tuner" in keywords and keywords["tuner"] is None:
        if not isinstance(gain, FuzzyGain):
            keywords = {k: v for k, v in keywords.items() if k != "tuner"}  # "no tuner": right
        else:
            raise ConfigError(
                "tuner: a fuzzy-tuned gain needs a tuner; for a fixed gain give "
                "gain=FixedGain(k) (or gain=k)",
                field="tuner",
            )
    if not keywords:
        return gain
    tuner = keywords.get("tuner")
    if tuner is not None and not isinstance(tuner, FuzzyTuner):
        raise ConfigError(
            f"tuner: expected a frsmc.FuzzyTuner, got {type(tuner).__name__}", field="tuner"
        )
    name = next(iter(keywords))
    if not isinstance(gain, FuzzyGain):
        raise ConfigError(
            f"{name}: only the fuzzy-tuned gain has {name}, and the gain is "
            f"{type(gain).__name__}; give gain=FuzzyGain({name}=...) or leave {name} out",
            field=name,
        )
    return dataclasses.replace(gain, **keywords)
