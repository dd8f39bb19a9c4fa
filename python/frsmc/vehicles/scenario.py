"""FRSMC channels flying a vehicle: a :class:`VehicleScenario` (the vehicle, the trim it starts
from, one or two :class:`VehicleChannel` s, the inputs no channel drives) that
:func:`frsmc.simulate` runs on the 6-DOF model in the Rust core, and its
:class:`VehicleResult`.

Each channel is designed on a linear block of the vehicle about the trim (eq. 12 on that
block's ``A_o``), so it works in deviations from the trim: its measured states are
``x_s - x_s,trim``, its output ``y = c^T (x_s - x_s,trim)`` (the heading change
``psi - psi_trim``, the depth change ``z - z_trim``), its reference is of that deviation, and
the fin command the vehicle receives is the trim command plus the channel's ``u``, clamped to
the fin's travel. The vehicle's own fin servo (its lag and its state) is inside the plant, so
a channel's ``u`` is a fin *command*.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import _coerce
from .._format import show
from .._parts import config_of
from ..errors import ConfigError
from ..law import BoundaryLayer, FuzzyGain, Gain, Switching, as_gain, as_switching
from ..plant import LtiPlant, Plant
from ..result import ChannelResult, SimulationResult
from ..scenario import Scenario, check_choices, put_setting
from ..schema import law_setting, settings_of
from ..signals import Reference
from ..system import System
from .trim import Trim, plant_layout

__all__ = [
    "VehicleChannel",
    "VehicleScenario",
    "ChannelResult",
    "VehicleResult",
    "linear_prediction",
]

_DEFAULT_NAMES = {"psi": "heading", "z": "depth", "theta": "pitch", "r": "yaw_rate"}
#: The held commands a System names (its field, the core's command role).
HELD_COMMANDS = (("delta_r", "rudder"), ("delta_s", "stern_plane"), ("rpm", "propeller"))


def input_indices(vehicle: Any) -> dict[str, int]:
    """The command index of each name a channel's input may have on the vehicle: the
    actuator state (the linear block's view, the servo left out) or the command; either way
    the channel drives the command. An LTI plant's inputs have no actuator state.

    Parameters
    ----------
    vehicle : str or frsmc.LtiPlant
        The core's name of the vehicle, or the LTI plant.

    Returns
    -------
    dict of str to int
    """
    layout = plant_layout(vehicle)
    names = layout["state_names"]
    out: dict[str, int] = {}
    for k, state in enumerate(layout["actuators"]):
        out[names[state]] = k
    for k, command in enumerate(layout["command_names"]):
        out[command] = k
    return out


def state_index(name: Any, where: str, vehicle: Any = "remus100") -> int:
    names = tuple(plant_layout(vehicle)["state_names"])
    if isinstance(name, str):
        if name not in names:
            raise ConfigError(
                f"{where}: unknown state {name!r} (the plant's states: {', '.join(names)})",
                field=where,
            )
        return names.index(name)
    if isinstance(name, (int, np.integer)) and not isinstance(name, bool):
        if not 0 <= name < len(names):
            raise ConfigError(
                f"{where}: must be a state index in 0..{len(names)} or a state name, got {name!r}",
                field=where,
            )
        return int(name)
    raise ConfigError(f"{where}: expected a state name, got {name!r}", field=where)


def _fins(vehicle: Any) -> tuple[str, ...]:
    """The names an FRSMC channel's input may have on the vehicle: every command but the
    propeller's (it holds the speed), by actuator state or command name; every input of an
    LTI plant."""
    propeller = plant_layout(vehicle)["command_roles"].get("propeller")
    return tuple(name for name, k in input_indices(vehicle).items() if k != propeller)


def channel_fin(name: Any, where: str, vehicle: Any = "remus100") -> str:
    """The input of an FRSMC channel: a fin, by its actuator state or its command name; the
    one check of it, for the Python channels and the scenario files (before a block is cut).

    Parameters
    ----------
    name : object
        A fin of the vehicle: on the REMUS 100 ``"delta_r"``, ``"delta_r_c"``,
        ``"delta_s"`` or ``"delta_s_c"``.
    where : str
        How errors name it (``channels[0].input``).
    vehicle : str or frsmc.LtiPlant
        The core's name of the vehicle (``"remus100"``, ``"nps_auv2"``), or the LTI plant.

    Returns
    -------
    str

    Raises
    ------
    ConfigError
        Anything else; the propeller (``n``, ``n_c``) too: a heading or depth design would
        drive the speed.
    """
    fins = _fins(vehicle)
    if name in fins:
        return str(name)
    why = " (the propeller holds the speed: give rpm)" if name in input_indices(vehicle) else ""
    what = "an input" if isinstance(vehicle, LtiPlant) else "a fin"
    raise ConfigError(
        f"{where}: an FRSMC channel drives {what}, one of {', '.join(fins)}; got {show(name)}{why}",
        field=where,
    )


def _agrees_with_block(
    plant: Plant, states: tuple[str, ...], fin: str, output: str, where: str, vehicle: Any
) -> None:
    """Refuses a channel whose states, input or output contradict the block it is designed on.

    A block cut by ``Linearization.subsystem`` (a :class:`VehiclePlant`) names its states in
    the order of its ``A`` and of the design's ``g``: measurements given in another order, or
    for other states, would be fed to a design made for different ones, and another input or
    output is another block. The scenario files cut the block from the names they give, so
    they pass here unchanged; a plain :class:`Plant` has no names to contradict.
    """
    block_states = tuple(getattr(plant, "states", ()) or ())
    if not block_states:
        return
    if states != block_states:
        raise ConfigError(
            f"{where}.states: the block (and its design) is on ({', '.join(block_states)}), in "
            f"that order; got ({', '.join(states)}). Leave states out, or cut the block you "
            f"mean: lin.subsystem({states!r}, ...)",
            field=f"{where}.states",
        )
    block_input = getattr(plant, "input", "")
    inputs = input_indices(vehicle)
    if block_input in inputs and inputs[block_input] != inputs[fin]:
        raise ConfigError(
            f"{where}.input: the block is driven by {block_input!r}; got {fin!r}, another "
            "actuator. Leave input out, or cut the block of that fin",
            field=f"{where}.input",
        )
    block_output = getattr(plant, "output", "")
    if block_output and output != block_output:
        raise ConfigError(
            f"{where}.output: the block's (and its design's) output is {block_output!r}; got "
            f"{output!r}. Leave output out, or cut the block with that output",
            field=f"{where}.output",
        )


@dataclass(frozen=True, eq=False)
class VehicleChannel:
    """One FRSMC loop on the vehicle: a fin driven from measured states.

    Parameters
    ----------
    plant : Plant
        The linear block the law is designed on, about the trim: a
        :class:`frsmc.vehicles.VehiclePlant` from ``linearize(...).steering()`` or
        ``.diving()`` carries its state, input and output names; a plain :class:`frsmc.Plant`
        needs ``states``, ``input`` and ``output``. Its nominal ``A`` (``A_nominal`` when
        given), ``b`` and ``c`` are the channel's nominal model (eq. 12).
    design : SurfaceDesign
        The sliding surface on that block (``g``, ``lam``), e.g. from
        ``frsmc.root_locus_design(plant, zeta=..., wn=...)``. Its order must be the number
        of states.
    reference : Reference
        Desired output, as a deviation from the trim (rad for psi, m for z):
        ``frsmc.RaisedSine``, ``StepReference``, ``TableReference``, ``ConstantReference``.
    gain : FixedGain, BoundGain, FuzzyGain or float, default FuzzyGain()
        The switching gain.
    switching : Sign or BoundaryLayer, default BoundaryLayer(0.05)
        The switching function.
    sample_time : float, default 0.02
        T of the fuzzy update and of the sampled-data law (s), a multiple of the run's ``dt``.
    sampled : bool, default False
        Hold the law's output every T (zero-order hold) instead of evaluating it at every
        RK4 stage.
    discretization : {"digital", "held"}, default "digital"
        The sampled law: designed for T (``docs/digital.md``) or the continuous law held.
    anti_windup : {"none", "conditional", "back_calculation"}, optional
        None: back-calculation (continuous law) or conditional (digital law), since a
        channel always has its fin's limit.
    tracking_time : float, default 1.0
        Tracking time constant T_t (s) of the back-calculation anti-windup.
    max_abs_u : float, optional
        Limit on the channel's ``u`` (the command's deviation from the trim command, rad).
        Default: the fin's travel less the trim's fin command, so that the command stays
        within the fin's stops on both sides. The vehicle clamps the total command to its
        stops in any case.
    max_rate_u : float, optional
        Rate limit on the channel's ``u`` (rad/s).
    noise_std : sequence of float, optional
        Standard deviation of white Gaussian noise on each measured state as the sampled law
        reads it (one per state, in ``states``' order; ``sampled=True`` only; seeded by the
        run's seed, each channel its own stream).
    quantization : sequence of float, optional
        Quantisation step of each measured state as read (0: none; ``sampled=True`` only).
    delay : int, default 0
        Computational delay, 0 or 1 sample: the ``u`` computed at kT is applied at (k+1)T.
    lag : float, optional
        Refused on the vehicle: its fin servo is already a state of the vehicle (its
        ``t_fin``, 0.1 s for REMUS 100); the field exists so that the error says so.
    states : sequence of str, optional
        The measured states, in the block's order (default: the block's).
    input : str, optional
        The fin (``"delta_r"`` or ``"delta_s"``, or the command names ``"delta_r_c"``,
        ``"delta_s_c"``; default: the block's input).
    output : str, optional
        The output, one of ``states`` (default: the block's output, as its ``c``).
    name : str, optional
        Label of the channel (default: ``"heading"`` for psi, ``"depth"`` for z, else the
        output's name).
    sensors : frsmc.SensorSuite, optional
        The instruments the channel reads, on its measured states, each at its own rate
        (``sampled=True`` only; instead of ``noise_std``). Seeded by the run's seed, each
        channel its own stream (docs/estimation.md).
    estimator : str or frsmc.Raw, frsmc.Kalman, frsmc.Complementary, optional
        What the law reads of ``sensors`` (default ``"raw"``: the latest readings).
    """

    plant: Plant
    design: Any
    reference: Reference
    gain: Gain = field(default_factory=FuzzyGain)
    switching: Switching = BoundaryLayer(0.05)
    sample_time: float = law_setting(
        "sample_time",
        default=0.02,
        doc="T of the fuzzy update and of the sampled-data law (s), a multiple of the run's "
        "``dt``; 0.02 s on a vehicle (the single loop's 0.01 s is the paper's).",
    )
    sampled: bool = law_setting("sampled")
    discretization: str = law_setting("discretization")
    anti_windup: str | None = law_setting("anti_windup")
    tracking_time: float = law_setting("tracking_time")
    max_abs_u: float | None = law_setting("max_abs_u")
    max_rate_u: float | None = law_setting("max_rate_u")
    noise_std: Sequence[float] | None = law_setting("noise_std")
    quantization: Sequence[float] | None = law_setting("quantization")
    delay: int = law_setting("delay")
    lag: float | None = law_setting("actuator_lag")
    states: Sequence[str] | None = None
    input: str | None = None  # noqa: A003 (the control engineer's word)
    output: str | None = None
    name: str | None = None
    sensors: Any = None
    estimator: Any = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "gain", as_gain(self.gain))
        object.__setattr__(self, "switching", as_switching(self.switching))
        check_choices(self)

    def resolved(
        self, where: str = "channel", vehicle: Any = "remus100"
    ) -> tuple[tuple[str, ...], str, str, str]:
        """The channel's states, input, output and name, defaults filled in from the block.

        Parameters
        ----------
        where : str
            How errors name this channel (``channels[0]``).
        vehicle : str or frsmc.LtiPlant, default "remus100"
            The core's name of the vehicle whose states and commands the names are, or the
            LTI plant.

        Returns
        -------
        tuple
            ``(states, input, output, name)``.

        Raises
        ------
        ConfigError
            A name missing or unknown, or an output that is not one of the states.
        """
        if not isinstance(self.plant, Plant):
            raise ConfigError(
                f"{where}.plant: expected a frsmc.Plant (the linear block), got "
                f"{type(self.plant).__name__}",
                field=f"{where}.plant",
            )
        states = self.states if self.states is not None else getattr(self.plant, "states", ())
        if isinstance(states, str) or not states:
            raise ConfigError(
                f"{where}.states: give the measured states' names (a plain Plant has none), "
                f"got {states!r}",
                field=f"{where}.states",
            )
        # Indices are accepted too; from here on the states are names.
        names = plant_layout(vehicle)["state_names"]
        states = tuple(
            names[
                state_index(
                    s,
                    f"{where}.states" if isinstance(s, str) else f"{where}.states[{k}]",
                    vehicle,
                )
            ]
            for k, s in enumerate(states)
        )
        if len(set(states)) != len(states):
            raise ConfigError(
                f"{where}.states: a state given twice, got {states}", field=f"{where}.states"
            )
        fin = channel_fin(
            self.input if self.input is not None else getattr(self.plant, "input", ""),
            f"{where}.input",
            vehicle,
        )
        if self.output is not None:
            output = self.output
        elif getattr(self.plant, "output", ""):
            output = self.plant.output  # type: ignore[attr-defined]
        else:
            nz = np.flatnonzero(self.plant.c)
            output = str(states[int(nz[0])]) if nz.size == 1 else ""
        outputs = tuple(getattr(vehicle, "output_names", ()) or ())
        if output not in states and output not in outputs:
            raise ConfigError(
                f"{where}.output: must be one of the states {states}, got {output!r}",
                field=f"{where}.output",
            )
        _agrees_with_block(self.plant, states, fin, output, where, vehicle)
        name = self.name or _DEFAULT_NAMES.get(str(output), str(output))
        return states, fin, str(output), name

    def to_config(self, where: str, trim: Trim, limits: np.ndarray) -> dict[str, Any]:
        """The core's ``channels[i]`` entry.

        Parameters
        ----------
        where : str
            How errors name this channel (``channels[0]``).
        trim : Trim
            The operating point (for the default ``max_abs_u``).
        limits : ndarray (3,)
            The vehicle's actuator limits.

        Returns
        -------
        dict
            The configuration.

        Raises
        ------
        ConfigError
            As :meth:`resolved`, or a design or block of another order than the states.
        """
        states, fin, output, _ = self.resolved(where, trim.vehicle)
        n = len(states)
        if self.plant.n != n:
            raise ConfigError(
                f"{where}.plant: the block has {self.plant.n} states, the channel measures {n} "
                f"({', '.join(map(str, states))})",
                field=f"{where}.plant",
            )
        try:
            g, lam = self.design.g, self.design.lam
        except AttributeError:
            raise ConfigError(
                f"{where}.design: expected a SurfaceDesign with g and lam, got "
                f"{type(self.design).__name__}",
                field=f"{where}.design",
            ) from None
        g = _coerce.array(g, f"{where}.design.g", ndim=1)
        if g.shape[0] != n:
            raise ConfigError(
                f"{where}.design: a design of order {g.shape[0]} for a channel on {n} states "
                f"({', '.join(map(str, states))})",
                field=f"{where}.design",
            )
        if self.output is not None and output in states:
            c = np.zeros(n)
            c[states.index(output)] = 1.0
        elif self.output is not None:  # an output of an LTI plant: its row of C
            c = trim.vehicle.output_row(output, states)
        else:
            c = np.asarray(self.plant.c, dtype=float)
        k = input_indices(trim.vehicle)[fin]
        max_abs = self.max_abs_u
        travel = float(limits[k] - abs(trim.command[k]))
        propeller = plant_layout(trim.vehicle)["command_roles"].get("propeller")
        if max_abs is None and k != propeller and np.isfinite(travel):
            max_abs = travel
        from ..scenario import signal_config  # the scenario's one reader of references
        from .schedule import schedule_config  # a speed schedule's law.schedule, if any

        law_estimator = self._estimator_config(where, states, c)
        config: dict[str, Any] = {
            "input": k,
            "states": [state_index(s, f"{where}.states", trim.vehicle) for s in states],
            "nominal": {
                "a": _coerce.array(self.plant.A_nominal, f"{where}.plant.A", ndim=2).tolist(),
                "b": _coerce.array(self.plant.b, f"{where}.plant.b", ndim=1).tolist(),
                "c": c.tolist(),
            },
            "surface": {
                "g": g.tolist(),
                "lambda": _coerce.real(lam, f"{where}.design.lam"),
                "kind": getattr(self.design, "kind", "integral"),
            },
            "law": {
                "gain": config_of(self.gain, f"{where}.gain"),
                "switching": config_of(self.switching, f"{where}.switching"),
                **law_estimator,
            },
            "reference": signal_config(self.reference, f"{where}.reference"),
        }
        # The law's options, from the one table (frsmc.schema.LAW); the vehicle's own
        # default is the magnitude limit, the fin's travel left at the trim.
        for row in CHANNEL_SETTINGS:
            value = max_abs if row.python == "max_abs_u" else getattr(self, row.python)
            if value is not None:  # None: the core's default (as a channel always wrote it)
                put_setting(config, row, value, f"{where}.{row.python}", finite=True)
        schedule = schedule_config(self.design, trim)
        if schedule is not None:
            config["law"] = {**config["law"], "schedule": schedule}
        return config

    def _estimator_config(
        self, where: str, states: tuple[str, ...], c: np.ndarray
    ) -> dict[str, Any]:
        """The law's ``estimator`` entry (none without ``sensors``)."""
        if self.sensors is None:
            if self.estimator is not None:
                raise ConfigError(
                    f"{where}.estimator: needs the instruments it reads ({where}.sensors), got "
                    f"{self.estimator!r} without them",
                    field=f"{where}.estimator",
                )
            return {}
        if self.noise_std is not None:
            raise ConfigError(
                f"{where}.noise_std: give the per-state noise or the sensors, not both",
                field=f"{where}.noise_std",
            )
        from ..estimators import estimator_config

        cfg = estimator_config(
            "raw" if self.estimator is None else self.estimator,
            self.sensors,
            states,
            _coerce.array(self.plant.A_nominal, f"{where}.plant.A", ndim=2),
            _coerce.array(self.plant.b, f"{where}.plant.b", ndim=1),
            c,
            f"{where}.estimator",
            f"{where}.sensors",
        )
        return {"estimator": cfg}


#: The law options of a vehicle channel (rows of frsmc.schema.LAW).
CHANNEL_SETTINGS = settings_of(VehicleChannel)


#: The one concrete scenario class (issue 19), under its former name: channels on a vehicle at
#: a trim or on an LtiPlant are a :class:`frsmc.System`.
VehicleScenario = System

#: The result of a run of channels on a plant: the one result class (issue 19), under its
#: former name.
VehicleResult = SimulationResult


def _simulate_vehicle(scenario: VehicleScenario, **overrides: Any) -> VehicleResult:
    """Deprecated: :func:`frsmc.simulate` runs every scenario (this one without its
    warnings, as before)."""
    from ..simulate import run

    return run(scenario, overrides)  # type: ignore[no-any-return]


#: The names that went away with the one System (issue 19), kept for one release with a
#: DeprecationWarning: the old name, the new one, and how to get it.
DEPRECATED = {
    "simulate_vehicle": ("frsmc.simulate", lambda: _simulate_vehicle),
    "simulate_vehicle_batch": ("frsmc.simulate_batch", lambda: _batch().simulate_batch),
    "VehicleBatchResult": ("frsmc.BatchResult", lambda: _batch().BatchResult),
}


def _batch() -> Any:
    from .. import batch

    return batch


def __getattr__(name: str) -> object:
    if name in DEPRECATED:
        import warnings

        new, get = DEPRECATED[name]
        warnings.warn(
            f"frsmc.vehicles.{name} is deprecated: use {new} (one System for every scenario); "
            "the old name goes in the next release",
            DeprecationWarning,
            stacklevel=2,
        )
        return get()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def linear_prediction(
    scenario: VehicleScenario, channel: int | str = 0, **overrides: Any
) -> SimulationResult:
    """What the linear design predicts for one channel: the same law, gain, limits and
    reference on the channel's linear block alone (the paper's single loop, the servo left
    out), run as an :class:`frsmc.Scenario`.

    Parameters
    ----------
    scenario : VehicleScenario
        The vehicle run.
    channel : int or str, default 0
        Which channel, by position or name.
    **overrides
        :class:`frsmc.Scenario` fields (``dt=``...).

    Returns
    -------
    SimulationResult
        ``y`` is the block's output, the deviation from the trim the channel would see.

    Raises
    ------
    ConfigError
        An unknown channel.
    """
    names = scenario.channel_names
    j = names.index(channel) if isinstance(channel, str) and channel in names else channel
    if not isinstance(j, int) or not 0 <= j < len(names):
        raise ConfigError(
            f"channel: expected one of {names} or 0..{len(names) - 1}, got {channel!r}",
            field="channel",
        )
    c = scenario.channels[j]
    if not isinstance(c, VehicleChannel):
        raise ConfigError(
            f"channel: {names[j]!r} is a baseline channel, which has no linear design",
            field="channel",
        )
    cfg = c.to_config(f"channels[{j}]", scenario.trim, scenario.vehicle.limits)
    base = Scenario(
        plant=c.plant,
        design=c.design,
        reference=c.reference,
        gain=c.gain,
        switching=c.switching,
        sample_time=c.sample_time,
        sampled=c.sampled,
        discretization=c.discretization,
        anti_windup=c.anti_windup,
        tracking_time=c.tracking_time,
        max_abs_u=cfg["law"]["actuator"].get("max_abs"),
        max_rate_u=c.max_rate_u,
        dt=scenario.dt,
        t_final=scenario.t_final,
        name=f"{scenario.name}: {names[j]} on its linear block",
    )
    from ..simulate import simulate

    return simulate(base.replace(**overrides) if overrides else base)
