"""Gain scheduling on speed, the design side (issue 21, item 1): the two-channel autopilot's
channels designed by the paper's Steps 1-6 (:func:`frsmc.root_locus_design`) on the blocks
linearised at a grid of trim speeds across the vehicle's envelope, kept as data: each grid
point's nominal model (``A``, ``b`` of eq. 12), the surface's coefficients (``g``, ``lambda``),
``g^T b`` and the command limits in deviation terms.

Why: fin force grows with the square of the speed through the water, the damping and the
kinematic coupling ``z' = -U theta`` with the speed, so a surface placed at one speed is
mis-scaled at another (docs/vehicles.md, "The speed envelope").

Between two grid points :meth:`ChannelSchedule.at` interpolates each entry as the power of the
speed that passes through both (``c(U) = c_0 (U / U_0)^p``), linearly where the entry is zero or
changes sign: the documented physics is power laws, fin lift ``1/2 rho U^2 A C_L delta``
(on the REMUS 100 ``b_q(0.5) / b_q(1.0) = 0.2500`` exactly), ``z' = -U theta``, and the
surfaces follow (``g^T b = 1``: ``g ~ 1/U^2``, the depth's z entry ``~ 1/U^3``), which a
straight line between 0.5 and 0.76 m/s misses by 12-25 %. ``g^T b`` is recomputed from the
interpolated ``g`` and ``b``. Outside the grid's range it refuses (``speed``): a schedule is
not extrapolated.

The runtime side (interpolating at the measured speed every sample) belongs in the core's law
stage; until then :func:`design_autopilot` with ``schedule="speed"`` flies the schedule at the
design's speed, which at a grid point is the unscheduled channel itself.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _coerce
from .._optional import require
from .._pickle import reduce_frozen
from ..design import SurfaceDesign, root_locus_design
from ..errors import ConfigError, DesignError, FrsmcWarning
from .linearize import linearize
from .model import Remus100, VehicleModel
from .trim import Trim, plant_layout

if TYPE_CHECKING:
    from .design_autopilot import ChannelDesign

__all__ = [
    "ChannelSchedule",
    "SpeedSchedule",
    "ScheduledSurface",
    "speed_schedule",
    "envelope",
]

#: Grid points of a default schedule, evenly spaced from the lowest speed to the top speed.
DEFAULT_POINTS = 9
#: The lowest speed of a default schedule (m/s): the REMUS 100's docking speed of issue 21.
LOWEST_SPEED = 0.5

_CHANNELS = {"heading": ("steering", "rudder"), "depth": ("diving", "stern_plane")}


@dataclass(frozen=True, eq=False)
class ChannelSchedule:
    """One channel's designs at the grid's speeds.

    Attributes
    ----------
    name : str
        ``"heading"`` or ``"depth"``.
    speeds : ndarray (n,)
        The grid (m/s, through the water), increasing.
    A : ndarray (n, k, k)
        The block's nominal model at each speed (eq. 12), k its states (3; 4 for the depth
        channel on ``"w-q-theta-z"``).
    b : ndarray (n, k)
        Its input vector.
    g : ndarray (n, k)
        The surface's coefficients (eq. 5), Step 5.
    lam : ndarray (n,)
        lambda, Step 6.
    gb : ndarray (n,)
        ``g^T b``.
    limits : ndarray (n, 2)
        The command's limits in deviation terms: the fin's travel less the trim's command.
    states : tuple of str
        The block's states.
    """

    name: str
    speeds: np.ndarray
    A: np.ndarray
    b: np.ndarray
    g: np.ndarray
    lam: np.ndarray
    gb: np.ndarray
    limits: np.ndarray
    states: tuple[str, ...] = ()

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor, its arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def __post_init__(self) -> None:
        for name in ("speeds", "A", "b", "g", "lam", "gb", "limits"):
            a = np.array(getattr(self, name), dtype=float)
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        object.__setattr__(self, "states", tuple(self.states))

    def at(self, speed: float) -> dict[str, Any]:
        """The schedule at ``speed``: ``A``, ``b``, ``g``, ``lam``, ``gb``, ``limits``,
        interpolated (module docstring); at a grid point, that point's values exactly.

        Parameters
        ----------
        speed : float
            m/s, within the grid's range.

        Returns
        -------
        dict

        Raises
        ------
        ConfigError
            ``speed`` outside the grid's range, or not a finite number.
        """
        u = _coerce.real(speed, "speed", finite=True)
        lo, hi = float(self.speeds[0]), float(self.speeds[-1])
        if not lo <= u <= hi:
            raise ConfigError(
                f"speed: {speed!r} m/s is outside the schedule's grid, {lo:g} to {hi:g} m/s "
                "(a schedule is not extrapolated)",
                field="speed",
            )
        j = int(np.searchsorted(self.speeds, u))
        if j < len(self.speeds) and self.speeds[j] == u:
            return {
                "A": self.A[j].copy(),
                "b": self.b[j].copy(),
                "g": self.g[j].copy(),
                "lam": float(self.lam[j]),
                "gb": float(self.gb[j]),
                "limits": self.limits[j].copy(),
            }
        i = j - 1
        lo_u, hi_u = float(self.speeds[i]), float(self.speeds[j])

        def between(a: np.ndarray) -> np.ndarray:
            return _power_interp(a[i], a[j], lo_u, hi_u, u)

        g, b = between(self.g), between(self.b)
        return {
            "A": between(self.A),
            "b": b,
            "g": g,
            "lam": float(between(self.lam)),
            "gb": float(g @ b),
            "limits": between(self.limits),
        }

    def coefficients(self) -> dict[str, np.ndarray]:
        """Every scheduled number against the speed, by name (``g[0]``, ``A[1][2]``, ...),
        for a table or a plot (constant entries included)."""
        out: dict[str, np.ndarray] = {}
        for k in range(self.g.shape[1]):
            out[f"g[{k}]"] = self.g[:, k]
        out["lambda"] = self.lam
        out["gb"] = self.gb
        for r in range(self.A.shape[1]):
            for c in range(self.A.shape[2]):
                out[f"A[{r}][{c}]"] = self.A[:, r, c]
        for k in range(self.b.shape[1]):
            out[f"b[{k}]"] = self.b[:, k]
        out["limit_low"], out["limit_high"] = self.limits[:, 0], self.limits[:, 1]
        return out

    def to_dict(self) -> dict[str, Any]:
        """Plain lists (for JSON and scenario files)."""
        return {
            "name": self.name,
            "speeds": self.speeds.tolist(),
            "A": self.A.tolist(),
            "b": self.b.tolist(),
            "g": self.g.tolist(),
            "lam": self.lam.tolist(),
            "gb": self.gb.tolist(),
            "limits": self.limits.tolist(),
            "states": list(self.states),
        }


@dataclass(frozen=True, eq=False)
class SpeedSchedule:
    """The two channels' schedules on one speed grid (:func:`speed_schedule`).

    Attributes
    ----------
    vehicle : str
        The core's name of the vehicle (``"remus100"``, ``"nps_auv2"``).
    speeds, rpm : ndarray (n,)
        The grid's speeds (m/s) and the rpm of each trim.
    heading, depth : ChannelSchedule
        The channels.
    """

    vehicle: str
    speeds: np.ndarray
    rpm: np.ndarray
    heading: ChannelSchedule
    depth: ChannelSchedule

    def __post_init__(self) -> None:
        for name in ("speeds", "rpm"):
            a = np.array(getattr(self, name), dtype=float)
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    def __reduce__(self) -> tuple[Any, ...]:
        return reduce_frozen(self)

    def channel(self, name: str) -> ChannelSchedule:
        """``"heading"`` or ``"depth"``."""
        if name not in _CHANNELS:
            raise ConfigError(
                f"channel: expected 'heading' or 'depth', got {name!r}", field="channel"
            )
        return self.heading if name == "heading" else self.depth

    def table(self) -> str:
        """The schedule as a text table: a row per grid speed, the surface's coefficients
        and ``g^T b`` of each channel (what ``frsmc design`` prints)."""
        head = ["speed (m/s)", "rpm"]
        for ch in ("heading", "depth"):
            n = self.channel(ch).g.shape[1]
            head += [f"{ch} g[{k}]" for k in range(n)] + [f"{ch} lambda", f"{ch} g^T b"]
        rows = [" | ".join(head)]
        for i, u in enumerate(self.speeds):
            cells = [f"{u:.4g}", f"{self.rpm[i]:.1f}"]
            for sch in (self.heading, self.depth):
                cells += [f"{x:.5g}" for x in sch.g[i]]
                cells += [f"{sch.lam[i]:.5g}", f"{sch.gb[i]:.5g}"]
            rows.append(" | ".join(cells))
        return "\n".join(rows)

    def to_dict(self) -> dict[str, Any]:
        """Plain lists (for JSON and scenario files)."""
        return {
            "vehicle": self.vehicle,
            "speeds": self.speeds.tolist(),
            "rpm": self.rpm.tolist(),
            "heading": self.heading.to_dict(),
            "depth": self.depth.to_dict(),
        }

    @classmethod
    def from_dict(cls, doc: dict[str, Any]) -> SpeedSchedule:
        """The inverse of :meth:`to_dict`.

        Raises
        ------
        ConfigError
            A missing key, or a grid that is not increasing (``schedule.speeds``).
        """
        try:
            channels = {
                ch: ChannelSchedule(**{**doc[ch], "states": tuple(doc[ch].get("states", ()))})
                for ch in ("heading", "depth")
            }
            out = cls(
                vehicle=str(doc["vehicle"]),
                speeds=doc["speeds"],
                rpm=doc["rpm"],
                heading=channels["heading"],
                depth=channels["depth"],
            )
        except (KeyError, TypeError) as exc:
            raise ConfigError(f"schedule: not a speed schedule ({exc})", field="schedule") from exc
        check_grid(out.speeds, "schedule.speeds")
        return out

    def plot(self, fig: Any = None) -> Any:
        """Each channel's surface coefficients and ``lambda`` against the speed (log-log: the
        power laws the interpolation follows; an entry zero at every speed left out), the
        command limits and the entries of ``b``, the grid points marked.

        Parameters
        ----------
        fig : matplotlib Figure, optional
            Where to draw (default: a new figure).

        Returns
        -------
        matplotlib Figure
        """
        plt = require("matplotlib.pyplot", "SpeedSchedule.plot()")
        if fig is None:
            fig = plt.figure(figsize=(12.0, 6.0))
        axes = fig.subplots(2, 4, squeeze=False)
        for row, ch in enumerate((self.heading, self.depth)):
            deg = 180.0 / math.pi
            panels = (
                (
                    "surface |g| (log-log)",
                    [(f"g[{k}] ({s})", np.abs(ch.g[:, k])) for k, s in enumerate(ch.states)],
                ),
                ("|lambda| (log-log)", [("lambda", np.abs(ch.lam))]),
                (
                    "command limits (deg, about the trim)",
                    [("low", ch.limits[:, 0] * deg), ("high", ch.limits[:, 1] * deg)],
                ),
                ("input vector b", [(f"b[{k}]", ch.b[:, k]) for k in range(ch.b.shape[1])]),
            )
            for ax, (title, series) in zip(axes[row], panels, strict=True):
                for label, y in series:
                    if "log" in title and not np.all(y > 1e-9):
                        continue  # an entry that is zero (to round-off) at every speed
                    ax.plot(self.speeds, y, "o-", ms=3, label=label)
                if "log" in title:
                    ax.set_xscale("log")
                    ax.set_yscale("log")
                ax.set_title(f"{ch.name}: {title}", fontsize=9)
                ax.set_xlabel("speed (m/s)", fontsize=8)
                ax.grid(True, which="both", alpha=0.3)
                ax.tick_params(labelsize=7)
                if len(series) > 1:
                    ax.legend(fontsize=7)
        fig.suptitle(
            f"{self.vehicle}: the channels' designs (Steps 1-6) at {len(self.speeds)} trim speeds",
            fontsize=10,
        )
        fig.tight_layout()
        return fig


def _power_interp(a: Any, b: Any, u0: float, u1: float, u: float) -> np.ndarray:
    """Entry by entry between two grid points: as the power of the speed through both where
    the entry keeps its sign (exact for the U^2 of fin lift, the U of z' = -U theta and the
    1/U^2, 1/U^3 the designs follow), linearly where it is zero or changes sign."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    w = (u - u0) / (u1 - u0)
    out = (1.0 - w) * a + w * b
    same = (a * b) > 0.0
    if np.any(same):
        with np.errstate(divide="ignore", invalid="ignore"):
            p = np.log(b / a) / math.log(u1 / u0)
            power = a * (u / u0) ** p
        out = np.where(same, power, out)
    return np.asarray(out)


def check_grid(speeds: np.ndarray, name: str) -> None:
    """Refuses a grid that is not 1-D, finite, positive and increasing (naming ``name[i]``):
    a schedule's, whether made or read from a file."""
    if speeds.ndim != 1 or speeds.size < 1:
        raise ConfigError(f"{name}: expected a 1-D grid of speeds, got {speeds!r}", field=name)
    for i in range(speeds.size):
        if not (math.isfinite(speeds[i]) and speeds[i] > 0.0):
            raise ConfigError(
                f"{name}[{i}]: must be finite and > 0, got {speeds[i]!r}",
                field=f"{name}[{i}]",
            )
    for i in range(1, speeds.size):
        if not speeds[i] > speeds[i - 1]:
            raise ConfigError(
                f"{name}: the grid must be increasing; {name}[{i}] = {speeds[i]!r} after "
                f"{speeds[i - 1]!r}",
                field=f"{name}[{i}]",
            )


def envelope(vehicle: VehicleModel) -> tuple[float, float]:
    """The speed range of a default schedule: ``LOWEST_SPEED`` to the top speed (straight and
    level at the propeller's limit, still water).

    Parameters
    ----------
    vehicle : Remus100 or NpsAuv2
        The vehicle (its current is ignored).

    Returns
    -------
    (float, float)
        The lowest and the top speed (m/s).
    """
    still = type(vehicle)(**{**vehicle.parameters(), "current_speed": 0.0})
    rpm_max = float(still.limits[plant_layout(still.name)["command_roles"]["propeller"]])
    return LOWEST_SPEED, float(still.trim(rpm=rpm_max).speed)


def _grid(values: Any, name: str) -> np.ndarray:
    try:
        grid = np.array(values, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{name}: expected numbers, got {values!r}", field=name) from exc
    check_grid(grid, name)
    return grid


def _trim_at(vehicle: VehicleModel, value: float, where: str, by: str = "speed") -> Trim:
    unit = "m/s" if by == "speed" else "rpm"
    try:
        return vehicle.trim(**{by: value})
    except ConfigError as exc:
        raise ConfigError(f"{where}: {value!r} {unit} has no trim: {exc}", field=where) from exc


def _design_at(name: str, lin: Any, design: ChannelDesign) -> tuple[Any, SurfaceDesign]:
    """One grid point's block and surface, by the channel's own design (the depth channel on
    its ``design.block``: ``design_autopilot.depth_block_design``, the one place it is made)."""
    if name == "depth":
        from .design_autopilot import depth_block_design

        return depth_block_design(lin, design)
    plant = lin.steering()
    return plant, root_locus_design(plant, zeta=design.zeta, wn=design.wn)


def _channel(
    name: str, design: ChannelDesign, vehicle: VehicleModel, trims: Sequence[Trim], speeds: Any
) -> ChannelSchedule:
    fin = _CHANNELS[name][1]
    limit = float(vehicle.limits[plant_layout(vehicle.name)["command_roles"][fin]])
    fin_i = plant_layout(vehicle.name)["command_roles"][fin]
    a_s, b_s, g_s, lam_s, gb_s, lim_s = [], [], [], [], [], []
    states: tuple[str, ...] = ()
    for i, tr in enumerate(trims):
        lin = linearize(vehicle, tr)
        with warnings.catch_warnings():
            # the steering block's slow sway zero, cancelled on purpose (docs/vehicles.md)
            warnings.simplefilter("ignore", FrsmcWarning)
            try:
                plant, d = _design_at(name, lin, design)
            except DesignError as exc:
                where = f"{name}[{i}]"
                raise DesignError(
                    f"{where}: no surface at {speeds[i]:g} m/s: {exc}", field=where
                ) from exc
        states = tuple(plant.states)
        a_s.append(np.asarray(plant.A, dtype=float))
        b_s.append(np.asarray(plant.b, dtype=float).ravel())
        g_s.append(np.asarray(d.g, dtype=float))
        lam_s.append(float(d.lam))
        gb_s.append(float(d.g @ np.asarray(plant.b, dtype=float).ravel()))
        u0 = float(tr.command[fin_i])
        lim_s.append((-limit - u0, limit - u0))
    return ChannelSchedule(
        name=name,
        speeds=np.asarray(speeds, dtype=float),
        A=np.array(a_s),
        b=np.array(b_s),
        g=np.array(g_s),
        lam=np.array(lam_s),
        gb=np.array(gb_s),
        limits=np.array(lim_s),
        states=states,
    )


def speed_schedule(
    vehicle: VehicleModel | None = None,
    speeds: Sequence[float] | None = None,
    *,
    rpms: Sequence[float] | None = None,
    heading: ChannelDesign | None = None,
    depth: ChannelDesign | None = None,
) -> SpeedSchedule:
    """Design both channels at a grid of trim speeds (the paper's Steps 1-6 on the blocks
    linearised at each straight-and-level trim, still water).

    Parameters
    ----------
    vehicle : Remus100 or NpsAuv2, optional
        Default: the REMUS 100. Its current is ignored (the design's condition is still
        water, as :func:`design_autopilot`'s).
    speeds : sequence of float, optional
        The grid (m/s), increasing, each with a trim. Default: ``DEFAULT_POINTS`` speeds evenly
        from 0.5 m/s to the top speed (``frsmc.vehicles.schedule.envelope``).
    rpms : sequence of float, optional
        The grid as propeller speeds instead (increasing), each point the trim at that rpm,
        as :func:`design_autopilot` trims (so a one-point schedule at the manoeuvre's rpm is
        its design bit for bit). Not with ``speeds``.
    heading, depth : ChannelDesign, optional
        The channels' ``zeta`` and ``wn`` (defaults ``HEADING_DESIGN``, ``DEPTH_DESIGN``).

    Returns
    -------
    SpeedSchedule

    Raises
    ------
    ConfigError
        A grid that is not increasing or has a speed <= 0 (``speeds[i]``, ``rpms[i]``), or a
        speed or rpm with no trim, beyond the propeller's reach (``speeds[i]``, ``rpms[i]``,
        naming the value); both ``speeds`` and ``rpms``.
    DesignError
        No surface at a grid speed (``heading[i]``, ``depth[i]``).
    """
    from .design_autopilot import DEPTH_DESIGN, HEADING_DESIGN, channel_design

    v = Remus100() if vehicle is None else vehicle
    if not isinstance(v, VehicleModel):
        raise ConfigError(
            f"vehicle: expected a frsmc.vehicles.Remus100 or NpsAuv2, got {type(v).__name__}",
            field="vehicle",
        )
    hd = channel_design(HEADING_DESIGN if heading is None else heading, "heading")
    dd = channel_design(DEPTH_DESIGN if depth is None else depth, "depth")
    still = type(v)(**{**v.parameters(), "current_speed": 0.0})
    if speeds is not None and rpms is not None:
        raise ConfigError("rpms: give speeds or rpms, not both", field="rpms")
    if rpms is not None:
        rgrid = _grid(rpms, "rpms")
        trims = [_trim_at(still, float(r), f"rpms[{i}]", "rpm") for i, r in enumerate(rgrid)]
        grid = np.array([t.speed for t in trims])
        check_grid(grid, "rpms")  # a higher rpm is a higher speed; said if not
    elif speeds is None:
        lo, hi = envelope(still)
        grid = np.linspace(lo, hi, DEFAULT_POINTS)
        grid[-1] = hi
        rpm_max = float(still.limits[plant_layout(still.name)["command_roles"]["propeller"]])
        # the top speed's own trim: a speed trim there sits on the propeller's limit
        trims = [_trim_at(still, float(u), f"speeds[{i}]") for i, u in enumerate(grid[:-1])]
        trims.append(still.trim(rpm=rpm_max))
    else:
        grid = _grid(speeds, "speeds")
        trims = [_trim_at(still, float(u), f"speeds[{i}]") for i, u in enumerate(grid)]
    return SpeedSchedule(
        vehicle=still.name,
        speeds=grid,
        rpm=np.array([t.rpm for t in trims]),
        heading=_channel("heading", hd, still, trims, grid),
        depth=_channel("depth", dd, still, trims, grid),
    )


@dataclass(frozen=True, eq=False)
class ScheduledSurface(SurfaceDesign):
    """A channel's surface taken from a speed schedule at the design's speed, carrying the
    schedule: ``g`` and ``lam`` are the schedule's there (at a grid point, that point's design
    bit for bit), every other field the fresh design's at the trim.

    Parameters
    ----------
    g, lam, poles, k_hat, p_hat, zeros, kind, method, steps, a_eq, A, b, c, z_poly
        As :class:`frsmc.SurfaceDesign` (``g`` and ``lam`` the schedule's at ``speed``).
    schedule : ChannelSchedule, optional
        The channel's schedule.
    speed : float
        The speed the surface is the schedule at (m/s).
    """

    schedule: ChannelSchedule | None = None
    speed: float = math.nan


def schedule_surfaces(
    schedule: Any,
    vehicle: VehicleModel,
    trim: Trim,
    heading: ChannelDesign,
    depth: ChannelDesign,
    surfaces: tuple[SurfaceDesign, SurfaceDesign],
) -> tuple[ScheduledSurface, ScheduledSurface]:
    """The heading and depth surfaces of :func:`design_autopilot` with ``schedule=``.

    Parameters
    ----------
    schedule : "speed" or SpeedSchedule
        ``"speed"``: :func:`speed_schedule` over the vehicle's envelope; or a schedule made.
    vehicle : Remus100 or NpsAuv2
        The design's vehicle (still water).
    trim : Trim
        The design's trim: the schedule is taken at its speed.
    heading, depth : ChannelDesign
        The channels' design parameters.
    surfaces : (SurfaceDesign, SurfaceDesign)
        The fresh designs at the trim.

    Returns
    -------
    (ScheduledSurface, ScheduledSurface)

    Raises
    ------
    ConfigError
        ``schedule`` neither ``"speed"`` nor a SpeedSchedule of this vehicle, or the design's
        speed outside the schedule's grid (``schedule``, naming the speed).
    """
    if isinstance(schedule, str) and schedule == "speed":
        sched = speed_schedule(vehicle, heading=heading, depth=depth)
    elif isinstance(schedule, SpeedSchedule):
        sched = schedule
        if sched.vehicle != vehicle.name:
            raise ConfigError(
                f"schedule: made for {sched.vehicle!r}, the vehicle is {vehicle.name!r}",
                field="schedule",
            )
    else:
        raise ConfigError(
            f"schedule: expected None, 'speed' or a SpeedSchedule, got {schedule!r}",
            field="schedule",
        )
    speed = float(trim.speed)
    out = [
        scheduled_surface(fresh, sched.channel(name), speed)
        for name, fresh in zip(("heading", "depth"), surfaces, strict=True)
    ]
    return out[0], out[1]


def scheduled_surface(
    fresh: SurfaceDesign, ch: ChannelSchedule, speed: float, where: str = "schedule"
) -> ScheduledSurface:
    """The channel's surface ``fresh`` (designed at the trim) with ``g`` and ``lam`` the
    schedule's at ``speed``, carrying the schedule: what :func:`schedule_surfaces` makes of
    each channel, and a scenario file's ``[channels.design.schedule]`` reads back to.

    Raises
    ------
    ConfigError
        ``speed`` outside the grid, or a schedule of another block's order (``where``).
    """
    try:
        at = ch.at(speed)
    except ConfigError as exc:
        raise ConfigError(
            f"{where}: the design's speed {speed:.6g} m/s is outside the grid "
            f"({ch.speeds[0]:g} to {ch.speeds[-1]:g} m/s)",
            field=where,
        ) from exc
    if ch.g.shape[1] != np.asarray(fresh.g).shape[0]:
        raise ConfigError(
            f"{where}: its {ch.name} channel is designed on ({', '.join(ch.states)}), the "
            f"channel on a block of {np.asarray(fresh.g).shape[0]} states (depth.block)",
            field=where,
        )
    fields = {f.name: getattr(fresh, f.name) for f in dataclasses.fields(fresh) if f.init}
    g = np.array(at["g"], dtype=float)
    g.setflags(write=False)  # as a design's arrays are
    fields.update(g=g, lam=at["lam"], schedule=ch, speed=speed)
    return ScheduledSurface(**fields)


def schedule_config(design: Any, trim: Trim) -> dict[str, Any] | None:
    """The core's ``law.schedule`` of a channel whose design carries a schedule (None for
    any other design): the grid, each point's ``g``, ``lambda``, ``A``, ``b``, and where the
    speed is read, the surge state about the trim (``state``, ``offset`` = the trim's surge:
    the speed over ground, as a DVL measures it)."""
    sched = getattr(design, "schedule", None)
    if not isinstance(sched, ChannelSchedule):
        return None
    surge = plant_layout(trim.vehicle)["state_roles"]["surge"]
    return {
        "state": int(surge),
        "offset": float(trim.state[surge]),
        "speeds": sched.speeds.tolist(),
        "g": sched.g.tolist(),
        "lambda": sched.lam.tolist(),
        "a": sched.A.tolist(),
        "b": sched.b.tolist(),
    }
