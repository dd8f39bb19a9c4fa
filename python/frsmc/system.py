"""``frsmc.System``: one closed loop to run, a plant, its channels and the run's settings.

:class:`System` is the one concrete scenario class (issue 19): a plant (a vehicle at a trim,
or a :class:`frsmc.LtiPlant` about its origin), a tuple of channels and the run's settings.
``frsmc.vehicles.VehicleScenario`` is this class under its former name; :class:`frsmc.Scenario`
is its one-channel LTI case with the paper's flat keywords (a subclass that adds them and
their read-only accessors; ``Scenario(...).as_system()`` is the same loop as a plain
:class:`System`). Every run's result is one class, :class:`frsmc.SimulationResult`.
:func:`frsmc.simulate`, :func:`frsmc.simulate_batch`, :func:`frsmc.monte_carlo`,
``frsmc run`` and ``frsmc sweep`` and the scenario files reach a scenario through the methods
below only, so that the data flow is one path whatever the plant::

    system.with_overrides(...) -> system.to_config() -> core run -> system.result_of(out)

and a core error is named in the caller's words by one table (:func:`frsmc.schema.user_error`).
A new kind of plant is a new plant value (its ``to_config`` and ``layout``, see
docs/architecture.md), not a new scenario class; nothing downstream tests which kind it has.
"""

from __future__ import annotations

import dataclasses
import functools
import os
from collections.abc import Mapping, Sequence
from dataclasses import KW_ONLY, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import _coerce
from ._format import show
from .errors import ConfigError, DivergenceError
from .plant import LtiPlant
from .schema import setting, settings_of, user_message

if TYPE_CHECKING:
    from .vehicles.baseline import BaselineChannel
    from .vehicles.scenario import VehicleChannel
    from .vehicles.trim import Trim

__all__ = ["System", "as_system", "channel_metrics", "user_divergence", "RUN_DOCS"]

#: The run settings' documentation lines, shared by :class:`System` and
#: :class:`frsmc.Scenario` (which gives some of them other defaults).
RUN_DOCS = {
    "seed": "Seed of the sensor noise (the same seed, the same noise, bit for bit).",
    "dt": "RK4 step (s).",
    "t_final": "Run length (s), a multiple of ``dt``.",
    "divergence_bound": "A state beyond this magnitude stops the run with "
    ":class:`DivergenceError`.",
    "record_every": "Decimation of the recorded series (metrics use every step).",
    "max_record_bytes": "A run whose records would need more memory than this is refused "
    "before it starts.",
    "settling_band": "Settling band as a fraction of the output's travel.",
    "metrics": "The metrics to accumulate, by name (``frsmc.metrics.METRICS``); None: every "
    "one. The others cost nothing in the run and are absent from its result.",
}


@dataclass(frozen=True, eq=False)
class System:
    """One closed loop to run, for :func:`frsmc.simulate`: a plant, its channels and the run's
    settings -- the one concrete scenario class (issue 19).

    The plant is a vehicle at a trim or a :class:`frsmc.LtiPlant` (about its origin); the
    channels are FRSMC loops (:class:`frsmc.vehicles.VehicleChannel`) and channels of the
    baseline autopilot. ``frsmc.vehicles.VehicleScenario`` is this class, under the name it
    had; :class:`frsmc.Scenario` is its one-channel LTI case with the single loop's flat
    keywords (``Scenario(...).as_system()`` is the same run as a plain :class:`System`).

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
    name : str, default "vehicle"
        Label.
    seed : int, default 0
        Seed of the channels' sensor noise (``VehicleChannel.noise_std``; each channel draws
        its own stream from it): the same seed, the same noise, bit for bit.
    max_record_bytes : int, default 4 GiB
        A run whose records would need more memory than this is refused before it starts.
    metrics : sequence of str, optional
        The metrics every channel accumulates (``frsmc.metrics.METRICS``); None: every one.
        The others cost nothing in the run and are absent from its result.
    sources : mapping of str to str
        Where each default came from (our choice and why).
    guidance : frsmc.guidance.Mission, optional
        A mission whose guidance (the core's) generates the references of the heading
        channel and of the depth channel, if any, every sample
        (:func:`frsmc.vehicles.design_autopilot` with a mission sets it).
    """

    vehicle: Any  # a VehicleModel or an LtiPlant
    trim: Trim = None  # type: ignore[assignment] # an LtiPlant's origin when left out
    channels: Sequence[VehicleChannel | BaselineChannel] = ()
    _: KW_ONLY  # the run's settings by keyword (their order is no API)
    t_final: float = setting("solver.t_final", "simulation.t_final", 60.0, RUN_DOCS["t_final"])
    dt: float = setting("solver.dt", "simulation.dt", 0.01, RUN_DOCS["dt"])
    rpm: float | None = None
    delta_s: float | None = None
    delta_r: float | None = None
    x0: Any = None
    record_every: int = setting(
        "record.every", "simulation.record_every", 1, RUN_DOCS["record_every"]
    )
    divergence_bound: float = setting(
        "solver.divergence_bound",
        "simulation.divergence_bound",
        1e6,
        RUN_DOCS["divergence_bound"],
    )
    settling_band: float = setting(
        "metrics.settling_band", "simulation.settling_band", 0.02, RUN_DOCS["settling_band"]
    )
    name: str = "vehicle"
    seed: int = setting("seed", "simulation.seed", 0, RUN_DOCS["seed"], kind="natural")
    guidance: Any = None  # a frsmc.guidance.Mission: its guidance makes the references
    max_record_bytes: int = setting(
        "record.max_bytes",
        "simulation.max_record_bytes",
        4 * 2**30,
        RUN_DOCS["max_record_bytes"],
    )
    metrics: Sequence[str] | None = setting(
        "metrics.select", "simulation.metrics", None, RUN_DOCS["metrics"]
    )
    sources: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        # the vehicles' package imports this module: its classes are imported here
        from .vehicles.baseline import BaselineChannel
        from .vehicles.model import VehicleModel
        from .vehicles.scenario import VehicleChannel
        from .vehicles.trim import Trim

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
        self._warn_angle_references()

    def _warn_angle_references(self) -> None:
        """The angle warning of every channel (as the single loop's): a reference in rad
        beyond 2 pi. A channel that does not resolve is refused later, where it always was
        (when the run is configured)."""
        from .scenario import warn_angle_reference

        for i, c in enumerate(self.channels):
            reference = getattr(c, "reference", None)
            if reference is None:
                continue
            try:
                output = c.resolved(f"channels[{i}]", self.trim.vehicle)[2]
            except ConfigError:
                continue
            unit = self.vehicle.state_units.get(output, "")
            warn_angle_reference(output, unit, reference, stacklevel=4)

    def __setstate__(self, state: dict[str, Any]) -> None:
        # A pickle of an older release lacks the fields added since (``sources``): their
        # defaults. Frozen: the instance's dict is filled directly, as pickle does.
        for f in dataclasses.fields(self):
            if f.init and f.name not in state and f.default_factory is not dataclasses.MISSING:
                state[f.name] = f.default_factory()
        self.__dict__.update(state)

    def replace(self, **changes: Any) -> System:
        """A copy with some fields changed.

        Parameters
        ----------
        **changes
            Fields of :class:`System`.

        Returns
        -------
        System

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
        """The channels' labels, in order (the single loop's is its output's name)."""
        return tuple(
            c.resolved(f"channels[{i}]", self.trim.vehicle)[3] for i, c in enumerate(self.channels)
        )

    def export_controller(self, path: str | os.PathLike[str], *, force: bool = False) -> Path:
        """Writes the controller file of its FRSMC channels (what the vehicle's computer
        runs; ``frsmc.vehicles.controller_file.export_controller``) and returns its path."""
        from .vehicles.controller_file import export_controller

        return export_controller(self, path, force=force)

    # -- the System interface: what simulate, the batches, the CLI and the files call

    @property
    def run_files(self) -> tuple[str, ...]:
        """The files ``frsmc run`` writes for this scenario."""
        from .run_files import LTI_RUN_FILES, VEHICLE_RUN_FILES

        return LTI_RUN_FILES if isinstance(self.vehicle, LtiPlant) else VEHICLE_RUN_FILES

    def with_overrides(self, overrides: Mapping[str, Any]) -> System:
        """A copy with keyword overrides (:meth:`replace`).

        Parameters
        ----------
        overrides : mapping
            Fields of the scenario.

        Returns
        -------
        System
        """
        return self.replace(**overrides) if overrides else self

    def result_of(self, out: dict[str, Any]) -> Any:
        """The :class:`frsmc.SimulationResult` of the core's output of this system's run.

        Parameters
        ----------
        out : dict
            The core's output.

        Returns
        -------
        SimulationResult
        """
        return _result(out, self)

    def design_text(self) -> str:
        """The channels' designs as ``frsmc design`` prints them and ``frsmc run`` writes them."""
        from .run_files import vehicle_design_text

        return vehicle_design_text(self)

    def write_run(self, result: Any, out: Any, **options: Any) -> list[Any]:
        """Writes a run of this scenario (:func:`frsmc.run_files.write_run`)."""
        from .run_files import write_vehicle_run

        return write_vehicle_run(result, out, **options)

    def to_toml(self) -> str:
        """The scenario as the text of a vehicle scenario file."""
        from .vehicles.scenario_file import dumps_vehicle_scenario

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
        from .vehicles.scenario import HELD_COMMANDS, input_indices
        from .vehicles.trim import plant_layout

        limits = self.vehicle.limits
        trim_u = np.asarray(self.trim.command, dtype=float)
        channels = [
            c.to_config(f"channels[{i}]", self.trim, limits) for i, c in enumerate(self.channels)
        ]
        channels = _padded(channels)
        from .sensors import check_channel_sensors  # an instrument on no state: refused or warned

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
        inputs_of = input_indices(self.trim.vehicle)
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
        layout = plant_layout(self.trim.vehicle)
        inputs = np.zeros(len(self.vehicle.command_names))
        for (name, role), value in zip(
            HELD_COMMANDS, (self.delta_r, self.delta_s, self.rpm), strict=True
        ):
            if value is not None:
                k = layout["command_roles"].get(role)
                if k is None:
                    raise ConfigError(
                        f"{name}: the plant has no {role.replace('_', ' ')}, got {show(value)}",
                        field=name,
                    )
                inputs[k] = _coerce.real(value, name, finite=True) - trim_u[k]
        x0 = np.asarray(self.trim.state, dtype=float)
        if self.x0 is not None:
            x0 = _coerce.array(self.x0, "x0", ndim=1)
            n = len(self.vehicle.state_names)
            if x0.shape != (n,):
                raise ConfigError(f"x0: expected shape ({n},), got {x0.shape}", field="x0")
        guided = {}
        if self.guidance is not None:
            from .guidance import guided_config

            guided["guidance"] = guided_config(self)
        config: dict[str, Any] = {
            **guided,
            "plant": _plant_config(self),
            "channels": channels,
            "inputs": inputs.tolist(),
            "x0": (x0 - np.asarray(self.trim.state, dtype=float)).tolist(),
            "record": {"trajectory": trajectory},
        }
        # The run's settings, from their rows (frsmc.schema.setting): the one writer
        from .scenario import put_setting

        for row in settings_of(type(self)):
            if row.python != "seed":  # below: the core's u64 holds it
                put_setting(config, row, getattr(self, row.python), row.python, finite=True)
        config["seed"] = _seed(self.seed)
        return config

    @property
    def metric_channels(self) -> tuple[str, ...]:
        """How a batch keys the metrics of this loop's channels: by the channels' names (the
        single loop, whose metrics a :class:`frsmc.BatchResult` keeps flat, says ``("",)``)."""
        return self.channel_names

    @classmethod
    def field_names(cls) -> set[str]:
        """Every field a scenario of any kind has (what a batch may override before it knows
        the kind a factory returns): the System's and the single loop's flat keywords."""
        out = {f.name for f in dataclasses.fields(System) if f.init}
        todo = list(System.__subclasses__())
        while todo:
            sub = todo.pop()
            out |= {f.name for f in dataclasses.fields(sub) if f.init}
            todo += sub.__subclasses__()
        return out

    def as_system(self) -> System:
        """This loop as a plain :class:`System` (itself).

        Returns
        -------
        System
        """
        return self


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


def _plant_config(s: System) -> dict[str, Any]:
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


def _result(out: dict[str, Any], s: System) -> Any:
    from .guidance import guided_result
    from .result import SIGNALS, ChannelResult, SimulationResult
    from .vehicles.baseline import BaselineChannel
    from .vehicles.scenario import input_indices
    from .vehicles.trim import plant_layout

    trim_x = np.asarray(s.trim.state, dtype=float)
    trim_u = np.asarray(s.trim.command, dtype=float)
    limits = s.vehicle.limits
    x = out["x"] + trim_x[:, None]
    n_ch = len(s.channels)
    held = np.array(s.to_config(trajectory=False)["inputs"])
    u = np.repeat((held + trim_u)[:, None], x.shape[1], axis=1)
    metrics = channel_metrics(out, n_ch)
    channels: dict[str, ChannelResult] = {}
    inputs = input_indices(s.trim.vehicle)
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
    guidance = guided_result(out)
    if guidance is not None and s.guidance.leg_rpm is not None:  # the legs' propeller commands
        u[plant_layout(s.vehicle.name)["command_roles"]["propeller"]] = guidance.rpm
    for a in (out["t"], x, u):
        a.setflags(write=False)
    return SimulationResult(
        t=out["t"],
        x=x,
        u=u,
        channels=channels,
        scenario=s,
        steps=int(out["steps"]),
        guidance=guidance,
    )


def as_system(value: Any, field: str, *, returned: bool = False) -> System:
    """``value`` if it is a :class:`System` (any kind), else a :class:`frsmc.ConfigError`.

    Parameters
    ----------
    value : object
        What the caller gave as a scenario.
    field : str
        How to name it (``scenario``, ``scenarios[3]``, ``factory``).
    returned : bool
        ``value`` is what the factory ``field`` returned.

    Returns
    -------
    System
    """
    if isinstance(value, System):
        return value
    what = "a callable returning a frsmc.Scenario or a frsmc.vehicles.VehicleScenario"
    if not returned:
        what = "a frsmc.Scenario"
    raise ConfigError(f"{field}: expected {what}, got {type(value).__name__}", field=field)


def channel_metrics(out: Mapping[str, Any], count: int) -> list[dict[str, float]]:
    """Each channel's metrics in the core's output of a run of ``count`` channels.

    Parameters
    ----------
    out : mapping
        The core's output.
    count : int
        Channels of the run.

    Returns
    -------
    list of dict
    """
    from .metrics import RunMetrics

    if count == 1:
        return [RunMetrics(out["metrics"])]
    return [RunMetrics(m) for m in out["channel_metrics"]]


def user_divergence(exc: DivergenceError, config: Mapping[str, Any]) -> DivergenceError:
    """The core's divergence in the caller's terms: the core paths of its message in the
    scenario's words, and its state in the caller's coordinates (a plant about a trim reports
    deviations; the caller gave absolute states).

    Parameters
    ----------
    exc : DivergenceError
        As the core raised it.
    config : mapping
        The run's core configuration.

    Returns
    -------
    DivergenceError
    """
    state = list(exc.state)
    offset = config.get("plant", {}).get("trim", {}).get("state")
    if offset is not None and len(state) == len(offset):
        state = (np.asarray(state) + np.asarray(offset, dtype=float)).tolist()
    new = DivergenceError(user_message(str(exc), "python"), t=exc.t, state=state)
    new.__cause__ = exc
    return new
