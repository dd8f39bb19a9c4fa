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
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, Literal

__all__ = [
    "Row",
    "PARTS",
    "setting",
    "settings_of",
    "rows",
    "user_field",
    "user_message",
    "rename",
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
        ``natural``, ``flag``, ``optional_vector``); ``part`` for a structured member.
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
    Row("reference", "reference", "reference"),
    Row("disturbances", "disturbances", "disturbances"),
    # The memory-limit error names the whole record; the setting to change is the decimation.
    Row("record_every", "record", "simulation.record_every"),
    Row("controller", "law", "controller"),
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
    for f in dataclasses.fields(cls):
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

    return settings_of(Scenario) + PARTS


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


def rename(path: str, source: Literal["python"], target: Vocabulary) -> str:
    """A Python field path in another vocabulary (``"record_every"`` ->
    ``"simulation.record_every"``, ``"Plant.A[0][1]"`` -> ``"plant.A[0][1]"``).

    Parameters
    ----------
    path : str
        The path in the ``source`` vocabulary.
    source : {"python"}
        Whose words ``path`` is in.
    target : {"python", "toml"}
        Whose words to give it in.

    Returns
    -------
    str
        The path unchanged when no row covers it.
    """
    row = _lookup(path, rows(), source)
    if row is None:
        return path
    return row.name(target) + path[len(row.name(source)) :]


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
    row = _lookup(path, rows())
    if row is None:
        return path
    return row.name(vocabulary) + path[len(row.core) :]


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
    out: list[str] = []
    i = 0
    while i < len(text):
        if i == 0 or (text[i - 1] not in _IDENT and text[i - 1] != "."):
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
