"""Perturbed vehicles for a robustness study: :class:`VehicleUncertainty` (ranges of the
current, the mass properties, the CG height, the fins' lift and the trim speed), its draws and
the :class:`Remus100` each draw describes, :func:`trim_at_speed` (the trim at a speed
through the water) and :func:`trim_in_current` (the trim in a current at a cruise rpm).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .. import _coerce
from ..errors import ConfigError
from .model import Remus100, finite_real
from .trim import Trim, trim

__all__ = ["VehicleUncertainty", "trim_at_speed", "trim_in_current"]

# Fields that are relative errors (the vehicle's value times 1 + draw): each draw must keep
# the quantity's sign, so a range must lie above -1.
_RELATIVE = ("mass", "added_mass", "cg_height", "rudder_lift", "stern_lift")


def trim_at_speed(
    vehicle: Remus100, speed: float, *, heading: float = 0.0, depth: float = 0.0
) -> Trim:
    """The straight-and-level trim at a surge speed through the water.

    What a propeller sets, and what an autopilot's design speed means, is the speed through
    the water ``u_r = u - u_c``; :func:`frsmc.vehicles.trim` with ``speed=`` takes the surge speed
    over ground ``u``. In a current ``V_c`` towards ``beta_c`` the two differ by the current's
    surge component at the heading, ``u_c = V_c cos(beta_c - psi)``, so this is
    ``vehicle.trim(speed=speed + u_c, heading=heading, depth=depth)``.

    Parameters
    ----------
    vehicle : Remus100
        The vehicle, with its current.
    speed : float
        Surge speed through the water (m/s), > 0.
    heading : float, default 0.0
        Heading psi (rad).
    depth : float, default 0.0
        Depth z (m).

    Returns
    -------
    Trim
        Its ``speed`` is over ground.

    Raises
    ------
    ConfigError
        ``speed`` not > 0, or beyond what the propeller reaches at ``rpm_max`` (the message
        names ``speed`` and the rpm the trim would need).
    """
    if not isinstance(vehicle, Remus100):
        raise ConfigError(
            f"vehicle: expected a frsmc.vehicles.Remus100, got {type(vehicle).__name__}",
            field="vehicle",
        )
    speed = finite_real("speed", speed)
    if speed <= 0.0:
        raise ConfigError(f"speed: must be > 0, got {speed}", field="speed")
    heading = finite_real("heading", heading)
    u_c = vehicle.current_speed * math.cos(vehicle.current_direction - heading)
    try:
        return trim(vehicle, speed=speed + u_c, heading=heading, depth=depth)
    except ConfigError as exc:
        if exc.field != "speed":
            raise
        raise ConfigError(
            f"speed: {speed} m/s through the water ({speed + u_c:.6g} m/s over ground in the "
            f"current) is beyond this vehicle's trim: {str(exc).removeprefix('speed: ')}",
            field="speed",
        ) from exc


def trim_in_current(
    vehicle: Remus100, speed: float, *, heading: float = 0.0, depth: float = 0.0
) -> Trim:
    """The trim in the vehicle's current at the propeller speed that gives ``speed`` in still
    water: the cruise rpm an operator sets for a speed, and the run a current then makes of it.

    A study cannot ask for a speed through the water in every current: this model's propeller
    sees the speed over ground (its advance speed is a fraction of it), so a following
    current unloads it, and 2.3 m/s through the water in a 0.7 m/s following current needs
    more than the 1525 rpm limit. The rpm of a still-water speed is always within reach when
    the speed is.

    Parameters
    ----------
    vehicle : Remus100
        The vehicle, with its current.
    speed : float
        Surge speed in still water (m/s), > 0, within the propeller's reach.
    heading, depth : float, default 0.0
        Heading psi (rad) and depth z (m) of the trim.

    Returns
    -------
    Trim
        ``vehicle.trim(rpm=trim_at_speed(still, speed).rpm, ...)``, ``still`` the same
        vehicle without current.

    Raises
    ------
    ConfigError
        ``speed`` beyond the propeller's reach in still water (naming ``speed``).
    """
    still = Remus100(**{**vehicle.parameters(), "current_speed": 0.0})
    rpm = trim_at_speed(still, speed, heading=heading, depth=depth).rpm
    return vehicle.trim(rpm=rpm, heading=heading, depth=depth)


@dataclass(frozen=True)
class VehicleUncertainty:
    """Uniform ranges of what a robustness study varies, with the defaults of a REMUS 100
    study: each run draws every field independently, ``rng.uniform(lo, hi)``.

    Parameters
    ----------
    current_speed : (lo, hi), default (0.0, 1.0)
        Speed of the ocean current (m/s).
    current_direction : (lo, hi), default (0.0, 2 pi)
        Direction the current flows to, NED (rad): any direction.
    mass : (lo, hi), default (-0.1, 0.1)
        Relative error of the rigid body's mass properties: the mass and the inertia about
        the CG are both the vehicle's times ``1 + draw``, so the rigid-body mass matrix about
        the origin, ``H(r_g)^T diag(m, m, m, Ix, Iy, Iz) H(r_g)`` (Fossen 2021, ch. 3),
        scales by ``1 + draw``. The weight scales with it and the buoyancy follows (the vehicle
        stays ballasted neutral, as the REMUS 100 is; an explicit ``buoyancy`` keeps its ratio
        to the weight). The model's linear damping is derived from ``M`` with fixed time
        constants and damping ratios, so it follows too.
    added_mass : (lo, hi), default (-0.1, 0.1)
        Relative error of the added-mass diagonal (``MA`` times ``1 + draw``), independent of
        ``mass``.
    cg_height : (lo, hi), default (-0.25, 0.25)
        Relative error of the CG's height below the CB, ``r_g[2]`` (times ``1 + draw``): the
        roll and pitch restoring moments ``W z_g``.
    rudder_lift, stern_lift : (lo, hi), default (-0.2, 0.2)
        Relative errors of the fins' lift coefficients.
    speed : (lo, hi), default (1.0, 2.5)
        Trim speed (m/s): the run starts from :func:`trim_in_current` of the perturbed vehicle
        (in its current, at the rpm of this speed in still water), while the design stays at
        its nominal speed.

    Raises
    ------
    ConfigError
        A range that is not two finite numbers ``lo <= hi``, a relative range reaching -1 or
        below, a negative current speed or a speed range not above 0; ``field`` names it.

    Notes
    -----
    :meth:`sample` draws the fields in the order above, each as one
    ``rng.uniform(lo, hi, n)`` vector: exactly what :func:`frsmc.monte_carlo` draws for
    ``ranges=uncertainty.ranges()`` with the same seed.
    """

    current_speed: tuple[float, float] = (0.0, 1.0)
    current_direction: tuple[float, float] = (0.0, 2.0 * math.pi)
    mass: tuple[float, float] = (-0.1, 0.1)
    added_mass: tuple[float, float] = (-0.1, 0.1)
    cg_height: tuple[float, float] = (-0.25, 0.25)
    rudder_lift: tuple[float, float] = (-0.2, 0.2)
    stern_lift: tuple[float, float] = (-0.2, 0.2)
    speed: tuple[float, float] = (1.0, 2.5)

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            lo, hi = _coerce.interval(getattr(self, f.name), f.name)
            if f.name in _RELATIVE and lo <= -1.0:
                raise ConfigError(
                    f"{f.name}: a relative error must stay above -1 (the quantity keeps its "
                    f"sign), got ({lo!r}, {hi!r})",
                    field=f.name,
                )
            if f.name == "current_speed" and lo < 0.0:
                raise ConfigError(
                    f"current_speed: must be >= 0, got ({lo!r}, {hi!r})", field="current_speed"
                )
            if f.name == "speed" and lo <= 0.0:
                raise ConfigError(f"speed: must be > 0, got ({lo!r}, {hi!r})", field="speed")
            object.__setattr__(self, f.name, (lo, hi))

    def ranges(self) -> dict[str, tuple[float, float]]:
        """Every field's range, in order: ``ranges=`` of :func:`frsmc.monte_carlo`.

        Returns
        -------
        dict of str to (float, float)
        """
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def sample(self, rng: np.random.Generator | int | None, n: int) -> dict[str, np.ndarray]:
        """``n`` draws of every field.

        Parameters
        ----------
        rng : numpy.random.Generator, int or None
            A generator, or the seed of :func:`numpy.random.default_rng` (None: fresh
            entropy).
        n : int
            Number of draws, >= 0.

        Returns
        -------
        dict of str to ndarray (n,)
            Per field, its draws (read-only); draw ``i`` is ``{k: v[i]}``.

        Raises
        ------
        ConfigError
            A bad ``n`` or seed.
        """
        n = _coerce.count(n, "n", minimum=0)
        if not isinstance(rng, np.random.Generator):
            if rng is not None and (
                isinstance(rng, bool) or not isinstance(rng, (int, np.integer)) or rng < 0
            ):
                raise ConfigError(
                    f"rng: expected a numpy Generator, a seed >= 0 or None, got {rng!r}",
                    field="rng",
                )
            rng = np.random.default_rng(rng)
        out = {k: rng.uniform(lo, hi, int(n)) for k, (lo, hi) in self.ranges().items()}
        for a in out.values():
            a.setflags(write=False)
        return out

    def apply(self, vehicle: Remus100, draw: Mapping[str, float]) -> Remus100:
        """The vehicle one draw describes.

        Parameters
        ----------
        vehicle : Remus100
            The nominal vehicle (its current is replaced by the draw's).
        draw : mapping of str to float
            One value of every field (``{k: v[i] for k, v in sample(...).items()}``). The
            ``speed`` is not a vehicle parameter: give it to :func:`trim_in_current`.

        Returns
        -------
        Remus100
            With ``mass``, ``inertia`` and ``added_mass`` set explicitly (the nominal
            vehicle's derived values, scaled), ``r_g[2]``, ``rudder_lift``, ``stern_lift``
            scaled, and the draw's current.

        Raises
        ------
        ConfigError
            A field missing from ``draw`` (``draw.<field>``), or a perturbed vehicle the
            model refuses.
        """
        if not isinstance(vehicle, Remus100):
            raise ConfigError(
                f"vehicle: expected a frsmc.vehicles.Remus100, got {type(vehicle).__name__}",
                field="vehicle",
            )
        d: dict[str, float] = {}
        for name in self.ranges():
            if name not in draw:
                raise ConfigError(f"draw.{name}: missing from the draw", field=f"draw.{name}")
            d[name] = finite_real(f"draw.{name}", draw[name])
        p = vehicle.parameters()
        derived = vehicle.derived
        scale = 1.0 + d["mass"]
        p["mass"] = float(derived["mass"]) * scale
        p["inertia"] = (np.asarray(derived["inertia"], dtype=float) * scale).tolist()
        p["added_mass"] = (
            np.asarray(derived["added_mass"], dtype=float) * (1.0 + d["added_mass"])
        ).tolist()
        if p.get("buoyancy") is not None:
            p["buoyancy"] = float(p["buoyancy"]) * scale
        r_g = [float(v) for v in p["r_g"]]
        r_g[2] *= 1.0 + d["cg_height"]
        p["r_g"] = r_g
        p["rudder_lift"] = float(p["rudder_lift"]) * (1.0 + d["rudder_lift"])
        p["stern_lift"] = float(p["stern_lift"]) * (1.0 + d["stern_lift"])
        p["current_speed"] = d["current_speed"]
        p["current_direction"] = d["current_direction"]
        return Remus100(**p)
