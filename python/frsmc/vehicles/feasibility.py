"""Feasibility before flight (issue 21, item 2): can a manoeuvre's set-point change be flown,
as asked, within the fins' travel at the vehicle's speed, and the reference shaped to what the
fins can do there when it cannot.

Fin force goes with the square of the speed through the water, the restoring and damping
moments of the linearised blocks do not (the REMUS 100's pitch restoring ``W z_G`` and its yaw
time constant are the same at every speed), so a descent rate or a turn rate that a small fin
holds at 2.55 m/s can need more than the whole fin at 1 m/s. The check reads the steady fin
from the blocks linearised at the design's trim (:meth:`Linearization.diving`,
:meth:`Linearization.steering`):

- **depth**: the steady descent (q = 0) solved on the whole linearisation for u, w, theta
  and the stern plane with ``u' = w' = q' = 0`` and ``z' = rate`` (the (q, theta, z) block
  alone, ``a_q_theta theta + b_q delta_s = 0`` with ``z' = -U theta``, leaves out the heave
  force of the stern plane's own lift, which lifts the hull, and promises more); the descent's
  acceleration ``z'' = a_z_theta q`` from the block, with the pitch rate the fin holds against
  the pitch damping, ``|b_q| delta / |a_q_q|``.
- **heading** (v, r, psi; delta_r): the steady turn solves the (v, r) rows with ``v' = r' = 0``
  for ``r / delta_r``; the yaw acceleration is ``r' = b_r delta_r`` from a straight course.

The fin the steady part may use is ``fin_share`` (default one half) of the travel left after
the trim's own command: the other half is the loop's, for the current, the corners of the
reference and the switching. A reference whose peak rate (of its own trajectory) needs more
is rate-limited to what the share holds; one whose peak acceleration needs more has its
bandwidth ``omega`` lowered until it does not (not the reference model's acceleration clip,
which makes the 3rd-order model overshoot; docs/vehicles.md). A reference within the fins is
left exactly as asked, so the run is then the same to the bit.

**The run's length**: the manoeuvre's ``t_final`` plus the extra time the slowest shaped
reference takes, over the asked one, to cover 98 % of its travel (so the time the manoeuvre
leaves for settling after the change is kept). An unshaped manoeuvre keeps its ``t_final``.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from .. import _coerce
from ..errors import ConfigError, DesignError, FrsmcWarning
from ..signals import ReferenceModel
from .linearize import Linearization, linearize
from .model import VehicleModel
from .trim import Trim, plant_layout

if TYPE_CHECKING:
    from .design_autopilot import ChannelDesign, Manoeuvre

__all__ = [
    "FIN_SHARE",
    "MAX_STRETCH",
    "ChannelFeasibility",
    "Current",
    "Feasibility",
    "current_conditions",
    "feasibility",
]

#: The share of a fin's travel (beyond the trim's command) a steady descent or turn may use:
#: the rest is the feedback's (docs/vehicles.md, "Feasibility before flight").
FIN_SHARE = 0.5

#: A manoeuvre the fins can fly only in more than this many times its own length is called
#: infeasible at that speed (``Feasibility.flyable``): the REMUS 100 at 0.5 m/s holds 0.0027 m/s
#: of descent on its stern plane's share, 30 m in 2.6 hours. It is still flown, as fast as the
#: fins allow; a study counts it apart.
MAX_STRETCH = 10.0

#: The share of its travel by which a reference counts as arrived, for the run's length.
_ARRIVED = 0.98
# Bandwidth steps at most, and the margin under the acceleration bound each aims at.
_OMEGA_STEPS = 12
_OMEGA_MARGIN = 0.97


@dataclass(frozen=True)
class ChannelFeasibility:
    """One channel's check: what the asked reference needs of its fin, what the fin can do.

    Attributes
    ----------
    channel : str
        ``"heading"`` or ``"depth"``.
    travel : float
        The set-point change (rad or m, magnitude).
    fin : float
        The fin the steady part may use (rad): ``fin_share`` of the travel beyond the trim's
        command.
    rate_per_fin : float
        The steady rate one radian of fin holds (rad/s or m/s per rad).
    accel_per_fin : float
        The acceleration one radian of fin gives (rad/s^2 or m/s^2 per rad).
    max_rate, max_accel : float
        What ``fin`` holds: ``rate_per_fin * fin``, ``accel_per_fin * fin``.
    asked_rate, asked_accel : float
        The peak rate and acceleration of the reference as asked.
    fin_needed : float
        The steady fin the asked peak rate needs (rad): ``asked_rate / rate_per_fin``.
    pitch_needed : float
        Depth only: the steady pitch of the asked descent (rad; NaN for heading).
    design : ChannelDesign
        The channel's design as it will be flown: as asked when feasible, else rate-limited
        to ``max_rate`` and with ``omega`` lowered to keep within ``max_accel``.
    arrival, asked_arrival : float
        When the shaped and the asked references cover 98 % of the travel (s).
    """

    channel: str
    travel: float
    fin: float
    rate_per_fin: float
    accel_per_fin: float
    max_rate: float
    max_accel: float
    asked_rate: float
    asked_accel: float
    fin_needed: float
    pitch_needed: float
    design: ChannelDesign
    arrival: float
    asked_arrival: float

    @property
    def feasible(self) -> bool:
        """The reference as asked is within the fin's share (rate and acceleration)."""
        return self.asked_rate <= self.max_rate and self.asked_accel <= self.max_accel

    def describe(self, speed: float) -> str:
        """The numbers, in a sentence (the warning's text)."""
        unit = "rad/s" if self.channel == "heading" else "m/s"
        what = "turn rate" if self.channel == "heading" else "descent rate"
        head = (
            f"{self.channel}: the {what} asked, {self.asked_rate:.4g} {unit}"
            + (
                f" (a steady pitch of {math.degrees(self.pitch_needed):.3g} deg)"
                if self.channel == "depth"
                else ""
            )
            + f", needs {self.fin_needed:.4g} rad of fin at {speed:.4g} m/s; "
            f"{FIN_SHARE_TEXT} gives {self.fin:.4g} rad, which holds {self.max_rate:.4g} {unit}"
        )
        if self.asked_accel > self.max_accel:
            head += (
                f", and an acceleration of {self.max_accel:.3g} {unit}/s (asked "
                f"{self.asked_accel:.3g}): omega lowered to {self.design.omega:.3g} rad/s"
            )
        return (
            head + f"; flown at {min(self.asked_rate, self.max_rate):.4g} {unit}, arriving at "
            f"{self.arrival:.4g} s instead of {self.asked_arrival:.4g} s"
        )


FIN_SHARE_TEXT = "its share of the fin"


@dataclass(frozen=True)
class Feasibility:
    """The check of a manoeuvre at one speed (:func:`feasibility`).

    Attributes
    ----------
    speed, rpm : float
        The design trim's speed (m/s) and propeller speed (rpm).
    heading, depth : ChannelFeasibility
        Each channel's check.
    t_final : float
        The run's length: the manoeuvre's plus the shaped references' extra time.
    fin_share : float
        The share of the fins' travel the steady parts may use.
    asked_t_final : float
        The manoeuvre's own length (s).
    current_speed, current_direction : float
        The current the check weighed (m/s, rad; 0 for the still-water check, the default).
    current_limit : str
        Why the manoeuvre cannot be flown at all in that current ("" when it can, and always
        in still water): no straight-and-level trim at one of its headings, or a fin whose
        steady effect is reversed there (the stern plane's heave force outweighing the descent
        its pitch gives, in a head current as fast as the vehicle).
    """

    speed: float
    rpm: float
    heading: ChannelFeasibility
    depth: ChannelFeasibility
    t_final: float
    fin_share: float = FIN_SHARE
    asked_t_final: float = math.nan
    current_speed: float = 0.0
    current_direction: float = 0.0
    current_limit: str = ""

    @property
    def flyable(self) -> bool:
        """The shaped manoeuvre fits in ``MAX_STRETCH`` times the manoeuvre's own length, and
        nothing in the current the check weighed forbids it (:attr:`current_limit`)."""
        return not self.current_limit and self.t_final <= MAX_STRETCH * self.asked_t_final

    @property
    def feasible(self) -> bool:
        """Both channels can be flown as asked."""
        return self.heading.feasible and self.depth.feasible

    def message(self) -> str:
        """What cannot be flown as asked, with the numbers ("" when feasible)."""
        parts = [c.describe(self.speed) for c in (self.heading, self.depth) if not c.feasible]
        if self.current_limit:
            parts.append(f"not flyable in the current: {self.current_limit}")
        if not parts:
            return ""
        where = (
            f" in the {self.current_speed:.3g} m/s current towards "
            f"{math.degrees(self.current_direction):.4g} deg"
            if self.current_speed > 0.0
            else ""
        )
        return (
            f"feasibility: at {self.speed:.4g} m/s ({self.rpm:.4g} rpm){where} the manoeuvre "
            "cannot be flown as asked within the fins; it is flown as fast as they allow: "
            + "; ".join(parts)
            + f"; the run lengthened to {self.t_final:.5g} s"
        )


def _reference(
    value: float, initial: float, d: ChannelDesign, *, wrap: bool, t_final: float, dt: float
) -> ReferenceModel:
    # the one place both the check and design_autopilot build a channel's reference model
    return ReferenceModel(
        value,
        initial,
        omega=d.omega,
        max_rate=d.max_rate,
        wrap=wrap,
        t_final=t_final,
        dt=dt,
    )


def _peaks(ref: ReferenceModel) -> tuple[float, float, float]:
    """Peak |rate| of a reference, its acceleration (90 % of the peak rate over the time it
    takes to get there) and its 98 % arrival time.

    The acceleration is the mean of the rise, not the model's internal ``y_d''`` (which peaks
    later, under the rate clip, where ``y_d`` itself no longer accelerates)."""
    t, y, dy, _ = ref.trajectory()
    rate = np.abs(dy)
    peak = float(np.max(rate))
    rise = float(t[np.argmax(rate >= 0.9 * peak)]) if peak > 0.0 else 0.0
    accel = 0.9 * peak / rise if rise > 0.0 else (math.inf if peak > 0.0 else 0.0)
    travel = abs(ref.target - ref.initial)
    arrival = 0.0
    if travel > 0.0:
        arrived = np.flatnonzero(np.abs(y - ref.initial) >= _ARRIVED * travel)
        arrival = float(t[arrived[0]]) if arrived.size else math.inf
    return peak, accel, arrival


def _fin_left(vehicle: VehicleModel, trim: Trim, role: str) -> float:
    i = plant_layout(vehicle.name)["command_roles"][role]
    return float(vehicle.limits[i]) - abs(float(trim.command[i]))


def _heave_capacity(lin: Linearization, block: str) -> tuple[float, float, float, float]:
    """:func:`_diving_capacity` on the (w, q, theta, z) block the depth channel is designed
    on: the steady descent solved on the block itself (q = 0; w' = q' = 0, z' = 1 m/s for
    w, theta and the stern plane; the block has the heave force the (q, theta, z) block
    lacks, so the whole linearisation is not needed: they differ by the surge coupling
    only), the acceleration as the (q, theta, z) block's (the same rows)."""
    d = lin.diving(warn=False, block=block)
    a, b = np.asarray(d.A, dtype=float), np.asarray(d.b, dtype=float).ravel()
    w, q, th, z = 0, 1, 2, 3
    m = np.array([[a[w, w], a[w, th], b[w]], [a[q, w], a[q, th], b[q]], [a[z, w], a[z, th], b[z]]])
    try:
        x = np.linalg.solve(m, np.array([0.0, 0.0, 1.0]))
    except np.linalg.LinAlgError:
        return 0.0, 0.0, math.inf, 1.0
    fin_per_rate, pitch_per_rate = abs(float(x[2])), abs(float(x[1]))
    a_qq, a_zt, b_q = a[q, q], a[z, th], b[q]
    accel = abs(a_zt) * abs(b_q) / abs(a_qq) if a_qq != 0.0 else math.inf
    rate = 1.0 / fin_per_rate if fin_per_rate > 0.0 else math.inf
    return rate, accel, pitch_per_rate, math.copysign(1.0, float(x[2]))


def _diving_capacity(
    lin: Linearization, block: str | None = None
) -> tuple[float, float, float, float]:
    """Descent rate and acceleration per radian of stern plane, pitch per m/s of descent, and
    the sign of the stern plane a steady descent needs.

    The steady descent is solved on the whole linearisation, not the (q, theta, z) block: the
    stern plane's lift is a heave force as well as a pitch moment, so the hull rises at
    ``w = -(a_w_delta / a_w_w) delta`` while the fin pitches it down, which the block (no w)
    leaves out; on the REMUS 100 at 1 m/s, ``z' = w - U theta`` gives
    ``(0.5126 / 0.8167 - 0.0790 / 0.6313) delta = 0.5025 delta`` where the block promises
    0.6276 delta, and at 0.5 m/s the two nearly cancel. Unknowns u, w, theta and the stern
    plane (q = 0, every other state and command at the trim); equations u' = w' = q' = 0 and
    z' = 1 m/s. The
    acceleration, a transient, is the block's: z'' = a_z_theta q with q held against the
    pitch damping by the fin, |b_q| delta / |a_q_q|. A channel designed on the block with
    heave (``block="w-q-theta-z"``) is checked on that block (:func:`_heave_capacity`)."""
    if block is not None and block != "q-theta-z":
        return _heave_capacity(lin, block)
    idx = {n: i for i, n in enumerate(lin.state_names)}
    roles = plant_layout(lin.vehicle.name)
    fin_state = roles["actuators"][roles["command_roles"]["stern_plane"]]
    rows = [idx["u"], idx["w"], idx["q"], idx["z"]]
    cols = [idx["u"], idx["w"], idx["theta"], fin_state]
    a_full = np.asarray(lin.A, dtype=float)
    try:
        x = np.linalg.solve(a_full[np.ix_(rows, cols)], np.array([0.0, 0.0, 0.0, 1.0]))
    except np.linalg.LinAlgError:
        return 0.0, 0.0, math.inf, 1.0
    fin_per_rate, pitch_per_rate = abs(float(x[3])), abs(float(x[2]))
    sign = math.copysign(1.0, float(x[3]))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        d = lin.diving(warn=False)
    a, b = np.asarray(d.A, dtype=float), np.asarray(d.b, dtype=float).ravel()
    a_qq, a_zt, b_q = a[0, 0], a[2, 1], b[0]
    accel = abs(a_zt) * abs(b_q) / abs(a_qq) if a_qq != 0.0 else math.inf
    rate = 1.0 / fin_per_rate if fin_per_rate > 0.0 else math.inf
    return rate, accel, pitch_per_rate, sign


def _steering_capacity(lin: Linearization) -> tuple[float, float, float]:
    """Steady turn rate and yaw acceleration per radian of rudder, from the (v, r) rows of the
    (v, r, psi) block with v' = r' = 0 (the sway-yaw coupling of the NPS AUV II kept), and the
    sign of the turn rate per rudder."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        s = lin.steering(warn=False)
    a, b = np.asarray(s.A, dtype=float), np.asarray(s.b, dtype=float).ravel()
    try:
        v_r = np.linalg.solve(a[:2, :2], -b[:2])
    except np.linalg.LinAlgError:
        return math.inf, abs(b[1]), math.copysign(1.0, float(b[1]))
    return abs(float(v_r[1])), abs(float(b[1])), math.copysign(1.0, float(v_r[1]))


def _horizon(t_final: float, travel: float, d: ChannelDesign, dt: float) -> float:
    """Long enough for a slower reference to arrive and settle, within the table's 1e6 rows."""
    assert d.max_rate is not None
    return min(t_final + travel / d.max_rate + 20.0 / d.omega, 0.99e6 * dt)


def _shaped(
    d: ChannelDesign,
    value: float,
    initial: float,
    *,
    wrap: bool,
    max_rate: float,
    max_accel: float,
    t_final: float,
    dt: float,
) -> tuple[ChannelDesign, ReferenceModel]:
    """The design with its reference rate-limited to ``max_rate`` and its bandwidth lowered
    until the reference's peak acceleration is within ``max_accel``."""
    asked = d.max_rate if d.max_rate is not None else math.inf
    out = replace(d, max_rate=min(asked, max_rate))
    travel = abs(value - initial)
    # long enough for the slower reference to arrive and settle
    horizon = _horizon(t_final, travel, out, dt)
    ref = _reference(value, initial, out, wrap=wrap, t_final=horizon, dt=dt)
    for _ in range(_OMEGA_STEPS):
        _, accel, _ = _peaks(ref)
        if accel <= max_accel:
            break
        out = replace(out, omega=out.omega * _OMEGA_MARGIN * max_accel / accel)
        horizon = _horizon(t_final, travel, out, dt)
        ref = _reference(value, initial, out, wrap=wrap, t_final=horizon, dt=dt)
    return out, ref


def _check(
    channel: str,
    d: ChannelDesign,
    value: float,
    initial: float,
    *,
    wrap: bool,
    fin: float,
    rate_per_fin: float,
    accel_per_fin: float,
    pitch_per_rate: float,
    fin_share: float,
    t_final: float,
    dt: float,
) -> ChannelFeasibility:
    if not fin > 0.0 or not rate_per_fin > 0.0:
        raise DesignError(
            f"manoeuvre.{channel}: the {channel} channel's fin has no authority at this trim "
            f"(travel beyond the trim's command {fin:.4g} rad, {rate_per_fin:.4g} per rad)",
            field=f"manoeuvre.{channel}",
        )
    asked = _reference(value, initial, d, wrap=wrap, t_final=t_final, dt=dt)
    rate, accel, arrival = _peaks(asked)
    # the steady rate on the fin's share; the acceleration, a transient of a second or two
    # at the corners, on the whole travel beyond the trim
    max_rate, max_accel = rate_per_fin * fin, accel_per_fin * fin / fin_share
    design, shaped_arrival = d, arrival
    if rate > max_rate or accel > max_accel:
        design, ref = _shaped(
            d,
            value,
            initial,
            wrap=wrap,
            max_rate=max_rate,
            max_accel=max_accel,
            t_final=t_final,
            dt=dt,
        )
        shaped_arrival = _peaks(ref)[2]
    return ChannelFeasibility(
        channel=channel,
        travel=abs(asked.target - initial),
        fin=fin,
        rate_per_fin=rate_per_fin,
        accel_per_fin=accel_per_fin,
        max_rate=max_rate,
        max_accel=max_accel,
        asked_rate=rate,
        asked_accel=accel,
        fin_needed=rate / rate_per_fin,
        pitch_needed=rate * pitch_per_rate,
        design=design,
        arrival=shaped_arrival,
        asked_arrival=arrival,
    )


class _Capacity(NamedTuple):
    """A channel's capacity at one operating point."""

    rate: float  # steady rate per radian of fin (magnitude)
    accel: float  # acceleration per radian of fin (magnitude)
    pitch: float  # steady pitch per unit of descent rate (NaN for heading)
    fin: float  # fin travel beyond the trim's command (rad)
    sign: float  # the sign of the steady rate per fin


def _capacity(
    vehicle: VehicleModel, trim: Trim, lin: Linearization, block: str | None
) -> dict[str, _Capacity]:
    d_rate, d_accel, pitch_per_rate, d_sign = _diving_capacity(lin, block)
    h_rate, h_accel, h_sign = _steering_capacity(lin)
    return {
        "heading": _Capacity(h_rate, h_accel, math.nan, _fin_left(vehicle, trim, "rudder"), h_sign),
        "depth": _Capacity(
            d_rate, d_accel, pitch_per_rate, _fin_left(vehicle, trim, "stern_plane"), d_sign
        ),
    }


def _least(a: _Capacity, b: _Capacity) -> _Capacity:
    # the worse of two operating points, entry by entry (the steady pitch: the larger)
    pitch = a.pitch if math.isnan(b.pitch) else max(a.pitch, b.pitch)
    return _Capacity(min(a.rate, b.rate), min(a.accel, b.accel), pitch, min(a.fin, b.fin), a.sign)


@dataclass(frozen=True)
class Current:
    """The operating points of a manoeuvre in its current (``feasibility.current_conditions``).

    Attributes
    ----------
    speed, direction : float
        The current (m/s, rad: where it flows to, NED).
    points : tuple of (vehicle, Trim, Linearization)
        The vehicle in the current, its straight-and-level trim at the manoeuvre's rpm and
        the linearisation there, at each heading the manoeuvre holds (start, set point) that
        has a trim.
    limit : str
        "" when every such heading has a trim, else which has none (a current stronger than
        a slow vehicle's fins can hold straight and level).
    """

    speed: float
    direction: float
    points: tuple[tuple[VehicleModel, Trim, Linearization], ...]
    limit: str


def current_conditions(
    vehicle: VehicleModel, manoeuvre: Manoeuvre, trim: Trim, x0: np.ndarray
) -> Current:
    """The manoeuvre's operating points in its current: the trims at its rpm, at the start's
    heading and the set point's, of the vehicle carrying the manoeuvre's current.

    Why both headings: in this model (as in Fossen's MSS ``remus100.m``) the current enters
    the body axes through the heading only, ``nu_c = V_c [cos(beta_c - psi),
    sin(beta_c - psi), 0]``, so the kinematics ``z' = -u sin(theta) + ...`` turn pitch into
    descent with the surge over ground ``u = u_r + u_c``, and the propeller's advance speed is
    the speed over ground: a current along the course changes both the fin's lift (``~ u_r^2``)
    and what a pitch gives of descent (``~ u``), and both change as the vehicle turns
    (docs/vehicles.md, "Why the current-driven draws fail").

    Parameters
    ----------
    vehicle : VehicleModel
        The vehicle (its parameters; the current is the manoeuvre's).
    manoeuvre : Manoeuvre
        The manoeuvre: its current, its rpm and its set-point heading.
    trim : Trim
        The still-water trim the design was made at (the trims in the current are at its
        depth).
    x0 : numpy.ndarray
        The run's initial state (its heading is the start's).

    Returns
    -------
    Current
        The operating points at each heading that has a trim, and which has none.
    """
    roles = plant_layout(vehicle.name)["state_roles"]
    psi, z = roles["heading"], roles["depth"]
    wet = type(vehicle)(
        **{
            **vehicle.parameters(),
            "current_speed": manoeuvre.current_speed,
            "current_direction": manoeuvre.current_direction,
        }
    )
    points = []
    limit = ""
    for heading in dict.fromkeys((float(x0[psi]), float(manoeuvre.heading))):
        try:
            t = wet.trim(rpm=manoeuvre.rpm, heading=heading, depth=float(trim.state[z]))
        except ConfigError as exc:
            if exc.field != "rpm":
                raise
            limit = (
                limit or f"no straight-and-level trim at heading {math.degrees(heading):.4g} deg"
            )
            continue
        points.append((wet, t, linearize(wet, t)))
    return Current(
        float(manoeuvre.current_speed), float(manoeuvre.current_direction), tuple(points), limit
    )


def check_manoeuvre(
    vehicle: VehicleModel,
    trim: Trim,
    lin: Linearization,
    manoeuvre: Manoeuvre,
    heading: ChannelDesign,
    depth: ChannelDesign,
    *,
    x0: np.ndarray,
    dt: float,
    fin_share: float = FIN_SHARE,
    current: Current | None = None,
) -> Feasibility:
    """The check on a linearisation already made (what :func:`design_autopilot` calls).

    Parameters
    ----------
    vehicle : Remus100 or NpsAuv2
        The design's vehicle (its fin limits).
    trim : Trim
        The design's trim.
    lin : Linearization
        ``linearize(vehicle, trim)``.
    manoeuvre : Manoeuvre
        Set points and length.
    heading, depth : ChannelDesign
        The channels' designs as asked.
    x0 : ndarray
        The run's initial state (absolute): the references start at its deviation.
    dt : float
        The reference models' step (the law's sample time).
    fin_share : float, default FIN_SHARE
        Share of each fin's travel beyond the trim's command the steady parts may use.
    current : Current, optional
        The operating points in the current (``feasibility.current_conditions``): each channel's
        capacity is then the least of the still-water one and theirs.

    Returns
    -------
    Feasibility
    """
    roles = plant_layout(vehicle.name)["state_roles"]
    psi, z = roles["heading"], roles["depth"]
    cap = _capacity(vehicle, trim, lin, depth.block)
    limit = "" if current is None else current.limit
    if current is not None:
        for point in current.points:
            for c, other in _capacity(*point, depth.block).items():
                if other.sign != cap[c].sign and not limit:
                    # the fin's steady effect reversed: the stern plane's own heave force
                    # outweighs the descent its pitch gives over ground
                    limit = (
                        f"at heading {math.degrees(float(point[1].state[psi])):.4g} deg the "
                        f"{c} channel's fin acts the other way in steady state ({other.rate:.3g} "
                        "per rad, reversed)"
                    )
                cap[c] = _least(cap[c], other)
    h_rate, h_accel, _, h_fin, _ = cap["heading"]
    d_rate, d_accel, pitch_per_rate, d_fin, _ = cap["depth"]
    common = {"t_final": manoeuvre.t_final, "dt": dt, "fin_share": fin_share}
    h = _check(
        "heading",
        heading,
        manoeuvre.heading - trim.state[psi],
        x0[psi] - trim.state[psi],
        wrap=True,
        fin=fin_share * h_fin,
        rate_per_fin=h_rate,
        accel_per_fin=h_accel,
        pitch_per_rate=math.nan,
        **common,
    )
    d = _check(
        "depth",
        depth,
        manoeuvre.depth - trim.state[z],
        x0[z] - trim.state[z],
        wrap=False,
        fin=fin_share * d_fin,
        rate_per_fin=d_rate,
        accel_per_fin=d_accel,
        pitch_per_rate=pitch_per_rate,
        **common,
    )
    extra = max(0.0, h.arrival - h.asked_arrival, d.arrival - d.asked_arrival)
    return Feasibility(
        speed=float(trim.speed),
        rpm=float(trim.rpm),
        heading=h,
        depth=d,
        t_final=manoeuvre.t_final + extra if extra > 0.0 else manoeuvre.t_final,
        fin_share=fin_share,
        asked_t_final=manoeuvre.t_final,
        current_speed=0.0 if current is None else current.speed,
        current_direction=0.0 if current is None else current.direction,
        current_limit=limit,
    )


def shape_to_fins(
    vehicle: VehicleModel,
    trim: Trim,
    lin: Linearization,
    manoeuvre: Manoeuvre,
    heading: ChannelDesign,
    depth: ChannelDesign,
    *,
    x0: np.ndarray,
    dt: float,
    stacklevel: int = 3,
) -> tuple[ChannelDesign, ChannelDesign, float]:
    """:func:`check_manoeuvre`, warning (:class:`frsmc.FrsmcWarning`, with the numbers) when
    the manoeuvre cannot be flown as asked; returns the designs and run length to fly."""
    f = check_manoeuvre(vehicle, trim, lin, manoeuvre, heading, depth, x0=x0, dt=dt)
    if not f.feasible:
        warnings.warn(f.message(), FrsmcWarning, stacklevel=stacklevel)
    return f.heading.design, f.depth.design, f.t_final


def feasibility(
    vehicle: VehicleModel | None = None,
    manoeuvre: Manoeuvre | None = None,
    *,
    trim: Trim | None = None,
    heading: ChannelDesign | None = None,
    depth: ChannelDesign | None = None,
    sample_time: float = 0.02,
    fin_share: float = FIN_SHARE,
    current: bool = False,
) -> Feasibility:
    """Whether a manoeuvre can be flown as asked within the fins at the design's speed, and
    the references and run length that fly it as fast as the fins allow.

    The trim is :func:`design_autopilot`'s (the vehicle without current at the manoeuvre's
    rpm), so this is the check ``design_autopilot`` makes before it builds the run. With
    ``current=True`` the manoeuvre's current is weighed too (``feasibility.current_conditions``).

    Parameters
    ----------
    vehicle : Remus100 or NpsAuv2, optional
        Default: the REMUS 100.
    manoeuvre : Manoeuvre, optional
        Default: ``REFERENCE_MANOEUVRE``.
    trim : Trim, optional
        The design's trim (default: the vehicle without current at the manoeuvre's rpm).
    heading, depth : ChannelDesign, optional
        As asked (defaults ``HEADING_DESIGN``, ``DEPTH_DESIGN``).
    sample_time : float, default 0.02
        The reference models' step (s).
    fin_share : float, default FIN_SHARE
        In (0, 1]: the share of each fin's travel beyond the trim's command the steady
        descent and turn may use.
    current : bool, default False
        Weigh the manoeuvre's current (a measured one): each channel's capacity is the least
        of the still-water trim's and those of the trims in the current at the manoeuvre's
        rpm at its start's heading and its set point's; a heading with no trim in the
        current makes the manoeuvre not ``flyable``.

    Returns
    -------
    Feasibility

    Raises
    ------
    ConfigError
        A bad argument, named (``fin_share``, ``manoeuvre``, ...); ``rpm`` with no trim.
    DesignError
        A fin with no authority at the trim (``manoeuvre.depth``, ``manoeuvre.heading``).
    """
    from .design_autopilot import (
        DEPTH_DESIGN,
        HEADING_DESIGN,
        REFERENCE_MANOEUVRE,
        Manoeuvre,
        channel_design,
    )
    from .model import Remus100

    m = REFERENCE_MANOEUVRE if manoeuvre is None else manoeuvre
    if not isinstance(m, Manoeuvre):
        raise ConfigError(
            f"manoeuvre: expected a frsmc.vehicles.Manoeuvre, got {type(m).__name__}",
            field="manoeuvre",
        )
    share = _coerce.positive(fin_share, "fin_share")
    if share > 1.0:
        raise ConfigError(f"fin_share: must be in (0, 1], got {fin_share!r}", field="fin_share")
    hd = channel_design(HEADING_DESIGN if heading is None else heading, "heading")
    dd = channel_design(DEPTH_DESIGN if depth is None else depth, "depth")
    T = _coerce.positive(sample_time, "sample_time")
    v = Remus100() if vehicle is None else vehicle
    if not isinstance(v, VehicleModel):
        raise ConfigError(
            f"vehicle: expected a frsmc.vehicles.Remus100 or NpsAuv2, got {type(v).__name__}",
            field="vehicle",
        )
    still = type(v)(**{**v.parameters(), "current_speed": 0.0})
    if not isinstance(current, bool):
        raise ConfigError(f"current: expected True or False, got {current!r}", field="current")
    tr = still.trim(rpm=m.rpm) if trim is None else trim
    lin = linearize(still, tr)
    x0 = m.x0(tr)
    wet = current_conditions(still, m, tr, x0) if current and m.current_speed > 0.0 else None
    return check_manoeuvre(still, tr, lin, m, hd, dd, x0=x0, dt=T, fin_share=share, current=wet)
