"""The vehicle section of ``frsmc reproduce`` (not in the paper): the two-channel FRSMC
autopilot against the baseline autopilot on the reference manoeuvre of the REMUS 100
(``docs/vehicles.md``, "The two-channel autopilot"), its figures, ``vehicle.json`` and the
metrics table of ``report.md``."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

from .._json import json_value

__all__ = [
    "VEHICLE_FIGURES",
    "vehicle_comparison",
    "vehicle_figure_tasks",
    "vehicle_report",
    "vehicle_markdown",
]

#: The vehicle figures' stems, in the order ``frsmc reproduce`` draws them.
VEHICLE_FIGURES = ("vehicle_comparison", "vehicle_path")


def vehicle_comparison() -> Any:
    """The reference manoeuvre flown by the FRSMC autopilot and by the baseline.

    Returns
    -------
    AutopilotComparison
    """
    from ..studies import compare_autopilots

    return compare_autopilots()


def vehicle_figure_tasks(comparison: Any) -> list[tuple[str, Callable[[], Any]]]:
    """The vehicle figures as ``(stem, make)``.

    Parameters
    ----------
    comparison : AutopilotComparison
        From :func:`vehicle_comparison`.

    Returns
    -------
    list of (str, callable)
    """
    from matplotlib.figure import Figure

    from ..studies import plot_comparison, plot_comparison_path

    # Figures outside pyplot: a batch of files leaves no open figures behind.
    return [
        (
            "vehicle_comparison",
            lambda: plot_comparison(comparison, fig=Figure((13.0, 11.0), layout="constrained")),
        ),
        (
            "vehicle_path",
            lambda: plot_comparison_path(comparison, fig=Figure((9.0, 7.0), layout="constrained")),
        ),
    ]


def vehicle_report(comparison: Any) -> dict[str, Any]:
    """The report's ``vehicle`` entry: the manoeuvre, every metric of both autopilots (SI
    units and radians, as ``vehicle.json``), their units and the goal's inequalities.

    Parameters
    ----------
    comparison : AutopilotComparison
        From :func:`vehicle_comparison`.

    Returns
    -------
    dict
    """
    from ..studies import METRIC_UNITS

    m = comparison.manoeuvre
    return {
        "manoeuvre": {
            "depth": m.depth,
            "heading": m.heading,
            "rpm": m.rpm,
            "t_final": m.t_final,
            "current_speed": m.current_speed,
            "current_direction": m.current_direction,
            "start": m.start,
        },
        "autopilots": json_value(comparison.metrics),
        "units": METRIC_UNITS,
        "goal": {ch: {k: bool(v) for k, v in g.items()} for ch, g in comparison.goal().items()},
    }


def _cell(v: Any) -> str:
    return "not settled" if v is None else f"{v:.4g}"


def vehicle_markdown(vehicle: Mapping[str, Any]) -> list[str]:
    """The vehicle section of ``report.md``.

    Parameters
    ----------
    vehicle : mapping
        :func:`vehicle_report`'s dict.

    Returns
    -------
    list of str
        Markdown lines.
    """
    m = vehicle["manoeuvre"]
    lines = [
        "",
        "## The vehicle (not in the paper): FRSMC against the baseline autopilot",
        "",
        f"The REMUS 100 (6-DOF) dives to {m['depth']:g} m and turns to "
        f"{math.degrees(m['heading']):g} deg at {m['rpm']:g} rpm in a {m['current_speed']:g} "
        f"m/s current towards {math.degrees(m['current_direction']):g} deg, {m['t_final']:g} s "
        f"from {m['start']}: the two-channel FRSMC autopilot of `frsmc.vehicles."
        "design_autopilot` against the baseline (Fossen 2021's depth PID and heading integral "
        "SMC with the published gains), both channels of one simulator run, scored by the "
        "core's one metrics accumulator at every RK4 step, against the set point "
        "(`vehicle.json`).",
        "",
        "| channel | metric | unit | FRSMC | baseline |",
        "|---|---|---|---|---|",
    ]
    auto = vehicle["autopilots"]
    for ch in ("heading", "depth"):
        for key, unit in vehicle["units"][ch].items():
            lines.append(
                f"| {ch} | {key} | {unit} | {_cell(auto['frsmc'][ch][key])} | "
                f"{_cell(auto['baseline'][ch][key])} |"
            )
    goal = vehicle["goal"]
    met = [f"{ch}: {k} {'yes' if v else '**no**'}" for ch, g in goal.items() for k, v in g.items()]
    lines += [
        "",
        "Goal (FRSMC within the 2 % band sooner, overshoot at most 2 %, no more fin travel): "
        + "; ".join(met)
        + ".",
    ]
    return lines
