"""``frsmc sweep``: a Monte Carlo robustness sweep from the command line.

Draws the uncertain parameters of the paper's steering or diving scenario (``eta``, ``da11``,
the current ``Vc``) uniformly, runs them all in the Rust core across threads, and writes
``sweep.csv`` (one row per run: parameters, metrics, ``ok``, ``error``) and ``sweep.png``
(each metric of interest against each varied parameter). ``cli.py`` registers the command
with :func:`add_parser` and calls :func:`run`.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .batch import BatchResult, monte_carlo
from .errors import ConfigError, FrsmcError
from .scenario import Scenario
from .scenarios import diving_matrix, paper_diving, paper_steering, steering_matrix

__all__ = ["add_parser", "run", "plot_robustness", "DEFAULT_RANGES", "METRICS_OF_INTEREST"]

#: Ranges used when none is given on the command line: the paper's ``eta`` in [1, 3], its
#: ``|da11| <= 0.1`` (diving), and a current ``Vc`` in [0, 1] (steering; ours, the paper
#: gives no value).
DEFAULT_RANGES: dict[str, dict[str, tuple[float, float]]] = {
    "steering": {"eta": (1.0, 3.0), "current": (0.0, 1.0)},
    "diving": {"eta": (1.0, 3.0), "da11": (-0.1, 0.1)},
}

#: Metrics drawn in the robustness plot: tracking, chattering, control effort.
METRICS_OF_INTEREST = ("max_abs_error", "total_variation", "max_abs_u")

_FACTORIES: dict[str, Callable[..., Scenario]] = {
    "steering": paper_steering,
    "diving": paper_diving,
}


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``sweep`` subcommand to an ``argparse`` subparsers object; returns its parser."""
    p = subparsers.add_parser(
        "sweep",
        help="Monte Carlo robustness sweep over eta, da11 and the current",
        description=(
            "Run the steering or diving scenario many times with parameters drawn uniformly "
            "from the given ranges, in parallel, and write sweep.csv and sweep.png. With no "
            "range given: steering eta 1..3 and current 0..1; diving eta 1..3 and "
            "da11 -0.1..0.1."
        ),
    )
    p.add_argument(
        "--scenario",
        default="steering",
        help="steering, diving, or a scenario TOML file whose nominal plant is one of the "
        "paper's (default: steering)",
    )
    p.add_argument("-n", type=int, default=200, help="number of runs (default: 200)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    for name, what in (
        ("eta", "speed ratio of the true plant"),
        ("da11", "delta a11 of eq. (2), diving only"),
        ("current", "ocean current Vc of eq. (1), steering only"),
    ):
        p.add_argument(
            f"--{name}", nargs=2, type=float, metavar=("LO", "HI"), help=f"range of {what}"
        )
    p.add_argument("--t-final", type=float, default=None, help="run length (s)")
    p.add_argument("--workers", type=int, default=None, help="threads (default: one per core)")
    p.add_argument("--out", default="frsmc-sweep", help="output folder (default: frsmc-sweep)")
    p.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    p.set_defaults(func=run)
    return p


def _family_of(s: Scenario) -> str | None:
    """``"steering"`` / ``"diving"`` when the scenario's nominal plant is the paper's."""
    if s.plant.n != 3:
        return None
    if np.allclose(s.plant.A_nominal, steering_matrix(2.0)):
        return "steering"
    if np.allclose(s.plant.A_nominal, diving_matrix(2.0, 0.0)):
        return "diving"
    return None


def _load(spec: str) -> tuple[str, Scenario | None]:
    """The family name and, for a scenario file, the loaded scenario."""
    if spec in _FACTORIES:
        return spec, None
    path = Path(spec)
    if not path.is_file():
        raise ConfigError(
            f"--scenario: expected steering, diving or a scenario file, got {spec!r} "
            "(no such file)",
            field="scenario",
        )
    try:
        from . import scenario_file  # type: ignore[attr-defined]
    except ImportError:
        raise ConfigError(
            f"--scenario: reading {spec!r} needs frsmc.scenario_file, which this installation "
            "does not have",
            field="scenario",
        ) from None
    loader = getattr(scenario_file, "load_scenario", None) or getattr(scenario_file, "load", None)
    if loader is None:
        raise ConfigError(
            "--scenario: frsmc.scenario_file has no load_scenario()/load()", field="scenario"
        )
    base = loader(path)
    if not isinstance(base, Scenario):  # a loader may return (scenario, extras)
        base = next((b for b in base if isinstance(b, Scenario)), None)
        if base is None:
            raise ConfigError(f"--scenario: {spec!r} did not give a scenario", field="scenario")
    family = _family_of(base)
    if family is None:
        raise ConfigError(
            f"--scenario: {spec!r} is not a variant of the paper's steering or diving plant "
            "(its nominal A is neither); eta, da11 and the current are defined only for those",
            field="scenario",
        )
    return family, base


#: Axis labels of the swept parameters, with units: eta is the paper's dimensionless speed
#: ratio, the current Vc of eq. (1) has no unit there, da11 is a rate of eq. (2).
_PARAMETER_LABELS = {
    "eta": "eta (speed ratio, -)",
    "current": "current Vc (eq. 1; the paper gives no unit)",
    "da11": "delta a11 (1/s)",
    "run": "run index",
}


def plot_robustness(
    result: BatchResult,
    metrics: Sequence[str] = METRICS_OF_INTEREST,
    *,
    fig: Any = None,
    title: str | None = None,
) -> Any:
    """Each metric against each varied parameter, one scatter per (metric, parameter).

    Parameters
    ----------
    result : BatchResult
        A :func:`frsmc.monte_carlo` result.
    metrics : sequence of str
        Metric names (rows of the grid).
    fig : matplotlib Figure, optional
        Drawn into (a new :class:`matplotlib.figure.Figure`, not pyplot's, when omitted).
    title : str, optional
        Put before the run count in the figure's title.

    Returns
    -------
    ndarray of Axes
        ``(len(metrics), len(parameters))``.
    """
    from matplotlib.figure import Figure

    from .metrics import metric_units
    from .plot import no_offset

    units = metric_units(result.scenarios[0]) if result.scenarios else {}
    params = list(result.parameters) or ["run"]
    if fig is None:
        fig = Figure(figsize=(3.6 * len(params) + 0.6, 2.6 * len(metrics) + 0.6))
    axes = np.atleast_2d(fig.subplots(len(metrics), len(params), squeeze=False))
    ok = result.ok
    for c, pname in enumerate(params):
        xs = result.parameters.get(pname, np.arange(len(result), dtype=float))
        for r, mname in enumerate(metrics):
            ax = axes[r, c]
            ys = result.metrics[mname][ok]
            ax.plot(xs[ok], ys, ".", ms=3, alpha=0.6, label="ok")
            finite = ys[np.isfinite(ys)]
            if finite.size and finite.min() > 0 and finite.max() > 1e3 * finite.min():
                ax.set_yscale("log")  # a metric spanning decades (a nearly unstable run)
            if (~ok).any():
                for xf in xs[~ok]:
                    ax.axvline(xf, color="tab:red", lw=0.6, alpha=0.5)
            if r == len(metrics) - 1:
                ax.set_xlabel(_PARAMETER_LABELS.get(pname, pname))
            if c == 0:
                unit = units.get(mname, "")
                ax.set_ylabel(f"{mname} ({unit})" if unit else mname)
            ax.grid(True, alpha=0.3)
            no_offset(ax)  # an offset label blows a 1e-6 spread up to the full axis
    failed = result.n_failed
    text = f"{len(result)} runs"
    if failed:
        text += f", {failed} failed (red lines)"
    fig.suptitle(f"{title}: {text}" if title else text)
    fig.tight_layout()
    return axes


def run(args: argparse.Namespace) -> int:
    """Run the sweep described by parsed arguments; returns the exit status (0 ok, 2 bad
    input). Failed runs are reported in the table and the plot, not as an error."""
    try:
        family, base = _load(args.scenario)
        given = {k: getattr(args, k) for k in ("eta", "da11", "current")}
        ranges = {k: tuple(v) for k, v in given.items() if v is not None}
        wrong = {"steering": "da11", "diving": "current"}[family]
        if wrong in ranges:
            raise ConfigError(
                f"--{wrong}: the {family} scenario has no {wrong} "
                f"({'diving' if wrong == 'da11' else 'steering'} only)",
                field=wrong,
            )
        if not ranges:
            ranges = dict(DEFAULT_RANGES[family])
        overrides: dict[str, Any] = {}
        if args.t_final is not None:
            overrides["t_final"] = args.t_final
        factory = _FACTORIES[family]
        t0 = time.perf_counter()
        if base is None:
            result = monte_carlo(
                factory,
                n=args.n,
                seed=args.seed,
                workers=args.workers,
                progress=not args.quiet,
                **ranges,  # type: ignore[arg-type]
                **overrides,
            )
        else:
            result = monte_carlo(
                base,
                factory=factory,
                n=args.n,
                seed=args.seed,
                workers=args.workers,
                progress=not args.quiet,
                **ranges,  # type: ignore[arg-type]
                **overrides,
            )
        elapsed = time.perf_counter() - t0
    except (FrsmcError, ValueError) as exc:
        print(f"frsmc sweep: error: {exc}", file=sys.stderr)
        return 2

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    csv = out / "sweep.csv"
    png = out / "sweep.png"
    result.to_csv(csv)
    axes = plot_robustness(result, title=f"frsmc sweep, {family} (seed {args.seed})")
    axes.flat[0].figure.savefig(png, dpi=110)
    if not args.quiet:
        print(
            f"{len(result)} {family} runs in {elapsed:.2f} s, {result.n_failed} failed; "
            f"wrote {csv} and {png}"
        )
    return 0
