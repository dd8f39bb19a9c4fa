"""Plots of results and designs. Every function takes ``ax=``, returns what it drew and never
calls ``plt.show()``; it works with the Agg backend on a machine with no display.

Computation is kept apart from drawing: :func:`signal_values`, :func:`profile_values` and
:func:`root_locus` compute, the ``plot_*`` functions draw.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .design import RootLocusSteps
from .errors import ConfigError
from .result import SIGNALS

__all__ = [
    "plot_response",
    "plot_signal",
    "plot_family",
    "plot_profile",
    "plot_root_locus",
    "plot_bars",
    "signal_values",
    "signal_label",
    "signal_unit",
    "signal_units",
    "no_offset",
    "plot_control",
    "decimate",
    "profile_values",
    "root_locus",
    "RootLocus",
    "tex_safe",
]

#: Signals of a result besides its states (``SimulationResult`` attributes, and ``error``).
_SIGNALS = (*SIGNALS[:2], "error", *SIGNALS[2:])


def tex_safe(text: str) -> str:
    """``text`` with its dollar signs escaped, so that matplotlib draws a user's name as it is
    written instead of parsing it as mathtext (an unbalanced ``$`` or ``$\\frac$`` in a
    scenario or state name would otherwise fail when the figure is saved).

    Parameters
    ----------
    text : str
        A name from a scenario (its name, state names, units).

    Returns
    -------
    str
    """
    return str(text).replace("$", r"\$")


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots()
    return ax


# ---------------------------------------------------------------- time series


def signal_values(result: Any, name: str) -> np.ndarray:
    """One recorded signal of a result.

    Parameters
    ----------
    result : SimulationResult
        A run.
    name : str
        A state name of the scenario (``"psi"``, ``"theta"``; or ``"x1"``...), or one of
        ``"y"``, ``"y_ref"``, ``"error"`` (``y - y_ref``), ``"u"``, ``"u_nominal"``,
        ``"u_switch"``, ``"sigma"``, ``"k"``, ``"u_command"``.

    Returns
    -------
    ndarray (N,)

    Raises
    ------
    ConfigError
        An unknown name (the message lists the known ones).
    """
    names = tuple(result.scenario.state_names or ())
    if name in names:
        return np.asarray(result.x[names.index(name)])
    if name in _SIGNALS:
        return np.asarray(getattr(result, name))
    if name.startswith("x") and name[1:].isdigit() and 1 <= int(name[1:]) <= result.x.shape[0]:
        return np.asarray(result.x[int(name[1:]) - 1])
    raise ConfigError(
        f"signal: unknown signal {name!r}; known: {list(names) + list(_SIGNALS)}", field="signal"
    )


def signal_units(input_unit: str, output_unit: str) -> dict[str, str]:
    """The unit of every recorded signal of a loop: the one source of the units in CSV
    headers, plots, ``metrics.json`` and the docs (linear scenarios and vehicle channels).

    ``sigma`` is in ``[u]*s`` and ``k`` in ``[u]`` whatever the output:
    ``sigma' = g^T b u + ...`` and ``u_s = -(g^T b)^-1 k sat(sigma / phi)`` (eqs. 5, 13,
    18), and every frsmc design has ``g^T b = 1`` (a number), so a boundary layer ``phi`` is
    in ``[u]*s`` too. A depth channel's sigma is therefore in rad*s, not m.

    Parameters
    ----------
    input_unit : str
        The unit of the loop's input ``u`` (``""`` when not given).
    output_unit : str
        The unit of its output ``y`` (``""`` when not given).

    Returns
    -------
    dict of str to str
        ``y``, ``y_ref``, ``error``, ``u``, ``u_nominal``, ``u_switch``, ``u_command``,
        ``sigma``, ``k`` (``""`` where the unit is not known).
    """
    u, y = str(input_unit), str(output_unit)
    out = {name: y for name in ("y", "y_ref", "error")}
    out.update({name: u for name in ("u", "u_nominal", "u_switch", "k", "u_command")})
    out["sigma"] = f"{u}*s" if u else ""
    return out


def signal_unit(scenario: Any, name: str) -> str:
    """The unit of a signal in a scenario's units (``""`` where the scenario gives none).

    The signals' units are :func:`signal_units`'.

    Parameters
    ----------
    scenario : Scenario
        Supplies the names and units.
    name : str
        As for :func:`signal_values`, or ``"t"``.

    Returns
    -------
    str
    """
    from .metrics import output_unit

    names = tuple(scenario.state_names or ())
    units = tuple(scenario.state_units or ())
    if name == "t":
        return "s"
    if name in names:
        return units[names.index(name)] if len(units) == len(names) else ""
    return signal_units(str(scenario.input_unit), output_unit(scenario)).get(name, "")


def no_offset(ax: Any) -> None:
    """Plain tick labels on both axes: no offset (``+1.0e-6`` over a variation that small
    blows it up to the full axis) and no scientific factor hidden in a corner.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes.
    """
    for axis in (ax.xaxis, ax.yaxis):
        fmt = axis.get_major_formatter()
        if hasattr(fmt, "set_useOffset"):
            fmt.set_useOffset(False)


def signal_label(scenario: Any, name: str) -> str:
    """Axis label with units, e.g. ``"psi (rad)"`` or ``"delta_r (rad)"``.

    Parameters
    ----------
    scenario : Scenario
        Supplies the state, input and output names and units.
    name : str
        As for :func:`signal_values`.
    """
    names = tuple(scenario.state_names or ())
    unit = signal_unit(scenario, name)
    if name in names:
        text = name
    elif name in ("y", "y_ref", "error"):
        y = scenario.output_name
        text = {"y": y, "y_ref": f"{y}_d", "error": f"{y} - {y}_d"}[name]
    elif name in ("u", "u_nominal", "u_switch", "u_command"):
        u = scenario.input_name
        text = {
            "u": u,
            "u_nominal": f"{u} nominal part u_o",
            "u_switch": f"{u} switching part u_s",
            "u_command": f"{u} command (before the servo lag)",
        }[name]
    elif name == "sigma":
        text = "sliding function sigma"
    elif name == "k":
        text = "switching gain k"
    else:
        text = name
    return tex_safe(f"{text} ({unit})" if unit else text)


def decimate(t: Any, y: Any, max_points: int | None = 4000) -> tuple[np.ndarray, np.ndarray]:
    """Thin a long series for drawing while keeping its envelope.

    The series is cut into ``max_points // 2`` buckets and each bucket contributes its
    minimum and maximum (in time order), so peaks and a chattering band look as they do at
    full resolution while the file stays small and fast to render.

    Parameters
    ----------
    t, y : array_like (N,)
        Times and values.
    max_points : int or None
        Largest number of points returned; None returns the series unchanged.

    Returns
    -------
    t, y : ndarray
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if max_points is None or t.size <= max_points:
        return t, y
    buckets = max(1, int(max_points) // 2)
    edges = np.linspace(0, t.size, buckets + 1).astype(int)
    idx: list[int] = []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        if b <= a:
            continue
        seg = y[a:b]
        i, j = a + int(np.argmin(seg)), a + int(np.argmax(seg))
        idx.extend((i, j) if i <= j else (j, i))
    if idx[-1] != t.size - 1:
        idx.append(t.size - 1)
    sel = np.asarray(idx)
    return t[sel], y[sel]


def plot_response(
    result: Any,
    ax: Any = None,
    *,
    label: str | None = None,
    reference: bool = True,
    max_points: int | None = None,
) -> list[Any]:
    """Output ``y`` (and the reference ``y_ref``) against time.

    Parameters
    ----------
    result : SimulationResult
        A run.
    ax : matplotlib.axes.Axes, optional
        Where to draw (a new figure when omitted).
    label : str, optional
        Legend entry of the output (default: output name and scenario name).
    reference : bool
        Draw the reference as a dashed black line.
    max_points : int or None
        Thin long series to this many points keeping their envelope (:func:`decimate`);
        None (the default) draws every sample.

    Returns
    -------
    list of matplotlib.lines.Line2D
    """
    ax = _axes(ax)
    sc = result.scenario
    lines = ax.plot(
        *decimate(result.t, result.y, max_points),
        label=label or tex_safe(f"{sc.output_name} ({sc.name})"),
    )
    if reference:
        lines += ax.plot(
            *decimate(result.t, result.y_ref, max_points),
            "k--",
            linewidth=1.0,
            label=tex_safe(f"{sc.output_name}_d"),
        )
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(signal_label(sc, "y"))
    no_offset(ax)
    ax.legend()
    return lines


def plot_signal(
    result: Any,
    name: str,
    ax: Any = None,
    *,
    label: str | None = None,
    max_points: int | None = 4000,
    **line_kwargs: Any,
) -> list[Any]:
    """One signal of a run against time, with labelled axes.

    Parameters
    ----------
    result : SimulationResult
        A run.
    name : str
        As for :func:`signal_values`.
    ax : matplotlib.axes.Axes, optional
        Where to draw.
    label : str, optional
        Legend entry (default: the scenario name).
    max_points : int or None
        Thin the series to this many points keeping its envelope (:func:`decimate`); None
        draws every sample.
    **line_kwargs
        Passed to ``Axes.plot``.

    Returns
    -------
    list of matplotlib.lines.Line2D
    """
    ax = _axes(ax)
    t, y = decimate(result.t, signal_values(result, name), max_points)
    lines = ax.plot(t, y, label=label or tex_safe(result.scenario.name), **line_kwargs)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(signal_label(result.scenario, name))
    no_offset(ax)
    return lines


def plot_family(
    results: Sequence[Any],
    name: str,
    ax: Any = None,
    *,
    labels: Sequence[str] | None = None,
    reference: bool = False,
    title: str | None = None,
    styles: Sequence[Mapping[str, Any]] | None = None,
) -> list[Any]:
    """The same signal of several runs (e.g. eta = 1, 2, 3) on one axes, with a legend.

    Parameters
    ----------
    results : sequence of SimulationResult
        The runs.
    name : str
        As for :func:`signal_values`.
    ax : matplotlib.axes.Axes, optional
        Where to draw.
    labels : sequence of str, optional
        Legend entries (default: the scenario names).
    reference : bool
        Also draw the first run's reference ``y_ref`` (dashed black).
    title : str, optional
        Axes title.
    styles : sequence of mapping, optional
        Per-run keyword arguments of ``Axes.plot`` (colours, line styles).

    Returns
    -------
    list of matplotlib.lines.Line2D
        One line per run, then the reference if drawn.
    """
    ax = _axes(ax)
    if not results:
        raise ConfigError("results: expected at least one result, got none", field="results")
    labels = list(labels) if labels is not None else [tex_safe(r.scenario.name) for r in results]
    if len(labels) != len(results):
        raise ConfigError(
            f"labels: expected {len(results)} labels, got {len(labels)}", field="labels"
        )
    lines: list[Any] = []
    for i, (res, lab) in enumerate(zip(results, labels, strict=True)):
        kw = dict(styles[i]) if styles is not None else {}
        kw.setdefault("linewidth", 1.4)
        lines += plot_signal(res, name, ax, label=lab, **kw)
    if reference:
        sc = results[0].scenario
        lines += ax.plot(
            *decimate(results[0].t, results[0].y_ref),
            "k--",
            linewidth=1.0,
            label=tex_safe(f"{sc.output_name}_d"),
        )
    if title:
        ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend()
    return lines


# ---------------------------------------------------------------- disturbance profiles


def profile_values(profile: Any, t: Any) -> np.ndarray:
    """A time profile d(t) of :mod:`frsmc.signals` evaluated on ``t``.

    Mirrors the core's ``Profile::eval`` (crates/frsmc-core/src/disturbance.rs): a step is 0
    before its time and ``value`` from it on; a pulse is ``value`` for ``start <= t <= end``;
    a table interpolates linearly and holds its end values.

    Parameters
    ----------
    profile : ConstantProfile, StepProfile, Pulse, Sine, SumOfSines or TableProfile
        The profile (anything with ``to_config()`` giving one of those types).
    t : array_like
        Times (s).

    Returns
    -------
    ndarray
        ``d(t)``, of the shape of ``t``.
    """
    t = np.asarray(t, dtype=float)
    cfg = profile.to_config()
    kind = cfg["type"]
    if kind == "constant":
        return np.full_like(t, cfg["value"])
    if kind == "step":
        return np.where(t < cfg["time"], 0.0, cfg["value"])
    if kind == "pulse":
        return np.where((t >= cfg["start"]) & (t <= cfg["end"]), cfg["value"], 0.0)
    if kind == "sine":
        return cfg["amplitude"] * np.sin(cfg["omega"] * t + cfg["phase"])
    if kind == "sum_of_sines":
        phases = cfg["phases"] or [0.0] * len(cfg["amplitudes"])
        out = np.zeros_like(t)
        for a, w, p in zip(cfg["amplitudes"], cfg["omegas"], phases, strict=True):
            out += a * np.sin(w * t + p)
        return out
    if kind == "table":
        return np.interp(t, cfg["t"], cfg["y"])
    raise ConfigError(f"profile: unknown profile type {kind!r}", field="profile")


def plot_profile(
    profile: Any, t: Any, ax: Any = None, *, label: str = "d(t)", unit: str = "", **line_kwargs: Any
) -> list[Any]:
    """A disturbance profile d(t) against time (Fig. 14 of the paper).

    Parameters
    ----------
    profile : Profile
        See :func:`profile_values`.
    t : array_like
        Times (s).
    ax : matplotlib.axes.Axes, optional
        Where to draw.
    label : str
        Legend entry and y-axis label.
    unit : str
        Unit of d for the y-axis label (the paper gives none).
    **line_kwargs
        Passed to ``Axes.plot``.

    Returns
    -------
    list of matplotlib.lines.Line2D
    """
    ax = _axes(ax)
    t = np.asarray(t, dtype=float)
    lines = ax.plot(*decimate(t, profile_values(profile, t)), label=label, **line_kwargs)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(f"{label} ({unit})" if unit else label)
    return lines


# ---------------------------------------------------------------- root locus


@dataclass(frozen=True, eq=False)
class RootLocus:
    """Root locus of ``p_hat(s) + K z(s) / lead`` (eq. 9 with ``z`` made monic).

    Attributes
    ----------
    gains : ndarray (m,)
        ``K`` from 0 to ``gain_factor * K_design``, with the sign of ``K_design``.
    roots : ndarray of complex (m, n)
        Closed-loop roots at each gain; column ``j`` follows one branch.
    design_gain : float
        ``K_design = k_hat * lead(z)`` (the paper's ``k`` of Step 4).
    open_loop_poles : ndarray of complex
        Roots of ``p_hat`` (where the branches start).
    zeros : ndarray of complex
        Roots of ``z`` (where finite branches end).
    closed_loop_poles : ndarray of complex
        The design's sliding poles ``eig(A_eq)``.
    """

    gains: np.ndarray
    roots: np.ndarray
    design_gain: float
    open_loop_poles: np.ndarray
    zeros: np.ndarray
    closed_loop_poles: np.ndarray

    @property
    def negative(self) -> bool:
        """True for a ``K <= 0`` (0-degree) locus."""
        return self.design_gain < 0


def _match(prev: np.ndarray, new: np.ndarray) -> np.ndarray:
    """``new`` reordered so that element j is the one nearest to ``prev[j]`` (greedy on the
    sorted pairwise distances; the gain grid is fine enough for this to follow branches)."""
    d = np.abs(prev[:, None] - new[None, :])
    order = np.argsort(d, axis=None)
    out = np.empty_like(new)
    used_p: set[int] = set()
    used_n: set[int] = set()
    for flat in order:
        i, j = divmod(int(flat), new.size)
        if i in used_p or j in used_n:
            continue
        out[i] = new[j]
        used_p.add(i)
        used_n.add(j)
        if len(used_p) == new.size:
            break
    return out


def root_locus(design: Any, *, gain_factor: float = 4.0, points: int = 1500) -> RootLocus:
    """Compute the root locus of a design's equivalent open loop G(s) (eq. 9 / eq. 20).

    The sliding poles are the roots of ``p_hat(s) + k_hat z(s)``. With ``z`` written monic,
    ``z = lead * z_m``, they are the roots of ``p_hat(s) + K z_m(s)`` with
    ``K = k_hat * lead``: ``k_hat`` is negative in both paper designs because ``lead < 0``,
    while ``K > 0`` (the paper's ``k``), so the usual 180-degree locus is drawn for ``K >= 0``.

    Parameters
    ----------
    design : SurfaceDesign
        An integral-surface design (``kind == "integral"``).
    gain_factor : float
        The locus runs from 0 to ``gain_factor * K_design``.
    points : int
        Number of gains (spaced quadratically, denser near 0 where branches move fastest).

    Returns
    -------
    RootLocus

    Raises
    ------
    ConfigError
        A design without ``G_open_loop`` (an explicit or classic surface) or bad arguments.
    """
    if not hasattr(design, "G_open_loop") or getattr(design, "kind", "integral") != "integral":
        raise ConfigError(
            "design: the root locus needs an integral-surface SurfaceDesign "
            f"(root_locus_design or place_surface), got {type(design).__name__} "
            f"of kind {getattr(design, 'kind', None)!r}",
            field="design",
        )
    if not (np.isfinite(gain_factor) and gain_factor > 0):
        raise ConfigError(f"gain_factor: must be > 0, got {gain_factor!r}", field="gain_factor")
    if int(points) < 2:
        raise ConfigError(f"points: must be >= 2, got {points!r}", field="points")
    num, den = design.G_open_loop()  # k_hat z(s), p_hat(s)
    z = np.asarray(design.z_poly, dtype=float)
    lead = float(z[0])
    z_monic = z / lead
    k_design = float(design.k_hat) * lead
    den = np.asarray(den, dtype=float)
    s = np.linspace(0.0, 1.0, int(points)) ** 2
    gains = s * gain_factor * k_design
    # Add the break-away gains (real roots of p_hat' z_m - p_hat z_m' = 0), where two
    # branches meet, so the drawn branches meet there exactly.
    slope = np.polysub(np.polymul(np.polyder(den), z_monic), np.polymul(den, np.polyder(z_monic)))
    for sb in np.roots(slope):
        if abs(sb.imag) <= 1e-9 * max(1.0, abs(sb)):
            kb = -np.polyval(den, sb.real) / np.polyval(z_monic, sb.real)
            if np.isfinite(kb) and 0.0 < kb / k_design < gain_factor:
                gains = np.append(gains, kb)
    gains = np.sort(gains) if k_design > 0 else -np.sort(-gains)
    roots = np.empty((gains.size, den.size - 1), dtype=complex)
    prev: np.ndarray | None = None
    for i, k in enumerate(gains):
        r = np.roots(np.polyadd(den, k * z_monic)).astype(complex)
        r = r if prev is None else _match(prev, r)
        roots[i] = r
        prev = r
    zeros = np.roots(z_monic).astype(complex) if z_monic.size > 1 else np.zeros(0, complex)
    return RootLocus(
        gains=gains,
        roots=roots,
        design_gain=k_design,
        open_loop_poles=np.roots(den).astype(complex),
        zeros=zeros,
        closed_loop_poles=np.asarray(design.poles, dtype=complex),
    )


_STEP_MARK = {"marker": "x", "s": 140, "linewidths": 2.5, "zorder": 5}


def _scatter_poles(ax: Any, points: Any, **style: Any) -> Any:
    """Complex points drawn at (real, imaginary)."""
    p = np.atleast_1d(np.asarray(points, dtype=complex))
    return ax.scatter(p.real, p.imag, **style)


def plot_root_locus(
    design: Any, ax: Any = None, *, gain_factor: float = 4.0, title: str | None = None
) -> dict[str, Any]:
    """Root locus of the equivalent open loop with the design's choices marked.

    Marks the open-loop poles of ``p_hat`` (x), the plant zeros (o), and, when the design
    recorded them (``root_locus_design``), the cancelling poles of Step 1, the far poles of
    Step 2, ``-p1`` of Step 3 and the dominant poles ``s_d1, s_d2`` of Step 2; the closed-loop
    poles at the chosen gain ``K = k`` of Step 4 are filled squares.

    Parameters
    ----------
    design : SurfaceDesign
        An integral-surface design.
    ax : matplotlib.axes.Axes, optional
        Where to draw.
    gain_factor : float
        Locus drawn for ``0 <= K <= gain_factor * k``.
    title : str, optional
        Axes title.

    Returns
    -------
    dict of str to matplotlib artists
        ``"branches"`` (list of Line2D), ``"open_loop_poles"``, ``"zeros"``,
        ``"closed_loop_poles"``, and when recorded ``"cancelling"``, ``"far"``, ``"p1"``,
        ``"dominant"``.
    """
    ax = _axes(ax)
    rl = root_locus(design, gain_factor=gain_factor)
    out: dict[str, Any] = {}
    sign = "K <= 0" if rl.negative else "K >= 0"
    out["branches"] = []
    for j in range(rl.roots.shape[1]):
        (line,) = ax.plot(
            rl.roots[:, j].real,
            rl.roots[:, j].imag,
            color="tab:blue",
            linewidth=1.3,
            label=f"locus, {sign} up to {gain_factor:g} k" if j == 0 else None,
        )
        out["branches"].append(line)
    out["open_loop_poles"] = _scatter_poles(
        ax,
        rl.open_loop_poles,
        marker="x",
        s=70,
        color="black",
        linewidths=1.5,
        label="open-loop poles of p_hat(s)",
        zorder=4,
    )
    if rl.zeros.size:
        out["zeros"] = _scatter_poles(
            ax,
            rl.zeros,
            marker="o",
            s=110,
            facecolors="none",
            edgecolors="black",
            linewidths=1.5,
            label="zeros of z(s)",
            zorder=4,
        )
    steps = getattr(design, "steps", None)
    if isinstance(steps, RootLocusSteps):
        # The choices of Steps 1-3, each a cross at -p_i.
        for key, p, color, label in (
            ("cancelling", steps.p_cancel, "tab:green", "cancelling pole(s), Step 1"),
            ("far", steps.far_poles, "tab:red", "far pole(s), Step 2"),
            ("p1", np.array([steps.p1]), "tab:purple", f"-p1 = {-steps.p1:.4g}, Step 3"),
        ):
            if np.size(p):
                at = -np.asarray(p, dtype=complex)
                out[key] = _scatter_poles(ax, at, label=label, color=color, **_STEP_MARK)
        out["dominant"] = _scatter_poles(
            ax,
            steps.dominant_poles,
            marker="D",
            s=150,
            facecolors="none",
            edgecolors="tab:orange",
            linewidths=2.0,
            label="dominant poles s_d1, s_d2, Step 2",
            zorder=6,
        )
    out["closed_loop_poles"] = _scatter_poles(
        ax,
        rl.closed_loop_poles,
        marker="s",
        s=45,
        color="tab:orange",
        edgecolors="black",
        label=f"closed-loop poles at K = k = {rl.design_gain:.4g}",
        zorder=7,
    )
    ax.axhline(0.0, color="0.6", linewidth=0.8, zorder=0)
    ax.axvline(0.0, color="0.6", linewidth=0.8, zorder=0)
    ax.set_xlabel("real part (1/s)")
    ax.set_ylabel("imaginary part (rad/s)")
    if title:
        ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    return out


# ---------------------------------------------------------------- bars


def plot_bars(
    values: Mapping[str, float],
    ax: Any = None,
    *,
    ylabel: str = "",
    log: bool = True,
    title: str | None = None,
    colors: Sequence[Any] | None = None,
) -> Any:
    """A bar per entry, each labelled with its value (for metrics such as total variation).

    Parameters
    ----------
    values : mapping of str to float
        Bar labels and heights.
    ax : matplotlib.axes.Axes, optional
        Where to draw.
    ylabel : str
        Y-axis label (with units).
    log : bool
        Logarithmic y axis (the metrics compared span decades).
    title : str, optional
        Axes title.
    colors : sequence, optional
        One colour per bar.

    Returns
    -------
    matplotlib.container.BarContainer
    """
    ax = _axes(ax)
    names = list(values)
    heights = [float(values[n]) for n in names]
    bars = ax.bar(range(len(names)), heights, color=colors)
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names, fontsize="small")
    if log:
        ax.set_yscale("log")
    for rect, h in zip(bars, heights, strict=True):
        ax.annotate(
            f"{h:.3g}",
            (rect.get_x() + rect.get_width() / 2, h),
            ha="center",
            va="bottom",
            fontsize="small",
        )
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    return bars


# ---------------------------------------------------------------- the control law of a run


#: Legends beside the axes, never over the data.
_OUTSIDE = {"fontsize": "small", "loc": "upper left", "bbox_to_anchor": (1.01, 1.0)}


def plot_control(result: Any, axes: Sequence[Any], *, max_points: int | None = 4000) -> None:
    """The control of a run on four axes: the *applied* input with the actuator limits drawn,
    the nominal and switching parts on their own axis, the sliding function and the gain.

    The applied ``u`` is what the actuator delivered (after ``max_abs_u`` / ``max_rate_u``);
    ``u_o + u_s`` is what the law asked for. Under saturation they differ, so they are never
    drawn on one axis (a switching part of -50 would flatten a +-0.4 rudder to a line).

    Parameters
    ----------
    result : SimulationResult
        A run.
    axes : sequence of 4 matplotlib.axes.Axes
        Where to draw, top to bottom.
    max_points : int or None
        As for :func:`plot_signal`.
    """
    if len(axes) != 4:
        raise ConfigError(f"axes: expected 4 axes, got {len(axes)}", field="axes")
    sc = result.scenario
    a_u, a_parts, a_sigma, a_k = axes
    plot_signal(
        result,
        "u",
        a_u,
        label=f"applied {tex_safe(sc.input_name)}",
        color="black",
        max_points=max_points,
        linewidth=1.0,
    )
    limit = sc.max_abs_u
    if limit is not None:
        for sign in (-1.0, 1.0):
            a_u.axhline(
                sign * limit,
                color="tab:red",
                linestyle="--",
                linewidth=1.0,
                label=f"actuator limit +-{limit:g}" if sign > 0 else None,
            )
        a_u.set_ylim(-1.15 * limit, 1.15 * limit)
    sat = result.metrics().get("saturation_time", 0.0)
    a_u.set_title(
        f"{tex_safe(sc.name)}: applied input (after actuator limits); at a limit for {sat:.3g} s"
    )
    a_u.legend(**_OUTSIDE)
    for name, color in (("u_nominal", "tab:blue"), ("u_switch", "tab:orange")):
        plot_signal(
            result,
            name,
            a_parts,
            label=signal_label(sc, name).split(" (")[0],
            color=color,
            max_points=max_points,
            linewidth=1.0,
        )
    unit = signal_unit(sc, "u")
    a_parts.set_ylabel(tex_safe(f"commanded ({unit})" if unit else "commanded"))
    a_parts.set_title("the law's parts: u_o (eq. 12) and u_s (eqs. 13, 18); u = sat(u_o + u_s)")
    a_parts.legend(**_OUTSIDE)
    plot_signal(
        result,
        "sigma",
        a_sigma,
        label="sigma",
        color="tab:green",
        max_points=max_points,
        linewidth=1.0,
    )
    phi = getattr(sc.switching, "phi", None)
    if phi is not None:
        for sign in (-1.0, 1.0):
            a_sigma.axhline(
                sign * phi,
                color="0.4",
                linestyle=":",
                linewidth=1.0,
                label=f"boundary layer +-phi = +-{phi:g}" if sign > 0 else None,
            )
        a_sigma.legend(**_OUTSIDE)
    a_sigma.set_title("sliding function sigma (eq. 5)")
    plot_signal(
        result, "k", a_k, label="k", color="tab:purple", max_points=max_points, linewidth=1.2
    )
    a_k.set_title("switching gain k in effect (fuzzy-tuned, eq. 17, or fixed)")
    a_k.legend(**_OUTSIDE)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        no_offset(ax)
    for ax in axes[:-1]:
        ax.set_xlabel("")
