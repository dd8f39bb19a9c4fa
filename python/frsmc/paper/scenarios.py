"""The paper's two experiments (section IV) as scenarios, every default with its source.

The design is always made on the nominal model (``eta = 2``, ``da11 = 0``); ``eta`` and
``da11`` change the true plant only, as in the paper. The parameters the paper leaves open,
and the readings of its misprints, are in ``docs/paper.md``.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

from .. import _coerce
from .._format import show
from ..design import SurfaceDesign, root_locus_design
from ..errors import ConfigError
from ..law import FuzzyGain
from ..plant import Plant
from ..scenario import Scenario
from ..signals import Disturbance, OceanCurrent, ProfileDisturbance, Pulse, RaisedSine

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

#: Pass as ``disturbance=`` to leave the diving plant undisturbed.
NO_DISTURBANCE = None

#: The default bounded disturbance of the diving scenario (ours: Fig. 14's shape is not given),
#: d = 1 for 100 s <= t <= 120 s, after the dive.
FIG14_PULSE = Pulse(100.0, 120.0, 1.0)

_COMMON_SOURCES = {
    "tuner": "paper Table 2 and Fig. 5 (sets and rules); scaling gains sigma_scale=1, "
    "dsigma_scale=0.05, dk_scale=0.5 are ours (the paper gives none; docs/paper.md, "
    "'Open parameters')",
    "k0": "ours: 0 (the paper gives no initial gain)",
    "k_min": "ours: 0, a negative switching gain would push away from the surface",
    "k_max": "ours: 50, the paper sets no bound; an unbounded gain is a defect",
    "boundary_layer": "ours: Phi = 0.05 (the paper says a boundary layer is used, not its width)",
    "sample_time": "ours: T = 10 ms (the paper's T is not given)",
    "dt": "ours: RK4 with h = 1 ms, law evaluated in every stage",
}


_STEERING_B = (0.12, -0.15, 0.0)
_DIVING_B = (0.035, 0.0, 0.0)
_OUTPUT_C = (0.0, 0.0, 1.0)  # y = the last state: heading psi, depth z


@functools.lru_cache(maxsize=64)
def _cached_design(which: str, zeta: float, wn: float) -> SurfaceDesign:
    A = steering_matrix(2.0) if which == "steering" else diving_matrix(2.0, 0.0)
    b = _STEERING_B if which == "steering" else _DIVING_B
    return root_locus_design(A, b, _OUTPUT_C, zeta=zeta, wn=wn)


def _nominal_design(which: str, zeta: Any, wn: Any) -> SurfaceDesign:
    """The Steps 1-6 design on the nominal model (eta = 2, da11 = 0).

    Made once per specification: a sweep builds thousands of scenarios that share it, and the
    design is frozen (read-only arrays), so one object can serve them all. Anything but plain
    numbers goes to ``root_locus_design`` uncached, which names what is wrong with it.
    """
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (zeta, wn)):
        return _cached_design(which, float(zeta), float(wn))
    A = steering_matrix(2.0) if which == "steering" else diving_matrix(2.0, 0.0)
    b = _STEERING_B if which == "steering" else _DIVING_B
    return root_locus_design(A, b, _OUTPUT_C, zeta=zeta, wn=wn)


def steering_matrix(eta: float) -> np.ndarray:
    """A(eta) of eq. (1).

    Parameters
    ----------
    eta : float
        Speed ratio.

    Returns
    -------
    ndarray (3, 3)
    """
    return np.array(
        [[-0.27 * eta, 0.40 * eta, 0.0], [-0.05 * eta, -0.54 * eta, 0.0], [0.0, 1.0, 0.0]]
    )


def diving_matrix(eta: float, da11: float = 0.0) -> np.ndarray:
    """A(eta, da11) of eq. (2).

    Parameters
    ----------
    eta : float
        Speed ratio.
    da11 : float
        The uncertain ``delta a11``.

    Returns
    -------
    ndarray (3, 3)
    """
    return np.array([[-0.7 + da11, -0.3, 0.0], [1.0, 0.0, 0.0], [0.0, -1.832 * eta, 0.0]])


def eq19_reference(literal: bool = False) -> RaisedSine:
    """The steering reference of eq. (19): 0 -> pi/2 rad in 35 s.

    Parameters
    ----------
    literal : bool
        Keep the printed ``0.785`` amplitude with the hold at ``pi/2`` (a 0.0008 rad step at
        t = 35 s); the default uses ``pi/4``, which is continuous (``docs/paper.md``,
        "Errata").

    Returns
    -------
    RaisedSine
    """
    if literal:
        return RaisedSine(0.785, 35.0, hold=math.pi / 2)
    return RaisedSine(math.pi / 4, 35.0)


def eq25_reference(literal: bool = False) -> RaisedSine:
    """The diving reference of eq. (25): 0 -> 10.6 m.

    Parameters
    ----------
    literal : bool
        Keep the printed ``pi/55`` with the switch at t = 85 s, which jumps from 4.55 m to
        10.6 m; the default ``pi/85`` is continuous and agrees with the paper's pitch figures
        (``docs/paper.md``, "Errata").

    Returns
    -------
    RaisedSine
    """
    if literal:
        return RaisedSine(5.3, 55.0, switch_time=85.0, hold=10.6)
    return RaisedSine(5.3, 85.0)


def _speed_ratio(eta: Any) -> float:
    """``eta`` of eqs. (1)-(2): the vehicle's speed over the nominal one, > 0 (at eta <= 0 the
    vehicle stands or goes backwards, where the linear model does not hold)."""
    v = _coerce.real(eta, "eta", finite=True)
    if not v > 0.0:
        raise ConfigError(
            f"eta: the speed ratio must be > 0 (the paper's range is [1, 3]), got {show(v)}",
            field="eta",
        )
    return v


def paper_steering(
    eta: float = 2.0,
    current: float = 0.5,
    *,
    literal_reference: bool = False,
    zeta: float = 0.95,
    wn: float = 7.0,
    **changes: Any,
) -> Scenario:
    """Heading control of section IV.1: eq. (1) tracking eq. (19) under the ocean current.

    Parameters
    ----------
    eta : float
        Speed ratio of the true plant, > 0; in [1, 3] in the paper (the design uses eta = 2).
    current : float
        Current amplitude ``Vc`` of eq. (1) (ours: 0.5, the paper gives none); 0 for none.
    literal_reference : bool
        Use eq. (19) as printed (0.785 amplitude, a 0.0008 rad step at 35 s) instead of the
        continuous ``pi/4`` form.
    zeta, wn : float
        Dominant-pole specification (paper: 0.95 and 7).
    **changes
        Any other :class:`Scenario` field.

    Returns
    -------
    Scenario

    Raises
    ------
    ConfigError
        ``eta`` not > 0, ``current`` negative, or either not a finite number.
    """
    eta = _speed_ratio(eta)
    current = _coerce.real(current, "current", finite=True)
    if current < 0.0:
        raise ConfigError(
            f"current: the current's amplitude Vc must be >= 0, got {show(current)}",
            field="current",
        )
    plant = Plant(
        steering_matrix(eta),
        np.array(_STEERING_B),
        np.array(_OUTPUT_C),
        A_nominal=steering_matrix(2.0),
    )
    design = _nominal_design("steering", zeta, wn)
    disturbances: tuple[Disturbance, ...] = ()
    if current:
        # eq. (1): w = -[-0.27 eta, -0.05 eta, 0]^T Vc sin(pi/2 - psi)
        disturbances = (OceanCurrent([0.27 * eta, 0.05 * eta, 0.0], current, math.pi / 2, 2),)
    sources = dict(_COMMON_SOURCES)
    sources.update(
        {
            "plant": f"paper eq. (1) at eta = {eta}; nominal A_o at eta = 2 (section III.1)",
            "design": f"paper Steps 1-6 with zeta = {zeta}, wn = {wn} (section IV.1)",
            "reference": "paper eq. (19); amplitude pi/4 (continuous) is ours, the printed "
            "0.785 with literal_reference=True",
            "disturbances": f"paper eq. (1) ocean current; Vc = {current} is ours",
            "t_final": "ours: 60 s (the figures show the 35 s turn and the hold)",
        }
    )
    fields: dict[str, Any] = {
        "plant": plant,
        "design": design,
        "reference": eq19_reference(literal=literal_reference),
        "disturbances": disturbances,
        "gain": FuzzyGain(),
        "t_final": 60.0,
        "name": f"steering eta={eta:g}",
        "state_names": ("v", "r", "psi"),
        "state_units": ("m/s", "rad/s", "rad"),
        "input_name": "delta_r",
        "input_unit": "rad",
        "output_name": "psi",
        "sources": sources,
    }
    fields.update(changes)
    return Scenario(**fields)


def paper_diving(
    eta: float = 2.0,
    da11: float = 0.0,
    disturbance: Any = FIG14_PULSE,
    *,
    literal_reference: bool = False,
    zeta: float = 0.9,
    wn: float = 0.5,
    **changes: Any,
) -> Scenario:
    """Depth control of section IV.2: eq. (2) tracking eq. (25).

    Parameters
    ----------
    eta : float
        Speed ratio of the true plant, > 0 (the design uses eta = 2).
    da11 : float
        The uncertain ``delta a11`` of eq. (2), ``|da11| <= 0.1``.
    disturbance : Profile or None
        The bounded d(t) of eq. (2), entering along ``[0.05, 0, 0]``. The paper does not give
        Fig. 14's shape; ours is a unit pulse for 100 s <= t <= 120 s, after the dive.
        None for no disturbance.
    literal_reference : bool
        Use eq. (25) as printed (``pi/55`` with the switch at 85 s, a jump from 4.55 m to
        10.6 m) instead of the continuous ``pi/85`` reading.
    zeta, wn : float
        Dominant-pole specification (paper: 0.9 and 0.5).
    **changes
        Any other :class:`Scenario` field.

    Returns
    -------
    Scenario

    Raises
    ------
    ConfigError
        ``eta`` not > 0, or ``eta`` or ``da11`` not a finite number.
    """
    eta = _speed_ratio(eta)
    da11 = _coerce.real(da11, "da11", finite=True)
    plant = Plant(
        diving_matrix(eta, da11),
        np.array(_DIVING_B),
        np.array(_OUTPUT_C),
        A_nominal=diving_matrix(2.0, 0.0),
    )
    design = _nominal_design("diving", zeta, wn)
    disturbances: tuple[Disturbance, ...] = ()
    if disturbance is not None:
        disturbances = (ProfileDisturbance([0.05, 0.0, 0.0], disturbance),)
    sources = dict(_COMMON_SOURCES)
    sources.update(
        {
            "plant": f"paper eq. (2) at eta = {eta}, da11 = {da11}; nominal at eta = 2, da11 = 0",
            "design": f"paper Steps 1-6 with zeta = {zeta}, wn = {wn} (section IV.2)",
            "reference": "paper eq. (25) read with pi/85 (continuous; docs/paper.md, 'Errata'); "
            "the printed pi/55 with literal_reference=True",
            "disturbances": "paper eq. (2) direction [0.05, 0, 0]; the pulse d = 1 on "
            "[100, 120] s is ours (Fig. 14's shape is not given)",
            "t_final": "ours: 160 s (dive, disturbance, recovery)",
        }
    )
    fields: dict[str, Any] = {
        "plant": plant,
        "design": design,
        "reference": eq25_reference(literal=literal_reference),
        "disturbances": disturbances,
        "gain": FuzzyGain(),
        "t_final": 160.0,
        "name": f"diving eta={eta:g}",
        "state_names": ("q", "theta", "z"),
        "state_units": ("rad/s", "rad", "m"),
        "input_name": "delta_s",
        "input_unit": "rad",
        "output_name": "z",
        "sources": sources,
    }
    fields.update(changes)
    return Scenario(**fields)
