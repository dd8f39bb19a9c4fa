"""The one table of frsmc's vocabulary: every configurable value with its three names, the
:class:`frsmc.Scenario` field (what a Python user writes), the core configuration path (what
the Rust core reads and names in its errors) and the TOML key (what a scenario file says).

Two kinds of rows:

* **settings**: plain values of the scenario (``dt``, ``sample_time``, ``max_abs_u``, ...).
  Each is declared *once*, as a field of :class:`frsmc.Scenario` made with ``setting()``
  (core path, TOML key, default, one line of documentation). That line drives
  ``frsmc.scenario.to_config``, the TOML loader and writer, the scenario's documentation
  and the naming of errors; adding a law option is that line plus the core's field.
* **parts**: the structured members (the plant's matrices, the surface, the gain and the
  switching function, the reference and the disturbances), whose names differ between the
  three vocabularies only at their root (``PARTS``).

``user_field()`` and ``user_message()`` put a core error in the user's words by looking
the core path up in this table (longest prefix wins), not by pattern matching.

The defaults of the settings are stated here and sent explicitly with every run, so the core's
serde defaults never decide a Python run; ``tests/test_schema.py`` checks that they agree.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

__all__ = [
    "Row",
    "PARTS",
    "setting",
    "LAW",
    "law_setting",
    "settings_of",
    "rows",
    "user_field",
    "user_message",
    "rename",
    "user_error",
    "renamed",
    "core_path",
    "channel_rows",
    "CHANNEL_PARTS",
]

Vocabulary = Literal["python", "toml"]

# How a setting's value is coerced, from the annotation of its Scenario field.
_KINDS = {
    "float": "real",
    "float | None": "optional_real",
    "int": "count",
    "bool": "flag",
    "Sequence[float] | None": "optional_vector",
    "str": "text",
    "str | None": "optional_text",
    "Sequence[str] | None": "optional_names",
}


@dataclass(frozen=True)
class Row:
    """One entry of the vocabulary.

    Parameters
    ----------
    python : str
        The name a Python user writes (a :class:`frsmc.Scenario` field, or a path into one
        of its parts such as ``Plant.A``).
    core : str
        The core configuration path (``solver.dt``).
    toml : str
        The key path in a scenario file (``simulation.dt``).
    kind : str
        How a setting's value is coerced (``real``, ``optional_real``, ``count``,
        ``natural``, ``flag``, ``optional_vector``, ``optional_names``); ``part`` for a
        structured member.
    default : object
        A setting's default (None for parts).
    doc : str
        One line of documentation.
    """

    python: str
    core: str
    toml: str
    kind: str = "part"
    default: Any = None
    doc: str = ""

    def name(self, vocabulary: Vocabulary) -> str:
        """The row's name in ``"python"`` or ``"toml"`` terms.

        Parameters
        ----------
        vocabulary : {"python", "toml"}
            Whose words.

        Returns
        -------
        str
        """
        return self.python if vocabulary == "python" else self.toml


#: The structured members of a scenario: core path prefix <-> Python name <-> TOML key.
PARTS: tuple[Row, ...] = (
    Row("Plant.A", "plant.a", "plant.A"),
    Row("Plant.A_nominal", "plant.a_nominal", "plant.A_nominal"),
    Row("Plant.b", "plant.b", "plant.b"),
    Row("Plant.c", "plant.c", "plant.c"),
    Row("plant", "plant", "plant"),
    Row("design.g", "surface.g", "design.g"),
    Row("design.lam", "surface.lambda", "design.lambda"),
    Row("design.kind", "surface.kind", "design.kind"),
    Row("design", "surface", "design"),
    Row("gain.tuner", "law.gain.tuner", "tuner"),
    Row("gain", "law.gain", "controller.gain"),
    Row("switching.phi", "law.switching.boundary_layer", "controller.boundary_layer"),
    Row("switching", "law.switching", "controller.switching"),
    Row("estimator", "law.estimator", "estimator"),
    Row("reference", "reference", "reference"),
    Row("disturbances", "disturbances", "disturbances"),
    # The memory-limit error names the whole record; the setting to change is the decimation.
    Row("record_every", "record", "simulation.record_every"),
    Row("controller", "law", "controller"),
    # A vehicle at a trim (frsmc.vehicles.VehicleScenario): its parameters and its trim.
    Row("vehicle", "plant.vehicle", "vehicle"),
    Row("trim", "plant.trim", "trim"),
)

#: The parts of a channel (``channels[i].<core path>``) besides its law's options (:data:`LAW`).
CHANNEL_PARTS: tuple[Row, ...] = (
    Row("plant.A", "nominal.a", "plant.A"),
    Row("plant.b", "nominal.b", "plant.b"),
    Row("plant.c", "nominal.c", "plant.c"),
    Row("design.g", "surface.g", "design.g"),
    Row("design.lam", "surface.lambda", "design.lambda"),
    Row("design", "surface", "design"),
    Row("gain.tuner", "law.gain.tuner", "tuner"),
    Row("gain", "law.gain", "controller.gain"),
    Row("switching.phi", "law.switching.boundary_layer", "controller.boundary_layer"),
    Row("switching", "law.switching", "controller.switching"),
    Row("estimator", "law.estimator", "estimator"),
    Row("autopilot", "gains", "gains"),
)


def setting(core: str, toml: str, default: Any, doc: str, kind: str | None = None) -> Any:
    """A :class:`frsmc.Scenario` field that is a row of the vocabulary.

    Parameters
    ----------
    core : str
        The core configuration path (``"solver.dt"``).
    toml : str
        The key in a scenario file (``"simulation.dt"``).
    default : object
        The default value (immutable).
    doc : str
        One line of documentation (it goes into ``Scenario``'s docstring).
    kind : str, optional
        How the value is coerced when its annotation does not say (``"natural"``: a whole
        number ``>= 0``, where an ``int`` is otherwise a count ``>= 1``).

    Returns
    -------
    dataclasses.Field
    """
    return dataclasses.field(
        default=default,
        metadata={"core": core, "toml": toml, "doc": doc, "setting": True, "kind": kind},
    )


@dataclass(frozen=True)
class _LawOption:
    core: str
    toml: str
    default: Any
    doc: str
    kind: str | None = None


#: The options of a channel's law, by their Python name: the one table that both
#: :class:`frsmc.Scenario` (the single loop) and :class:`frsmc.vehicles.VehicleChannel` declare
#: their law fields from (:func:`law_setting`). The core path is the one inside the loop's
#: configuration (``law.sample_time`` of a single loop, ``channels[i].law.sample_time`` of a
#: channel), so one row also names the option in every error. A new law option is one row
#: here, one ``law_setting`` line per class that offers it and the core's field.
LAW: dict[str, _LawOption] = {
    "sample_time": _LawOption(
        "law.sample_time",
        "controller.sample_time",
        0.01,
        "``T`` of the fuzzy update (and of the sampled-data law), a multiple of ``dt``.",
    ),
    "sampled": _LawOption(
        "law.sampled",
        "controller.sampled",
        False,
        "Zero-order-hold the law every ``T`` instead of evaluating it at every RK4 stage.",
    ),
    "discretization": _LawOption(
        "law.discretization",
        "controller.discretization",
        "digital",
        'The sampled law: ``"digital"`` (designed for T, docs/digital.md) or ``"held"`` '
        "(the continuous law held).",
    ),
    "anti_windup": _LawOption(
        "law.anti_windup",
        "controller.anti_windup",
        None,
        '``"none"``, ``"conditional"`` or ``"back_calculation"``; None: with an actuator '
        "limit, back-calculation (continuous law) or conditional (digital law); else none.",
    ),
    "tracking_time": _LawOption(
        "law.tracking_time",
        "controller.tracking_time",
        1.0,
        "Tracking time constant T_t (s) of the back-calculation anti-windup.",
    ),
    "max_abs_u": _LawOption(
        "law.actuator.max_abs", "actuator.max_abs", None, "Actuator magnitude limit on ``|u|``."
    ),
    "max_rate_u": _LawOption(
        "law.actuator.max_rate",
        "actuator.max_rate",
        None,
        "Actuator rate limit on ``|du/dt|`` (1/s).",
    ),
    "actuator_lag": _LawOption(
        "law.actuator.lag",
        "actuator.lag",
        None,
        "Time constant (s) of a first-order servo between the limited command and the "
        "applied ``u`` (``u' = (u_c - u) / lag``, integrated with the plant); None: no lag.",
    ),
    "noise_std": _LawOption(
        "law.sensor.noise_std",
        "sensor.noise_std",
        None,
        "Standard deviation of white Gaussian noise on each state, drawn at the samples "
        "(sampled laws only; seeded by ``seed``).",
    ),
    "quantization": _LawOption(
        "law.sensor.quantization",
        "sensor.quantization",
        None,
        "Quantisation step of each state as the controller reads it (0: none; sampled laws).",
    ),
    "delay": _LawOption(
        "law.sensor.delay",
        "sensor.delay",
        0,
        "Computational delay, 0 or 1 sample: the ``u`` computed at kT is applied at (k+1)T.",
        kind="natural",
    ),
}

_TABLE_DEFAULT = object()


def law_setting(name: str, *, default: Any = _TABLE_DEFAULT, doc: str | None = None) -> Any:
    """A dataclass field that is the law option ``name`` of :data:`LAW`.

    Parameters
    ----------
    name : str
        The option's Python name (a key of :data:`LAW`).
    default : object, optional
        Where one kind of loop needs another default (a vehicle channel's ``sample_time``
        of 0.02 s), that default; the table's otherwise.
    doc : str, optional
        The documentation line when the default differs (it says why).

    Returns
    -------
    dataclasses.Field
    """
    row = LAW[name]
    value = row.default if default is _TABLE_DEFAULT else default
    return setting(row.core, row.toml, value, doc or row.doc, kind=row.kind)


def settings_of(cls: type) -> tuple[Row, ...]:
    """The setting rows declared by a dataclass's fields (see :func:`setting`).

    Parameters
    ----------
    cls : type
        A dataclass, :class:`frsmc.Scenario`.

    Returns
    -------
    tuple of Row
    """
    out = []
    # in the order the class declares them (a subclass redeclaring its base's settings, as
    # frsmc.Scenario does System's, lists them where it writes them)
    own = list(inspect.get_annotations(cls))
    fields = dataclasses.fields(cls)
    ordered = sorted(fields, key=lambda f: own.index(f.name) if f.name in own else len(own))
    for f in ordered:
        if not f.metadata.get("setting"):
            continue
        kind = f.metadata.get("kind") or _KINDS[str(f.type)]
        out.append(
            Row(f.name, f.metadata["core"], f.metadata["toml"], kind, f.default, f.metadata["doc"])
        )
    return tuple(out)


def rows() -> tuple[Row, ...]:
    """Every row: the settings of :class:`frsmc.Scenario`, then :data:`PARTS`.

    Returns
    -------
    tuple of Row
    """
    from .scenario import Scenario

    return settings_of(Scenario) + PARTS + _held_inputs()


@functools.cache
def _held_inputs() -> tuple[Row, ...]:
    """The commands a vehicle run holds (``inputs[k]``), by their index on each vehicle; no
    index names two of them (the REMUS 100's propeller is input 2, the NPS AUV II's input 2 a
    bow plane that no field holds)."""
    from . import _frsmc

    held = (("delta_r", "rudder"), ("delta_s", "stern_plane"), ("rpm", "propeller"))
    return tuple(
        Row(name, f"inputs[{layout['command_roles'][role]}]", f"simulation.{name}")
        for layout in _frsmc.VEHICLE_LAYOUTS.values()
        for name, role in held
    )


@functools.cache
def channel_rows() -> tuple[Row, ...]:
    """Every row inside a channel: the law's options as a vehicle channel names them, then
    :data:`CHANNEL_PARTS`.

    Returns
    -------
    tuple of Row
    """
    from .vehicles.scenario import VehicleChannel

    return settings_of(VehicleChannel) + CHANNEL_PARTS


def _matches(path: str, prefix: str) -> bool:
    return path == prefix or path.startswith((prefix + ".", prefix + "["))


def _lookup(path: str, table: Iterable[Row], source: str = "core") -> Row | None:
    best: Row | None = None
    for row in table:
        key = row.core if source == "core" else row.name(source)  # type: ignore[arg-type]
        if _matches(path, key) and (best is None or len(key) > len(_key(best, source))):
            best = row
    return best


def _key(row: Row, source: str) -> str:
    return row.core if source == "core" else row.name(source)  # type: ignore[arg-type]


def rename(
    path: str,
    source: Literal["python"],
    target: Vocabulary,
    channels: Sequence[type] = (),
) -> str:
    """A Python field path in another vocabulary (``"record_every"`` ->
    ``"simulation.record_every"``, ``"Plant.A[0][1]"`` -> ``"plant.A[0][1]"``,
    ``"channels[0].max_abs_u"`` -> ``"channels[0].actuator.max_abs"``).

    Parameters
    ----------
    path : str
        The path in the ``source`` vocabulary.
    source : {"python"}
        Whose words ``path`` is in.
    target : {"python", "toml"}
        Whose words to give it in.
    channels : sequence of type
        The class of each channel of the system (a path inside ``channels[i]`` is named by
        that class's rows: a baseline channel's ``sample_time`` is its own key, an FRSMC
        channel's the controller's).

    Returns
    -------
    str
        The path unchanged when no row covers it.
    """
    end = _channel_head(path)
    table: Iterable[Row] = rows()
    prefix = path[: max(end, 0)]
    if end > 0:
        k = int(path[len("channels[") : end - 2])
        if k >= len(channels):
            return path
        path, table = path[end:], settings_of(channels[k]) + CHANNEL_PARTS
    row = _lookup(path, table, source)
    if row is None:
        return prefix + path
    return prefix + row.name(target) + path[len(row.name(source)) :]


def renamed(exc: Any, vocabulary: Vocabulary, channels: Sequence[type] = ()) -> Any:
    """An error raised in Python, naming a Python field, with that field (and the message's
    start) in ``vocabulary``'s words: a scenario file's errors from the Python-side checks.

    Parameters
    ----------
    exc : ConfigError
        The error, ``field`` a Python path (``channels[0].max_abs_u``).
    vocabulary : {"python", "toml"}
        Whose words.
    channels : sequence of type
        The class of each channel (:func:`rename`).

    Returns
    -------
    ConfigError
    """
    field = exc.field or ""
    name = rename(field, "python", vocabulary, channels)
    msg = str(exc)
    body = msg[len(field) :] if field and msg.startswith(field) else ": " + msg
    new = type(exc)(name + user_message(body, vocabulary), field=name)
    new.__cause__ = exc
    return new


def user_field(core_path: str, vocabulary: Vocabulary) -> str:
    """The user's name of a core configuration path (``"law.gain.k_max"`` ->
    ``"gain.k_max"`` in Python, ``"controller.gain.k_max"`` in TOML).

    Parameters
    ----------
    core_path : str
        A path as the core names it; the binding's ``config.`` prefix is dropped.
    vocabulary : {"python", "toml"}
        Whose words.

    Returns
    -------
    str
        The path unchanged when no row covers it.
    """
    path = core_path.removeprefix("config.")
    end = _channel_head(path)
    table = rows()
    prefix = path[: max(end, 0)]
    if end > 0:
        path, table = path[end:], channel_rows()
    row = _lookup(path, table)
    if row is None:
        return prefix + path
    return prefix + row.name(vocabulary) + path[len(row.core) :]


def _channel_head(text: str, i: int = 0) -> int:
    """The end of a ``channels[<k>].`` starting ``text`` at ``i`` (a path inside one channel
    of a system, ``channels[1].law.sample_time``), or -1."""
    if not text.startswith("channels[", i):
        return -1
    j = i + len("channels[")
    k = j
    while k < len(text) and text[k].isdigit():
        k += 1
    return k + 2 if k > j and text.startswith("].", k) else -1


def core_path(exc: Any) -> str:
    """The core's location of an error as a path (``channels[1].law.sample_time``), from its
    segments (``ConfigError.path``); the error's ``field`` for one raised in Python.

    Parameters
    ----------
    exc : ConfigError
        The error.

    Returns
    -------
    str
    """
    segments = getattr(exc, "path", ())
    if not segments:
        return str(exc.field or "")
    out = ""
    for s in segments:
        out += f"[{s}]" if isinstance(s, int) else (f".{s}" if out else s)
    return out


def user_error(exc: Any, vocabulary: Vocabulary = "python") -> Any:
    """A core :class:`frsmc.ConfigError` in the caller's words: its field and the core paths
    of its message looked up in this table (the one mapping, for every kind of system).

    Parameters
    ----------
    exc : ConfigError
        As the core raised it, naming core paths (``law.gain.k_max``,
        ``channels[1].law.sample_time``).
    vocabulary : {"python", "toml"}
        Whose words: a scenario's (``gain.k_max``) or a scenario file's
        (``controller.gain.k_max``).

    Returns
    -------
    ConfigError
        Of the same class, ``field`` and message renamed; its cause is the core's error.
    """
    core = core_path(exc)
    if not core:
        return exc
    name = user_field(core, vocabulary)
    msg = str(exc)
    if msg.startswith(core + ":"):
        msg = name + ":" + user_message(msg[len(core) + 1 :], vocabulary)
    else:
        msg = user_message(msg, vocabulary)
    new = type(exc)(msg, field=name)
    new.__cause__ = exc
    return new


_IDENT = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_")


def _ends_path(text: str, end: int, dotted: bool) -> bool:
    """Whether a core path matched up to ``end`` ends there; a one-word path (``record``,
    ``surface``) only counts when a field follows (``record.every``), so that the words of the
    message itself ("the run would record ...") stay as they are."""
    nxt = text[end] if end < len(text) else ""
    if nxt in _IDENT and nxt:
        return False
    return dotted or nxt in (".", "[")


def user_message(text: str, vocabulary: Vocabulary) -> str:
    """``text`` with every core path that a row covers written in the user's words.

    Parameters
    ----------
    text : str
        A core message (``"must be >= law.gain.k_min = 10, got 5"``).
    vocabulary : {"python", "toml"}
        Whose words.

    Returns
    -------
    str
    """
    table = sorted(rows(), key=lambda r: -len(r.core))
    prefixes = [(f"config.{r.core}", r) for r in table] + [(r.core, r) for r in table]
    inner = [(r.core, r) for r in sorted(channel_rows(), key=lambda r: -len(r.core))]
    out: list[str] = []
    i = 0
    while i < len(text):
        if i == 0 or (text[i - 1] not in _IDENT and text[i - 1] != "."):
            end = _channel_head(text, i)
            if end > 0:
                out.append(text[i:end])
                i = end
                hit = next(
                    (
                        (p, r)
                        for p, r in inner
                        if text.startswith(p, i) and _ends_path(text, i + len(p), True)
                    ),
                    None,
                )
                if hit is not None:
                    out.append(hit[1].name(vocabulary))
                    i += len(hit[0])
                continue
            hit = next(
                (
                    (p, r)
                    for p, r in prefixes
                    if text.startswith(p, i) and _ends_path(text, i + len(p), "." in r.core)
                ),
                None,
            )
            if hit is not None:
                out.append(hit[1].name(vocabulary))
                i += len(hit[0])
                continue
        out.append(text[i])
        i += 1
    return "".join(out)
