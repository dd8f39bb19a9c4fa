"""References y_d(t), time profiles d(t) and disturbance terms w(t, x).

Each is a small frozen dataclass mirroring one variant of the core's tagged enums: its fields
are the variant's keys, and its ``to_config()`` (computed from the fields,
``frsmc._parts``) gives the core's configuration. The core validates the values (and names
the field) when a run is configured.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

from ._parts import Part

__all__ = [
    "RaisedSine",
    "StepReference",
    "ConstantReference",
    "TableReference",
    "ConstantProfile",
    "StepProfile",
    "Pulse",
    "Sine",
    "SumOfSines",
    "TableProfile",
    "ProfileDisturbance",
    "OceanCurrent",
    "ConstantDisturbance",
    "Reference",
    "Profile",
    "Disturbance",
    "REFERENCES",
    "PROFILES",
    "DISTURBANCES",
]


# ---------------------------------------------------------------- references


@dataclass(frozen=True)
class RaisedSine(Part):
    """``offset + A sin(pi t / duration + 1.5 pi) + A`` up to ``switch_time``, then ``hold``.

    The ramp-and-hold shape of the paper's references, eqs. (19) and (25).

    Parameters
    ----------
    amplitude : float
        ``A``; the output travels ``2 A``.
    duration : float
        Length of the half-period ramp (s).
    switch_time : float, optional
        When the hold starts (s); ``duration`` when omitted.
    hold : float, optional
        The value held after ``switch_time``; ``offset + 2 A`` (the continuous form) when
        omitted.
    offset : float
        The starting value.
    """

    core_type: ClassVar[str] = "raised_sine"
    field_prefix: ClassVar[str] = "reference"

    amplitude: float
    duration: float
    switch_time: float | None = None
    hold: float | None = None
    offset: float = 0.0


@dataclass(frozen=True)
class StepReference(Part):
    """``initial`` before ``time``, ``value`` from then on.

    Parameters
    ----------
    value : float
        The value after the step.
    time : float
        When the step happens (s).
    initial : float
        The value before it.
    """

    core_type: ClassVar[str] = "step"
    field_prefix: ClassVar[str] = "reference"

    value: float
    time: float = 0.0
    initial: float = 0.0


@dataclass(frozen=True)
class ConstantReference(Part):
    """A constant set point.

    Parameters
    ----------
    value : float
        The set point.
    """

    core_type: ClassVar[str] = "constant"
    field_prefix: ClassVar[str] = "reference"

    value: float


@dataclass(frozen=True)
class TableReference(Part):
    """Linear interpolation in ``(t, y)``, held outside the table.

    Parameters
    ----------
    t : sequence of float
        Times (s), increasing.
    y : sequence of float
        Values at those times.
    """

    core_type: ClassVar[str] = "table"
    field_prefix: ClassVar[str] = "reference"

    t: Sequence[float]
    y: Sequence[float]


Reference = RaisedSine | StepReference | ConstantReference | TableReference
#: The reference variants, in the core's order.
REFERENCES = (RaisedSine, StepReference, ConstantReference, TableReference)

# ---------------------------------------------------------------- time profiles


@dataclass(frozen=True)
class ConstantProfile(Part):
    """d(t) = value.

    Parameters
    ----------
    value : float
        The constant.
    """

    core_type: ClassVar[str] = "constant"
    field_prefix: ClassVar[str] = "profile"

    value: float


@dataclass(frozen=True)
class StepProfile(Part):
    """d(t) = 0 before ``time``, ``value`` after.

    Parameters
    ----------
    time : float
        When the step happens (s).
    value : float
        The value after it.
    """

    core_type: ClassVar[str] = "step"
    field_prefix: ClassVar[str] = "profile"

    time: float
    value: float


@dataclass(frozen=True)
class Pulse(Part):
    """d(t) = ``value`` for ``start <= t <= end``, else 0 (a bounded disturbance).

    Parameters
    ----------
    start, end : float
        The interval (s).
    value : float
        The value on it.
    """

    core_type: ClassVar[str] = "pulse"
    field_prefix: ClassVar[str] = "profile"

    start: float
    end: float
    value: float = 1.0


@dataclass(frozen=True)
class Sine(Part):
    """d(t) = amplitude sin(omega t + phase).

    Parameters
    ----------
    amplitude : float
        The amplitude.
    omega : float
        Angular frequency (rad/s).
    phase : float
        Phase (rad).
    """

    core_type: ClassVar[str] = "sine"
    field_prefix: ClassVar[str] = "profile"

    amplitude: float
    omega: float
    phase: float = 0.0


@dataclass(frozen=True)
class SumOfSines(Part):
    """d(t) = sum_i a_i sin(omega_i t + phi_i).

    Parameters
    ----------
    amplitudes : sequence of float
        ``a_i``.
    omegas : sequence of float
        ``omega_i`` (rad/s), one per amplitude.
    phases : sequence of float, optional
        ``phi_i`` (rad); zeros when omitted.
    """

    core_type: ClassVar[str] = "sum_of_sines"
    field_prefix: ClassVar[str] = "profile"

    amplitudes: Sequence[float]
    omegas: Sequence[float]
    phases: Sequence[float] | None = None


@dataclass(frozen=True)
class TableProfile(Part):
    """Piecewise-linear d(t), held outside the table.

    Parameters
    ----------
    t : sequence of float
        Times (s), increasing.
    y : sequence of float
        Values at those times.
    """

    core_type: ClassVar[str] = "table"
    field_prefix: ClassVar[str] = "profile"

    t: Sequence[float]
    y: Sequence[float]


Profile = ConstantProfile | StepProfile | Pulse | Sine | SumOfSines | TableProfile
#: The time-profile variants, in the core's order.
PROFILES = (ConstantProfile, StepProfile, Pulse, Sine, SumOfSines, TableProfile)

# ---------------------------------------------------------------- disturbance terms


@dataclass(frozen=True)
class ProfileDisturbance(Part):
    """``vector * d(t)``, as the ``[0.05, 0, 0]^T d`` of eq. (2).

    Parameters
    ----------
    vector : sequence of float (n,)
        The direction in the state space.
    profile : Profile
        The time profile d(t).
    """

    core_type: ClassVar[str] = "profile"
    field_prefix: ClassVar[str] = "disturbance"

    vector: Sequence[float]
    profile: Profile


@dataclass(frozen=True)
class OceanCurrent(Part):
    """``vector * amplitude * sin(phase - x[state])``: a current seen from a turning vehicle.

    In eq. (1) the vector is ``-[-0.27 eta, -0.05 eta, 0]``, the amplitude ``Vc``, the phase
    ``pi/2`` and the state the heading (index 2).

    Parameters
    ----------
    vector : sequence of float (n,)
        The direction in the state space.
    amplitude : float
        The current's amplitude.
    phase : float
        Phase (rad).
    state : int
        The index (0-based) of the angle the current is seen under.
    """

    core_type: ClassVar[str] = "state_sine"
    toml_type: ClassVar[str] = "ocean_current"
    field_prefix: ClassVar[str] = "disturbance"

    vector: Sequence[float]
    amplitude: float
    phase: float = 1.5707963267948966  # pi/2
    state: int = 2


@dataclass(frozen=True)
class ConstantDisturbance(Part):
    """A constant vector.

    Parameters
    ----------
    vector : sequence of float (n,)
        The disturbance.
    """

    core_type: ClassVar[str] = "constant"
    field_prefix: ClassVar[str] = "disturbance"

    vector: Sequence[float]


Disturbance = ProfileDisturbance | OceanCurrent | ConstantDisturbance
#: The disturbance variants, in the core's order.
DISTURBANCES = (ProfileDisturbance, OceanCurrent, ConstantDisturbance)
