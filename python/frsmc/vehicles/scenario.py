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

import dataclasses
import functools
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from .. import _coerce
from .._format import show
from .._parts import config_of
from ..errors import ConfigError
from ..law import BoundaryLayer, FuzzyGain, Gain, Switching, as_gain, as_switching
from ..plant import LtiPlant, Plant
from ..result import SIGNALS, ChannelResult, SimulationResult
from ..scenario import SETTINGS, Scenario, check_choices, put_setting
from ..schema import law_setting, settings_of
from ..signals import Reference
from ..system import System, channel_metrics
from .baseline import BaselineChannel
from .model import VehicleModel, _is_finite
from .trim import Trim, _layout

__all__ = [
    "VehicleChannel",
    "VehicleScenario",
    "ChannelResult",
    "VehicleResult",
    "linear_prediction",
]

_DEFAULT_NAMES = {"psi": "heading", "z": "depth", "theta": "pitch", "r": "yaw_rate"}
# The held commands a VehicleScenario names, by the core's command role.
_HELD = (("delta_r", "rudder"), ("delta_s", "stern_plane"), ("rpm", "propeller"))
# The run's metric selection, the single loop's row (the one schema of the setting).
_METRICS_ROW = next(row for row in SETTINGS if row.python == "metrics")


def _inputs(vehicle: Any) -> dict[str, int]:
    """The command index of each name a channel's input may have on the vehicle: the
    actuator state (the linear block's view, the servo left out) or the command; either way
    the channel drives the command. An LTI plant's inputs have no actuator state."""
    layout = _layout(vehicle)
    names = layout["state_names"]
    out: dict[str, int] = {}
    for k, state in enumerate(layout["actuators"]):
        out[names[state]] = k
    for k, command in enumerate(layout["command_names"]):
        out[command] = k
    return out


def _state_index(name: Any, where: str, vehicle: Any = "remus100") -> int:
    names = tuple(_layout(vehicle)["state_names"])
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
    propeller = _layout(vehicle)["command_roles"].get("propeller")
    return tuple(name for name, k in _inputs(vehicle).items() if k != propeller)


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
    why = " (the propeller holds the speed: give rpm)" if name in _inputs(vehicle) else ""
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
    inputs = _inputs(vehicle)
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
        names = _layout(vehicle)["state_names"]
        states = tuple(
            names[
                _state_index(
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
        k = _inputs(trim.vehicle)[fin]
        max_abs = self.max_abs_u
        travel = float(limits[k] - abs(trim.command[k]))
        propeller = _layout(trim.vehicle)["command_roles"].get("propeller")
        if max_abs is None and k != propeller and np.isfinite(travel):
            max_abs = travel
        from ..scenario import _signal  # the scenario's one reader of references
        from .schedule import schedule_config  # a speed schedule's law.schedule, if any

        law_estimator = self._estimator_config(where, states, c)
        config: dict[str, Any] = {
            "input": k,
            "states": [_state_index(s, f"{where}.states", trim.vehicle) for s in states],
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
            "reference": _signal(self.reference, f"{where}.reference"),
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


@dataclass(frozen=True, eq=False)
class VehicleScenario(System):
    """FRSMC channels, and channels of the baseline autopilot, flying a vehicle from a trim,
    for :func:`frsmc.simulate`: the :class:`frsmc.System` of a vehicle at a trim.

    Parameters
    ----------
    vehicle : Remus100, NpsAuv2 or frsmc.LtiPlant
        The vehicle (its parameters and current), or a multi-input LTI plant whose states
        and inputs the channels name.
    trim : Trim
        The operating point the channels were designed about, and the start (``x0``); left
        out for an LtiPlant (its origin).
    channels : sequence of VehicleChannel or BaselineChannel
        One or two channels on different fins: FRSMC loops (each of three states) and the
        baseline autopilot's depth or heading channel, mixed as wished (e.g. an FRSMC
        heading channel with the baseline depth channel).
    t_final : float, default 60.0
        Run length (s), a whole number of steps.
    dt : float, default 0.01
        RK4 step (s).
    rpm : float, optional
        Propeller command (rpm), held; default: the trim's.
    delta_s, delta_r : float, optional
        Fin commands (rad) held when no channel drives that fin; default: the trim's.
    x0 : array_like (n,), optional
        Initial state (absolute); default: the trim state.
    record_every : int, default 1
        Decimation of the recorded series (the metrics use every step).
    divergence_bound : float, default 1e6
        A state's deviation from the trim beyond this stops the run as diverged.
    settling_band : float, default 0.02
        Settling band of every channel, as a fraction of its travel.
    metrics : sequence of str, optional
        The metrics every channel accumulates (``frsmc.metrics.METRICS``); None: every one.
    name : str, default "vehicle"
        Label.
    seed : int, default 0
        Seed of the channels' sensor noise (``VehicleChannel.noise_std``; each channel draws
        its own stream from it): the same seed, the same noise, bit for bit.
    guidance : frsmc.guidance.Mission, optional
        A mission whose guidance (the core's) generates the references of the heading
        channel and of the depth channel, if any, every sample
        (:func:`frsmc.vehicles.design_autopilot` with a mission sets it).
    """

    vehicle: Any  # a VehicleModel or an LtiPlant
    trim: Trim = None  # type: ignore[assignment] # an LtiPlant's origin when left out
    channels: Sequence[VehicleChannel | BaselineChannel] = ()
    t_final: float = 60.0
    dt: float = 0.01
    rpm: float | None = None
    delta_s: float | None = None
    delta_r: float | None = None
    x0: Any = None
    record_every: int = 1
    divergence_bound: float = 1e6
    settling_band: float = 0.02
    metrics: Sequence[str] | None = None
    name: str = "vehicle"
    seed: int = 0
    guidance: Any = None  # a frsmc.guidance.Mission: its guidance makes the references

    def __post_init__(self) -> None:
        if isinstance(self.vehicle, LtiPlant):
            # its channels work about the origin (a copy of the scenario passes it back)
            if self.trim is not None and getattr(self.trim, "vehicle", None) is not self.vehicle:
                raise ConfigError(
                    "trim: an LtiPlant's channels work about its origin; leave trim out",
                    field="trim",
                )
            origin = LtiPlant.operating_point(self.vehicle)  # type: ignore[arg-type]
            object.__setattr__(self, "trim", origin)
        elif not isinstance(self.vehicle, VehicleModel):
            raise ConfigError(
                "vehicle: expected a frsmc.vehicles.Remus100 or NpsAuv2, or a frsmc.LtiPlant, "
                f"got {type(self.vehicle).__name__}",
                field="vehicle",
            )
        elif not isinstance(self.trim, Trim):
            raise ConfigError(
                f"trim: expected a Trim (vehicle.trim(rpm=...)), got {type(self.trim).__name__}",
                field="trim",
            )
        elif self.trim.vehicle != self.vehicle.name:
            raise ConfigError(
                f"trim: a trim of the {self.trim.vehicle}, not of the {self.vehicle.name}",
                field="trim",
            )
        chans = self.channels
        if isinstance(chans, (VehicleChannel, BaselineChannel)):
            chans = (chans,)
        chans = tuple(chans)
        if not chans:
            raise ConfigError("channels: at least one channel, got none", field="channels")
        for i, c in enumerate(chans):
            if not isinstance(c, (VehicleChannel, BaselineChannel)):
                raise ConfigError(
                    f"channels[{i}]: expected a VehicleChannel or a BaselineChannel, got "
                    f"{type(c).__name__}",
                    field=f"channels[{i}]",
                )
        object.__setattr__(self, "channels", chans)

    def replace(self, **changes: Any) -> VehicleScenario:
        """A copy with some fields changed.

        Parameters
        ----------
        **changes
            Fields of :class:`VehicleScenario`.

        Returns
        -------
        VehicleScenario

        Raises
        ------
        ConfigError
            An unknown field.
        """
        known = {f.name for f in dataclasses.fields(self)}
        unknown = sorted(set(changes) - known)
        if unknown:
            raise ConfigError(
                f"{unknown[0]}: unknown field of a VehicleScenario; known: {sorted(known)}",
                field=unknown[0],
            )
        if isinstance(changes.get("vehicle"), LtiPlant) and "trim" not in changes:
            changes["trim"] = None  # the new plant's origin
        return dataclasses.replace(self, **changes)

    @property
    def channel_names(self) -> tuple[str, ...]:
        """The channels' labels, in order."""
        return tuple(
            c.resolved(f"channels[{i}]", self.trim.vehicle)[3] for i, c in enumerate(self.channels)
        )

    def export_controller(self, path: str | os.PathLike[str], *, force: bool = False) -> Path:
        """Writes the controller file of its FRSMC channels (what the vehicle's computer
        runs; ``frsmc.vehicles.controller_file.export_controller``) and returns its path."""
        from .controller_file import export_controller

        return export_controller(self, path, force=force)

    # -- the System interface: what simulate, the batches, the CLI and the files call

    @property
    def run_files(self) -> tuple[str, ...]:
        """The files ``frsmc run`` writes for this scenario."""
        from ..run_files import LTI_RUN_FILES, VEHICLE_RUN_FILES

        return LTI_RUN_FILES if isinstance(self.vehicle, LtiPlant) else VEHICLE_RUN_FILES

    def with_overrides(self, overrides: Mapping[str, Any]) -> VehicleScenario:
        """A copy with keyword overrides (:meth:`replace`).

        Parameters
        ----------
        overrides : mapping
            Fields of the scenario.

        Returns
        -------
        VehicleScenario
        """
        return self.replace(**overrides) if overrides else self

    def result_of(self, out: dict[str, Any]) -> VehicleResult:
        """The :class:`VehicleResult` of the core's output of this scenario's run.

        Parameters
        ----------
        out : dict
            The core's output.

        Returns
        -------
        VehicleResult
        """
        return _result(out, self)

    def design_text(self) -> str:
        """The channels' designs as ``frsmc design`` prints them and ``frsmc run`` writes them."""
        from ..run_files import vehicle_design_text

        return vehicle_design_text(self)

    def write_run(self, result: Any, out: Any, **options: Any) -> list[Any]:
        """Writes a run of this scenario (:func:`frsmc.run_files.write_run`)."""
        from ..run_files import write_vehicle_run

        return write_vehicle_run(result, out, **options)

    def to_toml(self) -> str:
        """The scenario as the text of a vehicle scenario file."""
        from .scenario_file import dumps_vehicle_scenario

        if self.guidance is not None:  # not silently dropped
            raise ConfigError(
                "guidance: a scenario flying a mission is written as its mission file "
                "(frsmc.guidance.dumps_mission(scenario.guidance)), not as a vehicle file",
                field="guidance",
            )

        return dumps_vehicle_scenario(self)

    def to_config(self, *, trajectory: bool = True) -> dict[str, Any]:
        """The core's general-form configuration (the vehicle's plant about the trim).

        Parameters
        ----------
        trajectory : bool, default True
            Record the time series (False keeps only the metrics).

        Returns
        -------
        dict
            Plain dicts, lists and floats.

        Raises
        ------
        ConfigError
            A bad channel or setting, named as written here (``channels[1].states``).
        """
        limits = self.vehicle.limits
        trim_u = np.asarray(self.trim.command, dtype=float)
        channels = [
            c.to_config(f"channels[{i}]", self.trim, limits) for i, c in enumerate(self.channels)
        ]
        channels = _padded(channels)
        from ..sensors import check_channel_sensors  # an instrument on no state: refused or warned

        check_channel_sensors(
            [
                (
                    f"channels[{i}]",
                    getattr(c, "sensors", None),
                    c.resolved(f"channels[{i}]", self.trim.vehicle)[0],
                )
                for i, c in enumerate(self.channels)
                if getattr(c, "sensors", None) is not None
            ],
            self.vehicle.state_names,
        )
        driven: dict[int, int] = {}  # input index -> the channel driving it
        inputs_of = _inputs(self.trim.vehicle)
        for j, c in enumerate(self.channels):
            fin = c.resolved(f"channels[{j}]", self.trim.vehicle)[1]
            k = inputs_of[fin]
            if k in driven:
                raise ConfigError(
                    f"channels[{j}].input: {self.vehicle.command_names[k]!r} is already driven "
                    f"by channels[{driven[k]}]; one channel per input",
                    field=f"channels[{j}].input",
                )
            driven[k] = j
        names = self.channel_names
        for j, name in enumerate(names):
            if name in names[:j]:
                raise ConfigError(
                    f"channels[{j}].name: {name!r} is also the name of "
                    f"channels[{names.index(name)}]; give the channels different names",
                    field=f"channels[{j}].name",
                )
        layout = _layout(self.trim.vehicle)
        inputs = np.zeros(len(self.vehicle.command_names))
        for (name, role), value in zip(_HELD, (self.delta_r, self.delta_s, self.rpm), strict=True):
            if value is not None:
                k = layout["command_roles"].get(role)
                if k is None:
                    raise ConfigError(
                        f"{name}: the plant has no {role.replace('_', ' ')}, got {show(value)}",
                        field=name,
                    )
                inputs[k] = _is_finite(name, value) - trim_u[k]
        x0 = np.asarray(self.trim.state, dtype=float)
        if self.x0 is not None:
            x0 = _coerce.array(self.x0, "x0", ndim=1)
            n = len(self.vehicle.state_names)
            if x0.shape != (n,):
                raise ConfigError(f"x0: expected shape ({n},), got {x0.shape}", field="x0")
        guided = {}
        if self.guidance is not None:
            from ..guidance import guided_config

            guided["guidance"] = guided_config(self)
        config = {
            **guided,
            "plant": _plant_config(self),
            "channels": channels,
            "inputs": inputs.tolist(),
            "solver": {
                "dt": _is_finite("dt", self.dt),
                "t_final": _is_finite("t_final", self.t_final),
                "divergence_bound": _is_finite("divergence_bound", self.divergence_bound),
            },
            "x0": (x0 - np.asarray(self.trim.state, dtype=float)).tolist(),
            "record": {
                "every": _coerce.count(self.record_every, "record_every"),
                "trajectory": trajectory,
            },
            "metrics": {"settling_band": _is_finite("settling_band", self.settling_band)},
            "seed": _seed(self.seed),
        }
        put_setting(config, _METRICS_ROW, self.metrics, "metrics")
        return config


def _grow(a: Any, *, extra: int, square: bool = False) -> list[Any]:
    """``a`` with ``extra`` zeros appended (to each axis of a square matrix)."""
    arr = np.asarray(a, dtype=float)
    width = ((0, extra), (0, extra)) if square else (0, extra)
    return np.pad(arr, width).tolist()  # type: ignore[no-any-return]


def _padded(channels: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The FRSMC channels' configurations at one measured size, as the core runs them: a
    channel on fewer states than another (the heading's (v, r, psi) beside a depth channel on
    (w, q, theta, z)) gets further states with a zero surface coefficient and a zero row and
    column of its model, so its sigma, equivalent control and command are its own."""
    sizes = [len(c["states"]) for c in channels if "surface" in c]
    size = max(sizes, default=0)
    out = []
    for i, c in enumerate(channels):
        extra = size - len(c["states"]) if "surface" in c else 0
        if extra <= 0:
            out.append(c)
            continue
        if "estimator" in c["law"]:
            raise ConfigError(
                f"channels[{i}].sensors: a channel on {len(c['states'])} states beside one on "
                f"{size} flies without instruments (its states are padded to {size}, the "
                "core's one size per run)",
                field=f"channels[{i}].sensors",
            )
        pad = [k for k in range(len(c["states"]) + size) if k not in c["states"]][:extra]
        grow = functools.partial(_grow, extra=extra)
        n = {key: grow(v) for key, v in c["nominal"].items() if key != "a"}
        c = {
            **c,
            "states": [*c["states"], *pad],
            "nominal": {**n, "a": grow(c["nominal"]["a"], square=True)},
            "surface": {**c["surface"], "g": grow(c["surface"]["g"])},
        }
        sensor = c["law"].get("sensor")
        if sensor is not None:
            # per-state noise and quantum: none on the padded states
            sensor = {k: grow(x) if isinstance(x, list) else x for k, x in sensor.items()}
            c["law"] = {**c["law"], "sensor": sensor}
        sched = c["law"].get("schedule")
        if sched is not None:
            sched = {
                **sched,
                "g": [grow(g) for g in sched["g"]],
                "b": [grow(b) for b in sched["b"]],
                "a": [grow(a, square=True) for a in sched["a"]],
            }
            c["law"] = {**c["law"], "schedule": sched}
        out.append(c)
    return out


def _plant_config(s: VehicleScenario) -> dict[str, Any]:
    """The core's ``plant``: the vehicle about the trim, or the LTI plant."""
    if isinstance(s.vehicle, LtiPlant):
        return s.vehicle.to_config()
    return {
        "type": s.vehicle.name,
        "vehicle": s.vehicle.to_config(),
        "trim": {
            "state": np.asarray(s.trim.state, dtype=float).tolist(),
            "command": np.asarray(s.trim.command, dtype=float).tolist(),
        },
    }


def _seed(value: Any) -> int:
    """The run's noise seed: a whole number the core's u64 holds."""
    seed = _coerce.count(value, "seed", minimum=0)
    if seed >= 2**64:
        raise ConfigError(f"seed: must be < 2**64, got {seed}", field="seed")
    return int(seed)


#: The result of a run of channels on a plant: the one result class (issue 19), under its
#: former name.
VehicleResult = SimulationResult


def _result(out: dict[str, Any], s: VehicleScenario) -> VehicleResult:
    trim_x = np.asarray(s.trim.state, dtype=float)
    trim_u = np.asarray(s.trim.command, dtype=float)
    limits = s.vehicle.limits
    x = out["x"] + trim_x[:, None]
    n_ch = len(s.channels)
    held = np.array(s.to_config(trajectory=False)["inputs"])
    u = np.repeat((held + trim_u)[:, None], x.shape[1], axis=1)
    metrics = channel_metrics(out, n_ch)
    channels: dict[str, ChannelResult] = {}
    inputs = _inputs(s.trim.vehicle)
    for j, c in enumerate(s.channels):
        states, fin, output, name = c.resolved(f"channels[{j}]", s.trim.vehicle)
        sig = {k: np.atleast_2d(out[k])[j] for k in SIGNALS}
        k_in = inputs[fin]
        u[k_in] = np.clip(sig["u"] + trim_u[k_in], -limits[k_in], limits[k_in])
        for a in sig.values():
            a.setflags(write=False)
        x_hat = None
        if "x_hat" in out and getattr(c, "sensors", None) is not None:
            x_hat = out["x_hat"] if n_ch == 1 else out["x_hat"][j]
            x_hat.setflags(write=False)
        readings: dict[str, Any] = {}
        suite = getattr(c, "sensors", None)
        if "measurements" in out and suite is not None:
            for key in ("measurements", "measured"):
                readings[key] = out[key][j]
                readings[key].setflags(write=False)
            readings["measurement_names"] = suite.reading_names(states)
        channels[name] = ChannelResult(
            x_hat=x_hat,
            **readings,
            name=name,
            input=s.vehicle.command_names[k_in],
            states=tuple(map(str, states)),
            output=output,
            metrics=metrics[j],
            kind="baseline" if isinstance(c, BaselineChannel) else "frsmc",
            output_unit=s.vehicle.state_units.get(output, ""),
            **sig,
        )
    from ..guidance import guided_result

    guidance = guided_result(out)
    if guidance is not None and s.guidance.leg_rpm is not None:  # the legs' propeller commands
        u[_layout(s.vehicle.name)["command_roles"]["propeller"]] = guidance.rpm
    for a in (out["t"], x, u):
        a.setflags(write=False)
    return VehicleResult(
        t=out["t"],
        x=x,
        u=u,
        channels=channels,
        scenario=s,
        steps=int(out["steps"]),
        guidance=guidance,
    )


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
