"""The conventional baseline autopilot of the REMUS 100 and closed-loop vehicle runs.

The baseline is the pair of autopilots that Fossen (2021) publishes with the REMUS 100 model
in his Python Vehicle Simulator: depth by successive loop closure on the stern plane, heading
by the integral sliding-mode controller of eq. (16.479) on the rudder, the propeller at a
commanded rpm. Both run in the Rust core as discrete controllers sampled every
``sample_time`` with their commands held in between.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _coerce, _frsmc
from .._pickle import freeze_arrays, reduce_frozen
from ..errors import ConfigError
from .model import (
    COMMAND_NAMES,
    COMMAND_UNITS,
    STATE_NAMES,
    STATE_UNITS,
    VehicleModel,
    finite_real,
)
from .run import NO_BOUND, Steps, Table, command_profile, roles_of

__all__ = ["BaselineAutopilot", "AutopilotRun", "fly", "GAIN_UNITS", "SIGNAL_UNITS", "STEPPINGS"]

_DEFAULTS: dict[str, dict[str, float]] = {
    channel: dict(gains) for channel, gains in _frsmc.default_baseline_config().items()
}
_CHANNEL_OF: dict[str, str] = {g: ch for ch, gains in _DEFAULTS.items() for g in gains}

#: Unit of each gain of :class:`BaselineAutopilot`.
GAIN_UNITS: dict[str, str] = {
    "wn_d_z": "rad/s",
    "kp_z": "rad/m",
    "t_z": "s",
    "kp_theta": "rad/rad",
    "kd_theta": "s",
    "ki_theta": "1/s",
    "k_w": "rad s/m",
    "wn_d": "rad/s",
    "zeta_d": "1",
    "r_max": "rad/s",
    "lam": "rad/s",
    "phi_b": "rad/s",
    "k_d": "1",
    "k_sigma": "rad/s",
    "k_nomoto": "1/s",
    "t_nomoto": "s",
}

#: Units of the autopilot's recorded internal signals.
SIGNAL_UNITS: dict[str, str] = {
    "z_d": "m",
    "theta_d": "rad",
    "psi_d": "rad",
    "r_d": "rad/s",
    "sigma_psi": "rad/s",
}

#: The integrators of :func:`fly`.
STEPPINGS: tuple[str, ...] = ("rk4", "reference")


def _caller_field(field_: str | None) -> str | None:
    """The core names a gain ``depth.kp_theta`` (or ``autopilot.depth.kp_theta``); the caller
    wrote ``kp_theta=``."""
    if field_ is None:
        return None
    parts = field_.split(".")
    if parts[0] == "autopilot":
        parts = parts[1:]
    if len(parts) == 2 and parts[0] in _DEFAULTS:
        return parts[1]
    return field_


def _renamed(exc: ConfigError, new: str | None) -> ConfigError:
    old = exc.field or ""
    message = str(exc)
    if new is not None and old and message.startswith(old):
        message = new + message[len(old) :]
    return type(exc)(message, field=new)


class BaselineAutopilot:
    """The REMUS 100 depth and heading autopilots of Fossen (2021), the published gains as
    defaults.

    Depth, by successive loop closure (Fossen 2021, PID control): the depth demand ``z_ref``
    through the low-pass filter ``z_d[k] = exp(-T wn_d_z) z_d[k-1] + (1 - exp(-T wn_d_z))
    z_ref``, an outer PI loop commanding the pitch ``theta_d = kp_z ((z - z_d) + z_int /
    t_z)``, an inner PID loop on pitch with heave-velocity feedback ``tau = -kp_theta
    ssa(theta - theta_d) - kd_theta q - ki_theta theta_int - k_w w`` and the stern-plane
    command ``delta_s_c = -tau``.

    Heading, by the integral sliding-mode controller of Fossen (2021), eq. (16.479), on the
    Nomoto model ``t_nomoto r' + r = k_nomoto delta``: with ``e = ssa(psi - psi_d)``,
    ``sigma = (r - r_d) + 2 lam e + lam^2 int(e)`` and the rudder command
    ``(t_nomoto r_r' + r_r - k_d sigma - k_sigma sat(sigma / phi_b)) / k_nomoto``, where
    ``psi_d, r_d`` come from a third-order reference model of ``psi_ref`` (natural
    frequency ``wn_d``, damping ``zeta_d``, yaw rate limited to ``r_max``).

    Both filters start at the measured state of the first sample (the reference
    implementation starts them at zero, where its runs start). The commands are clamped to
    the fins' travel by the run.

    Parameters
    ----------
    **gains : float
        Any of the gains below; the others keep the published values.

        Depth channel:

        - ``wn_d_z`` (rad/s, > 0, default 0.02): natural frequency of the depth-demand filter;
        - ``kp_z`` (rad/m, >= 0, default 0.1): outer-loop proportional gain, depth to pitch;
        - ``t_z`` (s, > 0, default 100): outer-loop integral time;
        - ``kp_theta`` (rad/rad, >= 0, default 5): inner-loop proportional gain on pitch;
        - ``kd_theta`` (s, >= 0, default 2): inner-loop gain on the pitch rate q;
        - ``ki_theta`` (1/s, >= 0, default 0.3): inner-loop integral gain on pitch;
        - ``k_w`` (rad s/m, >= 0, default 5): heave-velocity feedback gain.

        Heading channel:

        - ``wn_d`` (rad/s, > 0, default 0.1): reference-model natural frequency;
        - ``zeta_d`` (> 0, default 1): reference-model damping ratio;
        - ``r_max`` (rad/s, > 0, default 5 deg/s): reference-model yaw-rate limit;
        - ``lam`` (rad/s, > 0, default 0.1): sliding-surface bandwidth lambda;
        - ``phi_b`` (rad/s, > 0, default 0.1): boundary-layer thickness on sigma;
        - ``k_d`` (dimensionless, >= 0, default 0.5): linear gain on sigma;
        - ``k_sigma`` (rad/s, >= 0, default 0.05): switching gain;
        - ``k_nomoto`` (1/s, > 0, default 0.25): Nomoto gain K (yaw rate per rudder angle);
        - ``t_nomoto`` (s, >= 0, default 1): Nomoto time constant T.

    Raises
    ------
    ConfigError
        An unknown gain, a value that is not a finite number, or one out of its range (a
        negative gain, a zero time constant, ...); ``field`` names the gain.

    Notes
    -----
    T. I. Fossen, *Handbook of Marine Craft Hydrodynamics and Motion Control*, 2nd ed., Wiley
    2021: the integral SMC is eq. (16.479); the reference model and ``ssa`` (the smallest
    signed angle) are those of his toolboxes.
    """

    def __init__(self, **gains: float) -> None:
        config = {ch: dict(values) for ch, values in _DEFAULTS.items()}
        for name, value in gains.items():
            if name not in _CHANNEL_OF:
                known = ", ".join(sorted(_CHANNEL_OF))
                raise ConfigError(
                    f"{name}: not a gain of the baseline autopilot (known: {known}), got {value!r}",
                    field=name,
                )
            if isinstance(value, (bool, np.bool_)):
                raise ConfigError(f"{name}: must be a number, got {value!r}", field=name)
            config[_CHANNEL_OF[name]][name] = finite_real(name, value)
        try:
            _frsmc.check_baseline_config(config)
        except ConfigError as exc:
            raise _renamed(exc, _caller_field(exc.field)) from None
        self._config = config

    @staticmethod
    def defaults() -> dict[str, float]:
        """The published gains.

        Returns
        -------
        dict
            Gain name to value (units in ``frsmc.vehicles.GAIN_UNITS``).
        """
        return {g: v for gains in _DEFAULTS.values() for g, v in gains.items()}

    @property
    def gains(self) -> dict[str, float]:
        """Every gain, by name (units in ``frsmc.vehicles.GAIN_UNITS``)."""
        return {g: v for gains in self._config.values() for g, v in gains.items()}

    def to_config(self) -> dict[str, dict[str, float]]:
        """The core's configuration, ``{"depth": {...}, "heading": {...}}``.

        Returns
        -------
        dict
            A copy of the nested gains.
        """
        return {ch: dict(values) for ch, values in self._config.items()}

    def __eq__(self, other: object) -> bool:
        """Equal when every gain is."""
        if not isinstance(other, BaselineAutopilot):
            return NotImplemented
        return self._config == other._config

    def __hash__(self) -> int:
        """A hash of the gains."""
        return hash(tuple(sorted(self.gains.items())))

    def __repr__(self) -> str:
        changed = {g: v for g, v in self.gains.items() if v != self.defaults()[g]}
        args = ", ".join(f"{g}={v!r}" for g, v in changed.items())
        return f"BaselineAutopilot({args})"


@dataclass(frozen=True, eq=False)
class AutopilotRun:
    """A recorded closed-loop run, at the autopilot's samples.

    Attributes
    ----------
    t : ndarray, shape (S,)
        Sample times (s).
    x : ndarray, shape (15, S)
        States in ``frsmc.vehicles.STATE_NAMES`` order (the fins' actual angles are
        ``delta_r`` and ``delta_s``).
    u : ndarray, shape (3, S)
        Commands sent to the vehicle in ``frsmc.vehicles.COMMAND_NAMES`` order, after the
        clamp to the actuator limits: at each sample the command held from then on.
    signals : ndarray, shape (K, S)
        The autopilot's internal signals, named by ``signal_names`` (units in
        ``frsmc.vehicles.SIGNAL_UNITS``): the filtered depth demand ``z_d``, the pitch command
        ``theta_d``, the heading reference ``psi_d`` and ``r_d``, the sliding variable
        ``sigma_psi``.
    signal_names : tuple of str
        Names of the rows of ``signals``.
    metrics : dict
        Per channel (``"heading"``, ``"depth"``): ``settling_time`` (s, to the band of 2 % of
        the travel; inf when not settled at the end), ``overshoot`` (beyond the set point, in
        the direction of travel; m or rad), ``iae`` (m s or rad s), ``max_abs_fin`` (peak
        actual fin angle, rad), ``fin_total_variation`` (of the actual fin angle, rad),
        ``saturation_time`` (time with the fin command at its limit, s), ``final_value`` (the
        output at the end; m or rad). Accumulated at every integration step.
    steps : int
        Integration steps taken.
    dt : float
        Integration step (s).
    stepping : str
        ``"rk4"`` or ``"reference"``.
    config : dict
        The core configuration that produced it.
    """

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    signals: np.ndarray
    signal_names: tuple[str, ...]
    metrics: dict[str, dict[str, float]]
    steps: int
    dt: float
    stepping: str
    config: dict = field(repr=False)

    state_names = STATE_NAMES
    command_names = COMMAND_NAMES
    state_units = STATE_UNITS
    command_units = COMMAND_UNITS
    signal_units = SIGNAL_UNITS

    def __post_init__(self) -> None:
        # a run's series are read-only, as a SimulationResult's
        freeze_arrays(self)

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor, its arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def __getitem__(self, name: str) -> np.ndarray:
        """A state, command or signal series by name (``run["z"]``, ``run["delta_s_c"]``,
        ``run["psi_d"]``)."""
        if name in STATE_NAMES:
            return self.x[STATE_NAMES.index(name)]
        if name in COMMAND_NAMES:
            return self.u[COMMAND_NAMES.index(name)]
        if name in self.signal_names:
            return self.signals[self.signal_names.index(name)]
        raise KeyError(name)

    def unit(self, name: str) -> str:
        """The unit of a series, by the names that indexing takes.

        Parameters
        ----------
        name : str
            A state, command or signal name.

        Returns
        -------
        str
            Its unit.

        Raises
        ------
        KeyError
            An unknown name.
        """
        for table in (STATE_UNITS, COMMAND_UNITS, SIGNAL_UNITS):
            if name in table:
                return table[name]
        raise KeyError(name)


def _fly_field(field_: str | None, dt_given: bool) -> str | None:
    """The caller's name of a core field of ``fly``'s system: its channels are
    ``[heading, depth]``, its propeller profile ``rpm``."""
    if field_ is None:
        return None
    if field_.startswith("profiles["):
        rest = field_.partition("]")[2].removeprefix(".")
        return "rpm" if rest in ("", "value") else f"rpm.{rest}"
    step = "dt" if dt_given else "sample_time"
    named = {
        "channels[0].setpoint": "psi_ref",
        "channels[1].setpoint": "z_ref",
        "channels[0].sample_time": step,
        "channels[1].sample_time": step,
        "solver.dt": step,
        "solver.t_final": "t_final",
        "record.every": "record_every",
    }
    if field_ in named:
        return named[field_]
    for ch in ("channels[0].gains.", "channels[1].gains."):
        if field_.startswith(ch):
            return field_[len(ch) :]
    return _caller_field(field_)


#: The metrics of each channel that :func:`fly` reports (``AutopilotRun.metrics``).
FLY_METRICS: tuple[str, ...] = (
    "settling_time",
    "overshoot",
    "iae",
    "max_abs_fin",
    "fin_total_variation",
    "saturation_time",
    "final_value",
)


def fly(
    vehicle: VehicleModel,
    autopilot: BaselineAutopilot | None = None,
    *,
    z_ref: float,
    psi_ref: float,
    rpm: float | Steps | Table,
    t_final: float,
    sample_time: float = 0.02,
    dt: float | None = None,
    stepping: str = "rk4",
    x0: Any = None,
    record_every: int = 1,
) -> AutopilotRun:
    """Flies the vehicle under the autopilot to a depth and a heading (Rust core, GIL released).

    The autopilot is sampled every ``sample_time`` from the state and its fin commands are
    held until the next sample (zero-order hold), clamped to the fins' travel; the
    propeller follows ``rpm``.

    To compare the baseline with FRSMC channels, run it as channels of a scenario instead
    (:class:`frsmc.vehicles.BaselineChannel`, :func:`frsmc.vehicles.baseline_scenario`): the
    same run path and metrics as the FRSMC channels; with RK4 it equals this run to
    round-off. ``fly`` also steps the reference implementation's way, for checking against it.

    Parameters
    ----------
    vehicle : VehicleModel
        The vehicle (with its current).
    autopilot : BaselineAutopilot, optional
        The autopilot; the published gains when omitted.
    z_ref : float
        Depth set point (m, positive down, >= 0).
    psi_ref : float
        Heading set point (rad), taken as given: from a heading of 0, ``radians(350)`` is a
        350 deg turn to starboard (ask for ``radians(-10)`` for the short way).
    rpm : float, Steps or Table
        Propeller command (rpm), within the propeller's limit.
    t_final : float
        Run length (s), a whole number of samples.
    sample_time : float, default 0.02
        Autopilot sample time T (s): 50 Hz as in the reference implementation.
    dt : float, optional
        Integration step h (s), T a whole multiple of it. Default: T/2 for RK4, T for the
        reference stepping.
    stepping : {"rk4", "reference"}, default "rk4"
        ``"rk4"``: classic RK4 at ``dt``. ``"reference"``: forward Euler at the sample time,
        velocities first and then positions with the new velocities, after the autopilot's
        update, as the reference implementation (Fossen's Python Vehicle Simulator) steps;
        for comparing with it to round-off.
    x0 : array_like (15,), optional
        Initial state; zeros (at rest at the surface) when omitted.
    record_every : int, default 1
        Record every this many samples (and the last). The metrics do not depend on it.

    Returns
    -------
    AutopilotRun
        States, commands, the autopilot's signals and the metrics of each channel.

    Raises
    ------
    ConfigError
        A bad setting (``field`` names it as written here: ``rpm``, ``dt``, ``t_final``...).
    DivergenceError
        The state left the model's domain (pitch at +-90 deg), with the time and the state.
    """
    if not isinstance(vehicle, VehicleModel):
        raise ConfigError(
            f"vehicle: must be a vehicle model (Remus100, NpsAuv2), got {type(vehicle).__name__}",
            field="vehicle",
        )
    if autopilot is None:
        autopilot = BaselineAutopilot()
    if not isinstance(autopilot, BaselineAutopilot):
        raise ConfigError(
            f"autopilot: must be a BaselineAutopilot, got {type(autopilot).__name__}",
            field="autopilot",
        )
    if stepping not in STEPPINGS:
        raise ConfigError(
            f"stepping: must be one of {', '.join(STEPPINGS)}, got {stepping!r}", field="stepping"
        )
    t_s = finite_real("sample_time", sample_time)
    h = (0.5 * t_s if stepping == "rk4" else t_s) if dt is None else finite_real("dt", dt)
    # Recorded at the samples: every record_every-th sample is every (record_every * T/h)-th
    # integration step (a T that h does not divide is refused by the core, naming dt).
    per_sample = max(1, round(t_s / h)) if h > 0 else 1
    every = _coerce.count(record_every, "record_every")
    gains = autopilot.to_config()
    roles = roles_of(vehicle)
    profiles: list[dict[str, Any] | None] = [None] * len(vehicle.command_names)
    profiles[roles["propeller"]] = command_profile("rpm", rpm)
    # The other commands than the fins and the propeller (the NPS AUV II's bow planes) at 0.
    for k in range(len(profiles)):
        if k not in (roles["rudder"], roles["stern_plane"], roles["propeller"]):
            profiles[k] = {"type": "constant", "value": 0.0}
    config: dict[str, Any] = {
        "plant": {"type": vehicle.name, "vehicle": vehicle.to_config()},
        "channels": [
            {
                "kind": "baseline_heading",
                "setpoint": finite_real("psi_ref", psi_ref),
                "sample_time": t_s,
                "gains": gains["heading"],
            },
            {
                "kind": "baseline_depth",
                "setpoint": finite_real("z_ref", z_ref),
                "sample_time": t_s,
                "gains": gains["depth"],
            },
        ],
        "profiles": profiles,
        "solver": {
            "dt": h,
            "t_final": finite_real("t_final", t_final),
            "stepping": stepping,
            "divergence_bound": NO_BOUND,
        },
        "record": {"every": every * per_sample, "last": True},
        # What AutopilotRun reports: the run accumulates these only.
        "metrics": {"select": list(FLY_METRICS)},
    }
    if x0 is not None:
        arr = _coerce.array(x0, "x0", ndim=1)
        if arr.shape != (len(vehicle.state_names),):
            raise ConfigError(
                f"x0: expected shape ({len(vehicle.state_names)},), got {arr.shape}", field="x0"
            )
        config["x0"] = arr.tolist()
    try:
        out = _frsmc.fly_baseline(config)
    except ConfigError as exc:
        new = _fly_field(exc.field, dt is not None)
        raise (exc if new == exc.field else _renamed(exc, new)) from None
    return AutopilotRun(
        t=out["t"],
        x=out["x"],
        u=out["u"],
        signals=out["signals"],
        signal_names=tuple(out["signal_names"]),
        metrics={ch: {k: float(v) for k, v in m.items()} for ch, m in out["metrics"].items()},
        steps=int(out["steps"]),
        dt=float(out["dt"]),
        stepping=stepping,
        config=config,
    )
