"""References y_d(t), time profiles d(t) and disturbance terms w(t, x).

Each is a small frozen dataclass mirroring one variant of the core's tagged enums: its fields
are the variant's keys, and its ``to_config()`` (computed from the fields,
``frsmc._parts``) gives the core's configuration. The core validates the values (and names
the field) when a run is configured.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

from ._parts import Part

__all__ = [
    "RaisedSine",
    "StepReference",
    "ConstantReference",
    "TableReference",
    "ReferenceModel",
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


# ---------------------------------------------------------------- shaped references


@dataclass(frozen=True)
class ReferenceModel:
    """A step demand shaped by a marine reference model (Fossen 2021, ch. 12): the 3rd-order
    low-pass ``x_d''' + (2 zeta + 1) omega x_d'' + (2 zeta + 1) omega^2 x_d' + omega^3 x_d =
    omega^3 r`` (a mass-damper-spring cascaded with a first-order filter) with the velocity
    and the acceleration saturated, so that y_d(t) is one the vehicle can follow.

    The core integrates the model once when a run is built (RK4 at ``dt``) and reads it as a
    table (piecewise linear, with its exact slope): eq. (5) needs y_d only. The model travels
    to the core as these parameters, not as the table.

    Parameters
    ----------
    value : float
        The demand r after ``time``.
    initial : float
        y_d before ``time`` (and the model's initial state, at rest).
    time : float
        When the demand steps (s).
    omega : float
        Bandwidth (rad/s), ``> 0``.
    zeta : float
        Relative damping, ``> 0``.
    max_rate, max_accel : float, optional
        Saturation of dy_d/dt and d^2y_d/dt^2 (None: none).
    wrap : bool
        Treat y as a heading angle (rad): the model turns the shortest way, so 350 deg to
        10 deg is a 20-deg turn (the demand is ``initial`` plus the wrapped difference).
    t_final : float
        How long the table runs (s); held after it.
    dt : float
        Integration step of the model (s), within RK4's reach of the model's fastest pole:
        ``dt * omega * max(1, zeta + sqrt(zeta^2 - 1)) <= 1`` (refused beyond, naming
        ``reference.dt``; docs/digital.md).
    """

    #: Its ``type`` in scenario files (``[reference]`` with ``type = "reference_model"``).
    toml_type: ClassVar[str] = "reference_model"

    value: float
    initial: float = 0.0
    time: float = 0.0
    omega: float = 0.2
    zeta: float = 1.0
    max_rate: float | None = None
    max_accel: float | None = None
    wrap: bool = False
    t_final: float = 200.0
    dt: float = 0.01

    def __post_init__(self) -> None:
        from ._coerce import flag, real
        from .errors import ConfigError

        # Stored as coerced (floats, a bool): "yes" is not a flag, "30" not a number.
        for name in ("value", "initial", "time"):
            # A NaN here would reach the core as an entry of the table (reference.y[1]).
            object.__setattr__(
                self, name, real(getattr(self, name), f"reference.{name}", finite=True)
            )
        for name in ("omega", "zeta", "t_final", "dt"):
            v = real(getattr(self, name), f"reference.{name}", finite=True)
            if not v > 0.0:
                raise ConfigError(
                    f"reference.{name}: must be > 0, got {getattr(self, name)!r}",
                    field=f"reference.{name}",
                )
            object.__setattr__(self, name, v)
        for name in ("max_rate", "max_accel"):
            v = getattr(self, name)
            if v is not None:
                v = real(v, f"reference.{name}")
                if not v > 0.0:
                    raise ConfigError(
                        f"reference.{name}: must be > 0 (or None), got {getattr(self, name)!r}",
                        field=f"reference.{name}",
                    )
                object.__setattr__(self, name, v)
        object.__setattr__(self, "wrap", flag(self.wrap, "reference.wrap"))
        if self.t_final / self.dt > 1e6:
            raise ConfigError(
                f"reference.dt: t_final / dt = {self.t_final / self.dt:.3g} rows; at most 1e6",
                field="reference.dt",
            )
        _check_rk4_step(self.omega, self.zeta, self.dt)

    @property
    def target(self) -> float:
        """The demand the model converges to (with ``wrap``, the nearest equivalent angle)."""
        if not self.wrap:
            return float(self.value)
        turn = math.remainder(float(self.value) - float(self.initial), 2.0 * math.pi)
        return float(self.initial) + turn

    def trajectory(self) -> tuple[Any, Any, Any, Any]:
        """``(t, y_d, dy_d/dt, d^2y_d/dt^2)`` on the model's grid.

        Returns
        -------
        tuple of numpy.ndarray
            Read-only: computed once per model and kept (a Monte Carlo of a manoeuvre builds
            the same table for every run, 10^4 Python steps each).
        """
        cached = self.__dict__.get("_trajectory")
        if cached is None:
            cached = self._integrate()
            for arr in cached:
                arr.setflags(write=False)
            object.__setattr__(self, "_trajectory", cached)
        return cached

    def __getstate__(self) -> dict[str, Any]:
        # the cached table is rebuilt on demand, not pickled
        return {k: v for k, v in self.__dict__.items() if k != "_trajectory"}

    def _integrate(self) -> tuple[Any, Any, Any, Any]:
        from . import _frsmc

        # The core's integration, the one a run reads (this model travels to the core as
        # its parameters, to_config()).
        return _frsmc.reference_model_trajectory(self.to_config())

    def to_config(self) -> dict[str, Any]:
        """The core's configuration: the model's parameters (``type = "reference_model"``;
        the core integrates the table once when the run is built).

        Returns
        -------
        dict
        """
        return {
            "type": "reference_model",
            "value": self.target,
            "initial": float(self.initial),
            "time": float(self.time),
            "omega": float(self.omega),
            "zeta": float(self.zeta),
            "max_rate": self.max_rate,
            "max_accel": self.max_accel,
            "t_final": float(self.t_final),
            "dt": float(self.dt),
        }


def _check_rk4_step(omega: float, zeta: float, dt: float) -> None:
    """Refuses a ``ReferenceModel`` step that RK4 cannot follow.

    The model's poles are ``-omega`` and ``omega (-zeta +- sqrt(zeta^2 - 1))`` (its
    polynomial is ``(s + omega)(s^2 + 2 zeta omega s + omega^2)``), the fastest of magnitude
    ``p_max = omega max(1, zeta + sqrt(zeta^2 - 1))``. RK4 is unstable on a real pole for
    ``p dt > 2.785`` (``omega = 3, dt = 1``: a step to 1 becomes -2.2e6); just inside that,
    at ``zeta = 1`` (a triple pole) its amplification ``|R(p dt)| = 0.99`` per step and a step
    to 1 still swings to -6e4 first. ``p_max dt <= 1`` keeps each step's amplification near
    the exact ``exp(-p dt)`` (``R(-1) = 0.375``, ``exp(-1) = 0.368``; the step response within
    4 %): the bound refused beyond. The saturations only clip the rates, so they cannot
    restore it. Refusing (rather than integrating otherwise) keeps every table within the
    bound bit for bit.
    """
    from .errors import ConfigError

    p_max = omega * (zeta + math.sqrt(zeta * zeta - 1.0) if zeta > 1.0 else 1.0)
    if p_max * dt <= 1.0:
        return
    raise ConfigError(
        f"reference.dt: RK4 at dt = {dt:g} s cannot follow the model's fastest pole, "
        f"-{p_max:.4g} rad/s (omega = {omega:g} rad/s, zeta = {zeta:g}): dt * |p| = "
        f"{p_max * dt:.4g} > 1 (beyond 2.785 y_d grows without bound); use dt <= "
        f"{1.0 / p_max:.4g} s or a smaller reference.omega",
        field="reference.dt",
    )
