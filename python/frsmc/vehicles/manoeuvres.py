"""The standard manoeuvres of naval architecture on a vehicle: the turning circle (advance,
transfer, tactical diameter) and the zigzag (overshoot angles), run open loop in the core
from a straight-and-level trim, on any vehicle (the REMUS 100, the NPS AUV II): the turning
circle is a run of the one stepper with a constant rudder, the zigzag a run with the relay
channel on the rudder, the other commands held at the trim's."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._pickle import reduce_frozen
from ..errors import ConfigError
from .model import STATE_NAMES, VehicleModel, finite_real
from .run import VehicleRun, roles_of, run_open_loop
from .trim import Trim

__all__ = [
    "TurningCircle",
    "ZigzagTest",
    "turning_circle",
    "zigzag",
    "turning_metrics",
    "zigzag_metrics",
]

_I = {name: i for i, name in enumerate(STATE_NAMES)}


@dataclass(frozen=True, eq=False, repr=False)
class TurningCircle:
    """A turning-circle manoeuvre.

    Attributes
    ----------
    run : VehicleRun
        The recorded run (rudder put over at t = 0).
    trim : Trim
        The straight run it started from.
    rudder : float
        Rudder command (rad).
    metrics : dict
        ``advance`` (m, along the approach course at 90 deg heading change), ``transfer``
        (m, across it at 90 deg), ``tactical_diameter`` (m, across it at 180 deg),
        ``steady_diameter`` (m, twice the steady radius ``U / |r|`` at the end),
        ``steady_yaw_rate`` (rad/s), ``steady_speed`` (m/s), ``speed_loss`` (fraction),
        ``time_to_90``, ``time_to_180`` (s), ``depth_change`` (m over the run), ``max_roll``
        (rad). NaN where the run did not get there.
    """

    run: VehicleRun
    trim: Trim
    rudder: float
    metrics: dict = field(default_factory=dict)

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor, its arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def __repr__(self) -> str:
        from ._summary import manoeuvre_summary

        return manoeuvre_summary(self).text()

    def _repr_html_(self) -> str:
        from ._summary import manoeuvre_summary

        return manoeuvre_summary(self).html()


@dataclass(frozen=True, eq=False, repr=False)
class ZigzagTest:
    """A zigzag manoeuvre (e.g. 15/15: rudder 15 deg, check 15 deg).

    Attributes
    ----------
    run : VehicleRun
        The recorded run.
    trim : Trim
        The straight run it started from.
    rudder, check : float
        Rudder and check angles (rad).
    metrics : dict
        ``first_overshoot``, ``second_overshoot`` (rad, heading beyond the check angle after
        the first and the second rudder switch), ``initial_turning_time`` (s, to the first
        switch), ``time_to_first_peak`` (s), ``period`` (s, first to third switch),
        ``switches`` (count). NaN where the run did not get there.
    """

    run: VehicleRun
    trim: Trim
    rudder: float
    check: float
    metrics: dict = field(default_factory=dict)

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor, its arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def __repr__(self) -> str:
        from ._summary import manoeuvre_summary

        return manoeuvre_summary(self).text()

    def _repr_html_(self) -> str:
        from ._summary import manoeuvre_summary

        return manoeuvre_summary(self).html()


def _crossing(t, value, target, *series):
    """Linear interpolation of ``series`` at the first time ``value`` reaches ``target``."""
    hit = np.flatnonzero(value >= target)
    if hit.size == 0 or hit[0] == 0:
        return (math.nan,) * (1 + len(series))
    k = hit[0]
    a = (target - value[k - 1]) / (value[k] - value[k - 1])
    return tuple(float(s[k - 1] + a * (s[k] - s[k - 1])) for s in (t, *series))


def turning_metrics(run: VehicleRun) -> dict[str, float]:
    """Advance, transfer, tactical diameter and the steady turn from a recorded turn.

    Parameters
    ----------
    run : VehicleRun
        A run that starts on a straight course with the rudder put over at t = 0.

    Returns
    -------
    dict
        See :class:`TurningCircle`.
    """
    t, x = run.t, run.x
    psi0 = x[_I["psi"], 0]
    turn = x[_I["psi"]] - psi0
    sign = 1.0 if turn[-1] >= 0 else -1.0
    change = sign * turn
    # Along and across the approach course, from where the rudder was put over.
    dn, de = x[_I["x"]] - x[_I["x"], 0], x[_I["y"]] - x[_I["y"], 0]
    along = dn * math.cos(psi0) + de * math.sin(psi0)
    across = sign * (-dn * math.sin(psi0) + de * math.cos(psi0))
    t90, adv, tr = _crossing(t, change, math.pi / 2, along, across)
    t180, _, tac = _crossing(t, change, math.pi, along, across)
    u, v, w, r = (x[_I[k], -1] for k in ("u", "v", "w", "r"))
    speed = float(math.sqrt(u * u + v * v + w * w))
    u0 = x[_I["u"], 0]
    return {
        "advance": adv,
        "transfer": tr,
        "tactical_diameter": tac,
        "steady_diameter": float(2.0 * speed / abs(r)) if r != 0 else math.inf,
        "steady_yaw_rate": float(r),
        "steady_speed": speed,
        "speed_loss": float(1.0 - speed / u0) if u0 > 0 else math.nan,
        "time_to_90": t90,
        "time_to_180": t180,
        "depth_change": float(x[_I["z"], -1] - x[_I["z"], 0]),
        "max_roll": float(np.max(np.abs(x[_I["phi"]]))),
    }


def zigzag_metrics(run: VehicleRun, check: float) -> dict[str, float]:
    """Overshoot angles and times of a recorded zigzag.

    Parameters
    ----------
    run : VehicleRun
        A zigzag run (``run.switches`` holds the rudder switch times).
    check : float
        The check angle (rad).

    Returns
    -------
    dict
        See :class:`ZigzagTest`.
    """
    t = run.t
    change = run.x[_I["psi"]] - run.x[_I["psi"], 0]
    sw = np.asarray(run.switches)

    def extreme(k: int, sign: float) -> tuple[float, float]:
        # Heading extreme between switch k and the next one (or the end of the run).
        if sw.size <= k:
            return math.nan, math.nan
        end = sw[k + 1] if sw.size > k + 1 else math.inf
        if not math.isfinite(end) and sign * (change[-1] - change[-2]) > 0:
            return math.nan, math.nan  # still turning at the end: no peak recorded
        sel = (t >= sw[k]) & (t <= end)
        j = np.argmax(sign * change[sel])
        return float(sign * change[sel][j] - check), float(t[sel][j])

    first, t_peak = extreme(0, 1.0)
    second, _ = extreme(1, -1.0)
    return {
        "first_overshoot": first,
        "second_overshoot": second,
        "initial_turning_time": float(sw[0]) if sw.size else math.nan,
        "time_to_first_peak": t_peak,
        "period": float(sw[2] - sw[0]) if sw.size >= 3 else math.nan,
        "switches": int(sw.size),
    }


def _start(vehicle: VehicleModel, rpm: float | None) -> tuple[Trim, float]:
    if not isinstance(vehicle, VehicleModel):
        raise ConfigError(
            f"vehicle: must be a vehicle model (Remus100, NpsAuv2), got {type(vehicle).__name__}",
            field="vehicle",
        )
    limit = float(vehicle.limits[roles_of(vehicle)["propeller"]])
    rpm = limit if rpm is None else finite_real("rpm", rpm)
    return vehicle.trim(rpm=rpm), rpm


def _held(vehicle: VehicleModel, trim: Trim) -> dict[str, Any]:
    """The trim's commands for every input but the rudder and the propeller (the stern plane,
    the NPS AUV II's bow planes), as ``run_open_loop``'s keywords."""
    roles = roles_of(vehicle)
    names = vehicle.command_names
    others = {
        names[k]: float(trim.command[k])
        for k in range(len(names))
        if k not in (roles["rudder"], roles["propeller"], roles["stern_plane"])
    }
    return {"delta_s": float(trim.command[roles["stern_plane"]]), "commands": others}


def _rudder_limit(vehicle: VehicleModel) -> float:
    return float(vehicle.limits[roles_of(vehicle)["rudder"]])


def turning_circle(
    vehicle: VehicleModel,
    rudder: float | None = None,
    *,
    rpm: float | None = None,
    t_final: float = 120.0,
    dt: float = 0.01,
) -> TurningCircle:
    """The turning circle: from the straight trim at ``rpm``, the rudder put over and held.

    Parameters
    ----------
    vehicle : VehicleModel
        The vehicle (``Remus100``, ``NpsAuv2``).
    rudder : float, optional
        Rudder command (rad, positive turns to starboard); the rudder limit by default.
    rpm : float, optional
        Propeller speed (rpm); the limit by default (REMUS: 1525 rpm, 2.55 m/s).
    t_final : float, default 120.0
        Run length (s).
    dt : float, default 0.01
        RK4 step (s).

    Returns
    -------
    TurningCircle
        The run and its metrics.

    Raises
    ------
    ConfigError
        Bad settings (a rudder beyond its limit, ...).
    """
    trim, rpm = _start(vehicle, rpm)
    rudder = _rudder_limit(vehicle) if rudder is None else finite_real("rudder", rudder)
    run = run_open_loop(
        vehicle, t_final, x0=trim.state, delta_r=rudder, n=rpm, dt=dt, **_held(vehicle, trim)
    )
    return TurningCircle(run=run, trim=trim, rudder=rudder, metrics=turning_metrics(run))


def zigzag(
    vehicle: VehicleModel,
    rudder: float | None = None,
    check: float | None = None,
    *,
    rpm: float | None = None,
    t_final: float = 60.0,
    dt: float = 0.01,
) -> ZigzagTest:
    """The zigzag: rudder to ``+rudder``, reversed each time the heading change reaches
    ``+-check``.

    The classic 20/20 needs 20 deg of rudder; the REMUS 100 fins stop at 15 deg, so the
    default is rudder = check = the rudder limit (15/15 on the REMUS).

    Parameters
    ----------
    vehicle : VehicleModel
        The vehicle (``Remus100``, ``NpsAuv2``).
    rudder : float, optional
        Rudder angle (rad); the rudder limit by default.
    check : float, optional
        Check angle of heading change (rad); ``rudder`` by default.
    rpm : float, optional
        Propeller speed (rpm); the limit by default.
    t_final : float, default 60.0
        Run length (s).
    dt : float, default 0.01
        RK4 step (s).

    Returns
    -------
    ZigzagTest
        The run and its metrics.

    Raises
    ------
    ConfigError
        Bad settings (a rudder beyond its limit, ...).
    """
    trim, rpm = _start(vehicle, rpm)
    rudder = _rudder_limit(vehicle) if rudder is None else finite_real("rudder", rudder)
    check = rudder if check is None else finite_real("check", check)
    run = run_open_loop(
        vehicle,
        t_final,
        x0=trim.state,
        zigzag=(rudder, check),
        n=rpm,
        dt=dt,
        **_held(vehicle, trim),
    )
    return ZigzagTest(
        run=run, trim=trim, rudder=rudder, check=check, metrics=zigzag_metrics(run, check)
    )
