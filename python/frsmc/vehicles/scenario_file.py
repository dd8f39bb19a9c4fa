"""Vehicle scenarios as TOML files (schema: ``docs/scenario-files.md``, "Vehicle scenarios"):
read into a :class:`frsmc.vehicles.VehicleScenario` and written back.

A vehicle file has a ``[vehicle]`` table (``model = "remus100"``, the default, or
``"nps_auv2"``, and any parameter of that vehicle, the current among them), a ``[trim]``
(the operating point the channels are designed about), ``[simulation]``
(the run: ``t_final``, ``dt``, ``start``, the held ``rpm``, ...) and ``[[channels]]``, each an
FRSMC loop (``kind = "frsmc"``) or a channel of the baseline autopilot (``kind =
"baseline_depth"`` / ``"baseline_heading"``). An FRSMC channel's law, reference and design
are written as in a linear file (``[channels.controller]``, ``[channels.reference]``,
``[channels.design]``, ...): the same readers and the same settings table
(:mod:`frsmc.schema`) build them. :func:`frsmc.scenario_file.load_scenario` reads either kind
of file; this module is what it calls for a vehicle file.

Example
-------
>>> from frsmc.scenario_file import load_scenario
>>> s = load_scenario("examples/remus100_reference_manoeuvre.toml")  # doctest: +SKIP
>>> frsmc.simulate(s)  # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Mapping
from typing import Any

import numpy as np

from .. import _frsmc, _toml
from .. import scenario_file as _lin
from .._format import show
from .._parts import field_kind, toml_type
from ..design import RootLocusSteps
from ..errors import ConfigError, FrsmcWarning
from ..law import FuzzyGain, Sign
from ..plant import LtiPlant, Plant
from ..scenario import SETTINGS
from ..schema import renamed, user_error
from ..tuner import FuzzyTuner
from .autopilot import BaselineAutopilot
from .baseline import BASELINE_KINDS, BaselineChannel, default_blocks
from .design_autopilot import STARTS
from .linearize import linearize
from .model import Remus100, VehicleModel
from .registry import VEHICLES
from .scenario import VehicleChannel, VehicleScenario, channel_fin
from .trim import Trim

__all__ = [
    "VEHICLE_SCHEMA",
    "BLOCKS",
    "is_vehicle_file",
    "vehicle_scenario_from_dict",
    "dumps_vehicle_scenario",
    "TRIM_RESIDUAL_MAX",
]

#: The named linear blocks a channel may be designed on: states, input, output.
BLOCKS: dict[str, tuple[tuple[str, ...], str, str]] = {
    "steering": (("v", "r", "psi"), "delta_r", "psi"),
    "diving": (("q", "theta", "z"), "delta_s", "z"),
}

# A VehicleChannel's field for a linear setting whose Python name differs.
_CHANNEL_NAME = {"actuator_lag": "lag"}
_CHANNEL_FIELDS = {f.name for f in dataclasses.fields(VehicleChannel)}
# The law's settings (rows of the linear scenario's table, frsmc.schema) by TOML table; a row
# whose field a VehicleChannel lacks is refused with a message saying so.
_LAW_TABLES = _lin.LAW_TABLES
_LAW_ROWS = _lin.LAW_ROWS
# The run's settings: the linear [simulation] rows that a VehicleScenario has, and the
# vehicle's own (the held commands, where the run starts).
_RUN_FIELDS = {f.name for f in dataclasses.fields(VehicleScenario)}
_RUN_ROWS = tuple(
    row for row in SETTINGS if row.toml.startswith("simulation.") and row.python in _RUN_FIELDS
)
_HELD = ("rpm", "delta_r", "delta_s")
_TRIM_KEYS = ("rpm", "speed", "heading", "depth", "in_current", "state", "command")
_FRSMC_KEYS = (
    "kind",
    "name",
    "block",
    "states",
    "input",
    "output",
    "plant",
    "design",
    "controller",
    "tuner",
    "reference",
    "actuator",
    "sensor",
    "sensors",
    "estimator",
)
_BASELINE_KEYS = (
    "kind",
    "name",
    "setpoint",
    "sample_time",
    "gains",
    "sensors",
    "estimator",
    "plant",
)
# The keys of [channels.design.schedule]: a ChannelSchedule's (its to_dict) and the speed
# the surface is the schedule at.
_SCHEDULE_KEYS = ("name", "speeds", "A", "b", "g", "lam", "gb", "limits", "states", "speed")
# The estimator's block of a baseline channel with sensors (BaselineChannel.plant).
_BASELINE_PLANT_KEYS = ("A", "b", "c", "A_nominal", "states", "input", "output")

#: Allowed keys of every table of a vehicle file, by table path (``channels[].<kind>`` the
#: keys of a channel of that kind); the FRSMC channel's law tables are the linear file's
#: (:data:`frsmc.scenario_file.SCHEMA`).
VEHICLE_SCHEMA: dict[str, frozenset[str]] = {
    "": frozenset(
        {
            "name",
            "description",
            "vehicle",
            "trim",
            "plant",
            "disturbances",
            "simulation",
            "channels",
            "sources",
        }
    ),
    # an LTI plant instead of a vehicle at a trim (frsmc.LtiPlant)
    "plant": frozenset({"A", "B", "C", "A_nominal", "state_names", "input_names", "output_names"}),
    # ``model`` picks the vehicle (VEHICLES); the other keys are its parameters.
    "vehicle": frozenset({"model"}).union(*(cls.defaults() for cls in VEHICLES.values())),
    "trim": frozenset(_TRIM_KEYS),
    "simulation": frozenset({*(row.toml.split(".", 1)[1] for row in _RUN_ROWS), *_HELD, "start"}),
    "channels[].frsmc": frozenset(_FRSMC_KEYS),
    "channels[].plant": frozenset({"A", "b", "c", "A_nominal"}),
    "channels[].baseline_plant": frozenset(_BASELINE_PLANT_KEYS),
    "channels[].design.schedule": frozenset(_SCHEDULE_KEYS),
    **{
        f"channels[].baseline_{k}": frozenset(_BASELINE_KEYS)
        for k in BASELINE_KINDS  # the gains: those of BaselineAutopilot's channel
    },
    **{f"channels[].gains.{k}": frozenset(g) for k, g in BaselineAutopilot().to_config().items()},
}

_KINDS = ("frsmc", *(f"baseline_{k}" for k in BASELINE_KINDS))


def is_vehicle_file(data: Mapping[str, Any]) -> bool:
    """Whether parsed TOML is a vehicle scenario (it has ``[vehicle]`` or ``[[channels]]``).

    Parameters
    ----------
    data : mapping
        As :func:`tomllib.loads` returns it.

    Returns
    -------
    bool
    """
    return isinstance(data, Mapping) and ("vehicle" in data or "channels" in data)


# ---------------------------------------------------------------- reading


def vehicle_scenario_from_dict(
    data: Mapping[str, Any], *, source: str = "<dict>"
) -> VehicleScenario:
    """Build a vehicle scenario from the parsed TOML tables.

    Parameters
    ----------
    data : mapping
        As :func:`tomllib.loads` returns it.
    source : str
        Where it came from, for error messages.

    Returns
    -------
    VehicleScenario
        Checked by building its core configuration once.

    Raises
    ------
    ConfigError
        An unknown key, a wrong type, a bad value, a channel reading a state that does not
        exist, two channels on one fin, a design for another state set: the message names
        the key as the file writes it (``channels[1].states``) and the file.
    """
    try:
        scenario = _build(data)
        kinds = [type(c) for c in scenario.channels]
        try:
            config = scenario.to_config(trajectory=False)
        except ConfigError as exc:  # a Python-side check, in the file's words
            raise renamed(exc, "toml", kinds) from None
        try:
            _frsmc.validate(config)
        except ConfigError as exc:  # the core's path, in the file's words (one table)
            raise user_error(exc, "toml") from None
    except ConfigError as exc:
        raise type(exc)(f"{exc} (in {source})", field=exc.field) from None
    return scenario


class _LtiCut:
    """What the channels' blocks are cut from on an LTI plant, as a vehicle's
    :class:`~frsmc.vehicles.Linearization` (its ``vehicle``, ``trim`` and ``subsystem``)."""

    def __init__(self, plant: LtiPlant, trim: Trim) -> None:
        self.vehicle = plant
        self.trim = trim

    def subsystem(self, states: Any, input: str, output: str, **_: Any) -> Plant:  # noqa: A002
        return self.vehicle.subsystem(states, input, output)  # type: ignore[no-any-return]


def _lti_plant(t: Mapping[str, Any], disturbances: tuple[Any, ...]) -> LtiPlant:
    _toml.check_keys(t, "plant", VEHICLE_SCHEMA["plant"])
    for key in ("A", "B"):
        _toml.need(t, key, "plant")
    kw: dict[str, Any] = {"disturbances": disturbances}
    for key in ("C", "A_nominal"):
        if key in t:
            kw[key] = _toml.matrix(t[key], f"plant.{key}")
    for key in ("state_names", "input_names", "output_names"):
        if key in t:
            kw[key] = tuple(_toml.string_list(t[key], f"plant.{key}"))
    with _toml.section_errors("plant"):
        return LtiPlant(_toml.matrix(t["A"], "plant.A"), _toml.matrix(t["B"], "plant.B"), **kw)


def _build(data: Mapping[str, Any]) -> VehicleScenario:
    root = _toml.table(data, "")
    _toml.check_keys(root, "", VEHICLE_SCHEMA[""])
    if "plant" in root:
        both = sorted({"vehicle", "trim"} & set(root))
        if both:
            raise ConfigError(
                f"{both[0]}: a file flies [plant] (an LTI plant) or a [vehicle] at a [trim], "
                "not both",
                field=both[0],
            )
        plant = _lti_plant(_toml.table(root["plant"], "plant"), _lin.disturbances(root, {}))
        return _channels(root, plant, None, _LtiCut(plant, plant.operating_point()))
    if "disturbances" in root:
        raise ConfigError(
            "disturbances: [[disturbances]] act on an LTI [plant]; a vehicle's disturbance is "
            "its current (vehicle.current_speed, vehicle.current_direction)",
            field="disturbances",
        )
    vt = dict(_toml.table(root.get("vehicle", {}), "vehicle"))
    _toml.check_keys(vt, "vehicle", VEHICLE_SCHEMA["vehicle"])
    model = _toml.choice(vt.pop("model", "remus100"), "vehicle.model", tuple(VEHICLES))
    cls = VEHICLES[model]
    _toml.check_keys(vt, "vehicle", frozenset(cls.defaults()), note=f"model = {model!r}")
    params: dict[str, Any] = {}
    for key, value in vt.items():
        if isinstance(value, list):
            params[key] = _toml.vector(value, f"vehicle.{key}").tolist()
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            params[key] = value
        else:
            raise ConfigError(
                f"vehicle.{key}: expected a number or an array of numbers, got {show(value)}",
                field=f"vehicle.{key}",
            )
    with _toml.section_errors("vehicle"):
        vehicle = cls(**params)
    trim, design_vehicle = _trim(_toml.table(root.get("trim", {}), "trim"), vehicle)
    return _channels(root, vehicle, trim, None, design_vehicle)


def _channels(
    root: Mapping[str, Any],
    vehicle: Any,
    trim: Any,
    lin: Any,
    design_vehicle: Any = None,
) -> VehicleScenario:
    """The scenario of the file's channels and run on the plant (a vehicle at ``trim``, its
    blocks cut from ``design_vehicle``'s linearisation; or ``lin``, an LTI plant's)."""
    run = _run(
        _toml.table(root.get("simulation", {}), "simulation"), lin.trim if trim is None else trim
    )
    chans = root.get("channels")
    if not isinstance(chans, list) or not chans:
        raise ConfigError(
            f"channels: expected one or two [[channels]] tables, got {show(chans)}",
            field="channels",
        )
    channels: list[VehicleChannel | BaselineChannel] = []
    fin_keys: list[str] = []  # the key that chose each channel's fin, for the error
    for i, item in enumerate(chans):
        where = f"channels[{i}]"
        t = _toml.table(item, where)
        kind = _toml.choice(_toml.need(t, "kind", where), f"{where}.kind", _KINDS)
        fin_keys.append("kind" if kind != "frsmc" else "block" if "block" in t else "input")
        if kind == "frsmc":
            if lin is None:
                lin = linearize(design_vehicle, trim)
            channels.append(_frsmc_channel(t, where, lin))
        elif isinstance(vehicle, LtiPlant):
            raise ConfigError(
                f"{where}.kind: the baseline autopilot flies a vehicle, not an LTI plant; "
                f"got {kind!r}",
                field=f"{where}.kind",
            )
        else:
            channels.append(
                _baseline_channel(t, where, kind.removeprefix("baseline_"), vehicle, trim)
            )
    _one_per_fin(channels, fin_keys, vehicle if trim is None else vehicle.name)
    channels = _shared_suites(channels)
    if "name" in root:
        run["name"] = _toml.string(root["name"], "name")
    if "description" in root:
        _toml.string(root["description"], "description")
    if "sources" in root:
        for k, v in _toml.table(root["sources"], "sources").items():
            _toml.string(v, f"sources.{k}")
    return VehicleScenario(vehicle, trim, channels, **run)


def _trim(t: Mapping[str, Any], vehicle: VehicleModel) -> tuple[Trim, VehicleModel]:
    """The trim and the vehicle the channels' blocks are linearised on."""
    _toml.check_keys(t, "trim", VEHICLE_SCHEMA["trim"])
    in_current = t.get("in_current", False)
    if not isinstance(in_current, bool):
        raise ConfigError(
            f"trim.in_current: expected true or false, got {show(in_current)}",
            field="trim.in_current",
        )
    # The design's nominal condition is still water (as design_autopilot takes it): the
    # current is the disturbance the autopilot meets.
    design_vehicle = (
        vehicle if in_current else type(vehicle)(**{**vehicle.parameters(), "current_speed": 0.0})
    )
    if "state" in t or "command" in t:
        other = sorted(set(t) & {"rpm", "speed", "heading", "depth"})
        if other or "state" not in t or "command" not in t:
            raise ConfigError(
                f"trim: an explicit trim gives both state ({len(vehicle.state_names)} numbers) "
                f"and command ({len(vehicle.command_names)}), and none of rpm, speed, heading, "
                f"depth; got {sorted(t)}",
                field="trim",
            )
        x = _toml.vector(t["state"], "trim.state")
        u = _toml.vector(t["command"], "trim.command")
        sizes = (("state", x, len(vehicle.state_names)), ("command", u, len(vehicle.command_names)))
        for key, v, n in sizes:
            if v.shape != (n,):
                raise ConfigError(
                    f"trim.{key}: expected {n} numbers, got {v.size}", field=f"trim.{key}"
                )
        x.setflags(write=False)
        u.setflags(write=False)
        res = _check_equilibrium(design_vehicle, x, u, in_current)
        trim = Trim(state=x, command=u, residual=res, iterations=0, vehicle=vehicle.name)
        return trim, design_vehicle
    kw: dict[str, float] = {}
    for key in ("rpm", "speed", "heading", "depth"):
        if key in t:
            kw[key] = _toml.number(t[key], f"trim.{key}")
    if ("rpm" in kw) == ("speed" in kw):
        raise ConfigError(
            "trim: give exactly one of trim.rpm and trim.speed (or state and command)",
            field="trim",
        )
    with _toml.section_errors("trim"):
        return design_vehicle.trim(**kw), design_vehicle


#: The largest residual of an explicit ``[trim]``: the largest ``abs(d(state)/dt)`` over every
#: state but the north and east positions (which a straight run changes), in the states'
#: units per second. A trim found by ``Remus100.trim`` has at most 1e-9; the channels are designed
#: about the trim, so one that is not an equilibrium would fly a design made elsewhere.
TRIM_RESIDUAL_MAX = 1e-6


def _residuals(vehicle: VehicleModel, x: np.ndarray, u: np.ndarray) -> np.ndarray:
    return np.abs(np.asarray(vehicle.rhs(x, u), dtype=float)[2:])


def _check_equilibrium(
    vehicle: VehicleModel, x: np.ndarray, u: np.ndarray, in_current: bool
) -> float:
    r = _residuals(vehicle, x, u)
    res = float(np.max(r)) if np.all(np.isfinite(r)) else math.inf
    if not res <= TRIM_RESIDUAL_MAX:
        worst = vehicle.state_names[2 + int(np.nanargmax(np.where(np.isfinite(r), r, np.inf)))]
        water = "in its current" if in_current else "in still water (trim.in_current = false)"
        raise ConfigError(
            f"trim.state, trim.command: not an equilibrium of the vehicle {water}: "
            f"d{worst}/dt = {res:.3g} at it, above the {TRIM_RESIDUAL_MAX:g} an explicit trim "
            "may have; give trim.rpm or trim.speed to have the trim found",
            field="trim.command",
        )
    return res


def _run(t: Mapping[str, Any], trim: Trim) -> dict[str, Any]:
    _toml.check_keys(t, "simulation", VEHICLE_SCHEMA["simulation"])
    out: dict[str, Any] = {}
    for row in _RUN_ROWS:
        key = row.toml.split(".", 1)[1]
        if key in t:
            out[row.python] = _toml.file_setting(row.kind, t[key], row.toml)
    for key in _HELD:
        if key in t:
            out[key] = _toml.number(t[key], f"simulation.{key}")
    if "start" in t:
        start = _toml.choice(t["start"], "simulation.start", STARTS)
        if "x0" in t:
            raise ConfigError(
                f"simulation.start: give start or x0, not both (start = {start!r})",
                field="simulation.start",
            )
        if start == "rest":
            out["x0"] = np.zeros(len(trim.state))
    if "x0" in out:
        out["x0"] = np.asarray(out["x0"], dtype=float)
    return out


def _frsmc_channel(t: Mapping[str, Any], where: str, lin: Any) -> VehicleChannel:
    _toml.check_keys(t, where, VEHICLE_SCHEMA["channels[].frsmc"], note="kind = 'frsmc'")
    names: dict[str, Any] = {}
    if "block" in t:
        block = _toml.choice(t["block"], f"{where}.block", tuple(BLOCKS))
        clash = sorted(set(t) & {"states", "input", "output"})
        if clash:
            raise ConfigError(
                f"{where}.{clash[0]}: give block = {block!r} or states, input and output, not both",
                field=f"{where}.{clash[0]}",
            )
        states, fin, output = BLOCKS[block]
    else:
        for key in ("states", "input", "output"):
            _toml.need(t, key, where)
        states = tuple(_toml.string_list(t["states"], f"{where}.states"))
        known = lin.vehicle.state_names
        for k, s in enumerate(states):
            if s not in known:
                raise ConfigError(
                    f"{where}.states[{k}]: {s!r} is not a state of the plant ({', '.join(known)})",
                    field=f"{where}.states[{k}]",
                )
        fin = channel_fin(
            _toml.string(t["input"], f"{where}.input"), f"{where}.input", lin.trim.vehicle
        )
        output = _toml.string(t["output"], f"{where}.output")
    if "plant" in t:
        plant = _explicit_plant(_toml.table(t["plant"], f"{where}.plant"), where, states)
        names = {"states": states, "input": fin, "output": output}
    else:
        try:
            with warnings.catch_warnings():
                # A block's slow zero (the steering block's sway zero): cancelled on purpose,
                # as design_autopilot does; docs/vehicles.md explains it.
                warnings.simplefilter("ignore", FrsmcWarning)
                plant = lin.subsystem(states, fin, output, warn=False)
        except ConfigError as exc:
            raise _under(exc, where) from None
    _toml.need(t, "design", where)
    _toml.need(t, "reference", where)
    schedule_t = None
    design_t = _toml.table(t["design"], f"{where}.design")
    if "schedule" in design_t:  # the speed schedule the surface is taken from (below)
        schedule_t = _toml.table(design_t["schedule"], f"{where}.design.schedule")
        t = {**t, "design": {k: v for k, v in design_t.items() if k != "schedule"}}
    try:
        kw: dict[str, Any] = _lin.channel_law(t, f"{where}.", plant, {}, _channel_field)
    except ConfigError as exc:  # a reference model names its own fields reference.<key>
        if not (exc.field or "").startswith("reference"):
            raise
        raise _under(exc, where) from None
    design = kw["design"]
    if design.g.shape != (len(states),):
        raise ConfigError(
            f"{where}.design: a design of order {design.g.shape[0]} for a channel on "
            f"{len(states)} states ({', '.join(states)})",
            field=f"{where}.design",
        )
    if schedule_t is not None:
        kw["design"] = _scheduled(design, schedule_t, f"{where}.design.schedule")
    if "name" in t:
        kw["name"] = _toml.string(t["name"], f"{where}.name")
    kw.update(_lin.estimation(t, f"{where}."))
    try:
        return VehicleChannel(plant, **names, **kw)
    except ConfigError as exc:  # a channel's own check: its field as the file's key
        k = int(where.removeprefix("channels[").removesuffix("]"))
        inside = type(exc)(f"{where}.{exc}", field=f"{where}.{exc.field}")
        raise renamed(inside, "toml", [VehicleChannel] * (k + 1)) from None


def _scheduled(fresh: Any, t: Mapping[str, Any], path: str) -> Any:
    """The surface of a channel designed across the speed envelope
    (``design_autopilot(schedule="speed")``): the file's design at the trim, its ``g`` and
    ``lambda`` the schedule's at ``speed``, carrying the schedule (its grid, each point's
    model and surface) as the core's law reads it."""
    from .schedule import ChannelSchedule, check_grid, scheduled_surface

    _toml.check_keys(t, path, VEHICLE_SCHEMA["channels[].design.schedule"])
    for key in _SCHEDULE_KEYS:
        _toml.need(t, key, path)
    arrays: dict[str, Any] = {}
    for key in ("speeds", "A", "b", "g", "lam", "gb", "limits"):
        a = np.asarray(_toml.field_value(t[key], f"{path}.{key}"), dtype=object)
        if not all(isinstance(x, float) for x in a.ravel()):
            raise ConfigError(
                f"{path}.{key}: expected an array of numbers (of equal rows), got {show(t[key])}",
                field=f"{path}.{key}",
            )
        arrays[key] = a.astype(float)
    n = arrays["speeds"].shape
    k = fresh.g.shape[0]
    shapes = {"A": (*n, k, k), "b": (*n, k), "g": (*n, k), "lam": n, "gb": n, "limits": (*n, 2)}
    check_grid(arrays["speeds"], f"{path}.speeds")
    for key, shape in shapes.items():
        if arrays[key].shape != shape:
            raise ConfigError(
                f"{path}.{key}: expected shape {shape} (one per grid speed), got "
                f"{arrays[key].shape}",
                field=f"{path}.{key}",
            )
    ch = ChannelSchedule(
        name=_toml.string(t["name"], f"{path}.name"),
        states=tuple(_toml.string_list(t["states"], f"{path}.states")),
        **arrays,
    )
    return scheduled_surface(fresh, ch, _toml.number(t["speed"], f"{path}.speed"), path)


def _channel_field(row: Any, path: str) -> str:
    """A channel's field of a law setting's row (refused if a channel has none)."""
    name = _CHANNEL_NAME.get(row.python, row.python)
    if name not in _CHANNEL_FIELDS:
        raise ConfigError(f"{path}: not available on a channel", field=path)
    return str(name)


def _explicit_plant(t: Mapping[str, Any], where: str, states: tuple[str, ...]) -> Any:
    _toml.check_keys(t, f"{where}.plant", VEHICLE_SCHEMA["channels[].plant"])
    for key in ("A", "b", "c"):
        _toml.need(t, key, f"{where}.plant")
    A = _toml.matrix(t["A"], f"{where}.plant.A")
    b = _toml.vector(t["b"], f"{where}.plant.b")
    c = _toml.vector(t["c"], f"{where}.plant.c")
    extra = {}
    if "A_nominal" in t:
        extra["A_nominal"] = _toml.matrix(t["A_nominal"], f"{where}.plant.A_nominal")
    if b.shape != (len(states),):
        raise ConfigError(
            f"{where}.plant.b: expected {len(states)} values (one per state of "
            f"{', '.join(states)}), got {b.size}",
            field=f"{where}.plant.b",
        )
    with _toml.section_errors(f"{where}.plant"):
        return Plant(A, b, c, **extra)


def _shared_suites(
    channels: list[VehicleChannel | BaselineChannel],
) -> list[VehicleChannel | BaselineChannel]:
    """The channels with equal suites sharing one: a suite is checked once, against the
    states of every channel that reads it (frsmc.sensors.check_channel_sensors), as the
    scenario that was written had it (design_autopilot's channels share their suite)."""
    seen: list[Any] = []
    out: list[VehicleChannel | BaselineChannel] = []
    for c in channels:
        suite = c.sensors
        if suite is not None:
            same = next((x for x in seen if x == suite), None)
            if same is None:
                seen.append(suite)
            else:
                c = dataclasses.replace(c, sensors=same)
        out.append(c)
    return out


def _baseline_channel(
    t: Mapping[str, Any], where: str, kind: str, vehicle: Any, trim: Trim
) -> BaselineChannel:
    _toml.check_keys(
        t, where, VEHICLE_SCHEMA[f"channels[].baseline_{kind}"], note=f"kind = 'baseline_{kind}'"
    )
    gains_t = _toml.table(t.get("gains", {}), f"{where}.gains")
    _toml.check_keys(gains_t, f"{where}.gains", VEHICLE_SCHEMA[f"channels[].gains.{kind}"])
    gains = {k: _toml.number(v, f"{where}.gains.{k}") for k, v in gains_t.items()}
    with _toml.section_errors(f"{where}.gains"):
        autopilot = BaselineAutopilot(**gains)
    kw: dict[str, Any] = {}
    if "sample_time" in t:
        kw["sample_time"] = _toml.number(t["sample_time"], f"{where}.sample_time")
    if "name" in t:
        kw["name"] = _toml.string(t["name"], f"{where}.name")
    setpoint = _toml.number(_toml.need(t, "setpoint", where), f"{where}.setpoint")
    kw.update(_lin.estimation(t, f"{where}."))
    if "plant" in t:
        kw["plant"] = _baseline_plant(_toml.table(t["plant"], f"{where}.plant"), where)
    elif "sensors" in t:  # the estimator's block: as baseline_scenario cuts it by default
        kw["plant"] = default_blocks(vehicle, trim)[kind]
    return BaselineChannel(kind, setpoint, autopilot, **kw)


def _baseline_plant(t: Mapping[str, Any], where: str) -> Any:
    """A baseline channel's estimator block given explicitly (``[channels.plant]``)."""
    from .linearize import VehiclePlant

    path = f"{where}.plant"
    _toml.check_keys(t, path, VEHICLE_SCHEMA["channels[].baseline_plant"])
    for key in ("A", "b", "c", "states"):
        _toml.need(t, key, path)
    extra: dict[str, Any] = {"states": tuple(_toml.string_list(t["states"], f"{path}.states"))}
    if "A_nominal" in t:
        extra["A_nominal"] = _toml.matrix(t["A_nominal"], f"{path}.A_nominal")
    for key in ("input", "output"):
        if key in t:
            extra[key] = _toml.string(t[key], f"{path}.{key}")
    with _toml.section_errors(path):
        return VehiclePlant(
            _toml.matrix(t["A"], f"{path}.A"),
            _toml.vector(t["b"], f"{path}.b"),
            _toml.vector(t["c"], f"{path}.c"),
            **extra,
        )


def _one_per_fin(
    channels: list[VehicleChannel | BaselineChannel], keys: list[str], vehicle: Any
) -> None:
    fins: dict[str, int] = {}
    for i, c in enumerate(channels):
        _, fin, _, _ = c.resolved(f"channels[{i}]", vehicle)
        fin = fin.removesuffix("_c")
        if fin in fins:
            key = keys[i]
            raise ConfigError(
                f"channels[{i}].{key}: {fin} is already driven by channels[{fins[fin]}]; one "
                "channel per fin",
                field=f"channels[{i}].{key}",
            )
        fins[fin] = i


def _under(exc: ConfigError, where: str) -> ConfigError:
    field = exc.field or ""
    new = f"{where}.{field}" if field else where
    msg = str(exc)
    msg = f"{where}.{msg}" if field and msg.startswith(field) else f"{where}: {msg}"
    return type(exc)(msg, field=new)


# ---------------------------------------------------------------- writing


def dumps_vehicle_scenario(scenario: VehicleScenario) -> str:
    """A vehicle scenario as the text of a TOML file; loading it gives the same run, bit for
    bit.

    Parameters
    ----------
    scenario : VehicleScenario
        The scenario. A channel whose block is the linearisation of the file's vehicle and
        trim is written by its states, input and output (and a root-locus design by its
        ``zeta``, ``wn``); any other by its matrices and surface coefficients.

    Returns
    -------
    str

    Raises
    ------
    ConfigError
        A part that has no file form (a reference of your own class).
    """
    s = scenario
    lines = [
        "# Written by frsmc.scenario_file.dumps_scenario (schema: docs/scenario-files.md, "
        '"Vehicle scenarios").',
        f"name = {_toml.toml_value(s.name)}",
    ]
    tables: list[tuple[str, dict[str, Any]]]
    if isinstance(s.vehicle, LtiPlant):
        lin: Any = _LtiCut(s.vehicle, s.trim)
        tables = [("plant", _plant_table(s.vehicle)), ("simulation", _run_table(s))]
    else:
        defaults = type(s.vehicle).defaults()
        vehicle = {} if isinstance(s.vehicle, Remus100) else {"model": s.vehicle.name}
        vehicle |= {
            k: _toml.plain(v)
            for k, v in s.vehicle.parameters().items()
            if v is not None and v != defaults.get(k)
        }
        trim_t, lin = _trim_table(s)
        tables = [("vehicle", vehicle), ("trim", trim_t), ("simulation", _run_table(s))]
    for name, body in tables:
        lines += ["", f"[{name}]", *_toml.assignments(body)]
    lines += _lin.disturbance_lines(getattr(s.vehicle, "disturbances", ()))
    for i, c in enumerate(s.channels):
        lines += ["", "[[channels]]"]
        body, subs = _channel_tables(c, f"channels[{i}]", lin, s)
        keys, estimation = _lin.estimation_tables(c, f"channels[{i}]")
        body |= keys
        subs += estimation
        lines += _toml.assignments(body)
        for sub, st in subs:
            lines += ["", f"[channels.{sub}]"]
            lines += _toml.assignments(st)
    return "\n".join(lines) + "\n"


def _plant_table(p: LtiPlant) -> dict[str, Any]:
    """The ``[plant]`` of an LTI plant: what differs from its defaults."""
    t: dict[str, Any] = {"A": _toml.plain(p.A), "B": _toml.plain(p.B)}
    if not _same(p.C, np.eye(p.n)):
        t["C"] = _toml.plain(p.C)
    if not _same(p.A_nominal, p.A):
        t["A_nominal"] = _toml.plain(p.A_nominal)
    default = LtiPlant(p.A, p.B, p.C)
    for key in ("state_names", "input_names", "output_names"):
        if getattr(p, key) != getattr(default, key):
            t[key] = list(getattr(p, key))
    return t


def _same(a: Any, b: Any) -> bool:
    return bool(np.array_equal(np.asarray(a), np.asarray(b)))


def _trim_table(s: VehicleScenario) -> tuple[dict[str, Any], Any]:
    """The ``[trim]`` that rebuilds the scenario's trim bit for bit, and the linearisation
    its channels' blocks would be cut from."""
    tr = s.trim
    heading = float(tr.state[s.vehicle.state_names.index("psi")])
    depth = float(tr.state[s.vehicle.state_names.index("z")])
    still = type(s.vehicle)(**{**s.vehicle.parameters(), "current_speed": 0.0})
    for in_current, v in ((False, still), (True, s.vehicle)):
        for key, value in (("rpm", tr.rpm), ("speed", tr.speed)):
            try:
                found = v.trim(**{key: value}, heading=heading, depth=depth)
            except ConfigError:
                continue
            if _same(found.state, tr.state) and _same(found.command, tr.command):
                t: dict[str, Any] = {key: value}
                if heading:
                    t["heading"] = heading
                if depth:
                    t["depth"] = depth
                if in_current:
                    t["in_current"] = True
                return t, linearize(v, found)
    t = {"state": _toml.plain(tr.state), "command": _toml.plain(tr.command)}
    x, u = np.asarray(tr.state, dtype=float), np.asarray(tr.command, dtype=float)
    if np.max(_residuals(still, x, u)) > np.max(_residuals(s.vehicle, x, u)):
        t["in_current"] = True  # a trim in the vehicle's current: checked in it when read
        return t, linearize(s.vehicle, tr)
    return t, linearize(still, tr)


def _run_table(s: VehicleScenario) -> dict[str, Any]:
    out: dict[str, Any] = {}
    defaults = {f.name: f.default for f in dataclasses.fields(VehicleScenario)}
    for row in _RUN_ROWS:
        v = getattr(s, row.python)
        if v is None:
            continue
        if row.python == "x0":
            x0 = np.asarray(v, dtype=float)
            if not x0.any() and not np.signbit(x0).any():
                out["start"] = "rest"
            elif not _same(x0, s.trim.state):
                out["x0"] = _toml.plain(x0)
            continue
        if not (type(v) is type(defaults[row.python]) and v == defaults[row.python]):
            out[row.toml.split(".", 1)[1]] = _toml.plain(v)
    for key in _HELD:
        v = getattr(s, key)
        if v is not None:
            out[key] = float(v)
    return out


def _baseline_block(c: BaselineChannel, s: VehicleScenario) -> dict[str, Any] | None:
    """The ``[channels.plant]`` of a baseline channel's estimator block; None when it has
    none or it is the block the reader cuts by default (the steering or diving block at the
    trim in still water, as baseline_scenario cuts it)."""
    p = c.plant
    if p is None:
        return None
    default = default_blocks(s.vehicle, s.trim)[c.kind] if c.sensors is not None else None
    if default is not None and all(
        _same(getattr(p, k), getattr(default, k)) for k in _BASELINE_PLANT_KEYS
    ):
        return None
    block = {k: _toml.plain(getattr(p, k)) for k in ("A", "b", "c")}
    if not _same(p.A_nominal, p.A):
        block["A_nominal"] = _toml.plain(p.A_nominal)
    block["states"] = [str(x) for x in getattr(p, "states", ())]
    for key in ("input", "output"):
        if getattr(p, key, ""):
            block[key] = str(getattr(p, key))
    return block


def _channel_tables(
    c: VehicleChannel | BaselineChannel, where: str, lin: Any, s: VehicleScenario
) -> tuple[dict[str, Any], list[tuple[str, dict[str, Any]]]]:
    if isinstance(c, BaselineChannel):
        body: dict[str, Any] = {"kind": f"baseline_{c.kind}", "setpoint": float(c.setpoint)}
        if c.name is not None:
            body["name"] = c.name
        if c.sample_time != 0.02:
            body["sample_time"] = float(c.sample_time)
        mine = c.autopilot.to_config()[c.kind]
        published = BaselineAutopilot().to_config()[c.kind]
        gains = {k: v for k, v in mine.items() if v != published[k]}
        subs_b: list[tuple[str, dict[str, Any]]] = [("gains", gains)] if gains else []
        estimator_block = _baseline_block(c, s)
        if estimator_block is not None:
            subs_b.append(("plant", estimator_block))
        return body, subs_b
    states, fin, output, _ = c.resolved(where, lin.trim.vehicle)
    body = {"kind": "frsmc"}
    if c.name is not None:
        body["name"] = c.name
    subs: list[tuple[str, dict[str, Any]]] = []
    block = next((b for b, spec in BLOCKS.items() if spec == (states, fin, output)), None)
    cut = None
    if fin in lin.vehicle.state_names or fin in lin.vehicle.command_names:
        try:
            cut = lin.subsystem(states, fin, output, warn=False)
        except ConfigError:
            cut = None
    from_lin = (
        cut is not None
        and _same(cut.A, c.plant.A)
        and _same(cut.A_nominal, c.plant.A_nominal)
        and _same(cut.b, c.plant.b)
        and _same(cut.c, c.plant.c)
        and (c.output is None or c.output == output)
    )
    if from_lin and block is not None:
        body["block"] = block
    else:
        body.update({"states": list(states), "input": fin, "output": output})
    if not from_lin:
        p: dict[str, Any] = {
            "A": _toml.plain(c.plant.A),
            "b": _toml.plain(c.plant.b),
            "c": _toml.plain(c.plant.c),
        }
        if not _same(c.plant.A_nominal, c.plant.A):
            p["A_nominal"] = _toml.plain(c.plant.A_nominal)
        subs.append(("plant", p))
    steps = getattr(c.design, "steps", None)
    if isinstance(steps, RootLocusSteps) and from_lin:
        design = {"method": "root_locus", "zeta": steps.zeta, "wn": steps.wn}
        design["far_factor"] = steps.far_factor
    else:
        g = np.asarray(c.design.g, dtype=float)
        design = {
            "method": "explicit",
            "g": _toml.plain(g),
            "lambda": float(c.design.lam),
            "kind": getattr(c.design, "kind", "integral"),
        }
    subs.append(("design", design))
    schedule = getattr(c.design, "schedule", None)
    if schedule is not None:  # a surface taken from a speed schedule, carrying it
        subs.append(
            ("design.schedule", {**schedule.to_dict(), "speed": float(c.design.speed)})  # type: ignore[attr-defined]
        )
    controller: dict[str, Any] = {}
    if isinstance(c.switching, Sign):
        controller["switching"] = "sign"
    else:
        controller["boundary_layer"] = float(c.switching.phi)  # type: ignore[attr-defined]
    law: dict[str, dict[str, Any]] = {t: {} for t in _LAW_TABLES}
    channel_defaults = {f.name: f.default for f in dataclasses.fields(VehicleChannel)}
    for row in _LAW_ROWS:
        name = _CHANNEL_NAME.get(row.python, row.python)
        if name not in _CHANNEL_FIELDS:
            continue
        v = getattr(c, name)
        if v is None or (type(v) is type(channel_defaults[name]) and v == channel_defaults[name]):
            continue
        table, key = row.toml.split(".", 1)
        law[table][key] = _toml.plain(v)
    controller.update(law["controller"])
    subs.append(("controller", controller))
    gain = {"type": toml_type(type(c.gain))}
    for f in dataclasses.fields(c.gain):  # type: ignore[arg-type]
        if field_kind(f) != "tuner":
            gain[f.name] = _toml.plain(getattr(c.gain, f.name))
    subs.append(("controller.gain", gain))
    if isinstance(c.gain, FuzzyGain):
        tuner = _toml.plain(c.gain.tuner.to_config())
        default = FuzzyTuner().to_config()
        changed = {k: v for k, v in tuner.items() if v != default[k]}
        if changed:
            subs.append(("tuner", changed))
    subs.append(("reference", _lin.part_table(c.reference)))
    for table in ("actuator", "sensor"):
        if law[table]:
            subs.append((table, law[table]))
    return body, subs
