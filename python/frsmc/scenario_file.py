"""Scenarios as TOML files (schema: ``docs/scenario-files.md``): read into a
:class:`frsmc.Scenario` and written back.

The file's keys come from the same declarations as the Python API: the scenario's settings
(:mod:`frsmc.schema`: ``simulation.dt``, ``controller.sample_time``, ``actuator.max_abs``, ...)
and the fields of each variant class (references, disturbances, profiles, gains). Every table's
keys are checked; an unknown key is a :class:`frsmc.ConfigError` naming it with its table path
(``"tuner.rulez"``, ``"disturbances[1].vectr"``). Values are checked for their type here and
for their range by the core, whose errors name the file's keys (``simulation.dt``,
``plant.A[1][2]``), so a file that loads also runs.

Example
-------
>>> from frsmc.scenario_file import load_scenario
>>> scenario = load_scenario("examples/paper_steering.toml")  # doctest: +SKIP
>>> frsmc.simulate(scenario)  # doctest: +SKIP
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from . import _frsmc, _toml
from ._format import show
from ._parts import Part, by_toml_type, field_kind, toml_type
from ._toml import MAX_FILE_BYTES, MAX_KEY_PARTS, parse_toml
from .design import (
    ClassicSteps,
    PlaceSteps,
    RootLocusSteps,
    classic_surface,
    explicit_surface,
    place_surface,
    root_locus_design,
)
from .errors import ConfigError
from .law import GAINS, BoundaryLayer, FuzzyGain, Sign
from .plant import Plant
from .scenario import SETTINGS, Scenario, to_config
from .schema import renamed, user_error
from .signals import DISTURBANCES, PROFILES, REFERENCES, ReferenceModel
from .system import System, as_system
from .tuner import FuzzyTuner

if TYPE_CHECKING:
    from .vehicles.scenario import VehicleScenario


__all__ = [
    "load_scenario",
    "loads_scenario",
    "scenario_from_dict",
    "dumps_scenario",
    "save_scenario",
    "parse_toml",
    "SCHEMA",
    "MAX_FILE_BYTES",
    "MAX_KEY_PARTS",
]

_MISSING: Any = object()
_LABELS = ("state_names", "state_units", "input_name", "input_unit", "output_name")
_DESIGN_KEYS = {
    "root_locus": ("method", "zeta", "wn", "far_factor"),
    "place": ("method", "poles"),
    "classic": ("method", "poles"),
    "explicit": ("method", "g", "lambda", "kind"),
}


# The references of a file: the core's kinds, and the reference model shaped in Python.
# (ReferenceModel is not a Part but has its fields and its toml_type, all the reader uses.)
_REFERENCE_TYPES: tuple[type[Part], ...] = (*REFERENCES, ReferenceModel)  # type: ignore[assignment]


def _setting_keys(table: str) -> set[str]:
    return {row.toml.split(".", 1)[1] for row in SETTINGS if row.toml.startswith(table + ".")}


def _variant_keys(cls: type[Part]) -> frozenset[str]:
    return frozenset(
        {"type"} | {f.name for f in dataclasses.fields(cls) if field_kind(f) != "tuner"}  # type: ignore[arg-type]
    )


#: Allowed keys of every table, by table path (``[]`` marks an element of an array of tables,
#: ``.<type>`` the keys that depend on the ``type`` key), from the scenario's settings and the
#: variant classes. docs/scenario-files.md documents them.
SCHEMA: dict[str, frozenset[str]] = {
    "": frozenset(
        {
            "name",
            "description",
            "plant",
            "design",
            "controller",
            "tuner",
            "reference",
            "disturbances",
            "actuator",
            "sensor",
            "sensors",
            "estimator",
            "simulation",
            "sources",
        }
    ),
    "plant": frozenset({"A", "b", "c", "A_nominal", *_LABELS}),
    **{f"design.{m}": frozenset(keys) for m, keys in _DESIGN_KEYS.items()},
    "controller": frozenset({"gain", "switching", "boundary_layer", *_setting_keys("controller")}),
    **{f"controller.gain.{toml_type(c)}": _variant_keys(c) for c in GAINS},
    "tuner": frozenset(f.name for f in dataclasses.fields(FuzzyTuner)),
    **{f"reference.{toml_type(c)}": _variant_keys(c) for c in _REFERENCE_TYPES},
    **{f"disturbances[].{toml_type(c)}": _variant_keys(c) for c in DISTURBANCES},
    **{f"profile.{toml_type(c)}": _variant_keys(c) for c in PROFILES},
    "actuator": frozenset(_setting_keys("actuator")),
    "sensor": frozenset(_setting_keys("sensor")),
    "simulation": frozenset(_setting_keys("simulation")),
}


# ---------------------------------------------------------------- public loaders


def load_scenario(path: str | Path) -> Scenario | VehicleScenario:
    """Read a TOML scenario file.

    Parameters
    ----------
    path : str or Path
        The file (schema: ``docs/scenario-files.md``): a linear scenario, or a vehicle
        scenario (a file with ``[vehicle]`` or ``[[channels]]``).

    Returns
    -------
    Scenario or frsmc.vehicles.VehicleScenario

    Raises
    ------
    ConfigError
        The file is missing, is not UTF-8 or not TOML, has an unknown key or a bad value (the
        message names the key with its table path, and the file).
    DesignError
        The ``[design]`` cannot be made (a ``ConfigError`` too).
    """
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            raise ConfigError(
                f"file: {str(p)!r} is {size} bytes; a scenario file is at most "
                f"{MAX_FILE_BYTES} bytes (a long table belongs in a data file)",
                field="file",
            )
        raw = p.read_bytes()
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ConfigError(f"file: cannot read {str(p)!r} ({reason})", field="file") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            f"file: {str(p)!r} is not UTF-8 text (byte {exc.start} is "
            f"{raw[exc.start : exc.start + 1]!r}); TOML files are UTF-8",
            field="file",
        ) from None
    return loads_scenario(text, source=str(p))


def loads_scenario(text: str, *, source: str = "<string>") -> Scenario | VehicleScenario:
    """Parse a TOML scenario from a string; see :func:`load_scenario`.

    Parameters
    ----------
    text : str
        TOML text.
    source : str
        Where it came from, for error messages.

    Returns
    -------
    Scenario or frsmc.vehicles.VehicleScenario
    """
    return scenario_from_dict(parse_toml(text, source=source), source=source)


def scenario_from_dict(
    data: Mapping[str, Any], *, source: str = "<dict>"
) -> Scenario | VehicleScenario:
    """Build a scenario from the parsed TOML tables (plain dicts and lists).

    Parameters
    ----------
    data : mapping
        As :func:`tomllib.loads` returns it.
    source : str
        Where it came from, for error messages.

    Returns
    -------
    Scenario or frsmc.vehicles.VehicleScenario
        Already validated by the core (``frsmc._frsmc.validate``). A file with a
        ``[vehicle]`` table or ``[[channels]]`` is a vehicle scenario
        (:mod:`frsmc.vehicles.scenario_file`).
    """
    from .guidance import is_mission_file, mission_scenario_from_dict
    from .vehicles.scenario_file import is_vehicle_file, vehicle_scenario_from_dict

    if is_mission_file(data):  # [[waypoints]]: a mission (frsmc.guidance)
        return mission_scenario_from_dict(dict(data), source=source)  # type: ignore[no-any-return]
    if is_vehicle_file(data):
        return vehicle_scenario_from_dict(data, source=source)
    try:
        scenario = _build(data)
        try:
            config = to_config(scenario)
        except ConfigError as exc:  # a Python-side check, in the file's words
            raise renamed(exc, "toml") from None
        try:
            _frsmc.validate(config)
        except ConfigError as exc:  # the core's path, in the file's words (one table)
            raise user_error(exc, "toml") from None
    except ConfigError as exc:
        raise type(exc)(f"{exc} (in {source})", field=exc.field) from None
    return scenario


# ---------------------------------------------------------------- building


def _build(data: Mapping[str, Any]) -> Scenario:
    root = _toml.table(data, "")
    _toml.check_keys(root, "", SCHEMA[""])
    for required in ("plant", "design", "reference"):
        if required not in root:
            raise ConfigError(f"{required}: the [{required}] table is required", field=required)

    plant_t = _toml.table(root["plant"], "plant")
    _toml.check_keys(plant_t, "plant", SCHEMA["plant"])
    plant = _plant(plant_t)
    labels = _labels(plant_t, plant.n)

    # the one channel's law, read as a channel file reads each of its channels'
    fields: dict[str, Any] = {"plant": plant, **labels, **channel_law(root, "", plant, labels)}
    fields["disturbances"] = disturbances(root, labels)
    fields.update(estimation(root, ""))
    if "simulation" in root:
        sim = _toml.table(root["simulation"], "simulation")
        _toml.check_keys(sim, "simulation", SCHEMA["simulation"])
        for row in SETTINGS:
            table, key = row.toml.split(".", 1)
            if table == "simulation" and key in sim:
                fields[row.python] = _toml.file_setting(row.kind, sim[key], row.toml)
    if "name" in root:
        fields["name"] = _toml.string(root["name"], "name")
    if "description" in root:
        _toml.string(root["description"], "description")
    if "sources" in root:
        src = _toml.table(root["sources"], "sources")
        fields["sources"] = {str(k): _toml.string(v, f"sources.{k}") for k, v in src.items()}
    return Scenario(**fields)


def disturbances(root: Mapping[str, Any], labels: Mapping[str, Any]) -> tuple[Any, ...]:
    """The ``[[disturbances]]`` of a file (the single loop's, or an LTI plant's in a channel
    file): the one reader of them."""
    dist = root.get("disturbances", [])
    if not isinstance(dist, list):
        raise ConfigError(
            f"disturbances: expected an array of tables ([[disturbances]]), got {show(dist)}",
            field="disturbances",
        )
    return tuple(
        _variant(item, f"disturbances[{i}]", "disturbances[]", labels)
        for i, item in enumerate(dist)
    )


def disturbance_lines(terms: Any) -> list[str]:
    """The ``[[disturbances]]`` tables of ``terms``: the one writer of them."""
    lines: list[str] = []
    for d in terms:
        lines += ["", "[[disturbances]]"]
        lines += _toml.assignments(part_table(d))
    return lines


def estimation(t: Mapping[str, Any], prefix: str) -> dict[str, Any]:
    """A channel's ``sensors`` and ``estimator`` (``[sensors]``, ``[sensors.<kind>]``,
    ``estimator = "kalman"`` or ``[estimator]``; docs/scenario-files.md, "Sensors and
    estimators"): the one reader of them for every kind of file. ``prefix`` is the path of
    ``t`` with its dot (``"channels[0]."``; empty at the top).

    Returns
    -------
    dict
        The keyword arguments ``sensors`` and ``estimator``, those given.
    """
    from .estimators import estimator_from_file
    from .sensors import suite_from_table

    out: dict[str, Any] = {}
    if "sensors" in t:
        out["sensors"] = suite_from_table(t["sensors"], f"{prefix}sensors")
    if "estimator" in t:
        out["estimator"] = estimator_from_file(t["estimator"], f"{prefix}estimator")
    return out


def estimation_tables(part: Any, where: str) -> tuple[dict[str, Any], list[tuple[str, Any]]]:
    """What a file writes of a part's (a loop's, a channel's) ``sensors`` and ``estimator``
    (:func:`estimation`'s inverse): the keys of its own table (``estimator = "kalman"``, an
    estimator given by its name) and its sub-tables (``sensors``, ``sensors.compass``, ...,
    ``estimator``). ``where`` is the part's field (``channels[0]``; empty for a loop)."""
    from .estimators import estimator_entry
    from .sensors import suite_tables

    dot = f"{where}." if where else ""
    keys: dict[str, Any] = {}
    tables: list[tuple[str, Any]] = []
    sensors = getattr(part, "sensors", None)
    if sensors is not None:
        tables += suite_tables(sensors, f"{dot}sensors")
    estimator = getattr(part, "estimator", None)
    if estimator is not None:
        entry = estimator_entry(estimator, f"{dot}estimator")
        if isinstance(entry, str):
            keys["estimator"] = entry
        else:
            tables.append(("estimator", entry))
    return keys, tables


#: The law's settings of a channel, by TOML table (rows of :data:`frsmc.schema.LAW` as a
#: scenario declares them): what :func:`channel_law` reads.
LAW_TABLES = ("controller", "actuator", "sensor")
LAW_ROWS = tuple(row for row in SETTINGS if row.toml.split(".", 1)[0] in LAW_TABLES)


def channel_law(
    t: Mapping[str, Any],
    prefix: str,
    plant: Plant,
    labels: Mapping[str, Any],
    field: Callable[[Any, str], str] = lambda row, path: str(row.python),
) -> dict[str, Any]:
    """One channel's law from its tables: ``[design]``, ``[controller]`` (and ``[tuner]``),
    ``[reference]`` and the law's settings (:data:`LAW_ROWS`, in ``[controller]``,
    ``[actuator]``, ``[sensor]``). A single-loop file has them at its top (``prefix`` empty),
    a channel file (``frsmc.vehicles.scenario_file``) under each ``[[channels]]`` (``prefix``
    ``"channels[0]."``): the one reader of a channel for every kind of file.

    Parameters
    ----------
    t : mapping
        The tables (``design`` and ``reference`` required, checked by the caller).
    prefix : str
        The path of ``t`` with its dot, for errors.
    plant : Plant
        The block the design is made on.
    labels : mapping
        Names a reference may use (the single loop's state names).
    field : callable
        The channel's field of a setting's row (``(row, path) -> name``; it raises when the
        channel has none).

    Returns
    -------
    dict
        Keyword arguments of the channel: ``design``, ``reference``, ``gain``,
        ``switching`` when given, and the settings given.
    """
    kw: dict[str, Any] = {
        "design": _design(_toml.table(t["design"], f"{prefix}design"), plant, f"{prefix}design")
    }
    kw["reference"] = _variant(t["reference"], f"{prefix}reference", "reference", labels)
    kw.update(_controller(t, prefix))
    for table in LAW_TABLES[1:]:  # [controller]'s keys: checked by _controller
        if table in t:
            _toml.check_keys(
                _toml.table(t[table], f"{prefix}{table}"), f"{prefix}{table}", SCHEMA[table]
            )
    for row in LAW_ROWS:
        table, key = row.toml.split(".", 1)
        if table in t and key in t[table]:
            path = f"{prefix}{row.toml}"
            kw[field(row, path)] = _toml.file_setting(row.kind, t[table][key], path)
    return kw


def _plant(t: Mapping[str, Any]) -> Plant:
    for key in ("A", "b", "c"):
        if key not in t:
            raise ConfigError(f"plant.{key}: required", field=f"plant.{key}")
    A = _toml.matrix(t["A"], "plant.A")
    b = _toml.vector(t["b"], "plant.b")
    c = _toml.vector(t["c"], "plant.c")
    nominal = (
        {"A_nominal": _toml.matrix(t["A_nominal"], "plant.A_nominal")} if "A_nominal" in t else {}
    )
    with _toml.section_errors("plant"):
        return Plant(A, b, c, **nominal)


def _labels(t: Mapping[str, Any], n: int) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key in ("state_names", "state_units"):
        if key in t:
            names = _toml.string_list(t[key], f"plant.{key}")
            if len(names) != n:
                raise ConfigError(
                    f"plant.{key}: expected {n} names (one per state), got {len(names)}: "
                    f"{show(names)}",
                    field=f"plant.{key}",
                )
            out[key] = tuple(names)
    for key in ("input_name", "input_unit", "output_name"):
        if key in t:
            out[key] = _toml.string(t[key], f"plant.{key}")
    return out


_METHOD_BY_KEY = (
    ("zeta", "root_locus"),
    ("wn", "root_locus"),
    ("poles", "place"),
    ("g", "explicit"),
)


def _design(t: Mapping[str, Any], plant: Plant, path: str = "design") -> Any:
    """The surface a ``[design]`` table asks for, on the plant's nominal model; errors name
    ``path.<key>`` (``design.zeta``, ``channels[1].design.zeta``)."""
    method: str | None
    if "method" in t:
        method = _toml.choice(t["method"], f"{path}.method", tuple(_DESIGN_KEYS))
    else:
        method = next((m for key, m in _METHOD_BY_KEY if key in t), None)
        if method is None:
            raise ConfigError(
                f"{path}: give method = 'root_locus' (zeta, wn), 'place' (poles), 'classic' "
                "(poles) or 'explicit' (g, lambda); got none of zeta, wn, poles, g",
                field=path,
            )
    _toml.check_keys(t, path, SCHEMA[f"design.{method}"], note=f"method = {method!r}")
    A, b, c = plant.A_nominal, plant.b, plant.c
    with _toml.section_errors(path):
        if method == "root_locus":
            kw = {
                key: _toml.number(_toml.need(t, key, path), f"{path}.{key}")
                for key in ("zeta", "wn")
            }
            if "far_factor" in t:
                kw["far_factor"] = _toml.number(t["far_factor"], f"{path}.far_factor")
            return root_locus_design(A, b, c, **kw)
        if method == "place":
            return place_surface(A, b, c, _poles(_toml.need(t, "poles", path), f"{path}.poles"))
        if method == "classic":
            return classic_surface(A, b, _poles(_toml.need(t, "poles", path), f"{path}.poles"))
        g = _toml.vector(_toml.need(t, "g", path), f"{path}.g")
        lam = _toml.number(_toml.need(t, "lambda", path), f"{path}.lambda")
        kind = _toml.choice(t.get("kind", "integral"), f"{path}.kind", ("integral", "classic"))
        if g.shape != (plant.n,):
            raise ConfigError(
                f"{path}.g: expected {plant.n} values (one per state), got {g.size}",
                field=f"{path}.g",
            )
        return explicit_surface(A, b, c, g=g, lam=lam, kind=kind)


def _controller(root: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """The gain and switching function of ``[controller]`` (and ``[tuner]``) in ``root``;
    ``prefix`` is the path of ``root`` with its dot (``"channels[0]."``; empty at the top)."""
    out: dict[str, Any] = {}
    c = f"{prefix}controller"
    ctl = _toml.table(root.get("controller", {}), c)
    _toml.check_keys(ctl, c, SCHEMA["controller"])
    gain_t = dict(_toml.table(ctl.get("gain", {"type": "fuzzy"}), f"{c}.gain"))
    gain_t.setdefault("type", "fuzzy")
    gain = _variant(gain_t, f"{c}.gain", "controller.gain", {})
    if isinstance(gain, FuzzyGain):
        tuner_t = _toml.table(root.get("tuner", {}), f"{prefix}tuner")
        _toml.check_keys(tuner_t, f"{prefix}tuner", SCHEMA["tuner"])
        gain = dataclasses.replace(gain, tuner=_tuner(tuner_t, f"{prefix}tuner"))
    elif "tuner" in root:
        raise ConfigError(
            f"{prefix}tuner: only used with {c}.gain.type = 'fuzzy', got type = {gain_t['type']!r}",
            field=f"{prefix}tuner",
        )
    out["gain"] = gain
    switching = _toml.choice(
        ctl.get("switching", "saturation"), f"{c}.switching", ("saturation", "sign")
    )
    if switching == "sign":
        if "boundary_layer" in ctl:
            raise ConfigError(
                f"{c}.boundary_layer: not used with switching = 'sign' (the ideal sgn of "
                f"eq. 18), got {show(ctl['boundary_layer'])}",
                field=f"{c}.boundary_layer",
            )
        out["switching"] = Sign()
    elif "boundary_layer" in ctl:
        out["switching"] = BoundaryLayer(_toml.number(ctl["boundary_layer"], f"{c}.boundary_layer"))
    return out


def _tuner(t: Mapping[str, Any], where: str = "tuner") -> FuzzyTuner:
    kw: dict[str, Any] = {}
    for key, value in t.items():
        path = f"{where}.{key}"
        if key == "defuzzifier":
            kw[key] = _toml.choice(value, path, ("center_average", "centroid"))
        elif key in ("g_sets", "dg_sets", "dk_sets"):
            kw[key] = _toml.matrix(value, path)
        elif key in ("g_universe", "dg_universe", "dk_universe"):
            kw[key] = tuple(_toml.vector(value, path))
        elif key == "rules":
            kw[key] = _int_matrix(value, path)
        else:
            kw[key] = _toml.number(value, path)
    return FuzzyTuner(**kw)


_VARIANTS: dict[str, tuple[type[Part], ...]] = {
    "reference": _REFERENCE_TYPES,
    "disturbances[]": DISTURBANCES,
    "profile": PROFILES,
    "controller.gain": GAINS,
}


def _variant(value: Any, path: str, schema: str, labels: Mapping[str, Any]) -> Any:
    """One variant of a tagged enum (a reference, disturbance, profile or gain) from its table:
    the ``type`` key picks the class (among ``_VARIANTS[schema]``), whose fields are the other
    keys."""
    t = _toml.table(value, path)
    tags = by_toml_type(_VARIANTS[schema])
    cls = tags[_toml.choice(_toml.need(t, "type", path), f"{path}.type", tuple(tags))]
    _toml.check_keys(t, path, SCHEMA[f"{schema}.{toml_type(cls)}"], note=f"type = {t['type']!r}")
    kwargs: dict[str, Any] = {}
    for f in dataclasses.fields(cls):  # type: ignore[arg-type]
        kind = field_kind(f)
        if kind == "tuner":
            continue
        key = f"{path}.{f.name}"
        if f.name not in t:
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise ConfigError(f"{key}: required", field=key)
            continue
        v = t[f.name]
        if kind in ("real", "optional_real"):
            kwargs[f.name] = _toml.number(v, key)
        elif kind in ("vector", "optional_vector"):
            kwargs[f.name] = _toml.vector(v, key).tolist()
        elif kind == "index":
            kwargs[f.name] = _state_index(v, key, labels)
        elif kind == "flag":
            if not isinstance(v, bool):
                raise ConfigError(f"{key}: expected true or false, got {show(v)}", field=key)
            kwargs[f.name] = v
        elif kind == "profile":
            kwargs[f.name] = _variant(v, key, "profile", labels)
    return cls(**kwargs)


# ---------------------------------------------------------------- writing


def dumps_scenario(scenario: System) -> str:
    """A scenario as the text of a TOML scenario file (:func:`loads_scenario` reads it back
    to the same core configuration): the scenario's own form (:meth:`frsmc.System.to_toml`).

    Parameters
    ----------
    scenario : System
        The scenario. A single loop's design is written as its method and specification
        (root locus: ``zeta``, ``wn``, ``far_factor``; placement: the poles); any other design
        as its coefficients (``method = "explicit"``). A vehicle scenario is written as its
        vehicle file (:func:`frsmc.vehicles.scenario_file.dumps_vehicle_scenario`).

    Returns
    -------
    str
    """
    return as_system(scenario, "scenario").to_toml()


def dumps_single_loop(scenario: Scenario) -> str:
    """The file of a single loop (what :func:`dumps_scenario` writes for a :class:`Scenario`).

    Parameters
    ----------
    scenario : Scenario
        The scenario.

    Returns
    -------
    str
    """
    s = scenario
    top: dict[str, Any] = {"name": s.name}
    estimator_key, estimation_subs = estimation_tables(s, "")
    top.update(estimator_key)
    plant: dict[str, Any] = {
        "A": s.plant.A.tolist(),
        "b": s.plant.b.tolist(),
        "c": s.plant.c.tolist(),
    }
    if not np.array_equal(s.plant.A_nominal, s.plant.A):
        plant["A_nominal"] = s.plant.A_nominal.tolist()
    for key in _LABELS:
        v = getattr(s, key)
        if isinstance(v, tuple):
            v = list(v)
        plant[key] = v
    tables: list[tuple[str, dict[str, Any]]] = [("plant", plant), ("design", _design_table(s))]
    controller: dict[str, Any] = {}
    if isinstance(s.switching, Sign):
        controller["switching"] = "sign"
    else:
        controller["boundary_layer"] = s.switching.phi
    gain = {"type": toml_type(type(s.gain))}
    for f in dataclasses.fields(s.gain):
        if field_kind(f) != "tuner":
            gain[f.name] = _toml.plain(getattr(s.gain, f.name))
    settings: dict[str, dict[str, Any]] = {
        "controller": controller,
        "actuator": {},
        "sensor": {},
        "simulation": {},
    }
    for row in SETTINGS:
        v = getattr(s, row.python)
        if v is not None and not (type(v) is type(row.default) and v == row.default):
            table, key = row.toml.split(".", 1)
            settings[table][key] = _toml.plain(v)
    tables.append(("controller", settings["controller"]))
    tables.append(("controller.gain", gain))
    if isinstance(s.gain, FuzzyGain):
        tuner = _toml.plain(s.gain.tuner.to_config())
        default = FuzzyTuner().to_config()
        changed = {k: v for k, v in tuner.items() if v != default[k]}
        if changed:
            tables.append(("tuner", changed))
    tables.append(("reference", part_table(s.reference)))
    for table in ("actuator", "sensor", "simulation"):
        if settings[table]:
            tables.append((table, settings[table]))
    tables += estimation_subs
    if s.sources:
        tables.append(("sources", {str(k): str(v) for k, v in s.sources.items()}))
    lines = ["# Written by frsmc.scenario_file.dumps_scenario (schema: docs/scenario-files.md)."]
    lines += [f"{k} = {_toml.toml_value(v)}" for k, v in top.items()]
    for name, body in tables:
        lines += ["", f"[{name}]", *_toml.assignments(body)]
    lines += disturbance_lines(s.disturbances)
    return "\n".join(lines) + "\n"


def save_scenario(scenario: System, path: str | Path) -> Path:
    """Write :func:`dumps_scenario` of ``scenario`` to ``path`` (UTF-8).

    Parameters
    ----------
    scenario : Scenario
        The scenario.
    path : str or Path
        The file.

    Returns
    -------
    Path
    """
    p = Path(path)
    p.write_text(dumps_scenario(scenario), encoding="utf-8")
    return p


def _design_table(s: Scenario) -> dict[str, Any]:
    d = s.design
    steps = getattr(d, "steps", None)
    if isinstance(steps, RootLocusSteps):
        return {
            "method": "root_locus",
            "zeta": steps.zeta,
            "wn": steps.wn,
            "far_factor": steps.far_factor,
        }
    if isinstance(steps, PlaceSteps):
        return {"method": "place", "poles": _toml.plain(steps.requested_poles)}
    if isinstance(steps, ClassicSteps):
        return {"method": "classic", "poles": _toml.plain(steps.requested_poles)}
    cfg = to_config(s)["surface"]
    return {"method": "explicit", "g": cfg["g"], "lambda": cfg["lambda"], "kind": cfg["kind"]}


def part_table(part: Any) -> dict[str, Any]:
    if not isinstance(part, (Part, ReferenceModel)):
        raise ConfigError(
            f"scenario: only frsmc's own references and disturbances can be written to a "
            f"file, got {type(part).__name__}",
            field="scenario",
        )
    out: dict[str, Any] = {"type": toml_type(type(part))}  # type: ignore[arg-type]
    for f in dataclasses.fields(part):  # type: ignore[arg-type]
        v = getattr(part, f.name)
        if v is None:
            continue
        out[f.name] = part_table(v) if isinstance(v, Part) else _toml.plain(v)
    return out


# ---------------------------------------------------------------- typed getters (and _toml's)


def _int_matrix(v: Any, path: str) -> tuple[tuple[int, ...], ...]:
    if not isinstance(v, list) or not all(isinstance(row, list) for row in v):
        raise ConfigError(
            f"{path}: expected an array of rows of integers, got {show(v)}", field=path
        )
    out = []
    for i, row in enumerate(v):
        for j, x in enumerate(row):
            if isinstance(x, bool) or not isinstance(x, int):
                raise ConfigError(
                    f"{path}[{i}][{j}]: expected an integer (a set index), got {show(x)}",
                    field=f"{path}[{i}][{j}]",
                )
        out.append(tuple(row))
    return tuple(out)


def _poles(v: Any, path: str) -> np.ndarray:
    """Poles as numbers, ``[re, im]`` pairs or strings such as ``"-0.45+0.2179j"``."""
    if not isinstance(v, list) or not v:
        raise ConfigError(f"{path}: expected a non-empty array of poles, got {show(v)}", field=path)
    out = []
    for i, p in enumerate(v):
        item = f"{path}[{i}]"
        if isinstance(p, str):
            try:
                out.append(complex(p.replace(" ", "")))
            except ValueError:
                raise ConfigError(
                    f"{item}: expected a complex number such as '-1+2j', got {show(p)}",
                    field=item,
                ) from None
        elif isinstance(p, list):
            if len(p) != 2:
                raise ConfigError(f"{item}: expected [re, im], got {show(p)}", field=item)
            out.append(complex(_toml.number(p[0], f"{item}[0]"), _toml.number(p[1], f"{item}[1]")))
        else:
            out.append(complex(_toml.number(p, item)))
    return np.array(out, dtype=complex)


def _state_index(v: Any, path: str, labels: Mapping[str, Any]) -> int:
    names = labels.get("state_names") or ()
    if isinstance(v, str):
        if v not in names:
            raise ConfigError(
                f"{path}: {v!r} is not one of plant.state_names {list(names)!r}", field=path
            )
        return int(names.index(v))
    if isinstance(v, bool) or not isinstance(v, int):
        raise ConfigError(
            f"{path}: expected a state index (0-based) or a state name, got {show(v)}",
            field=path,
        )
    return v
