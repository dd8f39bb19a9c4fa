"""Reading a scenario file's TOML text with bounded time and memory: the size and dotted-key
checks made before the parser sees the text, and TOML's 64-bit integers checked after; the
typed readers of its values, each naming the field as the file writes it, and the writers of
TOML values (the single loop's and the channels' files share them)."""

from __future__ import annotations

import dataclasses
import json
import math
import re
import sys
from collections.abc import Mapping
from typing import Any

import numpy as np

from ._format import show
from .errors import ConfigError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["parse_toml", "MAX_FILE_BYTES", "MAX_KEY_PARTS"]


#: The largest scenario file read (bytes): the examples are 2-3 kB, a long table of a
#: reference a few hundred; the limit keeps the TOML parser's memory bounded.
MAX_FILE_BYTES = 4_000_000

#: The most parts of a dotted key (``a.b.c`` has 3; the schema's deepest has 4). The TOML
#: parser's memory grows with the square of a dotted key's parts (20 000 parts, 39 kB of
#: text: 2.3 GB), so longer ones are refused before parsing.
MAX_KEY_PARTS = 32

_KEY_PART = r"""(?:[A-Za-z0-9_-]+|"(?:[^"\\\n]|\\.)*"|'[^'\n]*')"""
_LONG_KEY = re.compile(rf"{_KEY_PART}(?:[ \t]*\.[ \t]*{_KEY_PART}){{{MAX_KEY_PARTS},}}")

# TOML's integers are 64-bit ("an integer that cannot be represented losslessly must be an
# error", TOML 1.0); the parser returns Python's unbounded ints, so they are checked here.
_I64 = (-(2**63), 2**63 - 1)


def parse_toml(text: str, *, source: str = "<string>") -> dict[str, Any]:
    """Parse a scenario file's TOML text, after the checks that keep the parser's time and
    memory bounded, and check its integers.

    Parameters
    ----------
    text : str
        TOML text (a leading byte-order mark, as some editors write, is skipped).
    source : str
        Where it came from, for error messages.

    Returns
    -------
    dict
        As :func:`tomllib.loads` returns it.

    Raises
    ------
    ConfigError
        Text longer than ``MAX_FILE_BYTES``, a dotted key of more
        than ``MAX_KEY_PARTS`` parts, not TOML, nesting too deep, or
        an integer outside TOML's 64-bit range (naming its key).
    """
    text = text.removeprefix("\ufeff")
    if len(text) > MAX_FILE_BYTES:
        raise ConfigError(
            f"{source}: {len(text)} characters; a scenario file is at most {MAX_FILE_BYTES}",
            field="file",
        )
    long_key = _LONG_KEY.search(text)
    if long_key is not None:
        line = text.count("\n", 0, long_key.start()) + 1
        raise ConfigError(
            f"{source}: line {line}: a dotted key of more than {MAX_KEY_PARTS} parts "
            f"({long_key.group(0)[:40]!r}...); no scenario key has more than 4",
            field="file",
        )
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{source}: not valid TOML ({exc})", field="file") from None
    except ValueError as exc:  # an integer beyond Python's int-from-text limit (4300 digits)
        raise ConfigError(f"{source}: not a scenario file ({exc})", field="file") from None
    except RecursionError:
        raise ConfigError(
            f"{source}: not a scenario file (its arrays or tables nest too deeply to read)",
            field="file",
        ) from None
    _check_integers(data, "", source)
    return data


def _check_integers(node: Any, where: str, source: str) -> None:
    if isinstance(node, dict):
        for k, v in node.items():
            _check_integers(v, f"{where}.{k}" if where else str(k), source)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            _check_integers(v, f"{where}[{i}]", source)
    elif isinstance(node, int) and not isinstance(node, bool) and not _I64[0] <= node <= _I64[1]:
        # (str() of an int over 4300 digits is refused by Python itself: then count by bits)
        exact = abs(node).bit_length() < 14_000
        digits = len(str(abs(node))) if exact else int(abs(node).bit_length() * 0.30103) + 1
        lead = f"{str(node)[:12]}..." if exact else "..."
        raise ConfigError(
            f"{where}: an integer of {'' if exact else 'about '}{digits} digits ({lead}) is beyond "
            f"TOML's 64-bit integers (-2**63 to 2**63 - 1) (in {source})",
            field=where,
        )


# ---------------------------------------------------------------- typed readers, writers


def file_setting(kind: str, v: Any, path: str) -> Any:
    if kind in ("real", "optional_real"):
        return number(v, path)
    if kind in ("count", "natural"):  # its range is checked once, where every scenario is
        if isinstance(v, bool) or not isinstance(v, int):
            raise ConfigError(f"{path}: expected a whole number, got {show(v)}", field=path)
        return v
    if kind == "flag":
        if not isinstance(v, bool):
            raise ConfigError(f"{path}: expected true or false, got {show(v)}", field=path)
        return v
    if kind == "optional_vector":
        return tuple(vector(v, path))
    if kind in ("text", "optional_text"):
        return string(v, path)
    if kind == "optional_names":  # the names are checked by the core, which knows them
        if not isinstance(v, list) or not all(isinstance(x, str) for x in v):
            raise ConfigError(f"{path}: expected a list of names, got {show(v)}", field=path)
        return tuple(v)
    raise AssertionError(kind)  # pragma: no cover - settings_of lists every kind


def plain(v: Any) -> Any:
    if isinstance(v, np.ndarray):
        return [plain(x) for x in v.tolist()] if v.dtype.kind != "c" else [plain(x) for x in v]
    if isinstance(v, (list, tuple)):
        return [plain(x) for x in v]
    if isinstance(v, Mapping):
        return {k: plain(x) for k, x in v.items()}
    if isinstance(v, (complex, np.complexfloating)):
        z = complex(v)
        return [z.real, z.imag] if z.imag else z.real
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v)
    return v


def toml_key(k: str) -> str:
    return k if k and all(ch.isalnum() or ch in "_-" for ch in k) else json.dumps(k)


def toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")  # pragma: no cover


def table(value: Any, path: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        where = path or "the file"
        raise ConfigError(f"{where}: expected a table, got {show(value)}", field=path or "file")
    return value


def check_keys(t: Mapping[str, Any], path: str, allowed: frozenset[str], note: str = "") -> None:
    unknown = sorted(set(t) - allowed)
    if unknown:
        names = [f"{path}.{k}" if path else k for k in unknown]
        extra = f" with {note}" if note else ""
        raise ConfigError(
            f"{names[0]}: unknown key{'s' if len(names) > 1 else ''} {', '.join(names)}"
            f"{extra}; allowed in [{path or 'top level'}]: {', '.join(sorted(allowed))}",
            field=names[0],
        )


def need(t: Mapping[str, Any], key: str, path: str) -> Any:
    if key not in t:
        full = f"{path}.{key}" if path else key
        raise ConfigError(f"{full}: required", field=full)
    return t[key]


def number(v: Any, path: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(f"{path}: expected a number, got {show(v)}", field=path)
    return float(v)


def string(v: Any, path: str) -> str:
    if not isinstance(v, str):
        raise ConfigError(f"{path}: expected a string, got {show(v)}", field=path)
    return v


def string_list(v: Any, path: str) -> list[str]:
    if not isinstance(v, list) or not all(isinstance(s, str) for s in v):
        raise ConfigError(f"{path}: expected an array of strings, got {show(v)}", field=path)
    return list(v)


def choice(v: Any, path: str, options: tuple[str, ...]) -> str:
    if not isinstance(v, str) or v not in options:
        raise ConfigError(
            f"{path}: expected one of {', '.join(map(repr, options))}, got {show(v)}", field=path
        )
    return v


def vector(v: Any, path: str) -> np.ndarray:
    if not isinstance(v, list) or not v:
        raise ConfigError(
            f"{path}: expected a non-empty array of numbers, got {show(v)}", field=path
        )
    for i, x in enumerate(v):
        if not math.isfinite(number(x, f"{path}[{i}]")):
            raise ConfigError(
                f"{path}[{i}]: must be a finite number, got {show(x)}", field=f"{path}[{i}]"
            )
    return np.array(v, dtype=float)


def matrix(v: Any, path: str) -> np.ndarray:
    if not isinstance(v, list) or not v or not all(isinstance(row, list) for row in v):
        raise ConfigError(
            f"{path}: expected an array of rows (arrays of numbers), got {show(v)}", field=path
        )
    rows = [vector(row, f"{path}[{i}]") for i, row in enumerate(v)]
    width = rows[0].size
    for i, row in enumerate(rows):
        if row.size != width:
            raise ConfigError(
                f"{path}[{i}]: expected {width} values like row 0, got {row.size}",
                field=f"{path}[{i}]",
            )
    return np.array(rows)


def assignments(body: Mapping[str, Any]) -> list[str]:
    """The lines ``key = value`` of a TOML table's body."""
    return [f"{toml_key(k)} = {toml_value(v)}" for k, v in body.items()]


class section_errors:  # noqa: N801 - a context manager, named as a function
    """Prefix a section to the field of the ConfigErrors raised inside (``zeta`` ->
    ``design.zeta``): the design functions and :class:`Plant` name their own arguments."""

    def __init__(self, section: str) -> None:
        self.section = section

    def __enter__(self) -> None:
        return None

    def __exit__(self, tp: Any, exc: Any, tb: Any) -> None:
        if isinstance(exc, ConfigError):
            field = exc.field or ""
            if field.startswith(self.section + ".") or field == self.section:
                return
            new = f"{self.section}.{field}" if field else self.section
            message = str(exc)
            if field and message.startswith(field):
                message = self.section + "." + message
            else:
                message = f"{self.section}: {message}"
            raise type(exc)(message, field=new) from None


# ---------------------------------------------------------------- frozen dataclasses as tables


def _writable(v: Any, path: str) -> Any:
    """A field's value in TOML's types: numbers, strings, booleans, arrays, tables."""
    out = plain(v)
    stack = [out]
    while stack:
        x = stack.pop()
        if isinstance(x, list):
            stack += x
        elif isinstance(x, Mapping):
            stack += list(x.values())
        elif x is None or not isinstance(x, (bool, int, float, str)):
            raise ConfigError(
                f"{path}: {show(v)} has no form in a scenario file (numbers, strings, "
                "booleans and arrays of them)",
                field=path,
            )
    return out


def fields_table(obj: Any, path: str) -> dict[str, Any]:
    """A frozen dataclass's fields as a TOML table's body, each keyed by its Python name and
    every one written but those left None (TOML has no null; None is their default): the one
    writer of an instrument's or an estimator's settings, so a new field is written without a
    line here, and a file says each instrument's rate whatever the defaults become."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if v is None and f.default is not None:  # left out, it would read as its default
            raise ConfigError(
                f"{path}.{f.name}: None has no form in a scenario file (its default is "
                f"{show(f.default)})",
                field=f"{path}.{f.name}",
            )
        if v is not None:
            out[f.name] = _writable(v, f"{path}.{f.name}")
    return out


def field_value(v: Any, path: str) -> Any:
    """A TOML value as the Python value a constructor takes: numbers as floats, arrays as
    tuples (an array of rows as a tuple of tuples), an inline table as a dict. Whether the
    value suits the field is the constructor's check (and the core's), named ``path``."""
    if isinstance(v, bool) or isinstance(v, str):
        return v
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, list):
        return tuple(field_value(x, f"{path}[{i}]") for i, x in enumerate(v))
    if isinstance(v, Mapping):
        return {str(k): field_value(x, f"{path}.{k}") for k, x in v.items()}
    raise ConfigError(f"{path}: expected a number, a string or an array, got {show(v)}", field=path)


def fields_from_table(
    cls: type, t: Mapping[str, Any], path: str, skip: frozenset[str] = frozenset()
) -> Any:
    """The frozen dataclass ``cls`` from its table (the inverse of :func:`fields_table`): each
    key a field (an unknown key is refused, naming it), a field without a default required.
    The keys in ``skip`` (a tag such as ``kind``) are the caller's."""
    names = {f.name for f in dataclasses.fields(cls)}
    check_keys(t, path, frozenset(names | skip))
    for f in dataclasses.fields(cls):
        missing = f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
        if missing:
            need(t, f.name, path)
    kw = {k: field_value(v, f"{path}.{k}") for k, v in t.items() if k not in skip}
    return cls(**kw)
