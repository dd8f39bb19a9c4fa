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

from .._json import json_value
from .._optional import require
from .._pickle import reduce_frozen
from ..errors import ConfigError
from .model import Remus100
from .scenario import VehicleScenario
from .trim import Trim
from .uncertainty import VehicleUncertainty, trim_in_current

__all__ = ["robustness", "RobustnessResult", "PerturbedFactory", "ROBUSTNESS_METRICS"]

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
    """

    factory: Factory
    uncertainty: VehicleUncertainty
    vehicle: Remus100
    heading: float = 0.0
    depth: float = 0.0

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
        trim = trim_in_current(vehicle, draw["speed"], heading=self.heading, depth=self.depth)
        s = self.factory(vehicle, trim, dict(draw))
        if not isinstance(s, VehicleScenario):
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
    """

    draws: dict[str, np.ndarray]
    metrics: dict[str, dict[str, dict[str, np.ndarray]]]
    errors: dict[str, tuple[BaseException | None, ...]]
    seed: int | None
    uncertainty: VehicleUncertainty
    units: dict[str, str] = dataclasses.field(default_factory=dict)

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor: arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def __len__(self) -> int:
        return len(next(iter(self.errors.values()), ()))

    @property
    def autopilots(self) -> tuple[str, ...]:
        """The autopilots' names (``"frsmc"``, and ``"baseline"`` when one was flown)."""
        return tuple(self.metrics)

    def success(self, autopilot: str = "frsmc") -> np.ndarray:
        """Which runs succeeded: finished without diverging, every channel settled (within
        its scenario's settling band, 2 % of the travel by default, by the end).

        Parameters
        ----------
        autopilot : str, default "frsmc"
            Whose runs.

        Returns
        -------
        ndarray of bool (runs,)
        """
        ok = np.fromiter((e is None for e in self.errors[autopilot]), dtype=bool)
        for m in self.metrics[autopilot].values():
            ok &= np.isfinite(m["settling_time"])
        return ok

    @property
    def success_rate(self) -> dict[str, float]:
        """Per autopilot, the fraction of runs that succeeded (:meth:`success`)."""
        return {a: float(np.mean(self.success(a))) if len(self) else math.nan for a in self.metrics}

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
        run's draws, success and metrics (NaN and inf as null).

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
            "summary": self.summary(),
            "draws": self.draws,
            "autopilots": {
                a: {
                    "success": self.success(a),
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
        """Box plots of each metric per channel, the autopilots side by side, over the runs
        that finished (an unsettled channel's infinite settling time left out), each axis in
        its unit (radians in degrees).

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
            fig = plt.figure(figsize=(2.4 * len(metrics) + 1, 2.6 * len(channels) + 0.6))
        axes = np.atleast_2d(fig.subplots(len(channels), len(metrics), squeeze=False))
        names = self.autopilots
        colours = ("tab:blue", "tab:orange", "tab:green")
        for i, ch in enumerate(channels):
            for j, name in enumerate(metrics):
                ax = axes[i, j]
                data = []
                for a in names:
                    v = self.metrics[a][ch][name]
                    data.append(v[np.isfinite(v)])
                unit, scale = _shown(name, self.units.get(ch, ""))
                data = [d * scale for d in data]
                box = ax.boxplot(data, patch_artist=True, widths=0.6, showfliers=True)
                ax.set_ylabel(f"{name} ({unit})", fontsize=8)
                ax.set_xticks(range(1, len(names) + 1), names)
                for patch, c in zip(box["boxes"], colours, strict=False):
                    patch.set_facecolor(c)
                    patch.set_alpha(0.5)
                ax.set_title(f"{ch}: {name}", fontsize=9)
                ax.tick_params(labelsize=8)
                ax.grid(True, axis="y", alpha=0.3)
        rates = ", ".join(f"{a} {100 * r:.1f} %" for a, r in self.success_rate.items())
        fig.suptitle(f"{len(self)} perturbed runs; success: {rates}", fontsize=10)
        fig.tight_layout()
        return fig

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
        first = next(iter(self.metrics.values()))
        if channel not in first:
            raise ConfigError(
                f"channel: expected one of {tuple(first)}, got {channel!r}", field="channel"
            )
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
            PerturbedFactory(f, unc, nominal, heading, depth),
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
    return RobustnessResult(
        draws=draws,
        metrics=metrics,
        errors=errors,
        seed=seed,
        uncertainty=unc,
        units=_output_units(PerturbedFactory(frsmc_factory, unc, nominal, heading, depth), unc),
    )


def _output_units(factory: PerturbedFactory, unc: VehicleUncertainty) -> dict[str, str]:
    """Each channel's output unit, from the run of the middle of every range."""
    from .model import STATE_UNITS

    try:
        s = factory(**{k: 0.5 * (lo + hi) for k, (lo, hi) in unc.ranges().items()})
    except ConfigError:
        return {}
    out = {}
    for i, c in enumerate(s.channels):
        _, _, output, name = c.resolved(f"channels[{i}]")
        out[name] = STATE_UNITS.get(output, "")
    return out
