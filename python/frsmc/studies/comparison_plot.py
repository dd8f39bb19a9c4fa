"""Figures of an :class:`frsmc.studies.AutopilotComparison`: FRSMC and the baseline on the same
axes (depth, heading, pitch and roll, both fins commanded and actual, the propeller, sigma and
k of each FRSMC channel), and the 3-D path. Each is drawn on its own
:class:`matplotlib.figure.Figure`: a new pyplot figure, or the one given as ``fig=``."""

from __future__ import annotations

from typing import Any

import numpy as np

from .._optional import require
from ..vehicles.model import STATE_NAMES

__all__ = ["plot_comparison", "plot_comparison_path", "plot_comparison_sensors"]

_I = {name: i for i, name in enumerate(STATE_NAMES)}
_FRSMC, _BASE = "C0", "C1"


def _degrees(v: Any) -> Any:
    return np.degrees(v)


def _metres(v: Any) -> Any:
    return v


def _runs(cmp: Any) -> tuple[Any, Any]:
    return cmp.frsmc, cmp.baseline


def _figure(fig: Any, size: tuple[float, float], what: str) -> Any:
    """The figure to draw in: the caller's, or a new pyplot figure (so that ``plt.show()`` and
    ``plt.gcf()`` see it, as every other plot of frsmc)."""
    if fig is not None:
        return fig
    plt = require("matplotlib.pyplot", what)
    return plt.figure(figsize=size, layout="constrained")


def _grid(
    fig: Any, size: tuple[float, float], what: str, shape: tuple[int, int]
) -> tuple[Any, Any]:
    """The figure (:func:`_figure`) and its grid of axes sharing the time axis."""
    fig = _figure(fig, size, what)
    return fig, fig.subplots(*shape, sharex=True)


def _finish(fig: Any, ax: Any, comparison: Any, before: str, after: str) -> Any:
    """Grid lines on every axis and the title: ``before``, the manoeuvre's set points and rpm,
    ``after``."""
    for row in ax:
        for a in row:
            a.grid(True, alpha=0.3)
    m = comparison.manoeuvre
    fig.suptitle(f"{before}{m.depth:g} m and {np.degrees(m.heading):g} deg at {m.rpm:g} rpm{after}")
    return fig


def plot_comparison(comparison: Any, *, fig: Any = None) -> Any:
    """FRSMC and the baseline autopilot against time, on a 4 x 3 grid.

    Parameters
    ----------
    comparison : AutopilotComparison
        From :func:`frsmc.studies.compare_autopilots`.
    fig : matplotlib.figure.Figure, optional
        Where to draw (empty); a new pyplot figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    require("matplotlib", "plot_comparison()")
    from ..run_files import channel_units

    f, b = _runs(comparison)
    m = comparison.manoeuvre
    deg = np.degrees
    fig, ax = _grid(fig, (13.0, 11.0), "plot_comparison()", (4, 3))
    fs = dict(color=_FRSMC)
    bs = dict(color=_BASE)

    def both(a: Any, name: str, scale: Any = None, **kw: Any) -> None:
        sc = scale or (lambda v: v)
        a.plot(f.t, sc(f.x[_I[name]]), label="FRSMC", **fs, **kw)
        a.plot(b.t, sc(b.x[_I[name]]), "--", label="baseline", **bs, **kw)

    a = ax[0, 0]
    both(a, "z")
    a.axhline(m.depth, color="k", lw=0.6, ls=":", label="set point")
    a.invert_yaxis()
    a.set_ylabel("depth z (m, down)")
    a.legend(fontsize="small")
    a = ax[0, 1]
    both(a, "psi", deg)
    a.axhline(deg(m.heading), color="k", lw=0.6, ls=":", label="set point")
    a.set_ylabel("heading psi (deg)")
    a.legend(fontsize="small")
    a = ax[0, 2]
    both(a, "theta", deg)
    a.plot(f.t, deg(f.x[_I["phi"]]), lw=0.8, color="C2", label="roll phi, FRSMC")
    a.plot(b.t, deg(b.x[_I["phi"]]), "--", lw=0.8, color="C3", label="roll phi, baseline")
    a.lines[0].set_label("pitch theta, FRSMC")
    a.lines[1].set_label("pitch theta, baseline")
    a.set_ylabel("pitch and roll (deg)")
    a.legend(fontsize="small")

    for col, (fin, cmd, title) in enumerate(
        (("delta_r", 0, "rudder"), ("delta_s", 1, "stern plane"))
    ):
        a = ax[1, col]
        a.plot(f.t, deg(f.u[cmd]), lw=0.8, color=_FRSMC, alpha=0.6, label="FRSMC command")
        a.plot(f.t, deg(f.x[_I[fin]]), color=_FRSMC, label="FRSMC actual")
        a.plot(b.t, deg(b.u[cmd]), lw=0.8, color=_BASE, alpha=0.6, label="baseline command")
        a.plot(b.t, deg(b.x[_I[fin]]), "--", color=_BASE, label="baseline actual")
        a.set_ylabel(f"{title} {fin} (deg)")
        a.legend(fontsize="small")
    a = ax[1, 2]
    a.plot(f.t, f.u[2], lw=0.8, color="k", alpha=0.5, label="command n_c (both)")
    both(a, "n")
    a.lines[1].set_label("FRSMC actual n")
    a.lines[2].set_label("baseline actual n")
    a.set_ylabel("propeller (rpm)")
    a.legend(fontsize="small")

    h, d = f.channel("heading"), f.channel("depth")
    hu, du = channel_units(h), channel_units(d)  # the units of the CSV headers
    ax[2, 0].plot(f.t, h.sigma, color=_FRSMC)
    ax[2, 0].set_ylabel(f"FRSMC heading sigma ({hu['sigma']})")
    ax[2, 1].plot(f.t, d.sigma, color=_FRSMC)
    ax[2, 1].set_ylabel(f"FRSMC depth sigma ({du['sigma']})")
    ax[2, 2].plot(f.t, h.k, color=_FRSMC, label=f"heading k ({hu['k']})")
    ax[2, 2].plot(f.t, d.k, color="C2", label=f"depth k ({du['k']})")
    ax[2, 2].set_ylabel(
        "FRSMC switching gain k (" + ", ".join(dict.fromkeys([hu["k"], du["k"]])) + ")"
    )
    ax[2, 2].legend(fontsize="small")

    # The errors to the set point, log scale: the 2 % bands and when each autopilot enters
    # its band for good.
    for col, (ch, name, sp, unit, scale) in enumerate(
        (
            ("heading", "psi", m.heading, "deg", _degrees),
            ("depth", "z", m.depth, "m", _metres),
        )
    ):
        a = ax[3, col]
        for run, style, label in ((f, "-", "FRSMC"), (b, "--", "baseline")):
            err = np.abs(scale(run.x[_I[name]] - sp))
            a.semilogy(
                run.t,
                np.maximum(err, 1e-6),
                style,
                label=label,
                color=_FRSMC if run is f else _BASE,
            )
        band = 0.02 * abs(scale(sp - f.x[_I[name], 0]))
        a.axhline(band, color="k", lw=0.6, ls=":", label="2 % band")
        for who, color in (("frsmc", _FRSMC), ("baseline", _BASE)):
            ts = comparison.metrics[who][ch]["settling_time"]
            if np.isfinite(ts):
                a.axvline(ts, color=color, lw=0.6)
        a.set_ylim(bottom=max(band * 1e-3, 1e-6))
        a.set_ylabel(f"|{ch} error| ({unit})")
        a.set_xlabel("time t (s)")
        a.legend(fontsize="small")
    a = ax[3, 2]
    for run, style, label, color in ((f, "-", "FRSMC", _FRSMC), (b, "--", "baseline", _BASE)):
        a.plot(run.t, run.x[_I["u"]], style, color=color, label=label)
    a.set_ylabel("surge u (m/s)")
    a.set_xlabel("time t (s)")
    a.legend(fontsize="small")
    return _finish(
        fig,
        ax,
        comparison,
        "FRSMC vs baseline autopilot, REMUS 100: ",
        f", current {m.current_speed:g} m/s towards {np.degrees(m.current_direction):g} deg, "
        f"from {m.start}",
    )


def plot_comparison_path(comparison: Any, *, fig: Any = None) -> Any:
    """The 3-D paths of both autopilots (north, east, depth down).

    Parameters
    ----------
    comparison : AutopilotComparison
        From :func:`frsmc.studies.compare_autopilots`.
    fig : matplotlib.figure.Figure, optional
        Where to draw (empty); a new pyplot figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    require("matplotlib", "plot_comparison_path()")
    f, b = _runs(comparison)
    fig = _figure(fig, (9.0, 7.0), "plot_comparison_path()")
    a = fig.add_subplot(projection="3d")
    for run, style, label, color in ((f, "-", "FRSMC", _FRSMC), (b, "--", "baseline", _BASE)):
        x, y, z = run.x[_I["x"]], run.x[_I["y"]], run.x[_I["z"]]
        a.plot(y, x, z, style, color=color, label=label)
        a.plot(y[-1:], x[-1:], z[-1:], "o", color=color)
    a.plot([0.0], [0.0], [0.0], "ks", label="start")
    a.invert_zaxis()
    a.set_xlabel("east y (m)")
    a.set_ylabel("north x (m)")
    a.set_zlabel("depth z (m, down)")
    a.legend()
    m = comparison.manoeuvre
    a.set_title(
        f"paths over {m.t_final:g} s in the current ({m.current_speed:g} m/s towards "
        f"{np.degrees(m.current_direction):g} deg); dots: the ends"
    )
    return fig


def _estimated(run: Any, channel: str, state: str) -> Any:
    """The estimate of ``state`` that ``channel``'s law read, absolute (None without one)."""
    ch = run.channel(channel)
    if ch.x_hat is None or state not in ch.states:
        return None
    return ch.x_hat[ch.states.index(state)] + run.scenario.trim.state[_I[state]]


def _measured(run: Any, channel: str, state: str) -> list[tuple[str, Any, Any]]:
    """The readings of ``state`` that ``channel``'s instruments delivered, absolute, and where
    each arrived."""
    ch = run.channel(channel)
    if getattr(ch, "measurements", None) is None:
        return []
    trim = run.scenario.trim.state[_I[state]]
    return [
        (name, value + trim, np.asarray(got, dtype=bool))
        for name, value, got in zip(ch.measurement_names, ch.measurements, ch.measured, strict=True)
        if name.rsplit(".", 1)[-1] == state
    ]


def plot_comparison_sensors(comparison: Any, *, fig: Any = None) -> Any:
    """FRSMC and the baseline on instruments: the true heading and depth, what FRSMC's
    instruments measured (the baseline's carry the same noise: the same instruments and
    seed), the estimate each autopilot's law read, the errors of the estimates, and the fins,
    on a 3 x 2 grid.

    Parameters
    ----------
    comparison : AutopilotComparison
        From ``compare_autopilots(sensors=...)`` (both autopilots on the same instruments
        and estimator).
    fig : matplotlib.figure.Figure, optional
        Where to draw (empty); a new pyplot figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ConfigError
        A comparison on the exact states (there is no estimate to draw).
    """
    require("matplotlib", "plot_comparison_sensors()")
    from ..errors import ConfigError

    f, b = _runs(comparison)
    if _estimated(f, "heading", "psi") is None or _estimated(b, "heading", "psi") is None:
        raise ConfigError(
            "comparison: plot_comparison_sensors() draws the estimates of a comparison on "
            "instruments (compare_autopilots(sensors=...)), got one on the exact states",
            field="comparison",
        )
    m = comparison.manoeuvre
    fig, ax = _grid(fig, (12.0, 9.0), "plot_comparison_sensors()", (3, 2))
    panels: list[tuple[str, str, float, str, Any]] = [
        ("heading", "psi", m.heading, "deg", _degrees),
        ("depth", "z", m.depth, "m", _metres),
    ]
    for col, (ch, state, sp, unit, scale) in enumerate(panels):
        top, err = ax[0, col], ax[1, col]
        for run, who, color in ((f, "FRSMC", _FRSMC), (b, "baseline", _BASE)):
            est = _estimated(run, ch, state)
            if run is f:  # the baseline's readings carry the same noise, on its own path
                for reading, value, got in _measured(run, ch, state):
                    top.plot(
                        run.t[got],
                        scale(value[got]),
                        ".",
                        ms=1.0,
                        color="0.5",
                        alpha=0.4,
                        label=f"FRSMC measured ({reading})",
                    )
            top.plot(run.t, scale(est), lw=0.6, color=color, alpha=0.5, label=f"{who} estimate")
            top.plot(run.t, scale(run.x[_I[state]]), color=color, label=f"{who} true")
            err.plot(
                run.t,
                scale(est - run.x[_I[state]]),
                lw=0.6,
                color=color,
                alpha=0.8,
                label=f"{who}",
            )
        top.axhline(scale(sp), color="k", lw=0.6, ls=":", label="set point")
        top.set_ylabel(f"{ch} {state} ({unit})")
        err.set_ylabel(f"{state} estimate - true ({unit})")
        if state == "z":
            top.invert_yaxis()
        top.legend(fontsize="small")
        err.legend(fontsize="small")
    for col, fin in enumerate(("delta_r", "delta_s")):
        a = ax[2, col]
        for run, who, style, color in ((b, "baseline", "-", _BASE), (f, "FRSMC", "-", _FRSMC)):
            a.plot(run.t, np.degrees(run.x[_I[fin]]), style, lw=0.7, color=color, label=who)
        a.set_ylabel(f"{'rudder' if fin == 'delta_r' else 'stern plane'} {fin} (deg)")
        a.set_xlabel("time t (s)")
        a.legend(fontsize="small")
    return _finish(
        fig,
        ax,
        comparison,
        f"FRSMC vs baseline, both on {comparison.reading}: ",
        f", seed {comparison.scenario.seed}",
    )
