"""Open-loop runs of a vehicle in the Rust core: a command profile per input (constant, steps,
a table) or the zigzag rudder, RK4 at a fixed step, every state and command recorded."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _coerce, _frsmc
from .._pickle import freeze_arrays, reduce_frozen
from ..errors import ConfigError
from .model import COMMAND_NAMES, COMMAND_UNITS, STATE_NAMES, STATE_UNITS, Remus100, _is_finite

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


def _profile(name: str, value: Any) -> dict[str, Any]:
    if isinstance(value, (Steps, Table)):
        return value.to_config(name)
    return {"type": "constant", "value": _is_finite(name, value)}


@dataclass(frozen=True, eq=False)
class VehicleRun:
    """A recorded vehicle run.

    Attributes
    ----------
    t : ndarray, shape (S,)
        Sample times (s).
    x : ndarray, shape (15, S)
        States in ``frsmc.vehicles.STATE_NAMES`` order.
    u : ndarray, shape (3, S)
        Commands in ``frsmc.vehicles.COMMAND_NAMES`` order.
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

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor, its arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def __getitem__(self, name: str) -> np.ndarray:
        """A state or command series by name (``run["psi"]``, ``run["delta_r_c"]``)."""
        if name in STATE_NAMES:
            return self.x[STATE_NAMES.index(name)]
        if name in COMMAND_NAMES:
            return self.u[COMMAND_NAMES.index(name)]
        raise KeyError(name)

    @classmethod
    def _from_native(cls, out: dict, config: dict) -> VehicleRun:
        return cls(
            t=out["t"],
            x=out["x"],
            u=out["u"],
            steps=int(out["steps"]),
            switches=out["switches"],
            config=config,
        )


def run_config(
    vehicle: Remus100,
    t_final: float,
    *,
    x0: Any = None,
    delta_r: Any = 0.0,
    delta_s: Any = 0.0,
    n: Any = 0.0,
    zigzag: tuple[float, float] | None = None,
    dt: float = 0.01,
    record_every: int = 1,
) -> dict[str, Any]:
    """The core configuration of an open-loop run (see :func:`run_open_loop`).

    Parameters
    ----------
    vehicle : Remus100
        The vehicle.
    t_final : float
        Run length (s), a whole number of steps.
    x0 : array_like (15,), optional
        Initial state; zeros when omitted.
    delta_r, delta_s, n : float, Steps or Table
        Command profiles (rad, rad, rpm), within the actuator limits.
    zigzag : (rudder, check), optional
        The zigzag rudder (rad, rad) instead of ``delta_r``.
    dt : float, default 0.01
        RK4 step (s).
    record_every : int, default 1
        Record every this many steps.

    Returns
    -------
    dict
        The configuration.

    Raises
    ------
    ConfigError
        A value that is not a number or of the wrong shape.
    """
    if not isinstance(vehicle, Remus100):
        raise ConfigError(
            f"vehicle: must be a Remus100, got {type(vehicle).__name__}", field="vehicle"
        )
    commands: dict[str, Any] = {"delta_s": _profile("delta_s", delta_s), "n": _profile("n", n)}
    cfg: dict[str, Any] = {
        "vehicle": vehicle.to_config(),
        "commands": commands,
        "dt": _is_finite("dt", dt),
        "t_final": _is_finite("t_final", t_final),
        "record_every": _coerce.count(record_every, "record_every"),
    }
    if zigzag is None:
        commands["delta_r"] = _profile("delta_r", delta_r)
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
        cfg["zigzag"] = {
            "rudder": _is_finite("zigzag.rudder", rudder),
            "check": _is_finite("zigzag.check", check),
        }
    if x0 is not None:
        arr = _coerce.array(x0, "x0", ndim=1)
        if arr.shape != (len(STATE_NAMES),):
            raise ConfigError(f"x0: expected shape (15,), got {arr.shape}", field="x0")
        cfg["x0"] = arr.tolist()
    return cfg


def run_open_loop(vehicle: Remus100, t_final: float, **kwargs: Any) -> VehicleRun:
    """Runs the vehicle open loop in the core (RK4, GIL released).

    Time profiles are evaluated at each RK4 stage's time; the zigzag rudder is decided at the
    end of each step (switched when the heading change from the initial heading passes
    ``+check`` with the rudder positive, ``-check`` with it negative) and held.

    Parameters
    ----------
    vehicle : Remus100
        The vehicle.
    t_final : float
        Run length (s).
    **kwargs
        ``x0``, ``delta_r``, ``delta_s``, ``n``, ``zigzag``, ``dt``, ``record_every`` as in
        :func:`run_config`.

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
        raise _as_caller_wrote_it(exc) from None
    return VehicleRun._from_native(out, cfg)


def _as_caller_wrote_it(exc: ConfigError) -> ConfigError:
    """The core names a command ``commands.n.value``; the caller wrote ``n=``."""
    field = exc.field or ""
    if not field.startswith("commands."):
        return exc
    name, _, rest = field[len("commands.") :].partition(".")
    new = name if rest in ("", "value") else f"{name}.{rest}"
    return type(exc)(new + str(exc)[len(field) :], field=new)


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
        o if isinstance(o, Exception) else VehicleRun._from_native(o, c)
        for o, c in zip(outs, cfgs, strict=True)
    ]
