"""The REMUS 100 6-DOF vehicle (Fossen 2021, section 8.4.2; Allen et al. 2000) as a Python
object: parameters, the state derivative (computed by the Rust core), names and units."""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _coerce, _frsmc
from ..errors import ConfigError

__all__ = [
    "Remus100",
    "STATE_NAMES",
    "COMMAND_NAMES",
    "STATE_UNITS",
    "COMMAND_UNITS",
]

#: State names, in the core's order.
STATE_NAMES: tuple[str, ...] = tuple(_frsmc.VEHICLE_STATE_NAMES)
#: Command names, in the core's order.
COMMAND_NAMES: tuple[str, ...] = tuple(_frsmc.VEHICLE_COMMAND_NAMES)
#: Units of the states.
STATE_UNITS: dict[str, str] = {
    "x": "m",
    "y": "m",
    "z": "m",
    "phi": "rad",
    "theta": "rad",
    "psi": "rad",
    "u": "m/s",
    "v": "m/s",
    "w": "m/s",
    "p": "rad/s",
    "q": "rad/s",
    "r": "rad/s",
    "delta_r": "rad",
    "delta_s": "rad",
    "n": "rpm",
}
#: Units of the commands.
COMMAND_UNITS: dict[str, str] = {"delta_r_c": "rad", "delta_s_c": "rad", "n_c": "rpm"}

_DEFAULTS: dict[str, Any] = dict(_frsmc.default_vehicle_config())


def _parameter(name: str, value: Any) -> Any:
    """A parameter value as the core's schema wants it, or a ConfigError naming it (types here,
    by the one coercion layer; ranges in the core)."""
    default = _DEFAULTS[name]
    if value is None:
        return None
    if name == "crossflow_strips":
        return _coerce.count(value, name, minimum=1)
    if isinstance(default, (list, tuple)) or name in ("inertia", "added_mass"):
        size = {"inertia": 3, "added_mass": 6}.get(name, 3)
        return _coerce.vector(value, name, size).tolist()
    return _coerce.real(value, name)


class VehicleModel:
    """What every vehicle model shares: a native (Rust) model behind ``rhs``, names, units,
    limits, the current, pickling and equality by configuration. A vehicle is a subclass
    setting the class attributes and building ``_native``; ``VEHICLES`` maps the core's
    vehicle name to its class."""

    #: The core's name of the vehicle (``[vehicle] model`` in scenario files).
    name: str = ""
    state_names: tuple[str, ...] = ()
    command_names: tuple[str, ...] = ()
    state_units: dict[str, str] = {}
    command_units: dict[str, str] = {}
    _native: Any
    _config: dict[str, Any]
    _derived: dict[str, Any]

    @staticmethod
    def defaults() -> dict[str, Any]:
        """The vehicle's parameters with their defaults (each vehicle its own)."""
        raise NotImplementedError

    def _bind(self, native: Any) -> None:
        self._native = native
        self._config = dict(native.config())
        self._derived = dict(native.derived())

    @property
    def config(self) -> dict[str, Any]:
        """The full configuration, defaults filled in (a copy)."""
        return dict(self._config)

    @property
    def derived(self) -> dict[str, Any]:
        """Derived constants (``mass``, ``M``, ``limits``, and more for some vehicles)."""
        return dict(self._derived)

    @property
    def limits(self) -> np.ndarray:
        """Actuator limits, one per command (rad for fins, rpm for the propeller)."""
        return np.array(self._derived["limits"])

    @property
    def current_speed(self) -> float:
        """Ocean-current speed (m/s)."""
        return float(self._config["current_speed"])

    @property
    def current_direction(self) -> float:
        """Direction the current flows to (rad)."""
        return float(self._config["current_direction"])

    def parameters(self) -> dict[str, Any]:
        """Keyword arguments that rebuild this vehicle.

        Returns
        -------
        dict
            ``type(vehicle)(**vehicle.parameters())`` is an equal vehicle.
        """
        return dict(self._config)

    def to_config(self) -> dict[str, Any]:
        """The core's ``vehicle`` section of a run configuration."""
        return dict(self._config)

    def rhs(self, state: Any, command: Any) -> np.ndarray:
        """The state derivative.

        Parameters
        ----------
        state : array_like, shape (n,) or (N, n)
            State(s) in :attr:`state_names` order.
        command : array_like, shape (m,) or (N, m)
            Command(s) in :attr:`command_names` order.

        Returns
        -------
        ndarray, shape (n,) or (N, n)
            ``dx/dt``.

        Raises
        ------
        ConfigError
            Wrong shapes.
        """
        n, m = len(self.state_names), len(self.command_names)
        x = np.ascontiguousarray(_coerce.array(state, "state"))
        u = np.ascontiguousarray(_coerce.array(command, "command"))
        if x.ndim == 1:
            if u.ndim != 1:
                raise ConfigError(f"command: expected shape ({m},), got {u.shape}", field="command")
            return self._native.deriv(x, u)
        if x.ndim != 2:
            raise ConfigError(
                f"state: expected shape ({n},) or (N, {n}), got {x.shape}", field="state"
            )
        if u.ndim == 1:
            u = np.ascontiguousarray(np.broadcast_to(u, (x.shape[0], u.shape[0])))
        return self._native.deriv_many(x, u)

    def domain_error(self, state: Any) -> str | None:
        """Why ``state`` lies outside the model's domain, or ``None``.

        Parameters
        ----------
        state : array_like, shape (n,)
            A state.

        Returns
        -------
        str or None
            The reason (pitch at +-90 deg, a non-finite entry, ...), ``None`` inside it.
        """
        return self._native.domain_error(np.ascontiguousarray(_coerce.array(state, "state")))

    def trim(
        self,
        *,
        rpm: float | None = None,
        speed: float | None = None,
        heading: float = 0.0,
        depth: float = 0.0,
    ) -> Any:
        """The steady straight-and-level run at a propeller speed or a surge speed.

        See :func:`frsmc.vehicles.trim`.

        Parameters
        ----------
        rpm : float, optional
            Propeller speed (rpm); give exactly one of ``rpm`` and ``speed``.
        speed : float, optional
            Surge speed ``u`` (m/s).
        heading : float, default 0.0
            Heading psi (rad).
        depth : float, default 0.0
            Depth z (m).

        Returns
        -------
        Trim
            State, command and residual.

        Raises
        ------
        ConfigError
            Bad arguments, or no trim found.
        """
        from .trim import trim

        return trim(self, rpm=rpm, speed=speed, heading=heading, depth=depth)

    def __reduce__(self) -> tuple[Any, ...]:
        # The native vehicle does not pickle: rebuild it from the parameters (for process
        # pools and Dask workers).
        return (_rebuild, (type(self), self.parameters()))

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        assert isinstance(other, VehicleModel)
        return self._config == other._config

    def __hash__(self) -> int:
        return hash((type(self).__name__, repr(sorted(self._config.items()))))


class Remus100(VehicleModel):
    """The REMUS 100 AUV, or your own torpedo-shaped vehicle with the same force model.

    The state (15) is ``x, y, z`` (NED position, z = depth, m), ``phi, theta, psi`` (zyx
    Euler angles, rad), ``u, v, w`` (body velocity over ground, m/s), ``p, q, r`` (body
    rates, rad/s), ``delta_r, delta_s`` (actual rudder and stern-plane angles, rad), ``n``
    (actual propeller speed, rpm). The command (3) is ``delta_r_c, delta_s_c`` (rad) and
    ``n_c`` (rpm). A positive rudder angle gives a positive yaw rate.

    Parameters
    ----------
    current_speed : float, default 0.0
        Speed of the constant ocean current (m/s), >= 0.
    current_direction : float, default 0.0
        Direction the current flows to, in NED (rad).
    **parameters
        Any field of the vehicle configuration (see ``Remus100.defaults()`` and
        docs/vehicles.md), e.g. ``length``, ``diameter``, ``mass``, ``inertia``, ``r_g``,
        ``rudder_area``, ``rudder_max``, ``rpm_max``, ``t_fin``. ``None`` for ``mass``,
        ``inertia``, ``added_mass``, ``buoyancy``, ``crossflow_drag``, ``rudder_x``,
        ``stern_x`` keeps the spheroid derivation of Fossen (2021).

    Raises
    ------
    ConfigError
        An unknown parameter, or a non-physical value (mass <= 0, the CG not below the CB,
        a fin area < 0, limits or lags <= 0, ...); ``field`` names the parameter.
    """

    name = "remus100"
    state_names: tuple[str, ...] = STATE_NAMES
    command_names: tuple[str, ...] = COMMAND_NAMES
    state_units: dict[str, str] = STATE_UNITS
    command_units: dict[str, str] = COMMAND_UNITS

    def __init__(
        self, *, current_speed: float = 0.0, current_direction: float = 0.0, **parameters: Any
    ) -> None:
        config: dict[str, Any] = {}
        parameters = dict(parameters, current_speed=current_speed)
        parameters["current_direction"] = current_direction
        for name, value in parameters.items():
            if name not in _DEFAULTS:
                known = ", ".join(sorted(_DEFAULTS))
                raise ConfigError(
                    f"{name}: not a vehicle parameter (known: {known}), got {value!r}", field=name
                )
            config[name] = _parameter(name, value)
        self._bind(_frsmc.NativeVehicle(config))

    @staticmethod
    def defaults() -> dict[str, Any]:
        """The REMUS 100 parameters.

        Returns
        -------
        dict
            Every configuration field with its default (``None``: derived from the hull).
        """
        return dict(_DEFAULTS)

    def __repr__(self) -> str:
        changed = {k: v for k, v in self._config.items() if k in _DEFAULTS and v != _DEFAULTS[k]}
        args = ", ".join(f"{k}={v!r}" for k, v in changed.items())
        return f"Remus100({args})"


def _rebuild(cls: Any, parameters: dict[str, Any]) -> VehicleModel:
    return cls(**parameters)


def finite_real(name: str, value: Any) -> float:
    """A finite real number, by the one coercion layer (no strings, bools or complex)."""
    return _coerce.real(value, name, finite=True)
