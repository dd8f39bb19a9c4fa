"""The documented robustness study (issue 12, item 4): the two-channel FRSMC autopilot of
:func:`design_autopilot` and the baseline autopilot of :func:`baseline_scenario` flying a
manoeuvre's set points on perturbed vehicles (:class:`VehicleUncertainty`).

The FRSMC design is made once, on the nominal vehicle without current at the manoeuvre's
rpm, and kept: every run flies those channels (surfaces, gains, reference models) on the
perturbed vehicle, written about the perturbed trim (:func:`trim_in_current` at the draw's
speed) and starting there, at that trim's rpm, in the draw's current. The baseline flies the
same draws from the same trims with its published gains.
"""

from __future__ import annotations

import dataclasses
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
from ..vehicles.model import STATE_NAMES, Remus100
from ..vehicles.robustness import RobustnessResult, robustness
from ..vehicles.scenario import VehicleScenario
from ..vehicles.trim import Trim
from ..vehicles.uncertainty import VehicleUncertainty

__all__ = ["FrsmcFactory", "BaselineFactory", "autopilot_factories", "robustness_study"]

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
    """

    manoeuvre: Manoeuvre
    autopilot: BaselineAutopilot
    sample_time: float = 0.02
    dt: float = 0.01
    record_every: int = 2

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
        return baseline_scenario(
            vehicle,
            trim,
            depth=m.depth,
            heading=m.heading,
            t_final=m.t_final,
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
) -> tuple[FrsmcFactory, BaselineFactory]:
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
        The nominal vehicle the FRSMC design is made on (default: the REMUS 100).

    Returns
    -------
    (FrsmcFactory, BaselineFactory)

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
    nominal = dataclasses.replace(manoeuvre, current_speed=0.0, start="trim")
    design = design_autopilot(vehicle, manoeuvre=nominal, heading=heading, depth=depth)
    ap = BaselineAutopilot() if baseline is None else baseline
    if not isinstance(ap, BaselineAutopilot):
        raise ConfigError(
            f"baseline: expected a BaselineAutopilot, got {type(ap).__name__}", field="baseline"
        )
    return FrsmcFactory(design), BaselineFactory(
        nominal,
        ap,
        sample_time=design.channels[0].sample_time,
        dt=design.dt,
        record_every=design.record_every,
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
        The ranges (default ``VehicleUncertainty()``).
    heading, depth : ChannelDesign
        The FRSMC design parameters.
    baseline : BaselineAutopilot, optional
        The baseline's gains.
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
    f, b = autopilot_factories(manoeuvre, heading=heading, depth=depth, baseline=baseline)
    return robustness(f, b, n=n, seed=seed, uncertainty=uncertainty, **options)
