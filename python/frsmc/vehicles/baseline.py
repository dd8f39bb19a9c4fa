"""The conventional baseline autopilot as channels of a :class:`VehicleScenario`: the depth
autopilot (stern plane) and the heading autopilot (rudder) of :class:`BaselineAutopilot`,
run by :func:`frsmc.simulate` next to FRSMC :class:`VehicleChannel` s on the same vehicle, in
the same run conditions (RK4 at the same ``dt``, sampled at ``sample_time`` with the command
held in between, the fins' stops, the same recording, metrics and divergence checks).

This is the path to compare FRSMC and the baseline in. :func:`frsmc.vehicles.fly` runs the
same autopilots on their own, and also steps them the reference implementation's way
(forward Euler), for checking against it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import ConfigError
from .autopilot import BaselineAutopilot
from .model import VehicleModel, finite_real
from .trim import Trim

if TYPE_CHECKING:
    from .scenario import VehicleScenario

__all__ = ["BaselineChannel", "baseline_scenario", "BASELINE_KINDS"]

#: The kinds of baseline channel: what each measures, the fin it drives and its output.
BASELINE_KINDS: dict[str, dict[str, Any]] = {
    "depth": {"states": ("z", "theta", "w", "q"), "input": "delta_s", "output": "z"},
    "heading": {"states": ("psi", "r"), "input": "delta_r", "output": "psi"},
}


@dataclass(frozen=True, eq=False)
class BaselineChannel:
    """One channel of the baseline autopilot on the vehicle, for
    :class:`frsmc.vehicles.VehicleScenario`.

    Parameters
    ----------
    kind : {"depth", "heading"}
        The depth autopilot (successive loop closure on the stern plane) or the heading
        autopilot (the integral SMC of Fossen 2021, eq. 16.479, on the rudder).
    setpoint : float
        The set point, **absolute**: depth in m (positive down, >= 0) or heading in rad
        (taken as given, not wrapped).
    autopilot : BaselineAutopilot, default BaselineAutopilot()
        Its gains (the published ones by default); a depth channel uses the depth gains, a
        heading channel the heading gains.
    sample_time : float, default 0.02
        The autopilot's sample time T (s), a whole multiple of the run's ``dt``.
    name : str, optional
        Label of the channel (default: the kind).
    sensors : frsmc.SensorSuite, optional
        The instruments it reads, on the states of ``plant``, each at its own rate, as an
        FRSMC :class:`VehicleChannel` reads them (docs/estimation.md). Without them the
        autopilot reads the vehicle's states exactly, as the reference implementation does.
    estimator : str or frsmc.Raw, frsmc.Kalman, frsmc.Complementary, optional
        What the autopilot reads of ``sensors`` (default ``"raw"``: the latest readings).
    plant : frsmc.vehicles.VehiclePlant, optional
        The linear block the estimator works on (its design model), with the names of its
        states: the steering block (v, r, psi) for heading, the diving block (q, theta, z)
        for depth; required with ``sensors`` (:func:`baseline_scenario` fills it in from
        the trim). The autopilot reads each of its states that the block holds (psi and r;
        z, theta and q) from the estimate. The depth autopilot's heave velocity ``w`` is
        not a state of the diving block and stays exact, which favours the baseline.

    Notes
    -----
    In the run's :class:`frsmc.vehicles.ChannelResult`, ``y`` and ``y_ref`` (the set point)
    are deviations from the trim as for an FRSMC channel, ``u`` is the fin command's
    deviation from the trim command after the fin's stop and ``u_nominal`` the autopilot's
    command before it; ``sigma`` is the heading autopilot's sliding variable (0 for depth);
    ``u_switch`` and ``k`` are 0. The metrics are the FRSMC channels' (``final_value``,
    ``max_abs_fin`` absolute).
    """

    kind: str
    setpoint: float
    autopilot: BaselineAutopilot = field(default_factory=BaselineAutopilot)
    sample_time: float = 0.02
    name: str | None = None
    sensors: Any = None
    estimator: Any = None
    plant: Any = None

    def __post_init__(self) -> None:
        if self.kind not in BASELINE_KINDS:
            raise ConfigError(
                f"kind: expected one of {', '.join(map(repr, BASELINE_KINDS))}, got {self.kind!r}",
                field="kind",
            )
        if not isinstance(self.autopilot, BaselineAutopilot):
            raise ConfigError(
                f"autopilot: expected a BaselineAutopilot, got {type(self.autopilot).__name__}",
                field="autopilot",
            )

    def resolved(
        self, where: str = "channel", vehicle: str = "remus100"
    ) -> tuple[tuple[str, ...], str, str, str]:
        """The channel's measured states, fin, output and name.

        Parameters
        ----------
        where : str
            How errors name this channel (``channels[0]``); unused, for the interface that
            :class:`VehicleChannel` shares.
        vehicle : str, default "remus100"
            The vehicle's core name; unused (every vehicle has these states and fins).

        Returns
        -------
        tuple
            ``(states, input, output, name)``.
        """
        k = BASELINE_KINDS[self.kind]
        states = k["states"] if self.sensors is None else self._block(where).states
        return tuple(states), k["input"], k["output"], self.name or self.kind

    def _block(self, where: str) -> Any:
        """The estimator's block, checked to name its states."""
        states = getattr(self.plant, "states", ())
        if self.plant is None or isinstance(states, str) or not states:
            raise ConfigError(
                f"{where}.plant: the estimator of a baseline channel with sensors needs its "
                f"linear block with the names of its states (linearize(vehicle, trim)."
                f"{'steering' if self.kind == 'heading' else 'diving'}()), got {self.plant!r}",
                field=f"{where}.plant",
            )
        return self.plant

    def to_config(self, where: str, trim: Trim, limits: np.ndarray) -> dict[str, Any]:
        """The core's ``channels[i]`` entry (``kind = "baseline_depth"`` or
        ``"baseline_heading"``).

        Parameters
        ----------
        where : str
            How errors name this channel (``channels[0]``).
        trim : Trim
            The operating point (unused: the core adds it back itself).
        limits : ndarray (3,)
            The vehicle's actuator limits (unused: the core clamps to them).

        Returns
        -------
        dict
            The configuration.

        Raises
        ------
        ConfigError
            A set point or sample time that is not a finite number.
        """
        out = {
            "kind": f"baseline_{self.kind}",
            "gains": self.autopilot.to_config()[self.kind],
            "setpoint": finite_real(f"{where}.setpoint", self.setpoint),
            "sample_time": finite_real(f"{where}.sample_time", self.sample_time),
        }
        return out | self._estimation_config(where, trim.vehicle)

    def _estimation_config(self, where: str, vehicle: str) -> dict[str, Any]:
        """The core's ``states``, ``nominal`` and ``estimator`` of a channel with sensors
        (none without)."""
        if self.sensors is None:
            for key in ("estimator", "plant"):
                if getattr(self, key) is not None:
                    raise ConfigError(
                        f"{where}.{key}: needs the instruments it reads ({where}.sensors), got "
                        f"{getattr(self, key)!r} without them",
                        field=f"{where}.{key}",
                    )
            return {}
        from .. import _coerce
        from ..estimators import estimator_config
        from .scenario import state_index

        block = self._block(where)
        a = _coerce.array(block.A_nominal, f"{where}.plant.A", ndim=2)
        b = _coerce.array(block.b, f"{where}.plant.b", ndim=1)
        c = _coerce.array(block.c, f"{where}.plant.c", ndim=1)
        states = tuple(map(str, block.states))
        return {
            "states": [state_index(s, f"{where}.plant.states", vehicle) for s in states],
            "nominal": {"a": a.tolist(), "b": b.tolist(), "c": c.tolist()},
            "estimator": estimator_config(
                "raw" if self.estimator is None else self.estimator,
                self.sensors,
                states,
                a,
                b,
                c,
                f"{where}.estimator",
                f"{where}.sensors",
            ),
        }


def baseline_scenario(
    vehicle: VehicleModel,
    trim: Trim,
    *,
    depth: float | None,
    heading: float | None,
    t_final: float,
    x0: Any = None,
    rpm: float | None = None,
    autopilot: BaselineAutopilot | None = None,
    sample_time: float = 0.02,
    dt: float = 0.01,
    sensors: Any = None,
    estimator: Any = None,
    blocks: dict[str, Any] | None = None,
    **settings: Any,
) -> VehicleScenario:
    """A :class:`VehicleScenario` flown by the baseline autopilot: its heading channel
    (rudder) and its depth channel (stern plane), set points absolute.

    Parameters
    ----------
    vehicle : Remus100 or NpsAuv2
        The vehicle (with its current).
    trim : Trim
        The operating point the run is written about (and its start unless ``x0``).
    depth : float or None
        Depth set point (m, positive down); None leaves the stern plane held.
    heading : float or None
        Heading set point (rad, as given); None leaves the rudder held.
    t_final : float
        Run length (s).
    x0 : array_like (15,), optional
        Initial state (absolute), e.g. ``np.zeros(15)`` for at rest at the surface; default
        the trim state.
    rpm : float, optional
        Propeller command (rpm), held; default the trim's.
    autopilot : BaselineAutopilot, optional
        The gains; the published ones when omitted.
    sample_time : float, default 0.02
        Autopilot sample time (s).
    dt : float, default 0.01
        RK4 step (s).
    sensors : frsmc.SensorSuite, optional
        The instruments both channels read (:class:`BaselineChannel`); default none, the
        states read exactly.
    estimator : str or frsmc.Raw, frsmc.Kalman, frsmc.Complementary, optional
        What they read of ``sensors`` (default ``"raw"``); ``"kalman"`` is the filter
        :func:`frsmc.vehicles.design_autopilot` gives the FRSMC channels (with the disturbance
        state :data:`frsmc.vehicles.KALMAN_DISTURBANCE`).
    blocks : dict, optional
        The estimators' blocks, ``{"heading": ..., "depth": ...}``; default the steering and
        diving blocks linearised at ``trim`` (``vehicle`` without its current, as
        :func:`frsmc.vehicles.design_autopilot` designs).
    **settings
        Other :class:`VehicleScenario` fields (``record_every=``, ``settling_band=``, ``name=``).

    Returns
    -------
    VehicleScenario
        Channels ``"heading"`` then ``"depth"`` (those asked for).

    Raises
    ------
    ConfigError
        Neither set point given, or a bad setting.

    Examples
    --------
    The reference manoeuvre from rest (29.73 m and 49.999 deg at 200 s):

    >>> import math, numpy as np, frsmc, frsmc.vehicles as fv
    >>> auv = fv.Remus100(current_speed=0.5, current_direction=math.radians(170))
    >>> s = fv.baseline_scenario(auv, auv.trim(rpm=1525), depth=30.0, heading=math.radians(50),
    ...                          t_final=200.0, x0=np.zeros(15), rpm=1525)
    >>> run = frsmc.simulate(s)
    >>> round(run.channel("depth").metrics["final_value"], 2)
    29.73
    """
    from .scenario import VehicleScenario

    ap = BaselineAutopilot() if autopilot is None else autopilot
    if estimator is not None:
        from .sensors import vehicle_estimator

        estimator = vehicle_estimator(estimator, vehicle, "estimator")
    if sensors is not None and blocks is None:
        blocks = default_blocks(vehicle, trim)
    channels = [
        BaselineChannel(
            kind,
            value,
            ap,
            sample_time,
            sensors=sensors,
            estimator=estimator,
            plant=None if sensors is None else (blocks or {}).get(kind),
        )
        for kind, value in (("heading", heading), ("depth", depth))
        if value is not None
    ]
    if not channels:
        raise ConfigError("depth, heading: give at least one set point, got neither", field="depth")
    return VehicleScenario(
        vehicle, trim, channels, t_final=t_final, dt=dt, rpm=rpm, x0=x0, **settings
    )


def default_blocks(vehicle: VehicleModel, trim: Trim) -> dict[str, Any]:
    """The steering and diving blocks at ``trim``, of ``vehicle`` without its current: the
    estimator's blocks of :func:`baseline_scenario`'s channels, and of a vehicle file's
    baseline channel with sensors and no ``[channels.plant]``."""
    import warnings

    from ..errors import FrsmcWarning
    from .linearize import linearize

    still = type(vehicle)(**{**vehicle.parameters(), "current_speed": 0.0})
    lin = linearize(still, trim)
    with warnings.catch_warnings():
        # the steering block's slow sway zero (docs/vehicles.md) does not concern a filter
        warnings.simplefilter("ignore", FrsmcWarning)
        return {"heading": lin.steering(), "depth": lin.diving()}
