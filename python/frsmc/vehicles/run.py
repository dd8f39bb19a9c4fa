"""Open-loop runs of a vehicle in the Rust core: a command profile per input (constant, steps,
a table) or the zigzag rudder, RK4 at a fixed step, every state and command recorded.

Each is a run of the core's one stepper (``_frsmc.run_vehicle``): a system of the vehicle
with zero channels and a command profile on every input, or with the zigzag's relay channel
on the rudder."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _coerce, _frsmc
from .._pickle import freeze_arrays, reduce_frozen
from ..errors import ConfigError
from .model import COMMAND_NAMES, COMMAND_UNITS, STATE_NAMES, STATE_UNITS, VehicleModel, finite_real

__all__ = ["Steps", "Table", "VehicleRun", "run_config", "run_open_loop", "run_open_loop_batch"]


@dataclass(frozen=True)
class Steps:
    """A staircase command: ``initial`` before ``times[0]``, ``values[k]`` from ``times[k]`` on.

    Parameters
    ----------
    times : sequence of float
        Strictly increasing step times (s).
    values : sequence of float
        Values after each step.
    initial : float, default 0.0
        Value before the first step.
    """

    times: Sequence[float]
    values: Sequence[float]
    initial: float = 0.0

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor, its arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def to_config(self, where: str = "steps") -> dict[str, Any]:
        """The core's ``steps`` profile (``where``: how errors name it, e.g. ``delta_r``)."""
        return {
            "type": "steps",
            "initial": _coerce.real(self.initial, f"{where}.initial"),
            "times": _coerce.array(self.times, f"{where}.times", ndim=1).tolist(),
            "values": _coerce.array(self.values, f"{where}.values", ndim=1).tolist(),
        }


@dataclass(frozen=True)
class Table:
    """A command by linear interpolation in a table, held flat outside it.

    Parameters
    ----------
    t : sequence of float
        Strictly increasing times (s).
    y : sequence of float
        Values.
    """

    t: Sequence[float]
    y: Sequence[float]

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor, its arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def to_config(self, where: str = "table") -> dict[str, Any]:
        """The core's ``table`` profile (``where``: how errors name it, e.g. ``n``)."""
        return {
            "type": "table",
            "t": _coerce.array(self.t, f"{where}.t", ndim=1).tolist(),
            "y": _coerce.array(self.y, f"{where}.y", ndim=1).tolist(),
        }


def command_profile(name: str, value: Any) -> dict[str, Any]:
    if isinstance(value, (Steps, Table)):
        return value.to_config(name)
    return {"type": "constant", "value": finite_real(name, value)}


#: The largest finite float: a vehicle run has no divergence bound of its own (the vehicle's
#: domain check stops it), so the stepper's is set beyond any state.
NO_BOUND = float(np.finfo(float).max)


def roles_of(vehicle: VehicleModel) -> dict[str, int]:
    """The vehicle's commands by role (``rudder``, ``stern_plane``, ``propeller``)."""
    return dict(_frsmc.VEHICLE_LAYOUTS[vehicle.name]["command_roles"])


@dataclass(frozen=True, eq=False)
class VehicleRun:
    """A recorded vehicle run.

    Attributes
    ----------
    t : ndarray, shape (S,)
        Sample times (s).
    x : ndarray, shape (n, S)
        States in the vehicle's ``state_names`` order (15 for the REMUS 100,
        ``frsmc.vehicles.STATE_NAMES``).
    u : ndarray, shape (m, S)
        Commands in the vehicle's ``command_names`` order (3 for the REMUS 100).
    steps : int
        RK4 steps taken.
    switches : ndarray
        Times of the zigzag's rudder switches (s); empty otherwise.
    config : dict
        The core configuration that produced it.
    """

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    steps: int
    switches: np.ndarray
    config: dict = field(repr=False)

    state_names = STATE_NAMES
    command_names = COMMAND_NAMES
    state_units = STATE_UNITS
    command_units = COMMAND_UNITS

    def __post_init__(self) -> None:
        # a run's series are read-only, as a SimulationResult's
        freeze_arrays(self)
        # the names of the vehicle that ran (the REMUS 100's when the config names none)
        from .registry import VEHICLES

        cls = VEHICLES.get(self.config.get("plant", {}).get("type", ""))
        if cls is not None and cls.state_names != STATE_NAMES:
            for name in ("state_names", "command_names", "state_units", "command_units"):
                object.__setattr__(self, name, getattr(cls, name))

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor, its arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def __getitem__(self, name: str) -> np.ndarray:
        """A state or command series by name (``run["psi"]``, ``run["delta_r_c"]``)."""
        if name in self.state_names:
            return self.x[self.state_names.index(name)]
        if name in self.command_names:
            return self.u[self.command_names.index(name)]
        raise KeyError(name)

    @classmethod
    def of_single_loop(cls, out: dict, config: dict) -> VehicleRun:
        return cls(
            t=out["t"],
            x=out["x"],
            u=out["u"],
            steps=int(out["steps"]),
            switches=out["switches"],
            config=config,
        )


def run_config(
    vehicle: VehicleModel,
    t_final: float,
    *,
    x0: Any = None,
    delta_r: Any = 0.0,
    delta_s: Any = 0.0,
    n: Any = 0.0,
    zigzag: tuple[float, float] | None = None,
    dt: float = 0.01,
    record_every: int = 1,
    commands: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The core configuration of an open-loop run (see :func:`run_open_loop`): the one
    stepper's system of the vehicle, zero channels (or the zigzag's) and a profile per input.

    Parameters
    ----------
    vehicle : VehicleModel
        The vehicle (``Remus100``, ``NpsAuv2``).
    t_final : float
        Run length (s), a whole number of steps.
    x0 : array_like (n,), optional
        Initial state; zeros when omitted.
    delta_r, delta_s, n : float, Steps or Table
        Command profiles of the rudder, the stern plane and the propeller (rad, rad, rpm),
        within the actuator limits.
    zigzag : (rudder, check), optional
        The zigzag rudder (rad, rad) instead of ``delta_r``.
    dt : float, default 0.01
        RK4 step (s).
    record_every : int, default 1
        Record every this many steps (and the last).
    commands : dict, optional
        Profiles of the vehicle's other commands by name (the NPS AUV II's ``delta_bp_c``,
        ``delta_bs_c``); zero when omitted.

    Returns
    -------
    dict
        The configuration.

    Raises
    ------
    ConfigError
        A value that is not a number or of the wrong shape.
    """
    if not isinstance(vehicle, VehicleModel):
        raise ConfigError(
            f"vehicle: must be a vehicle model (Remus100, NpsAuv2), got {type(vehicle).__name__}",
            field="vehicle",
        )
    roles = roles_of(vehicle)
    names = list(vehicle.command_names)
    profiles: list[dict[str, Any] | None] = [{"type": "constant", "value": 0.0} for _ in names]
    for name, value in (commands or {}).items():
        if name not in names:
            raise ConfigError(
                f"commands: {name!r} is not a command of the vehicle ({', '.join(names)})",
                field="commands",
            )
        profiles[names.index(name)] = command_profile(name, value)
    profiles[roles["stern_plane"]] = command_profile("delta_s", delta_s)
    profiles[roles["propeller"]] = command_profile("n", n)
    channels: list[dict[str, Any]] = []
    if zigzag is None:
        profiles[roles["rudder"]] = command_profile("delta_r", delta_r)
    else:
        if not (isinstance(delta_r, (int, float)) and delta_r == 0.0):
            raise ConfigError(
                "delta_r: leave it out with zigzag (zigzag drives the rudder)", field="delta_r"
            )
        try:
            rudder, check = zigzag
        except (TypeError, ValueError):
            raise ConfigError(
                f"zigzag: must be (rudder, check) in rad, got {zigzag!r}", field="zigzag"
            ) from None
        profiles[roles["rudder"]] = None
        channels.append(
            {
                "kind": "zigzag",
                "rudder": finite_real("zigzag.rudder", rudder),
                "check": finite_real("zigzag.check", check),
            }
        )
    cfg: dict[str, Any] = {
        "plant": {"type": vehicle.name, "vehicle": vehicle.to_config()},
        "channels": channels,
        "profiles": profiles,
        "solver": {
            "dt": finite_real("dt", dt),
            "t_final": finite_real("t_final", t_final),
            "divergence_bound": NO_BOUND,
        },
        "record": {"every": _coerce.count(record_every, "record_every"), "last": True},
    }
    if x0 is not None:
        arr = _coerce.array(x0, "x0", ndim=1)
        if arr.shape != (len(vehicle.state_names),):
            raise ConfigError(
                f"x0: expected shape ({len(vehicle.state_names)},), got {arr.shape}", field="x0"
            )
        cfg["x0"] = arr.tolist()
    return cfg


def run_open_loop(vehicle: VehicleModel, t_final: float, **kwargs: Any) -> VehicleRun:
    """Runs the vehicle open loop in the core (RK4, GIL released).

    Time profiles are evaluated at each RK4 stage's time; the zigzag rudder is decided at the
    end of each step (switched when the heading change from the initial heading passes the
    check angle in the direction the rudder turns the vehicle: ``+check`` first for the REMUS
    100, which turns to starboard under a positive rudder) and held.

    Parameters
    ----------
    vehicle : VehicleModel
        The vehicle (``Remus100``, ``NpsAuv2``).
    t_final : float
        Run length (s).
    **kwargs
        ``x0``, ``delta_r``, ``delta_s``, ``n``, ``zigzag``, ``dt``, ``record_every``,
        ``commands`` as in :func:`run_config`.

    Returns
    -------
    VehicleRun
        Every state and command against time.

    Raises
    ------
    ConfigError
        Bad settings (a command beyond its actuator limit, ...).
    DivergenceError
        The state left the model's domain (pitch at +-90 deg), with the time and state.
    """
    cfg = run_config(vehicle, t_final, **kwargs)
    try:
        out = _frsmc.run_vehicle(cfg)
    except ConfigError as exc:
        raise _as_caller_wrote_it(exc, cfg) from None
    return VehicleRun.of_single_loop(out, cfg)


#: The one stepper's names of a vehicle run's settings, and the caller's.
_SETTINGS = {
    "solver.dt": "dt",
    "solver.t_final": "t_final",
    "record.every": "record_every",
    "record.max_bytes": "max_record_bytes",
    "channels[0].rudder": "zigzag.rudder",
    "channels[0].check": "zigzag.check",
}


def _caller_name(field_: str, cfg: dict[str, Any]) -> str:
    """The caller's name of a core field of an open-loop run's configuration."""
    if field_ in _SETTINGS:
        return _SETTINGS[field_]
    if field_.startswith("profiles["):
        k, _, rest = field_[len("profiles[") :].partition("]")
        vehicle_type = cfg.get("plant", {}).get("type", "remus100")
        roles = dict(_frsmc.VEHICLE_LAYOUTS[vehicle_type]["command_roles"])
        names = list(_frsmc.VEHICLE_LAYOUTS[vehicle_type]["command_names"])
        by_role = {roles["rudder"]: "delta_r", roles["stern_plane"]: "delta_s"}
        by_role[roles["propeller"]] = "n"
        name = by_role.get(int(k), names[int(k)] if int(k) < len(names) else field_)
        rest = rest.removeprefix(".")
        return name if rest in ("", "value") else f"{name}.{rest}"
    return field_


def _renamed(exc: ConfigError, new: str) -> ConfigError:
    old = exc.field or ""
    message = str(exc)
    if old and message.startswith(old):
        message = new + message[len(old) :]
    return type(exc)(message, field=new)


def _as_caller_wrote_it(exc: ConfigError, cfg: dict[str, Any]) -> ConfigError:
    """The core names a command ``profiles[2].value`` and the step ``solver.dt``; the caller
    wrote ``n=`` and ``dt=``."""
    field_ = exc.field or ""
    new = _caller_name(field_, cfg)
    return exc if new == field_ else _renamed(exc, new)


def run_open_loop_batch(
    configs: Sequence[dict[str, Any]], *, workers: int | None = None
) -> list[VehicleRun | Exception]:
    """Runs many open-loop configurations on threads in the core.

    Parameters
    ----------
    configs : sequence of dict
        Configurations from :func:`run_config`.
    workers : int, optional
        Threads (default: one per core). The numbers do not depend on it.

    Returns
    -------
    list
        A :class:`VehicleRun` or the exception of each run.

    Raises
    ------
    ConfigError
        An unreadable configuration or a bad worker count.
    """
    cfgs = list(configs)
    outs = _frsmc.run_vehicle_batch(cfgs, workers)
    return [
        (_as_caller_wrote_it(o, c) if isinstance(o, ConfigError) else o)
        if isinstance(o, Exception)
        else VehicleRun.of_single_loop(o, c)
        for o, c in zip(outs, cfgs, strict=True)
    ]
