"""The mirror of the core's tagged enums: a :class:`Part` is a frozen dataclass whose class
names the core's ``type`` tag and whose fields are the variant's keys. Its core configuration
is computed from its fields (:func:`config_of`), so a variant's keys are written once, in its
class; the TOML loader and writer read the same fields.

Field kinds come from the annotations: ``float``, ``float | None``, ``Sequence[float]``,
``Sequence[float] | None``, ``int`` (a state index) and ``Profile`` (a nested time profile).
A field whose core key differs from its Python name says so in its metadata (``core=``).
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar

from . import _coerce
from ._format import show
from .errors import ConfigError

__all__ = ["Part", "config_of", "field_kind", "core_key", "by_toml_type"]


class Part:
    """Base of the configuration variants (references, profiles, disturbances, gains).

    Subclasses are frozen dataclasses with the class attributes ``core_type`` (the core's tag)
    and, when the scenario files spell it differently, ``toml_type``; ``field_prefix`` names
    the part in messages when it is converted on its own.
    """

    core_type: ClassVar[str] = ""
    toml_type: ClassVar[str] = ""
    field_prefix: ClassVar[str] = ""

    def to_config(self) -> dict[str, Any]:
        """The core's configuration of this variant (``{"type": ..., key: value, ...}``).

        Returns
        -------
        dict
        """
        return config_of(self, self.field_prefix)


def field_kind(f: dataclasses.Field[Any]) -> str:
    """The coercion kind of a variant's field, from its annotation.

    Parameters
    ----------
    f : dataclasses.Field
        A field of a :class:`Part`.

    Returns
    -------
    str
        One of ``real``, ``optional_real``, ``vector``, ``optional_vector``, ``index``,
        ``profile``, ``tuner``, ``flag`` (a bool).
    """
    return {
        "float": "real",
        "float | None": "optional_real",
        "Sequence[float]": "vector",
        "Sequence[float] | None": "optional_vector",
        "int": "index",
        "Profile": "profile",
        "FuzzyTuner": "tuner",
        "bool": "flag",
    }[str(f.type)]


def core_key(f: dataclasses.Field[Any]) -> str:
    """The core's key of a variant's field (its name unless its metadata says ``core``).

    Parameters
    ----------
    f : dataclasses.Field
        A field of a :class:`Part`.

    Returns
    -------
    str
    """
    return str(f.metadata.get("core", f.name))


def toml_type(cls: type[Part]) -> str:
    """The ``type`` tag of a variant in scenario files."""
    return cls.toml_type or cls.core_type


def by_toml_type(classes: tuple[type[Part], ...]) -> dict[str, type[Part]]:
    """Variants by their scenario-file ``type`` tag.

    Parameters
    ----------
    classes : tuple of type
        :class:`Part` subclasses.

    Returns
    -------
    dict of str to type
    """
    return {toml_type(c): c for c in classes}


def convert(kind: str, value: Any, path: str) -> Any:
    """One field's value in the core's terms (a float, a list of floats, an int, a dict)."""
    if kind == "real":
        return _coerce.real(value, path)
    if kind == "optional_real":
        return None if value is None else _coerce.real(value, path)
    if kind == "vector":
        return _coerce.array(value, path, ndim=1).tolist()
    if kind == "optional_vector":
        return None if value is None else _coerce.array(value, path, ndim=1).tolist()
    if kind == "index":
        return _coerce.count(value, path, minimum=0)
    if kind == "profile":
        from .signals import PROFILES

        if not isinstance(value, PROFILES):
            names = ", ".join(c.__name__ for c in PROFILES)
            raise ConfigError(
                f"{path}: expected a time profile ({names}), got {show(value)}", field=path
            )
        return config_of(value, path)
    if kind == "tuner":
        from .tuner import FuzzyTuner

        if not isinstance(value, FuzzyTuner):
            raise ConfigError(
                f"{path}: expected a frsmc.FuzzyTuner, got {type(value).__name__}", field=path
            )
        return value.to_config()
    raise AssertionError(kind)  # pragma: no cover - field_kind lists every kind


def config_of(part: Part, path: str) -> dict[str, Any]:
    """The core configuration of ``part``, naming its fields ``path.field`` on error.

    Parameters
    ----------
    part : Part
        A variant.
    path : str
        Where it sits in the scenario (``"reference"``, ``"disturbances[1]"``).

    Returns
    -------
    dict
    """
    out: dict[str, Any] = {"type": part.core_type}
    for f in dataclasses.fields(part):  # type: ignore[arg-type]
        out[core_key(f)] = convert(field_kind(f), getattr(part, f.name), f"{path}.{f.name}")
    return out
