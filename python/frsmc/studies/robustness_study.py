"""The documented robustness study (issue 12, item 4; issue 21, item 5): the two-channel FRSMC
autopilot of :func:`design_autopilot` and the baseline autopilot of :func:`baseline_scenario`
flying a manoeuvre's set points on perturbed vehicles (:class:`VehicleUncertainty`), speeds
from 0.5 m/s to the top speed among the perturbations.

``design="at_speed"`` (the default): the FRSMC channels are designed, on the nominal vehicle
without current, at the cruise rpm of the draw's speed (the rpm the operator sets: the design
a speed schedule would give there), with the references shaped to what the fins can do at
that speed (:mod:`frsmc.vehicles.feasibility`); ``design="nominal"``: one design at the
manoeuvre's rpm, kept for every run (issue 12's study). Either way every run flies the
channels on the perturbed vehicle, written about the perturbed trim (:func:`trim_in_current`
at the draw's speed) and starting there, at that trim's rpm, in the draw's current. The
baseline flies the same draws from the same trims with its published gains, for as long.

**Each run is as long as its speed needs**: the feasibility rule at the draw's speed, in the
draw's current (``current=True``, the default: the current is measured, the perturbations of
the hull are not; the manoeuvre's length plus the extra time the shaped references take,
docs/vehicles.md); a draw whose manoeuvre needs more than ``MAX_STRETCH`` times the
manoeuvre's length there, or whose perturbed vehicle has no straight-and-level trim in its
current (a current stronger than a slow vehicle), is *infeasible*: flown anyway (the latter
from its still-water trim) and counted apart.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from ..errors import ConfigError
from ..vehicles.autopilot import BaselineAutopilot
from ..vehicles.baseline import baseline_scenario
from ..vehicles.design_autopilot import (
    DEPTH_DESIGN,
    HEADING_DESIGN,
    REFERENCE_MANOEUVRE,
    ChannelDesign,
    Manoeuvre,
    design_autopilot,
)
from ..vehicles.feasibility import MAX_STRETCH, Feasibility, feasibility
from ..vehicles.model import STATE_NAMES, Remus100
from ..vehicles.robustness import RobustnessResult, has_trim, robustness
from ..vehicles.scenario import VehicleScenario
from ..vehicles.trim import Trim
from ..vehicles.uncertainty import VehicleUncertainty, trim_at_speed

__all__ = [
    "DESIGNS",
    "STUDY_SPEEDS",
    "FrsmcFactory",
    "SpeedFrsmcFactory",
    "BaselineFactory",
    "SpeedPlan",
    "autopilot_factories",
    "robustness_study",
]

#: How the study's FRSMC channels are designed (module docstring).
DESIGNS: tuple[str, ...] = ("at_speed", "nominal")

#: The study's speeds (m/s): 0.5 to the REMUS 100's top speed at 1525 rpm (2.5536 m/s).
STUDY_SPEEDS: tuple[float, float] = (0.5, 2.55)


@dataclass(frozen=True)
class SpeedPlan:
    """What the study flies at a speed: the FRSMC design's manoeuvre there and its check.

    Parameters
    ----------
    manoeuvre : Manoeuvre
        The study's manoeuvre (set points, length; its rpm the nominal design's).
    heading, depth : ChannelDesign
        The FRSMC channels' design parameters, as asked.
    current : bool, default True
        The check weighs each draw's current, as measured (``feasibility(...,
        current=True)``): the references are shaped to the fins in that current and the draw
        is infeasible when they need more than ``MAX_STRETCH`` times the manoeuvre's length
        there. False: the still-water check at the draw's speed only (the study before it).
    """

    manoeuvre: Manoeuvre
    heading: ChannelDesign = HEADING_DESIGN
    depth: ChannelDesign = DEPTH_DESIGN
    current: bool = True

    def at(
        self, speed: float, current_speed: float = 0.0, current_direction: float = 0.0
    ) -> tuple[Manoeuvre, Feasibility]:
        """The manoeuvre at the cruise rpm of ``speed`` (from the trim, no current: the
        design's condition; its length the check's) and the check there, in the current
        given when :attr:`current` (computed once per speed and current in a process)."""
        if not self.current:
            current_speed, current_direction = 0.0, 0.0
        return _plan(self, float(speed), float(current_speed), float(current_direction))

    def check(self, draw: Mapping[str, float]) -> Feasibility:
        """The check of a draw: at its speed, in its current when :attr:`current`."""
        return self.at(draw["speed"], draw["current_speed"], draw["current_direction"])[1]

    def run_length(self, draw: Mapping[str, float]) -> float:
        """The run's length at the draw's speed (s): the check's ``t_final``, or
        ``MAX_STRETCH`` times the manoeuvre's length when the shaped reference never
        arrives (an infeasible draw)."""
        return self.at(draw["speed"], draw["current_speed"], draw["current_direction"])[0].t_final

    def flyable(self, draw: Mapping[str, float]) -> bool:
        """Whether the fins can fly the manoeuvre at the draw's speed (``Feasibility.flyable``)."""
        return self.check(draw).flyable


@dataclass(frozen=True)
class _Flyable:
    """A draw is feasible when its perturbed vehicle has a trim in its current and the fins
    fly the manoeuvre at its speed (in its current) within ``MAX_STRETCH`` times its length."""

    plan: SpeedPlan
    uncertainty: VehicleUncertainty

    def __call__(self, draw: Mapping[str, float]) -> bool:
        return self.plan.flyable(draw) and has_trim(Remus100(), self.uncertainty, draw)


@functools.lru_cache(maxsize=4096)
def _plan(
    plan: SpeedPlan, speed: float, current_speed: float, current_direction: float
) -> tuple[Manoeuvre, Feasibility]:
    still = Remus100()
    rpm = trim_at_speed(still, speed).rpm
    m = dataclasses.replace(plan.manoeuvre, rpm=rpm, current_speed=0.0, start="trim")
    wet = dataclasses.replace(m, current_speed=current_speed, current_direction=current_direction)
    f = feasibility(still, wet, heading=plan.heading, depth=plan.depth, current=plan.current)
    # a shaped reference that never arrives within its table (an infeasible draw) is flown
    # for MAX_STRETCH times the manoeuvre's length
    length = f.t_final if math.isfinite(f.t_final) else MAX_STRETCH * m.t_final
    return dataclasses.replace(m, t_final=length), f


@functools.lru_cache(maxsize=4096)
def _design_at(
    plan: SpeedPlan, speed: float, current_speed: float, current_direction: float
) -> VehicleScenario:
    # The check's references and length flown as they are (shape=False): in still water this
    # is design_autopilot's own shaping, to the bit; in a current, the current's.
    m, f = plan.at(speed, current_speed, current_direction)
    return design_autopilot(
        manoeuvre=m, heading=f.heading.design, depth=f.depth.design, shape=False
    )


_PSI, _Z = STATE_NAMES.index("psi"), STATE_NAMES.index("z")


def _check_trim(trim: Trim, nominal: Trim) -> None:
    # The channels' references are deviations from the design's trim; they stay right for
    # another trim only at the same heading and depth.
    for i, name in ((_PSI, "psi"), (_Z, "z")):
        if trim.state[i] != nominal.state[i]:
            raise ConfigError(
                f"trim.{name}: the study's trims are at the design's {name} = "
                f"{nominal.state[i]!r}, got {trim.state[i]!r}",
                field=f"trim.{name}",
            )


@dataclass(frozen=True, eq=False)
class FrsmcFactory:
    """The FRSMC autopilot's run of one draw, for :func:`robustness`: the nominal design's
    scenario on the perturbed vehicle about its trim.

    Parameters
    ----------
    design : VehicleScenario
        The nominal design (:func:`design_autopilot` with ``start="trim"``).
    """

    design: VehicleScenario

    def __call__(self, vehicle: Remus100, trim: Trim, draw: Mapping[str, float]) -> VehicleScenario:
        """The run of one draw.

        Parameters
        ----------
        vehicle : Remus100
            The perturbed vehicle, with its current.
        trim : Trim
            Its trim at the draw's speed (the run's start and operating point).
        draw : mapping
            The drawn values (unused: the vehicle and trim carry them).

        Returns
        -------
        VehicleScenario
        """
        _check_trim(trim, self.design.trim)
        return self.design.replace(vehicle=vehicle, trim=trim, x0=None, rpm=None)


@dataclass(frozen=True, eq=False)
class SpeedFrsmcFactory:
    """The FRSMC autopilot's run of one draw designed at the draw's speed (``design=
    "at_speed"``): :func:`design_autopilot` on the nominal vehicle at the cruise rpm of the
    draw's speed, its references shaped to the fins there, flown on the perturbed vehicle
    about its trim for as long as that speed needs.

    Parameters
    ----------
    plan : SpeedPlan
        The manoeuvre and the channels' design parameters.
    """

    plan: SpeedPlan

    def __call__(self, vehicle: Remus100, trim: Trim, draw: Mapping[str, float]) -> VehicleScenario:
        """The run of one draw.

        Parameters
        ----------
        vehicle : Remus100
            The perturbed vehicle, with its current.
        trim : Trim
            Its trim at the draw's speed (the run's start and operating point).
        draw : mapping
            The drawn values (its ``speed`` chooses the design).

        Returns
        -------
        VehicleScenario
        """
        design = _design_at(
            self.plan,
            float(draw["speed"]),
            float(draw["current_speed"]) if self.plan.current else 0.0,
            float(draw["current_direction"]) if self.plan.current else 0.0,
        )
        _check_trim(trim, design.trim)
        return design.replace(vehicle=vehicle, trim=trim, x0=None, rpm=None)


@dataclass(frozen=True, eq=False)
class BaselineFactory:
    """The baseline autopilot's run of one draw, for :func:`robustness`: its heading and
    depth channels to the manoeuvre's set points from the perturbed trim.

    Parameters
    ----------
    manoeuvre : Manoeuvre
        The set points and run length.
    autopilot : BaselineAutopilot
        The gains.
    sample_time, dt : float
        Autopilot sample time and RK4 step (s), the FRSMC design's.
    record_every : int
        Recording decimation (the metrics use every step).
    plan : SpeedPlan, optional
        When given, each run is as long as the FRSMC run at the draw's speed
        (:meth:`SpeedPlan.run_length`); else the manoeuvre's ``t_final``.
    """

    manoeuvre: Manoeuvre
    autopilot: BaselineAutopilot
    sample_time: float = 0.02
    dt: float = 0.01
    record_every: int = 2
    plan: SpeedPlan | None = None

    def __call__(self, vehicle: Remus100, trim: Trim, draw: Mapping[str, float]) -> VehicleScenario:
        """The run of one draw.

        Parameters
        ----------
        vehicle : Remus100
            The perturbed vehicle, with its current.
        trim : Trim
            Its trim at the draw's speed (the run's start and operating point).
        draw : mapping
            The drawn values (unused).

        Returns
        -------
        VehicleScenario
        """
        m = self.manoeuvre
        t_final = m.t_final if self.plan is None else self.plan.run_length(draw)
        return baseline_scenario(
            vehicle,
            trim,
            depth=m.depth,
            heading=m.heading,
            t_final=t_final,
            autopilot=self.autopilot,
            sample_time=self.sample_time,
            dt=self.dt,
            record_every=self.record_every,
            name="baseline",
        )


def autopilot_factories(
    manoeuvre: Manoeuvre = REFERENCE_MANOEUVRE,
    *,
    heading: ChannelDesign = HEADING_DESIGN,
    depth: ChannelDesign = DEPTH_DESIGN,
    baseline: BaselineAutopilot | None = None,
    vehicle: Remus100 | None = None,
    design: str = "nominal",
    current: bool = True,
) -> tuple[FrsmcFactory | SpeedFrsmcFactory, BaselineFactory]:
    """The FRSMC and baseline factories of the robustness study, for :func:`robustness`.

    Parameters
    ----------
    manoeuvre : Manoeuvre, default REFERENCE_MANOEUVRE
        Its set points, rpm (the design's speed) and length; its current and start are the
        study's (drawn, and the perturbed trim).
    heading, depth : ChannelDesign
        The FRSMC channels' design parameters.
    baseline : BaselineAutopilot, optional
        The baseline's gains (default: the published ones).
    vehicle : Remus100, optional
        The nominal vehicle the FRSMC design is made on (default: the REMUS 100); with
        ``design="at_speed"`` only the REMUS 100 itself.
    design : {"nominal", "at_speed"}, default "nominal"
        One design at the manoeuvre's rpm kept for every run (:class:`FrsmcFactory`), or a
        design at each draw's speed with its shaped references and run length
        (:class:`SpeedFrsmcFactory`; the baseline then flies as long).
    current : bool, default True
        With ``design="at_speed"``: the check, the shaping and the run's length weigh each
        draw's current (:class:`SpeedPlan`); False, the still-water check only.

    Returns
    -------
    (FrsmcFactory or SpeedFrsmcFactory, BaselineFactory)

    Raises
    ------
    ConfigError
        A bad argument (named).
    """
    if not isinstance(manoeuvre, Manoeuvre):
        raise ConfigError(
            f"manoeuvre: expected a frsmc.vehicles.Manoeuvre, got {type(manoeuvre).__name__}",
            field="manoeuvre",
        )
    if design not in DESIGNS:
        raise ConfigError(
            f"design: must be one of {', '.join(DESIGNS)}, got {design!r}", field="design"
        )
    if design == "at_speed" and vehicle is not None:
        raise ConfigError(
            "vehicle: design='at_speed' designs on the REMUS 100 itself; give design='nominal' "
            "for another nominal vehicle",
            field="vehicle",
        )
    nominal = dataclasses.replace(manoeuvre, current_speed=0.0, start="trim")
    made = design_autopilot(vehicle, manoeuvre=nominal, heading=heading, depth=depth)
    ap = BaselineAutopilot() if baseline is None else baseline
    if not isinstance(ap, BaselineAutopilot):
        raise ConfigError(
            f"baseline: expected a BaselineAutopilot, got {type(ap).__name__}", field="baseline"
        )
    if not isinstance(current, bool):
        raise ConfigError(f"current: expected True or False, got {current!r}", field="current")
    plan = SpeedPlan(manoeuvre, heading, depth, current) if design == "at_speed" else None
    frsmc: FrsmcFactory | SpeedFrsmcFactory = (
        FrsmcFactory(made) if plan is None else SpeedFrsmcFactory(plan)
    )
    return frsmc, BaselineFactory(
        nominal,
        ap,
        sample_time=made.channels[0].sample_time,
        dt=made.dt,
        record_every=made.record_every,
        plan=plan,
    )


def robustness_study(
    n: int,
    seed: int | None,
    *,
    manoeuvre: Manoeuvre = REFERENCE_MANOEUVRE,
    uncertainty: VehicleUncertainty | None = None,
    heading: ChannelDesign = HEADING_DESIGN,
    depth: ChannelDesign = DEPTH_DESIGN,
    baseline: BaselineAutopilot | None = None,
    design: str = "at_speed",
    current: bool = True,
    **options: Any,
) -> RobustnessResult:
    """The robustness study of docs/vehicles.md: FRSMC (:func:`design_autopilot`) and the
    baseline (:func:`baseline_scenario`) on the same ``n`` perturbed vehicles.

    Parameters
    ----------
    n : int
        Runs per autopilot.
    seed : int or None
        Seed of the draws.
    manoeuvre : Manoeuvre, default REFERENCE_MANOEUVRE
        The set points, design rpm and length (:func:`autopilot_factories`).
    uncertainty : VehicleUncertainty, optional
        The ranges (default ``VehicleUncertainty(speed=STUDY_SPEEDS)``: 0.5 m/s to the top
        speed).
    heading, depth : ChannelDesign
        The FRSMC design parameters.
    baseline : BaselineAutopilot, optional
        The baseline's gains.
    design : {"at_speed", "nominal"}, default "at_speed"
        See :func:`autopilot_factories`. With ``"at_speed"`` each run is as long as its speed
        needs and the infeasible draws are marked (:attr:`RobustnessResult.feasible`).
    current : bool, default True
        See :func:`autopilot_factories`: the check weighs each draw's current.
    **options
        Anything else :func:`robustness` takes (``workers=``, ``executor=``, ``progress=``).

    Returns
    -------
    RobustnessResult
        Autopilots ``"frsmc"`` and ``"baseline"``, channels ``"heading"`` and ``"depth"``.

    Raises
    ------
    ConfigError
        A bad argument (named).
    """
    f, b = autopilot_factories(
        manoeuvre, heading=heading, depth=depth, baseline=baseline, design=design, current=current
    )
    unc = VehicleUncertainty(speed=STUDY_SPEEDS) if uncertainty is None else uncertainty
    if isinstance(f, SpeedFrsmcFactory):
        # a draw with no trim in its current is flown from its still-water trim, and
        # counted infeasible with the draws the fins cannot fly (in their current) in ten
        # times the manoeuvre's length
        options = {
            "run_length": f.plan.run_length,
            "feasible": _Flyable(f.plan, unc),
            "untrimmed": True,
            **options,
        }
    return robustness(f, b, n=n, seed=seed, uncertainty=unc, **options)
