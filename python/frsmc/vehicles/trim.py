"""Steady straight-and-level runs of a vehicle (trim), found by Newton's method on the
derivative of the core."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _frsmc
from .._pickle import reduce_frozen
from ..errors import ConfigError
from .model import VehicleModel, finite_real

__all__ = ["Trim", "trim", "plant_layout"]

# Steps of the Newton differences by unit: a "small" change of a state.
_SCALE_BY_UNIT = {"m/s": 1.0, "rad": 0.1, "rpm": 100.0}


def plant_layout(vehicle: Any) -> dict[str, Any]:
    """The core's layout of the vehicle called ``vehicle`` (names, roles, trim unknowns); a
    plant that is no vehicle (a ``frsmc.LtiPlant``) gives its own, with no roles.

    Parameters
    ----------
    vehicle : str or frsmc.LtiPlant
        The core's name of a vehicle (``"remus100"``), or a plant with a ``layout``.

    Returns
    -------
    dict
        ``state_names``, ``command_names``, ``actuators``, ``command_roles``,
        ``state_roles`` (and a vehicle's trim unknowns).
    """
    if not isinstance(vehicle, str):
        return vehicle.layout  # type: ignore[no-any-return]
    return _frsmc.VEHICLE_LAYOUTS[vehicle]  # type: ignore[no-any-return]


def _index(vehicle: str) -> dict[str, int]:
    return {name: i for i, name in enumerate(plant_layout(vehicle)["state_names"])}


@dataclass(frozen=True, repr=False)
class Trim:
    """A steady straight-and-level run.

    Attributes
    ----------
    state : ndarray, shape (n,)
        The trim state (actuator states equal to the commands; p = q = r = 0).
    command : ndarray, shape (m,)
        The commands that hold it.
    residual : float
        ``max |dx/dt|`` over every state but the horizontal position (x, y).
    iterations : int
        Newton iterations used.
    vehicle : str, default "remus100"
        The core's name of the vehicle whose state it is (``VehicleModel.name``); for the
        origin of a :class:`frsmc.LtiPlant` (``LtiPlant.operating_point``), the plant.
    """

    state: np.ndarray
    command: np.ndarray
    residual: float
    iterations: int
    vehicle: Any = "remus100"  # the core's name, or the LtiPlant whose origin this is

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor, its arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def __eq__(self, other: object) -> bool:
        # The generated __eq__ would compare arrays by truth value (an error): equal trims
        # are equal bit for bit.
        if not isinstance(other, Trim):
            return NotImplemented
        return (
            self.vehicle == other.vehicle
            and np.array_equal(self.state, other.state)
            and np.array_equal(self.command, other.command)
            and self.residual == other.residual
            and self.iterations == other.iterations
        )

    def __hash__(self) -> int:
        return hash(
            (
                self.vehicle,
                np.asarray(self.state, dtype=float).tobytes(),
                np.asarray(self.command, dtype=float).tobytes(),
                self.residual,
                self.iterations,
            )
        )

    def __repr__(self) -> str:
        from ._summary import trim_summary

        if not isinstance(self.vehicle, str):  # an LtiPlant's origin: no vehicle to sum up
            return f"Trim(origin of an LtiPlant of {len(self.state)} states)"
        return trim_summary(self).text()

    def _repr_html_(self) -> str:
        from ._summary import trim_summary

        return trim_summary(self).html()

    @property
    def speed(self) -> float:
        """Surge speed u (m/s)."""
        return float(self.state[plant_layout(self.vehicle)["state_roles"]["surge"]])

    @property
    def rpm(self) -> float:
        """Propeller speed (rpm)."""
        layout = plant_layout(self.vehicle)
        return float(self.state[layout["actuators"][layout["command_roles"]["propeller"]]])

    def __getitem__(self, name: str) -> float:
        """A state or command by name (``trim["phi"]``, ``trim["n_c"]``)."""
        idx = _index(self.vehicle)
        if name in idx:
            return float(self.state[idx[name]])
        commands = plant_layout(self.vehicle)["command_names"]
        if name in commands:
            return float(self.command[commands.index(name)])
        raise KeyError(name)


def trim(
    vehicle: VehicleModel,
    *,
    rpm: float | None = None,
    speed: float | None = None,
    heading: float = 0.0,
    depth: float = 0.0,
    tol: float = 1e-12,
    max_iter: int = 50,
) -> Trim:
    """The steady straight-and-level run at a given propeller speed or surge speed.

    Solves the six accelerations and the depth rate for zero with Newton's method
    (Jacobian by central differences of the core's derivative) in the unknowns ``u`` (or
    ``n`` when the speed is given), ``v``, ``w``, ``phi``, ``theta``, ``delta_r``,
    ``delta_s``, with ``p = q = r = 0`` (the unknowns besides ``u`` are the core's
    ``trim_free`` of the vehicle; other actuators, e.g. the NPS AUV II's bow planes, stay
    centred). The REMUS 100 rolls a little in a straight run: the propeller torque is balanced
    by the roll restoring moment (phi = 0.0178 rad at 1525 rpm).

    Parameters
    ----------
    vehicle : Remus100 or NpsAuv2
        The vehicle (with its current).
    rpm : float, optional
        Propeller speed (rpm), within the limit; give exactly one of ``rpm`` and ``speed``.
    speed : float, optional
        Surge speed ``u`` over ground (m/s), > 0.
    heading : float, default 0.0
        Heading psi (rad).
    depth : float, default 0.0
        Depth z (m).
    tol : float, default 1e-12
        Newton stops when the largest equation residual is below this.
    max_iter : int, default 50
        Newton iterations allowed.

    Returns
    -------
    Trim
        State, command and residual (<= 1e-9 or an error).

    Raises
    ------
    ConfigError
        Neither or both of ``rpm`` and ``speed``, values out of range, or no trim within
        the actuator limits.
    """
    if (rpm is None) == (speed is None):
        raise ConfigError(
            "rpm: give exactly one of rpm and speed, got both or neither", field="rpm"
        )
    heading = finite_real("heading", heading)
    depth = finite_real("depth", depth)
    limits = vehicle.limits
    layout = plant_layout(vehicle.name)
    idx = _index(vehicle.name)
    actuators = list(layout["actuators"])
    propeller = layout["command_roles"]["propeller"]
    n_name = layout["state_names"][actuators[propeller]]
    # Unknowns of the rpm trim; the speed trim swaps u for n. p = q = r = 0 in a straight run.
    free = tuple(layout["trim_free"])
    # The equations: the six accelerations and the depth rate (level flight).
    equations = np.array([idx[k] for k in ("u", "v", "w", "p", "q", "r", "z")])
    scale = {k: _SCALE_BY_UNIT[vehicle.state_units[k]] for k in ("u", n_name, *free)}
    base = np.zeros(len(vehicle.state_names))
    base[idx["psi"]] = heading
    base[idx["z"]] = depth
    # The current seen in body axes: the water the vehicle moves through.
    u_c = vehicle.current_speed * np.cos(vehicle.current_direction - heading)
    v_c = vehicle.current_speed * np.sin(vehicle.current_direction - heading)
    if rpm is not None:
        rpm = finite_real("rpm", rpm)
        if not 0.0 < rpm <= limits[propeller]:
            raise ConfigError(
                f"rpm: must lie in (0, rpm_max = {limits[propeller]}], got {rpm}", field="rpm"
            )
        unknowns = ("u", *free)
        base[idx[n_name]] = rpm
        z = np.array([u_c + 2.5 * rpm / 1525.0, v_c, 0.0, 0.0, 0.0, 0.0, 0.0])
    else:
        speed = finite_real("speed", speed)
        if speed <= 0.0:
            raise ConfigError(f"speed: must be > 0, got {speed}", field="speed")
        unknowns = (n_name, *free)
        base[idx["u"]] = speed
        z = np.array(
            [min(1525.0 * max(speed - u_c, 0.1) / 2.5, limits[propeller]), v_c, 0, 0, 0, 0, 0]
        )
    h = 1e-6 * np.array([scale[k] for k in unknowns])
    m = len(unknowns)

    def _assemble(zz, unknowns, base):
        x = base.copy()
        for value, name in zip(zz, unknowns, strict=True):
            x[idx[name]] = value
        return x, x[actuators].copy()

    def residual(zz):
        x, u = _assemble(zz, unknowns, base)
        return vehicle.rhs(x, u)[equations]

    f = residual(z)
    it = 0
    while np.max(np.abs(f)) > tol and it < max_iter:
        it += 1
        states = []
        for j in range(m):
            for sgn in (1.0, -1.0):
                zz = z.copy()
                zz[j] += sgn * h[j]
                states.append(_assemble(zz, unknowns, base))
        xs = np.array([s[0] for s in states])
        us = np.array([s[1] for s in states])
        d = vehicle.rhs(xs, us)[:, equations]
        jac = ((d[0::2] - d[1::2]) / (2.0 * h[:, None])).T
        try:
            step = np.linalg.solve(jac, -f)
        except np.linalg.LinAlgError:
            _beyond_top_speed(vehicle, speed, heading, depth)
            raise ConfigError(
                f"{'rpm' if rpm is not None else 'speed'}: no trim found (singular Jacobian at "
                f"{dict(zip(unknowns, z.round(6), strict=True))})",
                field="rpm" if rpm is not None else "speed",
            ) from None
        # Damped so that the first steps from a rough guess cannot leave the model's domain.
        step *= min(
            1.0, 0.5 / max(np.max(np.abs(step) / np.array([scale[k] for k in unknowns])), 1e-300)
        )
        z = z + step
        f = residual(z)
    x, u = _assemble(z, unknowns, base)
    field = "rpm" if rpm is not None else "speed"
    value = rpm if rpm is not None else speed
    for k, i in enumerate(actuators):
        name = vehicle.state_names[i]
        if abs(x[i]) > limits[k] * (1.0 + 1e-9):
            _beyond_top_speed(vehicle, speed, heading, depth)
            raise ConfigError(
                f"{field}: the trim at {value} needs {name} = {x[i]:.6g}, beyond its "
                f"limit {limits[k]}",
                field=field,
            )
        # Newton may land a rounding error beyond a limit that the trim just reaches.
        x[i] = float(np.clip(x[i], -limits[k], limits[k]))
    u = x[actuators].copy()
    deriv = vehicle.rhs(x, u)
    res = float(np.max(np.abs(np.delete(deriv, [idx["x"], idx["y"]]))))
    if not np.isfinite(res) or res > 1e-9:
        _beyond_top_speed(vehicle, speed, heading, depth)
        raise ConfigError(
            f"{field}: no straight-and-level trim found at {value} (residual {res:.3g} after "
            f"{it} Newton iterations)",
            field=field,
        )
    x.setflags(write=False)
    u.setflags(write=False)
    return Trim(state=x, command=u, residual=res, iterations=it, vehicle=vehicle.name)


def _beyond_top_speed(
    vehicle: VehicleModel, speed: float | None, heading: float, depth: float
) -> None:
    """When a speed trim fails: if the speed is beyond the one the propeller reaches at its
    limit, say so (Newton's failure there is only the symptom: a singular Jacobian, a
    propeller speed beyond ``rpm_max``)."""
    if speed is None:
        return
    rpm_max = float(vehicle.limits[plant_layout(vehicle.name)["command_roles"]["propeller"]])
    try:
        top = trim(vehicle, rpm=rpm_max, heading=heading, depth=depth)
    except ConfigError:
        return  # no trim even at full power: the failure is not the speed's
    if speed > top.speed:
        raise ConfigError(
            f"speed: {speed:g} m/s is beyond the propeller: at its limit, rpm_max = "
            f"{rpm_max:g} rpm, the vehicle runs at {top.speed:.4g} m/s (straight and level, "
            "in this current); give a speed up to that",
            field="speed",
        )
