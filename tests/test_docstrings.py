"""Every public name has a numpydoc docstring, python-control style: each name in ``__all__``
of the package and of every submodule that is a function or a class has a docstring; when it
takes parameters, a ``Parameters`` section documents each of them (for a dataclass of results,
its ``Attributes`` section may), and every documented parameter exists.

The native module ``frsmc._frsmc`` is left out: its stub is checked against it by
``mypy.stubtest``."""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import pkgutil
import re

import frsmc
import pytest

_ENTRY = re.compile(r"^(\*{0,2}[A-Za-z_]\w*(?:\s*,\s*\*{0,2}[A-Za-z_]\w*)*)\s*(?::.*)?$")


def _modules() -> list[str]:
    names = ["frsmc"]
    for info in pkgutil.walk_packages(frsmc.__path__, "frsmc."):
        names.append(info.name)
    # the deprecated shims (frsmc.scenarios, ...) re-export documented names and warn on import
    shims = ("frsmc.scenarios", "frsmc.claims", "frsmc.reproduce")
    return sorted(n for n in names if not n.endswith(("__main__", "._frsmc")) and n not in shims)


def _public() -> list[tuple[str, str]]:
    out = []
    for mod_name in _modules():
        mod = importlib.import_module(mod_name)
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name)
            if inspect.isclass(obj) or inspect.isfunction(obj):
                out.append(pytest.param(mod_name, name, id=f"{mod_name}.{name}"))
    return out


def documented_parameters(doc: str, section: str = "Parameters") -> list[str] | None:
    """The names in a section (``Parameters``) of a numpydoc docstring (None without one)."""
    lines = inspect.cleandoc(doc).splitlines()
    for i, line in enumerate(lines[:-1]):
        if line.strip() == section and set(lines[i + 1].strip()) == {"-"}:
            break
    else:
        return None
    indent = len(lines[i]) - len(lines[i].lstrip())
    names: list[str] = []
    for j in range(i + 2, len(lines)):
        line = lines[j]
        if j + 1 < len(lines) and line.strip() and set(lines[j + 1].strip()) == {"-"}:
            break  # the next section
        if not line.strip() or len(line) - len(line.lstrip()) != indent:
            continue
        m = _ENTRY.match(line.strip())
        assert m, f"not a parameter entry: {line!r}"
        names += [n.strip() for n in m.group(1).split(",")]
    return names


def _signature_names(obj) -> list[str] | None:
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return None
    out = []
    for p in sig.parameters.values():
        if p.name in ("self", "cls") or p.name.startswith("_"):
            continue
        prefix = {p.VAR_POSITIONAL: "*", p.VAR_KEYWORD: "**"}.get(p.kind, "")
        out.append(prefix + p.name)
    return out


@pytest.mark.parametrize(("module", "name"), _public())
def test_public_name_has_a_numpydoc_docstring(module, name):
    obj = getattr(importlib.import_module(module), name)
    doc = inspect.getdoc(obj)
    assert doc and doc.strip(), f"{module}.{name} has no docstring"
    if (
        inspect.isclass(obj)
        and issubclass(obj, BaseException)
        and obj.__init__ is BaseException.__init__
    ):
        return
    params = _signature_names(obj)
    if not params:
        return
    documented = documented_parameters(obj.__doc__ or "")
    if documented is None and dataclasses.is_dataclass(obj):
        documented = documented_parameters(obj.__doc__ or "", "Attributes")
    assert documented is not None, f"{module}.{name}{params} has no Parameters section"
    missing = [p for p in params if p not in documented and p.lstrip("*") not in documented]
    extra = [
        d
        for d in documented
        if d not in params and "*" + d not in params and "**" + d not in params
    ]
    assert not missing, f"{module}.{name}: parameters not documented: {missing}"
    assert not extra, f"{module}.{name}: documented parameters that do not exist: {extra}"


def test_the_parser_reads_the_sections():
    doc = """Summary.

    Parameters
    ----------
    a, b : float
        Two.
    *args
        More.

    Returns
    -------
    x : float
        Not a parameter.
    """
    assert documented_parameters(doc) == ["a", "b", "*args"]
    assert documented_parameters("Summary only.") is None
