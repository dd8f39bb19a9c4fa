"""Plots of results. Every function takes ``ax=``, returns what it drew and never calls
``plt.show()``; it works with the Agg backend on a machine with no display."""

from __future__ import annotations

from typing import Any

__all__ = ["plot_response"]


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots()
    return ax


def plot_response(result: Any, ax: Any = None, *, label: str | None = None, reference: bool = True) -> list[Any]:
    """Output ``y`` (and the reference ``y_ref``) against time.

    Returns
    -------
    list of matplotlib.lines.Line2D
    """
    ax = _axes(ax)
    sc = result.scenario
    lines = ax.plot(result.t, result.y, label=label or f"{sc.output_name} ({sc.name})")
    if reference:
        lines += ax.plot(result.t, result.y_ref, "k--", linewidth=1.0, label=f"{sc.output_name}_d")
    ax.set_xlabel("time t (s)")
    unit = ""
    names = sc.state_names or ()
    if sc.state_units and sc.output_name in names:
        unit = f" ({sc.state_units[names.index(sc.output_name)]})"
    ax.set_ylabel(f"{sc.output_name}{unit}")
    ax.legend()
    return lines
