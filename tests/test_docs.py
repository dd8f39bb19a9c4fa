"""The documentation's code is run, so that it cannot drift from the package.

- Every ``pycon`` block (``>>>`` lines and their expected output) of every Markdown page in
  ``docs/`` is run as a doctest, the blocks of one page in one namespace, in page order.
- The command-line examples in the README and in the CLI page are run as printed (in a
  scratch folder, from the checkout's ``examples/``), except ``frsmc reproduce``, which
  ``scripts/reproduce.sh`` and tests/test_cli.py cover.
- The docs configuration puts the optional pages (paper, vehicles, distributed) in the
  toctree exactly when their files exist.

The Sphinx build itself (warnings as errors, the gallery scripts) is ``scripts/docs.sh``.
"""

from __future__ import annotations

import doctest
import importlib.util
import re
import shlex
import subprocess
import sys
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
README = ROOT / "README.md"

PYCON = re.compile(r"^```pycon\n(.*?)^```", flags=re.S | re.M)
CONSOLE = re.compile(r"^```console\n(.*?)^```", flags=re.S | re.M)


def _pages_with_examples() -> list[Path]:
    pages = sorted(p for p in DOCS.rglob("*.md") if "_build" not in p.parts)
    return [p for p in pages if PYCON.search(p.read_text(encoding="utf-8"))]


def test_docs_have_examples():
    # the guide pages that promise executed examples; a lost block fails here
    names = {p.relative_to(DOCS).as_posix() for p in _pages_with_examples()}
    expected = {
        "guide/getting-started.md",
        "guide/method.md",
        "guide/design.md",
        "guide/scenarios.md",
        "guide/simulation.md",
        "guide/metrics.md",
        "guide/batch.md",
    }
    assert expected <= names, expected - names


@pytest.mark.parametrize(
    "page", _pages_with_examples(), ids=lambda p: p.relative_to(DOCS).as_posix()
)
def test_page_examples_run(page: Path):
    import matplotlib.pyplot as plt

    text = "\n".join(PYCON.findall(page.read_text(encoding="utf-8")))
    parser = doctest.DocTestParser()
    test = parser.get_doctest(text, {"__name__": "docs_page"}, page.name, str(page), 0)
    assert test.examples, page
    runner = doctest.DocTestRunner(
        optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE, verbose=False
    )
    out: list[str] = []
    try:
        runner.run(test, out=out.append)
    finally:
        plt.close("all")
    assert runner.failures == 0, "".join(out)


def _cli_lines(text: str, prompt: str) -> list[str]:
    lines = []
    for raw in text.splitlines():
        line = raw.strip()
        if line.startswith(prompt):
            line = line[len(prompt) :].strip()
        elif prompt:
            continue
        line = line.split("  #", 1)[0].strip()
        if line.startswith("frsmc ") and not line.startswith("frsmc reproduce"):
            lines.append(line)
    return lines


def _readme_cli() -> list[str]:
    # the README's indented command blocks (four spaces), as printed
    text = README.read_text(encoding="utf-8")
    blocks = re.findall(r"(?:^    \S.*\n)+", text, flags=re.M)
    return [c for b in blocks for c in _cli_lines(b, "")]


def _docs_cli() -> list[str]:
    text = (DOCS / "guide" / "cli.md").read_text(encoding="utf-8")
    return [c for b in CONSOLE.findall(text) for c in _cli_lines(b, "$ ")]


def test_cli_examples_found():
    assert len(_readme_cli()) >= 3 and len(_docs_cli()) >= 3


def _frsmc_executable() -> str:
    # the console script of the environment running the tests (the README says to use
    # .venv/bin/frsmc or to activate .venv: that is this environment under scripts/test.sh)
    exe = Path(sys.executable).with_name("frsmc")
    assert exe.exists(), f"no frsmc console script beside {sys.executable}"
    return str(exe)


@pytest.mark.parametrize("command", sorted(set(_readme_cli() + _docs_cli())))
def test_cli_example_runs(command: str, tmp_path: Path):
    (tmp_path / "examples").symlink_to(ROOT / "examples", target_is_directory=True)
    argv = [_frsmc_executable(), *shlex.split(command)[1:]]
    proc = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f"{command}\n{proc.stdout}\n{proc.stderr}"
    out = next((a for a in zip(argv, argv[1:], strict=False) if a[0] == "--out"), None)
    if out is not None:
        written = list((tmp_path / out[1]).iterdir())
        assert written, f"{command} wrote nothing into {out[1]}"


def _conf():
    pytest.importorskip("sphinx")
    spec = importlib.util.spec_from_file_location("frsmc_docs_conf", DOCS / "conf.py")
    assert spec is not None and spec.loader is not None
    conf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(conf)
    return conf


def test_optional_pages_follow_their_files(tmp_path: Path, monkeypatch: pytest.MonkeyPatch):
    conf = _conf()
    fake = tmp_path / "docs"
    fake.mkdir()
    monkeypatch.setattr(conf, "HERE", fake)
    assert conf._optional_pages() == ["/" + conf.PAPER_STUB]
    (fake / "vehicles.md").write_text("# Vehicles\n", encoding="utf-8")
    assert conf._optional_pages() == ["/" + conf.PAPER_STUB, "/vehicles"]
    for name in ("paper", "distributed"):
        (fake / f"{name}.md").write_text(f"# {name}\n", encoding="utf-8")
    assert conf._optional_pages() == ["/paper", "/vehicles", "/distributed"]


def test_paper_stub_excluded_once_paper_exists():
    conf = _conf()
    stub_excluded = conf.PAPER_STUB + ".md" in conf.exclude_patterns
    assert stub_excluded == (DOCS / "paper.md").exists()


def test_docs_script_is_wired_into_ci():
    # the docs build with warnings as errors is part of the one CI command
    assert "scripts/docs.sh" in (ROOT / "scripts" / "test.sh").read_text(encoding="utf-8")
    script = (ROOT / "scripts" / "docs.sh").read_text(encoding="utf-8")
    assert "-W" in script and "--keep-going" in script


def test_gallery_scripts_are_plot_scripts():
    scripts = sorted((ROOT / "examples" / "gallery").glob("plot_*.py"))
    assert len(scripts) >= 4
    for s in scripts:
        text = s.read_text(encoding="utf-8")
        assert text.startswith('"""') and "matplotlib" in text, s.name
