"""Steady straight-and-level runs of a vehicle (trim), found by Newton's method on the
derivative of the core."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._pickle import reduce_frozen
from ..errors import ConfigError
from .model import COMMAND_NAMES, STATE_NAMES, Remus100, _is_finite

__all__ = ["Trim", "trim"]

# Unknowns of the rpm trim; the speed trim swaps u for n. p = q = r = 0 in a straight run.
_IDX = {name: i for i, name in enumerate(STATE_NAMES)}
_RPM_UNKNOWNS = ("u", "v", "w", "phi", "theta", "delta_r", "delta_s")
_SPEED_UNKNOWNS = ("n", "v", "w", "phi", "theta", "delta_r", "delta_s")
# The equations: the six accelerations and the depth rate (level flight).
_EQUATIONS = np.array([_IDX[k] for k in ("u", "v", "w", "p", "q", "r", "z")])
_SCALE = {"u": 1.0, "v": 1.0, "w": 1.0, "phi": 0.1, "theta": 0.1, "delta_r": 0.1, "delta_s": 0.1}
_SCALE["n"] = 100.0


@dataclass(frozen=True, repr=False)
class Trim:
    """A steady straight-and-level run.

    Attributes
    ----------
    state : ndarray, shape (15,)
        The trim state (actuator states equal to the commands; p = q = r = 0).
    command : ndarray, shape (3,)
        The commands that hold it.
    residual : float
        ``max |dx/dt|`` over every state but the horizontal position (x, y).
    iterations : int
        Newton iterations used.
    """

    state: np.ndarray
    command: np.ndarray
    residual: float
    iterations: int

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor, its arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def __eq__(self, other: object) -> bool:
        # The generated __eq__ would compare arrays by truth value (an error): equal trims
        # are equal bit for bit.
        if not isinstance(other, Trim):
            return NotImplemented
        return (
            np.array_equal(self.state, other.state)
            and np.array_equal(self.command, other.command)
            and self.residual == other.residual
            and self.iterations == other.iterations
        )

    def __hash__(self) -> int:
        return hash(
            (
                np.asarray(self.state, dtype=float).tobytes(),
                np.asarray(self.command, dtype=float).tobytes(),
                self.residual,
                self.iterations,
            )
        )

    def __repr__(self) -> str:
        from ._summary import trim_summary

        return trim_summary(self).text()

    def _repr_html_(self) -> str:
        from ._summary import trim_summary

        return trim_summary(self).html()

    @property
    def speed(self) -> float:
        """Surge speed u (m/s)."""
        return float(self.state[_IDX["u"]])

    @property
    def rpm(self) -> float:
        """Propeller speed (rpm)."""
        return float(self.state[_IDX["n"]])

    def __getitem__(self, name: str) -> float:
        """A state or command by name (``trim["phi"]``, ``trim["n_c"]``)."""
        if name in _IDX:
            return float(self.state[_IDX[name]])
        if name in COMMAND_NAMES:
            return float(self.command[COMMAND_NAMES.index(name)])
        raise KeyError(name)


def _assemble(z, unknowns, base):
    x = base.copy()
    for value, name in zip(z, unknowns, strict=True):
        x[_IDX[name]] = value
    u = x[[_IDX["delta_r"], _IDX["delta_s"], _IDX["n"]]].copy()
    return x, u


def trim(
    vehicle: Remus100,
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
    ``delta_s``, with ``p = q = r = 0``. The REMUS 100 rolls a little in a straight run: the
    propeller torque is balanced by the roll restoring moment (phi = 0.0178 rad at 1525 rpm).

    Parameters
    ----------
    vehicle : Remus100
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
    heading = _is_finite("heading", heading)
    depth = _is_finite("depth", depth)
    limits = vehicle.limits
    base = np.zeros(len(STATE_NAMES))
    base[_IDX["psi"]] = heading
    base[_IDX["z"]] = depth
    # The current seen in body axes: the water the vehicle moves through.
    u_c = vehicle.current_speed * np.cos(vehicle.current_direction - heading)
    v_c = vehicle.current_speed * np.sin(vehicle.current_direction - heading)
    if rpm is not None:
        rpm = _is_finite("rpm", rpm)
        if not 0.0 < rpm <= limits[2]:
            raise ConfigError(
                f"rpm: must lie in (0, rpm_max = {limits[2]}], got {rpm}", field="rpm"
            )
        unknowns = _RPM_UNKNOWNS
        base[_IDX["n"]] = rpm
        z = np.array([u_c + 2.5 * rpm / 1525.0, v_c, 0.0, 0.0, 0.0, 0.0, 0.0])
    else:
        speed = _is_finite("speed", speed)
        if speed <= 0.0:
            raise ConfigError(f"speed: must be > 0, got {speed}", field="speed")
        unknowns = _SPEED_UNKNOWNS
        base[_IDX["u"]] = speed
        z = np.array([min(1525.0 * max(speed - u_c, 0.1) / 2.5, limits[2]), v_c, 0, 0, 0, 0, 0])
    h = 1e-6 * np.array([_SCALE[k] for k in unknowns])
    m = len(unknowns)

    def residual(zz):
        x, u = _assemble(zz, unknowns, base)
        return vehicle.rhs(x, u)[_EQUATIONS]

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
        d = vehicle.rhs(xs, us)[:, _EQUATIONS]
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
            1.0, 0.5 / max(np.max(np.abs(step) / np.array([_SCALE[k] for k in unknowns])), 1e-300)
        )
        z = z + step
        f = residual(z)
    x, u = _assemble(z, unknowns, base)
    field = "rpm" if rpm is not None else "speed"
    value = rpm if rpm is not None else speed
    for k, name in enumerate(("delta_r", "delta_s", "n")):
        i = _IDX[name]
        if abs(x[i]) > limits[k] * (1.0 + 1e-9):
            _beyond_top_speed(vehicle, speed, heading, depth)
            raise ConfigError(
                f"{field}: the trim at {value} needs {name} = {x[i]:.6g}, beyond its "
                f"limit {limits[k]}",
                field=field,
            )
        # Newton may land a rounding error beyond a limit that the trim just reaches.
        x[i] = float(np.clip(x[i], -limits[k], limits[k]))
    u = x[[_IDX["delta_r"], _IDX["delta_s"], _IDX["n"]]].copy()
    deriv = vehicle.rhs(x, u)
    res = float(np.max(np.abs(deriv[2:])))
    if not np.isfinite(res) or res > 1e-9:
        _beyond_top_speed(vehicle, speed, heading, depth)
        raise ConfigError(
            f"{field}: no straight-and-level trim found at {value} (residual {res:.3g} after "
            f"{it} Newton iterations)",
            field=field,
        )
    x.setflags(write=False)
    u.setflags(write=False)
    return Trim(state=x, command=u, residual=res, iterations=it)


def _beyond_top_speed(vehicle: Remus100, speed: float | None, heading: float, depth: float) -> None:
    """When a speed trim fails: if the speed is beyond the one the propeller reaches at its
    limit, say so (Newton's failure there is only the symptom: a singular Jacobian, a
    propeller speed beyond ``rpm_max``)."""
    if speed is None:
        return
    rpm_max = float(vehicle.limits[2])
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
