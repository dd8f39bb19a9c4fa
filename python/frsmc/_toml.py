"""Reading a scenario file's TOML text with bounded time and memory: the size and dotted-key
checks made before the parser sees the text, and TOML's 64-bit integers checked after."""

from __future__ import annotations

import re
import sys
from typing import Any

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
