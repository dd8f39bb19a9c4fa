"""The robustness study of a vehicle autopilot: :func:`robustness` flies the FRSMC autopilot
(and optionally a baseline) on many perturbed vehicles (:class:`VehicleUncertainty`) through
:func:`frsmc.monte_carlo`, and :class:`RobustnessResult` holds the draws, every run's metrics
per autopilot and channel, the success rate, a summary and the plots.

A factory ``f(vehicle, trim, draw) -> VehicleScenario`` builds one run: ``vehicle`` is the
perturbed vehicle, ``trim`` its trim at the draw's speed (:func:`trim_in_current`), ``draw``
the drawn values. The design is kept at its nominal speed: the factory's channels keep their
nominal model and surface, and only the run is about the perturbed trim.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _coerce
from .._json import json_value
from .._optional import require
from .._pickle import reduce_frozen
from ..errors import ConfigError
from .model import Remus100
from .scenario import VehicleScenario
from .trim import Trim
from .uncertainty import VehicleUncertainty, trim_in_current

__all__ = [
    "robustness",
    "RobustnessResult",
    "PerturbedFactory",
    "ROBUSTNESS_METRICS",
    "CRITERIA",
    "PINNED_SHARE",
    "FIN_TRAVEL_BOUND",
    "has_trim",
]

#: The success criteria of a run, each reported on its own (:meth:`RobustnessResult.criteria`):
#: it finished (did not diverge), every channel settled within the run, no fin was at its stop
#: for more than ``PINNED_SHARE`` of the run, and no fin travelled more than
#: ``FIN_TRAVEL_BOUND``.
CRITERIA: tuple[str, ...] = ("finished", "settled", "not_pinned", "fin_travel")

#: A fin at its stop for more than this share of the run is flying open loop (issue 21; the
#: run check's bound, vehicles/run_checks.py).
PINNED_SHARE = 0.10

#: The most fin travel (total variation of the actual fin, rad) a successful run may use per
#: channel: 15x the FRSMC stern plane's 0.13 rad on the reference manoeuvre and twice the
#: baseline's worst (under 1 rad) in the 200-draw study of issue 21; a run beyond it is
#: switching its fin for nothing (docs/vehicles.md, "Robustness").
FIN_TRAVEL_BOUND = 2.0

#: The metrics a study plots by default, per channel (the core's names), those of the
#: FRSMC-baseline comparison: each is against the set point (``iae_final``, not ``iae``,
#: which is against an FRSMC channel's shaped reference) or of the actual fin, so the two
#: kinds of autopilot compare on them.
ROBUSTNESS_METRICS: tuple[str, ...] = (
    "settling_time",
    "overshoot",
    "iae_final",
    "final_error",
    "max_abs_fin",
    "fin_total_variation",
    "saturation_time",
)

_DEG = 180.0 / math.pi


def _shown(metric: str, output_unit: str) -> tuple[str, float]:
    """A metric's unit as plotted and the factor to it: radians shown in degrees (an
    output in rad, and every fin angle)."""
    from ..metrics import METRICS

    unit = METRICS[metric].unit if metric in METRICS else "?"
    y, u = ("deg", _DEG) if output_unit == "rad" else (output_unit or "?", 1.0)
    scale = 1.0
    for sym, (name, f) in (("[y]", (y, u)), ("[u]", ("deg", _DEG))):
        if sym + "^2" in unit:
            scale *= f * f
        elif sym in unit:
            scale *= f
        unit = unit.replace(sym, name)
    return unit.replace("*", " "), scale


#: Factory signature of a study: the perturbed vehicle, its trim, the draw.
Factory = Callable[[Remus100, Trim, Mapping[str, float]], VehicleScenario]


@dataclass(frozen=True)
class PerturbedFactory:
    """One run of a study as a :func:`frsmc.monte_carlo` factory: ``self(**draw)`` perturbs
    the vehicle, trims it at the rpm of the draw's speed (:func:`trim_in_current`) and calls
    ``factory(vehicle, trim, draw)``.
    It pickles when ``factory`` does (a module-level function or a partial of one).

    Parameters
    ----------
    factory : callable
        ``factory(vehicle, trim, draw) -> VehicleScenario``.
    uncertainty : VehicleUncertainty
        How a draw perturbs the vehicle.
    vehicle : Remus100
        The nominal vehicle.
    heading, depth : float, default 0.0
        Where the trim is taken (rad, m).
    untrimmed : bool, default False
        A draw whose vehicle has no straight-and-level trim in its current (a current stronger
        than a slow vehicle, the stern plane at its stop to hold it): False, the trim's
        ``ConfigError``; True, flown from its still-water trim at the same rpm (a study
        counts it infeasible, ``frsmc.vehicles.robustness.has_trim``).
    """

    factory: Factory
    uncertainty: VehicleUncertainty
    vehicle: Remus100
    heading: float = 0.0
    depth: float = 0.0
    untrimmed: bool = False

    def __call__(self, **draw: float) -> VehicleScenario:
        """The run of one draw.

        Parameters
        ----------
        **draw : float
            One value of every field of the uncertainty.

        Returns
        -------
        VehicleScenario

        Raises
        ------
        ConfigError
            A perturbed vehicle the model refuses, a trim speed beyond the propeller's reach
            (``speed``), or a factory that does not return a VehicleScenario.
        """
        vehicle = self.uncertainty.apply(self.vehicle, draw)
        try:
            trim = trim_in_current(vehicle, draw["speed"], heading=self.heading, depth=self.depth)
        except ConfigError as exc:
            if not self.untrimmed or exc.field != "rpm":
                raise
            still = Remus100(**{**vehicle.parameters(), "current_speed": 0.0})
            rpm = trim_in_current(still, draw["speed"], heading=self.heading, depth=self.depth).rpm
            trim = still.trim(rpm=rpm, heading=self.heading, depth=self.depth)
        s = self.factory(vehicle, trim, dict(draw))
        if type(s) is not VehicleScenario:  # a single loop (a Scenario) is no vehicle run
            raise ConfigError(
                f"factory: expected f(vehicle, trim, draw) to return a VehicleScenario, got "
                f"{type(s).__name__}",
                field="factory",
            )
        return s


@dataclass(frozen=True, eq=False)
class RobustnessResult:
    """What a robustness study found.

    Attributes
    ----------
    draws : dict of str to ndarray (runs,)
        The drawn values of every :class:`VehicleUncertainty` field, per run (the same runs
        for every autopilot).
    metrics : dict of str to dict of str to dict of str to ndarray (runs,)
        ``metrics[autopilot][channel][metric]``: every run's metrics; NaN for a diverged run,
        ``settling_time`` ``inf`` for a channel that did not settle.
    errors : dict of str to tuple of (Exception or None)
        Per autopilot, each run's exception (None for a run that finished).
    seed : int or None
        The seed of the draws.
    uncertainty : VehicleUncertainty
        The ranges drawn from.
    units : dict of str to str
        Each channel's output unit (``"rad"``, ``"m"``; empty when not known), for the plots.
    run_length : ndarray (runs,), optional
        Each run's length (s), for the pinned criterion; None: not known (the criterion then
        reads every run as not pinned).
    feasible : ndarray of bool (runs,), optional
        Which draws the feasibility check calls flyable (``Feasibility.flyable``); None: all.
        The others are flown too, and counted and shown apart.
    fin_travel_bound : float, default FIN_TRAVEL_BOUND
        The fin-travel criterion's bound (rad per channel).
    """

    draws: dict[str, np.ndarray]
    metrics: dict[str, dict[str, dict[str, np.ndarray]]]
    errors: dict[str, tuple[BaseException | None, ...]]
    seed: int | None
    uncertainty: VehicleUncertainty
    units: dict[str, str] = dataclasses.field(default_factory=dict)
    run_length: np.ndarray | None = None
    feasible: np.ndarray | None = None
    fin_travel_bound: float = FIN_TRAVEL_BOUND

    def __post_init__(self) -> None:
        # read-only, as the other arrays of a result (and as a pickled one comes back)
        for name in ("run_length", "feasible"):
            v = getattr(self, name)
            if v is not None:
                a = np.array(v, dtype=float if name == "run_length" else bool)
                a.setflags(write=False)
                object.__setattr__(self, name, a)

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor: arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def __len__(self) -> int:
        return len(next(iter(self.errors.values()), ()))

    @property
    def autopilots(self) -> tuple[str, ...]:
        """The autopilots' names (``"frsmc"``, and ``"baseline"`` when one was flown)."""
        return tuple(self.metrics)

    def criteria(self, autopilot: str = "frsmc") -> dict[str, np.ndarray]:
        """Each success criterion (:data:`CRITERIA`) per run, on its own.

        - ``finished``: the run did not diverge;
        - ``settled``: every channel within its settling band (2 % of the travel by default)
          by the end of the run, and staying there (``settling_time`` finite);
        - ``not_pinned``: no channel's fin at its stop (``saturation_time``) for more than
          ``PINNED_SHARE`` of the run;
        - ``fin_travel``: no channel's fin travel (``fin_total_variation``) above
          ``fin_travel_bound``.

        A run that did not finish fails every criterion.

        Parameters
        ----------
        autopilot : str, default "frsmc"
            Whose runs.

        Returns
        -------
        dict of str to ndarray of bool (runs,)
        """
        finished = np.fromiter((e is None for e in self.errors[autopilot]), dtype=bool)
        out = {name: finished.copy() for name in CRITERIA}
        length = self.run_length
        for m in self.metrics[autopilot].values():
            out["settled"] &= np.isfinite(m["settling_time"])
            if length is not None:
                # a NaN (a diverged run) compares False: not counted as within
                out["not_pinned"] &= m["saturation_time"] <= PINNED_SHARE * length
            out["fin_travel"] &= m["fin_total_variation"] <= self.fin_travel_bound
        return out

    def success(self, autopilot: str = "frsmc") -> np.ndarray:
        """Which runs succeeded: every criterion of :meth:`criteria` met.

        Parameters
        ----------
        autopilot : str, default "frsmc"
            Whose runs.

        Returns
        -------
        ndarray of bool (runs,)
        """
        ok = np.ones(len(self), dtype=bool)
        for mask in self.criteria(autopilot).values():
            ok &= mask
        return ok

    @property
    def success_rate(self) -> dict[str, float]:
        """Per autopilot, the fraction of the feasible draws' runs that succeeded
        (:meth:`success`; every run when :attr:`feasible` is None)."""
        keep = self._feasible()
        return {
            a: float(np.mean(self.success(a)[keep])) if keep.any() else math.nan
            for a in self.metrics
        }

    def _check_channel(self, channel: str) -> None:
        """Refuses a channel the study's runs do not have."""
        first = next(iter(self.metrics.values()))
        if channel not in first:
            raise ConfigError(
                f"channel: expected one of {tuple(first)}, got {channel!r}", field="channel"
            )

    def _feasible(self) -> np.ndarray:
        if self.feasible is None:
            return np.ones(len(self), dtype=bool)
        return np.asarray(self.feasible, dtype=bool)

    def criteria_table(self) -> dict[str, dict[str, Any]]:
        """Per autopilot, each criterion's and the success's rate over the feasible draws,
        and the infeasible draws' count and success rate apart.

        Returns
        -------
        dict
            ``table[autopilot]`` = ``{"feasible": n, "infeasible": n, "<criterion>": rate,
            ..., "success": rate, "infeasible_success": rate or NaN}``.
        """
        keep = self._feasible()
        out: dict[str, dict[str, Any]] = {}
        for a in self.metrics:
            row: dict[str, Any] = {"feasible": int(keep.sum()), "infeasible": int((~keep).sum())}
            for name, mask in self.criteria(a).items():
                row[name] = float(np.mean(mask[keep])) if keep.any() else math.nan
            ok = self.success(a)
            row["success"] = float(np.mean(ok[keep])) if keep.any() else math.nan
            row["infeasible_success"] = float(np.mean(ok[~keep])) if (~keep).any() else math.nan
            out[a] = row
        return out

    def summary(self) -> dict[str, dict[str, dict[str, dict[str, float]]]]:
        """Median, 5th and 95th percentile of each metric, per autopilot and channel.

        Over the runs that finished, with the finite values only (an unsettled channel's
        ``inf`` settling time is counted by ``n`` and the success rate, not by the
        percentiles).

        Returns
        -------
        dict
            ``summary()[autopilot][channel][metric]`` = ``{"median", "p5", "p95", "n"}``
            (``n``: the values the statistics are over; NaN statistics when there are none).
        """
        out: dict[str, dict[str, dict[str, dict[str, float]]]] = {}
        for a, channels in self.metrics.items():
            out[a] = {}
            for ch, metrics in channels.items():
                out[a][ch] = {}
                for name, v in metrics.items():
                    good = v[np.isfinite(v)]
                    if good.size:
                        p5, med, p95 = np.percentile(good, [5.0, 50.0, 95.0])
                    else:
                        p5 = med = p95 = math.nan
                    out[a][ch][name] = {
                        "median": float(med),
                        "p5": float(p5),
                        "p95": float(p95),
                        "n": float(good.size),
                    }
        return out

    def to_json(self, path: str | os.PathLike[str] | None = None) -> str:
        """The study as JSON: the ranges, the seed, the success rates, the summary, and every
        run's draws, length, feasibility, criteria, success and metrics (NaN and inf as null).

        Parameters
        ----------
        path : str or path-like, optional
            Also write it there (UTF-8).

        Returns
        -------
        str
        """
        doc = {
            "runs": len(self),
            "seed": self.seed,
            "uncertainty": self.uncertainty.ranges(),
            "success_rate": self.success_rate,
            "criteria": self.criteria_table(),
            "fin_travel_bound": self.fin_travel_bound,
            "summary": self.summary(),
            "draws": self.draws,
            "run_length": self.run_length,
            "feasible": self._feasible(),
            "autopilots": {
                a: {
                    "success": self.success(a),
                    "criteria": self.criteria(a),
                    "errors": [None if e is None else str(e) for e in self.errors[a]],
                    "channels": self.metrics[a],
                }
                for a in self.metrics
            },
        }
        text = json.dumps(json_value(doc), indent=1)
        if path is not None:
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(text)
        return text

    def plot_metrics(self, metrics: Sequence[str] = ROBUSTNESS_METRICS, fig: Any = None) -> Any:
        """Box plots of each metric per channel, the autopilots side by side, over the feasible
        draws' runs that finished, each axis in its unit (radians in degrees).

        No run is dropped without saying so: an unsettled channel's settling time is infinite,
        so it cannot be in its box; each is drawn as a red cross at the top of the axis with
        the count ("k unsettled") over its autopilot, and the title counts the runs that did
        not finish and the infeasible draws (shown apart, :meth:`plot_speed_bands`).

        Parameters
        ----------
        metrics : sequence of str, default ROBUSTNESS_METRICS
            Which metrics (one column each); a row per channel.
        fig : matplotlib Figure, optional
            Where to draw (default: a new figure).

        Returns
        -------
        matplotlib Figure

        Raises
        ------
        ConfigError
            An unknown metric.
        """
        plt = require("matplotlib.pyplot", "RobustnessResult.plot_metrics()")
        channels = list(next(iter(self.metrics.values())))
        known = next(iter(next(iter(self.metrics.values())).values()))
        for name in metrics:
            if name not in known:
                raise ConfigError(
                    f"metrics: unknown metric {name!r} (known: {', '.join(known)})",
                    field="metrics",
                )
        if fig is None:
            fig = plt.figure(figsize=(2.4 * len(metrics) + 1, 2.6 * len(channels) + 0.9))
        axes = np.atleast_2d(fig.subplots(len(channels), len(metrics), squeeze=False))
        names = self.autopilots
        keep = self._feasible()
        colours = ("tab:blue", "tab:orange", "tab:green")
        for i, ch in enumerate(channels):
            for j, name in enumerate(metrics):
                ax = axes[i, j]
                data, lost = [], []
                for a in names:
                    finished = np.fromiter((e is None for e in self.errors[a]), dtype=bool)
                    v = self.metrics[a][ch][name][keep & finished]
                    data.append(v[np.isfinite(v)])
                    lost.append(int(np.sum(~np.isfinite(v))))
                unit, scale = _shown(name, self.units.get(ch, ""))
                data = [d * scale for d in data]
                box = ax.boxplot(data, patch_artist=True, widths=0.6, showfliers=True)
                ax.set_ylabel(f"{name} ({unit})", fontsize=8)
                ax.set_xticks(range(1, len(names) + 1), names)
                for patch, c in zip(box["boxes"], colours, strict=False):
                    patch.set_facecolor(c)
                    patch.set_alpha(0.5)
                for k, n_lost in enumerate(lost):
                    if n_lost:
                        # at the top edge, in axes coordinates: never outside the figure
                        tr = ax.get_xaxis_transform()
                        ax.plot([k + 1], [0.97], "x", color="red", ms=7, transform=tr)
                        what = "unsettled" if name == "settling_time" else "not finite"
                        ax.text(
                            k + 1.12,
                            0.97,
                            f"{n_lost} {what}",
                            transform=tr,
                            fontsize=7,
                            color="red",
                            va="center",
                        )
                ax.set_title(f"{ch}: {name}", fontsize=9)
                ax.tick_params(labelsize=8)
                ax.grid(True, axis="y", alpha=0.3)
        rates = ", ".join(f"{a} {100 * r:.1f} %" for a, r in self.success_rate.items())
        unfinished = ", ".join(
            f"{a} {sum(e is not None for e in np.array(self.errors[a], dtype=object)[keep])}"
            for a in names
        )
        fig.suptitle(
            f"{int(keep.sum())} feasible draws (+{int((~keep).sum())} infeasible, shown apart); "
            f"success: {rates}; did not finish: {unfinished}",
            fontsize=9,
        )
        fig.tight_layout()
        return fig

    def plot_speed_bands(
        self, bands: Sequence[float] = (0.5, 1.0, 1.5, 2.0, 2.6), fig: Any = None
    ) -> Any:
        """Each criterion's rate and the success rate per band of the draws' speed, the
        autopilots side by side, over the feasible draws; the infeasible draws' count (and
        their success) written under each band.

        Parameters
        ----------
        bands : sequence of float, default (0.5, 1.0, 1.5, 2.0, 2.6)
            Band edges (m/s), increasing.
        fig : matplotlib Figure, optional
            Where to draw (default: a new figure).

        Returns
        -------
        matplotlib Figure

        Raises
        ------
        ConfigError
            Band edges not increasing.
        """
        plt = require("matplotlib.pyplot", "RobustnessResult.plot_speed_bands()")
        edges = np.asarray(bands, dtype=float)
        if edges.ndim != 1 or edges.size < 2 or not np.all(np.diff(edges) > 0):
            raise ConfigError(
                f"bands: must be increasing edges, got {list(bands)!r}", field="bands"
            )
        speed, keep = self.draws["speed"], self._feasible()
        band = np.digitize(speed, edges[1:-1])
        panels = (*CRITERIA[1:], "success")
        if fig is None:
            fig = plt.figure(figsize=(4.2 * len(panels), 3.6))
        axes = fig.subplots(1, len(panels), squeeze=False)[0]
        names = self.autopilots
        width = 0.8 / len(names)
        labels = [f"{edges[b]:g}-{edges[b + 1]:g}" for b in range(edges.size - 1)]
        for ax, panel in zip(axes, panels, strict=True):
            for k, a in enumerate(names):
                mask = self.success(a) if panel == "success" else self.criteria(a)[panel]
                rates = [
                    100 * np.mean(mask[(band == b) & keep]) if np.any((band == b) & keep) else 0
                    for b in range(edges.size - 1)
                ]
                ax.bar(
                    np.arange(len(labels)) + (k - (len(names) - 1) / 2) * width,
                    rates,
                    width,
                    label=a,
                    alpha=0.8,
                )
            ax.set_xticks(
                range(len(labels)),
                [
                    f"{lab}\nn={int(np.sum((band == b) & keep))}"
                    + (
                        f"\n+{int(np.sum((band == b) & ~keep))} inf."
                        if np.any((band == b) & ~keep)
                        else ""
                    )
                    for b, lab in enumerate(labels)
                ],
                fontsize=6.5,
            )
            ax.set_ylim(0, 105)
            ax.set_ylabel("share of the feasible draws (%)", fontsize=8)
            ax.set_xlabel("speed band (m/s)", fontsize=8)
            ax.set_title(panel, fontsize=9)
            ax.grid(True, axis="y", alpha=0.3)
            ax.tick_params(labelsize=7)
        axes[0].legend(fontsize=7, loc="lower right")
        fig.suptitle(
            "success criteria per speed band (infeasible draws counted under each band)", fontsize=9
        )
        fig.tight_layout()
        return fig

    def plot_fin_travel(self, channel: str = "depth", ax: Any = None) -> Any:
        """Each run's fin travel against its speed, per autopilot, the bound as a line; the
        infeasible draws hollow, the unfinished runs as crosses at the bottom.

        Parameters
        ----------
        channel : str, default "depth"
            Whose fin.
        ax : matplotlib Axes, optional
            Where to draw (default: a new figure).

        Returns
        -------
        matplotlib Axes

        Raises
        ------
        ConfigError
            An unknown channel.
        """
        plt = require("matplotlib.pyplot", "RobustnessResult.plot_fin_travel()")
        self._check_channel(channel)
        if ax is None:
            ax = plt.figure(figsize=(6.0, 4.0)).add_subplot()
        speed, keep = self.draws["speed"], self._feasible()
        for a, c in zip(self.autopilots, ("tab:blue", "tab:orange", "tab:green"), strict=False):
            v = self.metrics[a][channel]["fin_total_variation"]
            ok = np.isfinite(v)
            ax.scatter(speed[ok & keep], v[ok & keep], s=10, color=c, alpha=0.6, label=a)
            if np.any(ok & ~keep):
                ax.scatter(
                    speed[ok & ~keep],
                    v[ok & ~keep],
                    s=14,
                    facecolors="none",
                    edgecolors=c,
                    label=f"{a} (infeasible draw)",
                )
            if np.any(~ok):
                tr = ax.get_xaxis_transform()
                ax.plot(
                    speed[~ok],
                    np.full(np.sum(~ok), 0.02),
                    "x",
                    color=c,
                    transform=tr,
                    label=f"{a}: did not finish",
                )
        ax.axhline(
            self.fin_travel_bound,
            color="red",
            lw=0.8,
            ls="--",
            label=f"bound {self.fin_travel_bound:g} rad",
        )
        ax.set_yscale("log")
        ax.set_xlabel("speed (m/s)")
        ax.set_ylabel(f"{channel} fin travel (rad)")
        ax.set_title(
            f"{channel}: fin travel (total variation of the actual fin) per run", fontsize=9
        )
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
        return ax

    def plot_heading_polar(
        self, metric: str = "max_abs_error", channel: str = "heading", ax: Any = None
    ) -> Any:
        """A polar plot of a heading metric (default: the peak heading error, deg) against
        the current's direction (north up, clockwise), coloured by the current's speed, one
        marker per autopilot.

        Parameters
        ----------
        metric : str, default "max_abs_error"
            A metric of the channel (its magnitude; radians shown in degrees).
        channel : str, default "heading"
            The channel.
        ax : matplotlib polar Axes, optional
            Where to draw (default: a new figure).

        Returns
        -------
        matplotlib Axes

        Raises
        ------
        ConfigError
            An unknown channel.
        """
        plt = require("matplotlib.pyplot", "RobustnessResult.plot_heading_polar()")
        self._check_channel(channel)
        if ax is None:
            ax = plt.figure(figsize=(5.5, 5.0)).add_subplot(projection="polar")
        ax.set_theta_zero_location("N")
        ax.set_theta_direction(-1)
        # radians in degrees
        unit, scale = _shown(metric, self.units.get(channel, "rad"))
        markers = ("o", "^", "s")
        sc = None
        for a, mk in zip(self.autopilots, markers, strict=False):
            v = np.abs(self.metrics[a][channel][metric]) * scale
            sc = ax.scatter(
                self.draws["current_direction"],
                v,
                c=self.draws["current_speed"],
                cmap="viridis",
                marker=mk,
                s=14,
                alpha=0.8,
                label=a,
                vmin=self.uncertainty.current_speed[0],
                vmax=max(self.uncertainty.current_speed[1], 1e-9),
            )
        if sc is not None:
            plt.colorbar(sc, ax=ax, pad=0.1, shrink=0.8, label="current speed (m/s)")
        ax.set_title(
            f"{channel} {metric} ({unit}) against the current's direction\n"
            "(north up, clockwise; radius the metric, colour the current's speed)",
            fontsize=9,
        )
        if len(self.autopilots) > 1:
            ax.legend(loc="lower left", bbox_to_anchor=(-0.15, -0.12), fontsize=8)
        return ax


def robustness(
    frsmc_factory: Factory,
    baseline_factory: Factory | None = None,
    *,
    n: int,
    seed: int | None,
    uncertainty: VehicleUncertainty | None = None,
    vehicle: Remus100 | None = None,
    heading: float = 0.0,
    depth: float = 0.0,
    executor: Any = None,
    workers: int | None = None,
    chunk_size: int | None = None,
    progress: Any = False,
    run_length: Callable[[Mapping[str, float]], float] | None = None,
    feasible: Callable[[Mapping[str, float]], bool] | None = None,
    fin_travel_bound: float = FIN_TRAVEL_BOUND,
    untrimmed: bool = False,
    **overrides: Any,
) -> RobustnessResult:
    """Fly an autopilot (and a baseline) on ``n`` perturbed vehicles.

    Each run draws the current, the mass properties, the CG height, the fins' lift and the
    trim speed (``uncertainty``), perturbs the vehicle (:meth:`VehicleUncertainty.apply`),
    trims it in its current at the rpm of the draw's speed (:func:`trim_in_current`) and runs the
    factory's scenario there, through :func:`frsmc.monte_carlo`: the same draws for every
    autopilot, the same bits on any executor, worker count and chunk size.

    Parameters
    ----------
    frsmc_factory : callable
        ``f(vehicle, trim, draw) -> VehicleScenario``: the FRSMC autopilot's run (its design
        made once on the nominal vehicle; the run about ``trim``).
    baseline_factory : callable, optional
        The same for the baseline autopilot, with the same channel names.
    n : int
        Runs per autopilot.
    seed : int or None
        Seed of the draws (:meth:`VehicleUncertainty.sample`).
    uncertainty : VehicleUncertainty, optional
        The ranges (default: ``VehicleUncertainty()``).
    vehicle : Remus100, optional
        The nominal vehicle (default: ``Remus100()``).
    heading, depth : float, default 0.0
        Where each run's trim is taken (rad, m).
    executor, workers, chunk_size, progress
        As :func:`frsmc.monte_carlo`. With a process pool the factories must pickle.
    run_length : callable, optional
        ``run_length(draw) -> seconds``: each run's length, for the pinned criterion, when
        the factory makes it depend on the draw. Default: ``t_final`` of the run at the middle
        of every range (or of ``overrides``), the same for every run.
    feasible : callable, optional
        ``feasible(draw) -> bool``: the draws the feasibility check calls flyable; the others
        are flown, and counted and shown apart (:attr:`RobustnessResult.feasible`).
    fin_travel_bound : float, default FIN_TRAVEL_BOUND
        The fin-travel criterion's bound (rad per channel), > 0.
    untrimmed : bool, default False
        Fly a draw with no trim in its current from its still-water trim
        (:class:`PerturbedFactory`) instead of refusing the study.
    **overrides
        :class:`VehicleScenario` fields applied to every run (``t_final=``).

    Returns
    -------
    RobustnessResult

    Raises
    ------
    ConfigError
        A bad argument, a factory that does not return a VehicleScenario, or a draw whose
        vehicle or trim the model refuses (naming the run and its draw).
    KeyboardInterrupt
        On Ctrl-C, after the outstanding chunks are cancelled.
    """
    from ..batch import monte_carlo

    unc = VehicleUncertainty() if uncertainty is None else uncertainty
    if not isinstance(unc, VehicleUncertainty):
        raise ConfigError(
            f"uncertainty: expected a VehicleUncertainty, got {type(unc).__name__}",
            field="uncertainty",
        )
    nominal = Remus100() if vehicle is None else vehicle
    if not isinstance(nominal, Remus100):
        raise ConfigError(
            f"vehicle: expected a frsmc.vehicles.Remus100, got {type(nominal).__name__}",
            field="vehicle",
        )
    bound = _coerce.real(fin_travel_bound, "fin_travel_bound", finite=True)
    if not bound > 0.0:
        raise ConfigError(
            f"fin_travel_bound: must be > 0 (rad), got {fin_travel_bound!r}",
            field="fin_travel_bound",
        )
    factories = {"frsmc": frsmc_factory}
    if baseline_factory is not None:
        factories["baseline"] = baseline_factory
    for name, f in factories.items():
        if not callable(f):
            raise ConfigError(
                f"{name}_factory: expected f(vehicle, trim, draw) -> VehicleScenario, got "
                f"{type(f).__name__}",
                field=f"{name}_factory",
            )
    metrics: dict[str, dict[str, dict[str, np.ndarray]]] = {}
    errors: dict[str, tuple[BaseException | None, ...]] = {}
    draws: dict[str, np.ndarray] = {}
    for name, f in factories.items():
        batch = monte_carlo(
            PerturbedFactory(f, unc, nominal, heading, depth, untrimmed),
            n,
            ranges=unc.ranges(),
            seed=seed,
            executor=executor,
            workers=workers,
            chunk_size=chunk_size,
            progress=progress,
            **overrides,
        )
        if metrics and tuple(batch.metrics) != tuple(metrics["frsmc"]):
            raise ConfigError(
                f"{name}_factory: channels {tuple(batch.metrics)}, the FRSMC autopilot has "
                f"{tuple(metrics['frsmc'])}",
                field=f"{name}_factory",
            )
        metrics[name] = batch.metrics
        errors[name] = batch.errors
        draws = batch.parameters
    per_run = [{k: float(v[i]) for k, v in draws.items()} for i in range(n)]
    middle = PerturbedFactory(frsmc_factory, unc, nominal, heading, depth)
    if run_length is not None:
        lengths = np.array([float(run_length(d)) for d in per_run])
    else:
        fixed = overrides.get("t_final")
        if fixed is None:
            s = _middle_run(middle, unc)
            fixed = None if s is None else s.t_final
        lengths = np.full(n, math.nan if fixed is None else float(fixed))
    return RobustnessResult(
        draws=draws,
        metrics=metrics,
        errors=errors,
        seed=seed,
        uncertainty=unc,
        units=_output_units(middle, unc),
        run_length=lengths,
        feasible=None if feasible is None else np.array([bool(feasible(d)) for d in per_run]),
        fin_travel_bound=bound,
    )


def has_trim(
    vehicle: Remus100,
    uncertainty: VehicleUncertainty,
    draw: Mapping[str, float],
    heading: float = 0.0,
    depth: float = 0.0,
) -> bool:
    """Whether a draw's perturbed vehicle has a straight-and-level trim in its current at the
    rpm of the draw's speed (:class:`PerturbedFactory` with ``untrimmed=True`` flies it
    either way).

    Parameters
    ----------
    vehicle : Remus100
        The nominal vehicle.
    uncertainty : VehicleUncertainty
        How the draw perturbs it.
    draw : mapping
        One value of every field of the uncertainty.
    heading, depth : float, default 0.0
        Where the trim is taken (rad, m).

    Returns
    -------
    bool

    Raises
    ------
    ConfigError
        Any refusal but the trim's (``rpm``): a perturbed vehicle the model refuses.
    """
    try:
        trim_in_current(
            uncertainty.apply(vehicle, draw), draw["speed"], heading=heading, depth=depth
        )
    except ConfigError as exc:
        if exc.field != "rpm":
            raise
        return False
    return True


def _middle_run(factory: PerturbedFactory, unc: VehicleUncertainty) -> VehicleScenario | None:
    """The run of the middle of every range (None when the model refuses it)."""
    try:
        return factory(**{k: 0.5 * (lo + hi) for k, (lo, hi) in unc.ranges().items()})
    except ConfigError:
        return None


def _output_units(factory: PerturbedFactory, unc: VehicleUncertainty) -> dict[str, str]:
    """Each channel's output unit, from the run of the middle of every range."""
    from .model import STATE_UNITS

    s = _middle_run(factory, unc)
    if s is None:
        return {}
    out = {}
    for i, c in enumerate(s.channels):
        _, _, output, name = c.resolved(f"channels[{i}]")
        out[name] = STATE_UNITS.get(output, "")
    return out
