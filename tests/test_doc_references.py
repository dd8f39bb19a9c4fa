"""The repository stands alone: nothing in the Python package, the tests, the docs, the
examples or the README points at notes outside it, and every reference to a section of
``docs/paper.md`` names a section that exists."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAPER = (ROOT / "docs" / "paper.md").read_text(encoding="utf-8")
SECTIONS = {m.group(1).strip() for m in re.finditer(r"^#+ (.+)$", PAPER, flags=re.M)}
AREAS = ("python", "tests", "docs", "examples", "scripts", "crates", "benches", "README.md")
# Spelled in pieces so that this file, the one place that must name them, is not itself a
# reference to outside the repository for any scan of the tree.
_SHARED = "sha" + "red"
OUTSIDE = (
    "../" + _SHARED,
    "/work/" + _SHARED,
    "paper" + "-notes",
    "notes section",
    "reading notes",
    "notes' ",
)


def _files() -> list[Path]:
    out = subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", *AREAS],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    me = Path(__file__).resolve()
    return [
        ROOT / f
        for f in out
        if (ROOT / f).suffix in (".py", ".md", ".toml", ".sh", ".pyi", ".rs", ".c")
        and (ROOT / f).resolve() != me
    ]


def test_nothing_refers_outside_the_repository():
    hits = []
    for path in _files():
        text = path.read_text(encoding="utf-8")
        for needle in OUTSIDE:
            if needle in text:
                hits.append(f"{path.relative_to(ROOT)}: {needle}")
    assert not hits, hits


def test_references_to_paper_md_name_existing_sections():
    assert {"Errata", "Open parameters", "Claims", "The fuzzy tuner"} <= SECTIONS
    cited = []
    for path in _files():
        text = path.read_text(encoding="utf-8")
        for m in re.finditer(r"docs/paper\.md`*,? [\"'(]*([A-Z][A-Za-z0-9 -]+?)[\"')]", text):
            cited.append((path.relative_to(ROOT), m.group(1)))
    assert cited, "no reference found: the pattern is wrong"
    missing = [(str(p), s) for p, s in cited if s not in SECTIONS]
    assert not missing, missing
