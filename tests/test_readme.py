"""The README's API tour is run as written, so that it cannot drift from the package."""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

README = Path(__file__).resolve().parent.parent / "README.md"


def _python_blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", README.read_text(encoding="utf-8"), flags=re.S)


def test_readme_has_a_tour():
    assert _python_blocks(), "README.md lost its ```python API tour"


def test_readme_tour_runs(capsys):
    import matplotlib.pyplot as plt

    for block in _python_blocks():
        exec(compile(block, str(README), "exec"), {"__name__": "readme_tour"})
    plt.close("all")
    out = capsys.readouterr().out
    # The numbers the tour's comments promise.
    assert "0.0191" in out
    assert "(3, 60001)" in out


def test_readme_figures_exist():
    for rel in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", README.read_text(encoding="utf-8")):
        path = README.parent / rel
        assert path.is_file() and path.stat().st_size > 10_000, rel
