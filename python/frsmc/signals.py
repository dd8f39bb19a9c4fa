"""References y_d(t), time profiles d(t) and disturbance terms w(t, x).

Each is a small frozen dataclass whose ``to_config()`` gives the core's schema; the core
validates the values (and names the field) when a run is configured.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._arrays import as_array, as_float
from .errors import ConfigError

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
]


def _vec(v: Any, field: str) -> list[float]:
    return as_array(v, field, ndim=1).tolist()


def _index(v: Any, field: str) -> int:
    """A state index: a whole number (``int()`` would truncate 1.5 silently)."""
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
        raise ConfigError(
            f"{field}: expected a whole number (a state index), got {v!r}", field=field
        )
    return int(v)


# ---------------------------------------------------------------- references


@dataclass(frozen=True)
class RaisedSine:
    """``offset + A sin(pi t / duration + 1.5 pi) + A`` up to ``switch_time``, then ``hold``.

    The ramp-and-hold of eqs. (19) and (25). ``switch_time`` defaults to ``duration`` and
    ``hold`` to ``offset + 2 A`` (the continuous form).
    """

    amplitude: float
    duration: float
    switch_time: float | None = None
    hold: float | None = None
    offset: float = 0.0

    def to_config(self) -> dict[str, Any]:
        return {
            "type": "raised_sine",
            "amplitude": as_float(self.amplitude, "reference.amplitude"),
            "duration": as_float(self.duration, "reference.duration"),
            "switch_time": None
            if self.switch_time is None
            else as_float(self.switch_time, "reference.switch_time"),
            "hold": None if self.hold is None else as_float(self.hold, "reference.hold"),
            "offset": as_float(self.offset, "reference.offset"),
        }

    @classmethod
    def eq19(cls, literal: bool = False) -> RaisedSine:
        """Steering reference (19): 0 -> pi/2 rad in 35 s.

        ``literal=True`` keeps the printed ``0.785`` amplitude with the hold at ``pi/2``
        (a 0.0008 rad step at t = 35 s); the default uses ``pi/4``, which is continuous.
        """
        if literal:
            return cls(0.785, 35.0, hold=math.pi / 2)
        return cls(math.pi / 4, 35.0)

    @classmethod
    def eq25(cls, literal: bool = False) -> RaisedSine:
        """Diving reference (25): 0 -> 10.6 m.

        The printed ``pi/55`` with the switch at t = 85 s jumps from 4.55 m to 10.6 m;
        ``literal=True`` keeps it. The default ``pi/85`` is continuous and agrees with the
        paper's pitch figures (notes section 5).
        """
        if literal:
            return cls(5.3, 55.0, switch_time=85.0, hold=10.6)
        return cls(5.3, 85.0)


@dataclass(frozen=True)
class StepReference:
    """``initial`` before ``time``, ``value`` from then on."""

    value: float
    time: float = 0.0
    initial: float = 0.0

    def to_config(self) -> dict[str, Any]:
        return {
            "type": "step",
            "time": as_float(self.time, "reference.time"),
            "value": as_float(self.value, "reference.value"),
            "initial": as_float(self.initial, "reference.initial"),
        }


@dataclass(frozen=True)
class ConstantReference:
    """A constant set point."""

    value: float

    def to_config(self) -> dict[str, Any]:
        return {"type": "constant", "value": as_float(self.value, "reference.value")}


@dataclass(frozen=True)
class TableReference:
    """Linear interpolation in ``(t, y)``, held outside the table."""

    t: Sequence[float]
    y: Sequence[float]

    def to_config(self) -> dict[str, Any]:
        return {"type": "table", "t": _vec(self.t, "reference.t"), "y": _vec(self.y, "reference.y")}


Reference = RaisedSine | StepReference | ConstantReference | TableReference

# ---------------------------------------------------------------- time profiles


@dataclass(frozen=True)
class ConstantProfile:
    """d(t) = value."""

    value: float

    def to_config(self) -> dict[str, Any]:
        return {"type": "constant", "value": as_float(self.value, "profile.value")}


@dataclass(frozen=True)
class StepProfile:
    """d(t) = 0 before ``time``, ``value`` after."""

    time: float
    value: float

    def to_config(self) -> dict[str, Any]:
        return {
            "type": "step",
            "time": as_float(self.time, "profile.time"),
            "value": as_float(self.value, "profile.value"),
        }


@dataclass(frozen=True)
class Pulse:
    """d(t) = ``value`` for ``start <= t <= end``, else 0 (a bounded disturbance, Fig. 14)."""

    start: float
    end: float
    value: float = 1.0

    def to_config(self) -> dict[str, Any]:
        return {
            "type": "pulse",
            "start": as_float(self.start, "profile.start"),
            "end": as_float(self.end, "profile.end"),
            "value": as_float(self.value, "profile.value"),
        }


@dataclass(frozen=True)
class Sine:
    """d(t) = amplitude sin(omega t + phase)."""

    amplitude: float
    omega: float
    phase: float = 0.0

    def to_config(self) -> dict[str, Any]:
        return {
            "type": "sine",
            "amplitude": as_float(self.amplitude, "profile.amplitude"),
            "omega": as_float(self.omega, "profile.omega"),
            "phase": as_float(self.phase, "profile.phase"),
        }


@dataclass(frozen=True)
class SumOfSines:
    """d(t) = sum_i a_i sin(omega_i t + phi_i)."""

    amplitudes: Sequence[float]
    omegas: Sequence[float]
    phases: Sequence[float] | None = None

    def to_config(self) -> dict[str, Any]:
        return {
            "type": "sum_of_sines",
            "amplitudes": _vec(self.amplitudes, "profile.amplitudes"),
            "omegas": _vec(self.omegas, "profile.omegas"),
            "phases": None if self.phases is None else _vec(self.phases, "profile.phases"),
        }


@dataclass(frozen=True)
class TableProfile:
    """Piecewise-linear d(t), held outside the table."""

    t: Sequence[float]
    y: Sequence[float]

    def to_config(self) -> dict[str, Any]:
        return {"type": "table", "t": _vec(self.t, "profile.t"), "y": _vec(self.y, "profile.y")}


Profile = ConstantProfile | StepProfile | Pulse | Sine | SumOfSines | TableProfile

# ---------------------------------------------------------------- disturbance terms


@dataclass(frozen=True)
class ProfileDisturbance:
    """``vector * d(t)``, as the ``[0.05, 0, 0]^T d`` of eq. (2)."""

    vector: Sequence[float]
    profile: Profile

    def to_config(self) -> dict[str, Any]:
        return {
            "type": "profile",
            "vector": _vec(self.vector, "disturbance.vector"),
            "profile": self.profile.to_config(),
        }


@dataclass(frozen=True)
class OceanCurrent:
    """``vector * amplitude * sin(phase - x[state])``: the current of eq. (1).

    In eq. (1) the vector is ``-[-0.27 eta, -0.05 eta, 0]``, the amplitude ``Vc``, the phase
    ``pi/2`` and the state the heading (index 2).
    """

    vector: Sequence[float]
    amplitude: float
    phase: float = math.pi / 2
    state: int = 2

    def to_config(self) -> dict[str, Any]:
        return {
            "type": "state_sine",
            "vector": _vec(self.vector, "disturbance.vector"),
            "amplitude": as_float(self.amplitude, "disturbance.amplitude"),
            "phase": as_float(self.phase, "disturbance.phase"),
            "state": _index(self.state, "disturbance.state"),
        }


@dataclass(frozen=True)
class ConstantDisturbance:
    """A constant vector."""

    vector: Sequence[float]

    def to_config(self) -> dict[str, Any]:
        return {"type": "constant", "vector": _vec(self.vector, "disturbance.vector")}


Disturbance = ProfileDisturbance | OceanCurrent | ConstantDisturbance
