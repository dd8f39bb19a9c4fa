"""Plots of vehicle runs: the path in the horizontal plane, heading and rudder against time."""

from __future__ import annotations

from typing import Any

import numpy as np

from .model import STATE_NAMES

__all__ = ["plot_path", "plot_heading_rudder"]

_I = {name: i for i, name in enumerate(STATE_NAMES)}


def _run(obj: Any) -> Any:
    return getattr(obj, "run", obj)


def _axes(ax: Any) -> Any:
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    return ax


def plot_path(result: Any, ax: Any = None, **line_kw: Any) -> list:
    """The path in the horizontal plane, north up, east to the right (equal scales).

    Parameters
    ----------
    result : VehicleRun, TurningCircle or ZigzagTest
        A run, or a manoeuvre holding one.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.
    **line_kw
        Passed to ``ax.plot``.

    Returns
    -------
    list of Line2D
        The path and the start marker.
    """
    run = _run(result)
    ax = _axes(ax)
    north, east = run.x[_I["x"]], run.x[_I["y"]]
    lines = ax.plot(east, north, **line_kw)
    lines += ax.plot(east[:1], north[:1], "o", color=lines[0].get_color(), label="start")
    ax.set_xlabel("east y (m)")
    ax.set_ylabel("north x (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    return lines


def plot_heading_rudder(result: Any, ax: Any = None) -> list:
    """Heading change, rudder angle and rudder command against time, in degrees.

    Parameters
    ----------
    result : VehicleRun, TurningCircle or ZigzagTest
        A run, or a manoeuvre holding one.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    list of Line2D
        Heading change, rudder angle, rudder command.
    """
    run = _run(result)
    ax = _axes(ax)
    t = run.t
    psi = np.degrees(run.x[_I["psi"]] - run.x[_I["psi"], 0])
    lines = ax.plot(t, psi, label="heading change psi - psi(0)")
    lines += ax.plot(t, np.degrees(run.x[_I["delta_r"]]), label="rudder delta_r")
    lines += ax.plot(t, np.degrees(run.u[0]), "--", lw=0.8, label="rudder command delta_r_c")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("angle (deg)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    return lines
