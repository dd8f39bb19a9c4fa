"""The paper's two experiments (section IV) as scenarios, every default with its source.

The design is always made on the nominal model (``eta = 2``, ``da11 = 0``); ``eta`` and
``da11`` change the true plant only, as in the paper.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

from .design import SurfaceDesign, root_locus_design
from .plant import Plant
from .scenario import Scenario
from .signals import Disturbance, OceanCurrent, ProfileDisturbance, Pulse, RaisedSine
from .tuner import FuzzyTuner

__all__ = [
    "paper_steering",
    "paper_diving",
    "steering_matrix",
    "diving_matrix",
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
    "dsigma_scale=0.05, dk_scale=0.5 are ours (the paper gives none; paper-notes section 6)",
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
    """A(eta) of eq. (1)."""
    return np.array(
        [[-0.27 * eta, 0.40 * eta, 0.0], [-0.05 * eta, -0.54 * eta, 0.0], [0.0, 1.0, 0.0]]
    )


def diving_matrix(eta: float, da11: float = 0.0) -> np.ndarray:
    """A(eta, da11) of eq. (2)."""
    return np.array([[-0.7 + da11, -0.3, 0.0], [1.0, 0.0, 0.0], [0.0, -1.832 * eta, 0.0]])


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
        Speed ratio of the true plant, in [1, 3] in the paper (the design uses eta = 2).
    current : float
        Current amplitude ``Vc`` of eq. (1) (ours: 0.5, the paper gives none); 0 for none.
    literal_reference : bool
        Use eq. (19) as printed (0.785 amplitude, a 0.0008 rad step at 35 s) instead of the
        continuous ``pi/4`` form.
    zeta, wn : float
        Dominant-pole specification (paper: 0.95 and 7).
    **changes
        Any other :class:`Scenario` field.
    """
    plant = Plant(steering_matrix(eta), _STEERING_B, _OUTPUT_C, A_nominal=steering_matrix(2.0))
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
        "reference": RaisedSine.eq19(literal=literal_reference),
        "disturbances": disturbances,
        "tuner": FuzzyTuner(),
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
        Speed ratio of the true plant (the design uses eta = 2).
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
    """
    plant = Plant(diving_matrix(eta, da11), _DIVING_B, _OUTPUT_C, A_nominal=diving_matrix(2.0, 0.0))
    design = _nominal_design("diving", zeta, wn)
    disturbances: tuple[Disturbance, ...] = ()
    if disturbance is not None:
        disturbances = (ProfileDisturbance([0.05, 0.0, 0.0], disturbance),)
    sources = dict(_COMMON_SOURCES)
    sources.update(
        {
            "plant": f"paper eq. (2) at eta = {eta}, da11 = {da11}; nominal at eta = 2, da11 = 0",
            "design": f"paper Steps 1-6 with zeta = {zeta}, wn = {wn} (section IV.2)",
            "reference": "paper eq. (25) read with pi/85 (continuous; paper-notes section 5); "
            "the printed pi/55 with literal_reference=True",
            "disturbances": "paper eq. (2) direction [0.05, 0, 0]; the pulse d = 1 on "
            "[100, 120] s is ours (Fig. 14's shape is not given)",
            "t_final": "ours: 160 s (dive, disturbance, recovery)",
        }
    )
    fields: dict[str, Any] = {
        "plant": plant,
        "design": design,
        "reference": RaisedSine.eq25(literal=literal_reference),
        "disturbances": disturbances,
        "tuner": FuzzyTuner(),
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
