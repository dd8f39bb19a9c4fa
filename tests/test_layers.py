"""The layering rule of ``docs/architecture.md``: the library never imports an application.

The applications sit on the library: the paper's reproduction (``frsmc.paper``), the studies
(``frsmc.studies``: the autopilot comparison, the robustness study) and the command line
(``frsmc.cli`` with its sweep and file writers), plus the deprecated shims that forward to
the paper. Every other module of ``python/frsmc`` is the library. The walk reads the source
(every ``import`` and ``from ... import`` anywhere in a file, and ``import_module("...")``
with a literal name), so a function-level import counts as much as one at the top.
"""

from __future__ import annotations

import ast
import importlib
import sys
import warnings
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "python" / "frsmc"

#: The application layer, by module prefix.
APPLICATIONS = (
    "frsmc.paper",
    "frsmc.studies",
    "frsmc.cli",
    "frsmc.__main__",
    "frsmc.sweep",
    "frsmc.vehicles.run_files",
    # deprecated shims, forwarding to frsmc.paper (gone in the next release)
    "frsmc.scenarios",
    "frsmc.claims",
    "frsmc.reproduce",
)
#: The one allowed upward reach: a module-level ``__getattr__`` that forwards a moved name
#: with a DeprecationWarning, for one release.
DEPRECATION_SHIMS = {"frsmc", "frsmc.vehicles"}
#: What the deprecated shims of the library may reach.
SHIM_TARGETS = {"frsmc.paper", "frsmc.scenarios", "frsmc.studies"}


def _is_application(module: str) -> bool:
    return any(module == a or module.startswith(a + ".") for a in APPLICATIONS)


def _module_name(path: Path) -> tuple[str, str]:
    """(module, package it resolves relative imports in)."""
    parts = list(path.relative_to(PACKAGE.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
        return ".".join(parts), ".".join(parts)
    return ".".join(parts), ".".join(parts[:-1])


def imports(source: str, module: str, package: str) -> list[tuple[str, int, str | None]]:
    """Every frsmc module ``source`` imports: (target, line, enclosing top-level function)."""
    out: list[tuple[str, int, str | None]] = []
    tree = ast.parse(source)

    def visit(node: ast.AST, where: str | None) -> None:
        for child in ast.iter_child_nodes(node):
            scope = where
            if where is None and isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                scope = child.name
            if isinstance(child, ast.ImportFrom):
                if child.level:
                    base = package.split(".")[: len(package.split(".")) - (child.level - 1)]
                    target = ".".join(base + ([child.module] if child.module else []))
                else:
                    target = child.module or ""
                # `from . import paper` imports the submodule frsmc.paper
                names = [f"{target}.{a.name}" for a in child.names]
                out.extend((t, child.lineno, scope) for t in [target, *names])
            elif isinstance(child, ast.Import):
                out.extend((a.name, child.lineno, scope) for a in child.names)
            elif (
                isinstance(child, ast.Call)
                and getattr(child.func, "attr", getattr(child.func, "id", None)) == "import_module"
                and child.args
                and isinstance(child.args[0], ast.Constant)
                and isinstance(child.args[0].value, str)
            ):
                out.append((child.args[0].value, child.lineno, scope))
            visit(child, scope)

    visit(tree, None)
    return [(t, line, fn) for t, line, fn in out if t == "frsmc" or t.startswith("frsmc.")]


def upward_imports(source: str, module: str, package: str) -> list[str]:
    """The imports of an application by a library module, as ``module:line -> target``."""
    if _is_application(module):
        return []
    bad = []
    for target, line, fn in imports(source, module, package):
        if not _is_application(target):
            continue
        if module in DEPRECATION_SHIMS and fn == "__getattr__" and target in SHIM_TARGETS:
            continue
        bad.append(f"{module}:{line} -> {target}")
    return bad


def _library_sources() -> list[tuple[str, str, str]]:
    out = []
    for path in sorted(PACKAGE.rglob("*.py")):
        module, package = _module_name(path)
        out.append((path.read_text(encoding="utf-8"), module, package))
    return out


def test_the_library_never_imports_an_application() -> None:
    bad = [b for src, mod, pkg in _library_sources() for b in upward_imports(src, mod, pkg)]
    assert not bad, "upward imports (library -> application):\n" + "\n".join(bad)


def test_the_walk_sees_every_kind_of_upward_import() -> None:
    # The rule must be able to fail: each form of import, planted in a library module.
    planted = {
        "from .paper import paper_steering": "frsmc.paper",
        "from . import studies": "frsmc.studies",
        "import frsmc.cli": "frsmc.cli",
        "def f():\n    from ..sweep import main": "frsmc.sweep",
        "import importlib\nimportlib.import_module('frsmc.paper.claims')": "frsmc.paper.claims",
    }
    for source, target in planted.items():
        module, package = ("frsmc.vehicles.model", "frsmc.vehicles")
        if source.startswith("from .paper") or source.startswith("from . import"):
            module, package = ("frsmc.simulate", "frsmc")
        found = upward_imports(source, module, package)
        assert any(f.endswith(f"-> {target}") for f in found), (source, found)
    # ... and the shims' allowance is only for their own module-level __getattr__
    shim = "def __getattr__(name):\n    import frsmc.studies\n"
    assert upward_imports(shim, "frsmc.vehicles", "frsmc.vehicles") == []
    assert upward_imports(shim, "frsmc.design", "frsmc") != []
    # an application may import anything
    assert upward_imports("import frsmc.studies", "frsmc.paper.report", "frsmc.paper") == []


def test_importing_the_library_imports_no_application() -> None:
    import subprocess

    code = (
        "import sys, frsmc, frsmc.vehicles\n"
        f"apps = [m for m in sys.modules if m.startswith({APPLICATIONS!r})]\n"
        "print(apps)\n"
        "raise SystemExit(1 if apps else 0)\n"
    )

    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


@pytest.mark.parametrize(
    ("old", "new"),
    [("frsmc.scenarios", "frsmc.paper"), ("frsmc.claims", "frsmc.paper.claims"),
     ("frsmc.reproduce", "frsmc.paper.reproduce")],
)  # fmt: skip
def test_the_old_modules_warn_and_forward(old: str, new: str) -> None:
    sys.modules.pop(old, None)
    with pytest.warns(DeprecationWarning, match=new.replace(".", r"\.")):
        shim = importlib.import_module(old)
    target = importlib.import_module(new)
    for name in shim.__all__:
        assert getattr(shim, name) is getattr(target, name)
    sys.modules.pop(old, None)


def test_moved_names_warn_and_forward() -> None:
    import frsmc.studies as studies
    import frsmc.vehicles as fv

    with pytest.warns(DeprecationWarning, match=r"frsmc\.studies\.compare_autopilots"):
        assert fv.compare_autopilots is studies.compare_autopilots
    with pytest.raises(AttributeError, match="no_such_name"):
        fv.no_such_name  # noqa: B018
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        import frsmc.paper  # the supported spelling says nothing

        assert frsmc.paper.paper_steering is not None


def _private_uses(source: str) -> list[str]:
    """``from X import _name`` and ``module._name`` of another frsmc module in ``source``.

    The package's private modules (``_coerce``, ``_toml``, the native ``_frsmc``, ...) are
    shared by design and named as modules, so importing one is not a private use; a name with
    a leading underscore taken from any module is.
    """
    private_modules = {p.stem for p in PACKAGE.rglob("_*.py")} | {"_frsmc"}
    tree = ast.parse(source)
    modules: set[str] = set()
    uses = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level == 0 and not (node.module or "").startswith("frsmc"):
                continue
            for alias in node.names:
                name = alias.name
                if name.startswith("_") and not name.startswith("__"):
                    if name not in private_modules:
                        uses.append(f"from {'.' * node.level}{node.module or ''} import {name}")
                elif name not in private_modules:
                    modules.add(alias.asname or name)
        elif isinstance(node, ast.Import):
            modules |= {
                (a.asname or a.name).split(".")[0] for a in node.names if a.name.startswith("frsmc")
            }
    for node in ast.walk(tree):
        if (
            isinstance(node, ast.Attribute)
            and isinstance(node.value, ast.Name)
            and node.value.id in modules
            and node.attr.startswith("_")
            and not node.attr.startswith("__")
        ):
            uses.append(f"{node.value.id}.{node.attr}")
    return uses


def test_the_walk_finds_a_private_use() -> None:
    source = "from ..batch import _range\nfrom . import _coerce, system\nsystem._helper()\n"
    assert _private_uses(source) == ["from ..batch import _range", "system._helper"]
    assert _private_uses("from . import _coerce\n_coerce.real(1, 'x')\n") == []


def test_no_module_uses_another_modules_private_names() -> None:
    found = {
        str(p.relative_to(PACKAGE)): uses
        for p in sorted(PACKAGE.rglob("*.py"))
        if (uses := _private_uses(p.read_text(encoding="utf-8")))
    }
    assert found == {}, "give these names a public spelling (docs/architecture.md)"
