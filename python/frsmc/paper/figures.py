"""The figures of the reproduction: the paper's Figures 6-14, the root loci of both designs and
the comparison with classic SMC, each drawn on its own :class:`matplotlib.figure.Figure` (no
pyplot, no global state, no display needed) from the runs of :mod:`frsmc.paper.claims`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from ..design import RootLocusSteps
from ..plot import (
    decimate,
    no_offset,
    plot_family,
    plot_profile,
    plot_root_locus,
    signal_values,
)
from .claims import PaperRuns
from .digital_figures import DIGITAL_FIGURES, digital_figure_tasks
from .scenarios import paper_diving, paper_steering
from .vehicle_section import VEHICLE_FIGURES

__all__ = ["FIGURES", "CAPTIONS", "CONTROLLERS", "SIGN_GAIN", "figure_tasks"]

#: Figure stems written by :func:`frsmc.paper.reproduce`, in order.
FIGURES = (
    "fig06_steering_heading",
    "fig07_steering_sway_velocity",
    "fig08_steering_yaw_rate",
    "fig09_steering_rudder",
    "fig10_diving_depth",
    "fig11_diving_pitch",
    "fig12_diving_pitch_rate",
    "fig13_diving_stern_plane",
    "fig14_diving_disturbance",
    "root_locus_steering",
    "root_locus_diving",
    "comparison_steering",
    *DIGITAL_FIGURES,
    *VEHICLE_FIGURES,
)

#: One caption per figure of :data:`FIGURES`, written under it in ``report.md``.
CAPTIONS = {
    "fig06_steering_heading": "Fig. 6: heading psi following the raised-sine turn of eq. (19) "
    "for eta = 1, 2, 3 with the current Vc = 0.5; below, the tracking error that tells the "
    "three curves apart.",
    "fig07_steering_sway_velocity": "Fig. 7: sway velocity v of the three steering runs.",
    "fig08_steering_yaw_rate": "Fig. 8: yaw rate r of the three steering runs; the three "
    "curves coincide to the line width (the loop on the surface does not depend on eta).",
    "fig09_steering_rudder": "Fig. 9: rudder delta_r applied in the three steering runs.",
    "fig10_diving_depth": "Fig. 10: depth z following the depth command, and its tracking "
    "error; d(t) acts on 100-120 s.",
    "fig11_diving_pitch": "Fig. 11: pitch theta of the diving runs with the paper's bounds.",
    "fig12_diving_pitch_rate": "Fig. 12: pitch rate q of the diving runs; the spike of eta = 2 "
    "at t = 100 s is the nominal plant's: its fuzzy gain k is still 0 when d(t) starts.",
    "fig13_diving_stern_plane": "Fig. 13: stern plane delta_s of the diving runs (the same "
    "eta = 2 spike at t = 100 s).",
    "fig14_diving_disturbance": "Fig. 14: the disturbance d(t), the stern plane's effort and "
    "the change it causes in depth and pitch (disturbed minus undisturbed run).",
    "root_locus_steering": "Root locus of the steering design (eq. 20) with Steps 1-4 marked; "
    "right, a zoom on the cluster of poles and zeros near the origin.",
    "root_locus_diving": "Root locus of the diving design with Steps 1-4 marked; right, a "
    "zoom on the dominant poles.",
    "comparison_steering": "Not in the paper: FRSMC against the classic surface of eq. (4) "
    "and a fixed-gain sgn SMC, steering with the current; linear bars, values written on them.",
    "digital_vs_held_20hz": "Not in the paper: the steering and diving loops (eta = 2) with the "
    "law sampled at 20 Hz. The continuous law held over T chatters (its rudder and stern plane "
    "leave the plot); the digital law, designed for T (docs/digital.md), tracks as the "
    "continuous law does.",
    "vehicle_comparison": "Not in the paper: the REMUS 100 (6-DOF) diving to 30 m and turning "
    "to 50 deg at 1525 rpm in a 0.5 m/s current towards 170 deg, from rest, under the "
    "two-channel FRSMC autopilot (design_autopilot: digital law at 50 Hz, fins +-15 deg with "
    "their 0.1 s lag) and the baseline (Fossen 2021, published gains): depth, heading, pitch "
    "and roll, both fins commanded and actual, the propeller, sigma and k of each FRSMC "
    "channel, the errors against the 2 % bands (vertical lines: settling times), surge.",
    "vehicle_path": "Not in the paper: the 3-D paths of the two autopilots on the reference "
    "manoeuvre (north, east, depth down), drifting with the current.",
    "anti_windup_step": "Not in the paper: a 1 rad heading step with the rudder limited to "
    "+-15 deg, without anti-windup (the integral winds up, the heading overshoots and stays "
    "off) and with conditional integration and back-calculation.",
    "sensor_noise": "Not in the paper: the steering and diving loops (eta = 2) with the digital "
    "law at the paper's T = 0.01 s on instruments (a compass of 0.5 deg at 20 Hz, a gyro of "
    "0.1 deg/s at 50 Hz, a DVL of 1 cm/s at 5 Hz; an attitude of 0.1 deg and a depth sensor of "
    "2 cm): without noise, the paper's design reading them raw (its high-gain surfaces turn "
    "the noise into tens of rad of fin demand), and the noise-aware design reading them "
    "through a Kalman filter (frsmc.noise_aware), with each run's peak error and total "
    "variation of u, and what the law read of its output against the truth.",
}

_ETA2_SPIKE = (
    "the spike at t = 100 s, eta = 2 only: the nominal plant,\n"
    "whose fuzzy gain k is still 0 when d(t) starts"
)

#: The fixed switching gain of the sign-switching SMC in the comparison. With the integral
#: surface g = [0, -6.67, -88.7], ``|g^T (dA x + w)|`` stays below about 0.9 over eta in [1, 3]
#: and Vc = 0.5 along the paper's turn, so k = 1 dominates it (eq. 13's condition).
SIGN_GAIN = 1.0

_ETA_STYLES = (
    {"color": "tab:blue"},
    {"color": "tab:orange", "linestyle": "--"},
    {"color": "tab:green", "linestyle": "-."},
)
#: The controllers of the comparison, in the order of its runs.
CONTROLLERS = ("FRSMC", "classic surface (eq. 4)", "fixed-gain sgn SMC")
_CONTROLLER_COLORS = ("tab:blue", "tab:red", "tab:gray")


# ---------------------------------------------------------------- figure helpers


def _figure(rows: int = 1, cols: int = 1, *, height: float = 4.2, width: float = 8.0) -> Any:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    return fig, axes


def _eta_labels(results: Mapping[float, Any], what: str = "") -> list[str]:
    return [f"eta = {e:g}{what}" for e in sorted(results)]


def _family(results: Mapping[float, Any]) -> list[Any]:
    return [results[e] for e in sorted(results)]


def _note(ax: Any, text: str, *, top: bool = False, right: bool = False) -> None:
    """A note on the figure itself, in a corner of the axes (lower left by default)."""
    ax.text(
        0.99 if right else 0.01,
        0.98 if top else 0.02,
        text,
        transform=ax.transAxes,
        fontsize="small",
        va="top" if top else "bottom",
        ha="right" if right else "left",
        bbox={"boxstyle": "round", "facecolor": "white", "alpha": 0.85, "edgecolor": "0.7"},
    )


def _fig_family(
    results: Mapping[float, Any],
    signal: str,
    title: str,
    *,
    reference: bool = False,
    note: str | None = None,
    note_right: bool = False,
) -> Any:
    fig, axes = _figure()
    plot_family(
        _family(results),
        signal,
        axes[0, 0],
        labels=_eta_labels(results),
        reference=reference,
        title=title,
        styles=_ETA_STYLES,
    )
    if note:
        _note(axes[0, 0], note, right=note_right)
    return fig


def _same_curves(results: Mapping[float, Any], signal: str) -> str:
    """The note of a figure whose curves coincide, with the largest difference measured."""
    runs = _family(results)
    ref = signal_values(runs[0], signal)
    diff = max(float(np.max(np.abs(signal_values(r, signal) - ref))) for r in runs[1:])
    peak = float(np.max(np.abs(ref)))
    return (
        f"the {len(runs)} curves coincide: they differ by at most {diff:.2g} "
        f"({100 * diff / peak:.2g} % of the peak)"
    )


def _steering_title(fig_no: int, what: str) -> str:
    return f"Fig. {fig_no}: {what} in steering (eta = 1, 2, 3; current Vc = 0.5)"


def _diving_title(fig_no: int, what: str) -> str:
    return f"Fig. {fig_no}: {what} in diving (eta = 1, 2, 3; d(t) on 100-120 s)"


def _fig06(runs: PaperRuns) -> Any:
    fig, axes = _figure(2, 1, height=3.6)
    res = runs.steering
    plot_family(
        _family(res),
        "psi",
        axes[0, 0],
        labels=_eta_labels(res),
        reference=True,
        title=_steering_title(6, "heading angle psi"),
        styles=_ETA_STYLES,
    )
    plot_family(
        _family(res),
        "error",
        axes[1, 0],
        labels=_eta_labels(res),
        title="tracking error psi - psi_d (the curves above are indistinguishable)",
        styles=_ETA_STYLES,
    )
    return fig


def _fig10(runs: PaperRuns) -> Any:
    fig, axes = _figure(2, 1, height=3.6)
    res = runs.diving
    plot_family(
        _family(res),
        "z",
        axes[0, 0],
        labels=_eta_labels(res),
        reference=True,
        title=_diving_title(10, "heave position (depth) z"),
        styles=_ETA_STYLES,
    )
    axes[0, 0].invert_yaxis()
    axes[0, 0].set_ylabel("z (m), positive down")
    plot_family(
        _family(res),
        "error",
        axes[1, 0],
        labels=_eta_labels(res),
        title="depth tracking error z - z_d",
        styles=_ETA_STYLES,
    )
    return fig


def _fig11(runs: PaperRuns) -> Any:
    fig, axes = _figure()
    ax = axes[0, 0]
    res = runs.diving
    plot_family(
        _family(res),
        "theta",
        ax,
        labels=_eta_labels(res),
        title=_diving_title(11, "pitch angle theta"),
        styles=_ETA_STYLES,
    )
    for bound, eta, color in ((0.035, 3, "tab:green"), (0.105, 1, "tab:blue")):
        ax.axhline(-bound, color=color, linewidth=0.8, linestyle=":")
        ax.axhline(bound, color=color, linewidth=0.8, linestyle=":")
        ax.annotate(
            f"paper: |theta| <= {bound} rad (eta = {eta})",
            (ax.get_xlim()[1], -bound),
            ha="right",
            va="bottom",
            fontsize="small",
            color=color,
        )
    ax.legend()
    return fig


def _fig14(runs: PaperRuns) -> Any:
    fig, axes = _figure(4, 1, height=2.6)
    res = runs.diving
    first = res[sorted(res)[0]]
    profile = next(d.profile for d in first.scenario.disturbances if hasattr(d, "profile"))
    ax = axes[0, 0]
    plot_profile(profile, first.t, ax, label="d(t)", color="black")
    ax.set_title("Fig. 14: the bounded external disturbance d(t) (entering as [0.05, 0, 0] d)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    etas = sorted(res)
    ax = axes[1, 0]
    for e, st in zip(etas, _ETA_STYLES, strict=False):
        ax.plot(*decimate(res[e].t, res[e].u), label=f"eta = {e:g}, with d(t)", **st)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("delta_s (rad)")
    ax.set_title("stern plane delta_s: the disturbance-rejection effort")
    _note(ax, _ETA2_SPIKE, right=True)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    for ax, signal, unit, name in (
        (axes[2, 0], "z", "m", "depth change z(with d) - z(without d)"),
        (axes[3, 0], "theta", "rad", "pitch change theta(with d) - theta(without d)"),
    ):
        for e, st in zip(etas, _ETA_STYLES, strict=False):
            if e not in runs.diving_undisturbed:
                continue
            diff = signal_values(res[e], signal) - signal_values(runs.diving_undisturbed[e], signal)
            ax.plot(*decimate(res[e].t, diff), label=f"eta = {e:g}", **st)
        ax.set_xlabel("time t (s)")
        ax.set_ylabel(f"change ({unit})")
        ax.set_title(name)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    return fig


def _zoom_window(design: Any) -> tuple[str, complex, float] | None:
    """A zoomed second panel on the dominant poles when other poles lie far away (diving's
    far pole at -4.5 against |s_d| = 0.5); None when one panel shows everything."""
    if not isinstance(design.steps, RootLocusSteps):
        return None
    sd = complex(design.steps.dominant_poles[0])
    radius = abs(sd)
    extent = float(np.max(np.abs(np.roots(design.p_hat))))
    if extent > 4.0 * radius:
        return "zoom on the dominant poles s_d1, s_d2", complex(sd.real, 0.0), 2.2 * radius
    # Poles and zeros crowded near the origin (steering: the origin pole, the cancelled
    # plant pole and the zero within 0.6 of it, against |s_d| = 7).
    near = [p for p in (*np.roots(design.p_hat), *design.zeros) if abs(p) < 0.2 * radius]
    if len(near) >= 2:
        half = 1.3 * max(float(np.max(np.abs(near))), 0.05 * radius)
        return "zoom on the cluster at the origin (Step 1's cancellation)", 0j, half
    return None


def _fig_root_locus(design: Any, label: str, eq: str) -> Any:
    zoom = _zoom_window(design)
    fig, axes = _figure(1, 2 if zoom else 1, height=5.2, width=13.0 if zoom else 8.0)
    fig.suptitle(f"Root locus of G(s) = k_hat z(s) / p_hat(s), {eq}: the {label} design (eta = 2)")
    plot_root_locus(design, axes[0, 0], title="0 <= K <= 4 k, with the design's choices marked")
    if zoom:
        title, centre, half = zoom
        ax = axes[0, 1]
        plot_root_locus(design, ax, title=title)
        ax.set_xlim(centre.real - half, centre.real + half)
        ax.set_ylim(-half, half)
        legend = ax.get_legend()
        if legend is not None:
            legend.remove()
        if centre == 0j:
            _note(ax, _origin_cluster(design, half), top=True)
    return fig


def _origin_cluster(design: Any, half: float) -> str:
    """What sits on top of each other near the origin (Step 1 cancels a plant pole with a
    zero, so one closed-loop pole stays there)."""
    zeros = [complex(z) for z in design.zeros if abs(z) < half]
    poles = [complex(p) for p in design.poles if abs(p) < half]
    parts = ["open-loop pole at 0 (the integral of eq. 5)"]
    parts += [f"zero of z(s) at {z.real:.4g}" for z in zeros]
    parts += [f"closed-loop pole at {p.real:.4g}" for p in poles]
    steps = design.steps
    if isinstance(steps, RootLocusSteps):
        parts += [f"cancelling pole (Step 1) at {-complex(p).real:.4g}" for p in steps.p_cancel]
    return "on top of each other here:\n" + "\n".join(parts)


def _bars(ax: Any, values: Mapping[str, float], unit: str, title: str) -> None:
    """Horizontal bars on a linear scale from 0, each labelled with its value and its ratio to
    FRSMC's (the first), so that a short bar is read as a number, not as zero."""
    names = list(values)
    vals = [float(values[n]) for n in names]
    y = np.arange(len(names))[::-1]
    ax.barh(y, vals, color=_CONTROLLER_COLORS[: len(names)], height=0.6)
    top = max(vals)
    for yi, v in zip(y, vals, strict=True):
        ratio = "" if v is vals[0] or vals[0] == 0 else f"  ({v / vals[0]:.3g} x FRSMC)"
        ax.text(v + 0.01 * top, yi, f"{v:.3g} {unit}{ratio}", va="center", fontsize="small")
    ax.set_yticks(y)
    ax.set_yticklabels(names, fontsize="small")
    ax.set_xlim(0.0, 1.6 * top)
    ax.set_xlabel(f"({unit}), linear scale from 0")
    ax.set_title(title)
    ax.grid(True, axis="x", alpha=0.3)
    no_offset(ax)


def _comparison_figure(runs: PaperRuns, eta: float) -> Any:
    fig, axes = _figure(3, 2, height=3.5, width=13.0)
    with_c = [runs.extra[n] for n in CONTROLLERS]
    without = [runs.extra[f"{n}, no current"] for n in CONTROLLERS]
    # FRSMC drawn last and thicker, so that the sgn SMC's chattering band does not hide it.
    order = (2, 1, 0)
    widths = {0: 1.6, 1: 1.0, 2: 0.8}
    for ax, group, tag in (
        (axes[0, 0], with_c, "with the current"),
        (axes[0, 1], without, "no current"),
    ):
        for i in order:
            res = group[i]
            ax.semilogy(
                *decimate(res.t, np.abs(res.error) + 1e-12),
                color=_CONTROLLER_COLORS[i],
                label=CONTROLLERS[i],
                linewidth=widths[i],
                zorder=3 - i,
            )
        ax.set_xlabel("time t (s)")
        ax.set_ylabel("|psi - psi_d| (rad), log scale, floor 1e-12")
        ax.set_title(f"tracking error, steering eta = {eta:g}, {tag}")
        ax.grid(True, alpha=0.3, which="both")
    ax = axes[1, 0]
    lim = 0.0
    for i in order:
        res, name = with_c[i], CONTROLLERS[i]
        peak = float(np.max(np.abs(res.u)))
        if name.startswith("classic"):
            ax.annotate(
                f"classic surface: peak {peak:.3g} rad, beyond the axes",
                (0.99, 0.03),
                xycoords="axes fraction",
                ha="right",
                fontsize="small",
                color=_CONTROLLER_COLORS[i],
            )
        else:
            lim = max(lim, peak)
        alpha = 0.45 if i == 2 else 1.0
        ax.plot(
            *decimate(res.t, res.u),
            color=_CONTROLLER_COLORS[i],
            linewidth=widths[i],
            alpha=alpha,
            zorder=3 - i,
        )
    ax.set_ylim(-1.3 * lim, 1.3 * lim)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("delta_r (rad)")
    ax.set_title("rudder delta_r, with the current (sgn SMC: the grey band)")
    ax.grid(True, alpha=0.3)
    no_offset(ax)
    ax = axes[1, 1]
    for i in order:
        res = with_c[i]
        if CONTROLLERS[i].startswith("classic"):
            continue
        m = (res.t >= 20.0) & (res.t <= 20.5)
        ax.plot(res.t[m], res.u[m], color=_CONTROLLER_COLORS[i], linewidth=1.0, marker=".", ms=2)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("delta_r (rad)")
    ax.set_title("rudder zoom 20-20.5 s: boundary layer vs sgn")
    ax.grid(True, alpha=0.3)
    no_offset(ax)
    short = [n.replace(" (eq. 4)", "\n(eq. 4)") for n in CONTROLLERS]
    _bars(
        axes[2, 0],
        {n: r.metrics()["total_variation"] for n, r in zip(short, with_c, strict=True)},
        "rad",
        "chattering: total variation sum |delta_r(t_i) - delta_r(t_i-1)|",
    )
    _bars(
        axes[2, 1],
        {n: r.metrics()["max_abs_error"] for n, r in zip(short, with_c, strict=True)},
        "rad",
        "tracking: peak heading error max |psi - psi_d|",
    )
    handles, labels = axes[0, 0].get_legend_handles_labels()
    keep = sorted(range(len(labels)), key=lambda j: CONTROLLERS.index(labels[j]))
    fig.legend(
        [handles[j] for j in keep],
        [labels[j] for j in keep],
        loc="outside lower center",
        ncol=3,
    )
    fig.suptitle(
        f"Not in the paper: FRSMC vs the classic surface of eq. (4) vs a fixed-gain "
        f"(k = {SIGN_GAIN:g}) sign-switching SMC, steering at eta = {eta:g}"
    )
    return fig


def figure_tasks(runs: PaperRuns, eta: float) -> list[tuple[str, Callable[[], Any]]]:
    """Every figure of :data:`FIGURES` drawn from the paper's runs as ``(stem, make)``,
    ``make()`` drawing it (the vehicle figures come from
    ``frsmc.paper.vehicle_section.vehicle_figure_tasks``).

    Parameters
    ----------
    runs : PaperRuns
        The runs of :func:`frsmc.paper.claims.paper_tasks` and the comparison.
    eta : float
        The comparison's speed ratio.

    Returns
    -------
    list of (str, callable)
    """
    st = paper_steering().design
    dv = paper_diving().design
    return [
        ("fig06_steering_heading", lambda: _fig06(runs)),
        (
            "fig07_steering_sway_velocity",
            lambda: _fig_family(runs.steering, "v", _steering_title(7, "sway velocity v")),
        ),
        (
            "fig08_steering_yaw_rate",
            lambda: _fig_family(
                runs.steering,
                "r",
                _steering_title(8, "yaw angular velocity r"),
                note=_same_curves(runs.steering, "r"),
            ),
        ),
        (
            "fig09_steering_rudder",
            lambda: _fig_family(runs.steering, "u", _steering_title(9, "control input delta_r")),
        ),
        ("fig10_diving_depth", lambda: _fig10(runs)),
        ("fig11_diving_pitch", lambda: _fig11(runs)),
        (
            "fig12_diving_pitch_rate",
            lambda: _fig_family(
                runs.diving,
                "q",
                _diving_title(12, "pitch angular velocity q"),
                note=_ETA2_SPIKE,
                note_right=True,
            ),
        ),
        (
            "fig13_diving_stern_plane",
            lambda: _fig_family(
                runs.diving,
                "u",
                _diving_title(13, "control input delta_s"),
                note=_ETA2_SPIKE,
                note_right=True,
            ),
        ),
        ("fig14_diving_disturbance", lambda: _fig14(runs)),
        ("root_locus_steering", lambda: _fig_root_locus(st, "steering", "eq. (20)")),
        (
            "root_locus_diving",
            lambda: _fig_root_locus(dv, "diving", "eq. (9) for the diving plant"),
        ),
        ("comparison_steering", lambda: _comparison_figure(runs, eta)),
        *digital_figure_tasks(),
    ]
