"""``frsmc sweep``: a Monte Carlo robustness sweep from the command line, on any scenario.

The scenario is a TOML scenario file, its ranges named by the file's own keys
(``--range plant.A[0][0]=-0.9:-0.7``), or one of the paper's presets (``steering``,
``diving``: ranges of their factory's arguments, ``--range eta=1:3``). The draws run in the
Rust core across threads, on a local Dask cluster (``--dask-local N``) or on a running one
(``--scheduler tcp://HOST:8786``); ``sweep.csv`` (one row per run: parameters, metrics,
``ok``, ``error``) and ``sweep.png`` (each metric of interest against each varied
parameter) are written. ``cli.py`` registers the command with :func:`add_parser` and calls
:func:`run`.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import logging
import math
import re
import sys
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ._files import figure_bytes
from .batch import BatchResult, monte_carlo
from .errors import ConfigError, FrsmcError
from .executors import MissingDaskError, connect, local_cluster
from .paper import paper_diving, paper_steering
from .scenario import Scenario
from .system import System
from .vehicles.scenario import VehicleScenario

__all__ = [
    "add_parser",
    "run",
    "plot_robustness",
    "parse_range",
    "ScenarioFileFactory",
    "DEFAULT_RANGES",
    "METRICS_OF_INTEREST",
    "VEHICLE_SWEEP_METRICS",
    "plot_vehicle_sweep",
    "vehicle_sweep_summary",
]

# ---------------------------------------------------------------- the paper's presets

#: The paper's presets and the ranges used when none is given: ``eta`` in [1, 3], its
#: ``|da11| <= 0.1`` (diving), and a current ``Vc`` in [0, 1] (steering; ours, the paper
#: gives no value). Each name is an argument of the preset's factory.
DEFAULT_RANGES: dict[str, dict[str, tuple[float, float]]] = {
    "steering": {"eta": (1.0, 3.0), "current": (0.0, 1.0)},
    "diving": {"eta": (1.0, 3.0), "da11": (-0.1, 0.1)},
}

_PRESETS: dict[str, Callable[..., Scenario]] = {
    "steering": paper_steering,
    "diving": paper_diving,
}

# The preset options of the earlier command line (--eta LO HI), kept as spellings of --range.
_PRESET_OPTIONS = {"eta": None, "da11": "diving", "current": "steering"}

#: Metrics drawn in the robustness plot: tracking, chattering, control effort.
METRICS_OF_INTEREST = ("max_abs_error", "total_variation", "max_abs_u")

# ---------------------------------------------------------------- ranges of a scenario file

_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*|\[(\d+)\]|\.")


def _key_path(key: str) -> list[str | int]:
    """``"plant.A[0][1]"`` -> ``["plant", "A", 0, 1]`` (the TOML file's dotted keys with
    0-based indices into arrays)."""
    parts: list[str | int] = []
    pos, expect_name = 0, True
    while pos < len(key):
        m = _KEY.match(key, pos)
        if m is None:
            break
        tok = m.group(0)
        if tok == ".":
            if expect_name:
                break
            expect_name = True
        elif m.group(1) is not None:
            if expect_name:
                break
            parts.append(int(m.group(1)))
        else:
            if not expect_name:
                break
            parts.append(tok)
            expect_name = False
        pos = m.end()
    if pos != len(key) or expect_name or not parts:
        raise ConfigError(
            f"{key!r}: expected a TOML key such as plant.A[0][1], controller.boundary_layer "
            "or disturbances[0].amplitude",
            field=key,
        )
    return parts


def _set(data: Any, key: str, value: float) -> None:
    """Set the number at ``key`` in parsed TOML ``data``; every table and index on the way
    must exist, the last key may be new (the loader then checks it is allowed)."""
    path = _key_path(key)
    node = data
    for depth, part in enumerate(path):
        last = depth == len(path) - 1
        where = key if last else _spelled(path[: depth + 1])
        if isinstance(part, int):
            if not isinstance(node, list) or not 0 <= part < len(node):
                size = f"has {len(node)} entries" if isinstance(node, list) else "is not an array"
                raise ConfigError(
                    f"{key}: no index [{part}] ({_spelled(path[:depth]) or 'it'} {size})",
                    field=key,
                )
        elif not isinstance(node, dict) or (not last and part not in node):
            raise ConfigError(f"{key}: the file has no {where}", field=key)
        if last:
            old = node[part] if isinstance(part, int) or part in node else None
            if isinstance(old, bool) or not (old is None or isinstance(old, (int, float))):
                raise ConfigError(
                    f"{key}: not a number in the file (it is {old!r}); a range varies a number",
                    field=key,
                )
            node[part] = value
        else:
            node = node[part]


def _spelled(path: Sequence[str | int]) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else p)
    return out


@dataclass(frozen=True)
class ScenarioFileFactory:
    """A scenario factory for :func:`frsmc.monte_carlo` from a TOML scenario file: each call
    sets the given TOML keys to numbers and builds the scenario, as the file would with
    those values written in.

    Parameters
    ----------
    data : mapping
        The parsed file (plain dicts and lists, as :func:`tomllib.loads` gives).
    source : str
        Where it came from, for error messages.

    Examples
    --------
    >>> f = ScenarioFileFactory.from_file("examples/paper_steering.toml")  # doctest: +SKIP
    >>> frsmc.monte_carlo(f, 1000, ranges={"plant.A[0][0]": (-0.9, -0.7)}, seed=1)  # doctest: +SKIP
    """

    data: Mapping[str, Any]
    source: str = "<dict>"

    @classmethod
    def from_file(cls, path: str | Path) -> ScenarioFileFactory:
        """Read a scenario file (checked by building it once, as written).

        Parameters
        ----------
        path : str or Path
            The TOML file (``docs/scenario-files.md``).

        Returns
        -------
        ScenarioFileFactory

        Raises
        ------
        ConfigError
            The file cannot be read or is not a valid scenario (naming the key).
        """
        from .scenario_file import load_scenario, parse_toml

        load_scenario(path)  # the file's own errors, named as load_scenario names them
        text = Path(path).read_text(encoding="utf-8")
        return cls(parse_toml(text, source=str(path)), source=str(path))

    def check(self, keys: Sequence[str]) -> None:
        """Check that every key names a number of the file (or a new key of an existing table).

        Parameters
        ----------
        keys : sequence of str
            TOML keys, e.g. ``"plant.A[0][1]"``.

        Raises
        ------
        ConfigError
            A key that is malformed, or names an index, table or value the file does not have.
        """
        trial = copy.deepcopy(dict(self.data))
        for key in keys:
            _set(trial, key, 0.0)

    def __call__(self, **values: float) -> Scenario | VehicleScenario:
        """The scenario with each key of ``values`` set to its number (a vehicle scenario
        for a vehicle file).

        Parameters
        ----------
        **values : float
            TOML keys (``**{"plant.A[0][0]": -0.8}``) and their values.

        Returns
        -------
        Scenario or frsmc.vehicles.VehicleScenario

        Raises
        ------
        ConfigError
            A bad key, or a value the file's schema or the core refuses (naming the key).
        """
        from .scenario_file import scenario_from_dict

        data = copy.deepcopy(dict(self.data))
        for key, value in values.items():
            _set(data, key, value)
        return scenario_from_dict(data, source=self.source)


def parse_range(text: str) -> tuple[str, tuple[float, float]]:
    """``"KEY=LO:HI"`` -> ``(KEY, (LO, HI))``.

    Parameters
    ----------
    text : str
        A ``--range`` argument, e.g. ``"plant.A[0][0]=-0.9:-0.7"`` or ``"eta=1:3"``.

    Returns
    -------
    tuple
        The key and its range.

    Raises
    ------
    ConfigError
        Not of that form, or the bounds are not finite numbers with ``LO <= HI``.
    """
    key, sep, spec = text.partition("=")
    lo_s, sep2, hi_s = spec.partition(":")
    key = key.strip()
    try:
        if not (sep and sep2 and key):
            raise ValueError
        lo, hi = float(lo_s), float(hi_s)
    except ValueError:
        raise ConfigError(
            f"--range: expected KEY=LO:HI (e.g. plant.A[0][0]=-0.9:-0.7), got {text!r}",
            field="range",
        ) from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
        raise ConfigError(f"--range {key}: expected finite LO <= HI, got {lo_s}:{hi_s}", field=key)
    return key, (lo, hi)


# ---------------------------------------------------------------- command line


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Add the ``sweep`` subcommand to an ``argparse`` subparsers object.

    Parameters
    ----------
    subparsers : argparse subparsers action
        As ``ArgumentParser.add_subparsers()`` returns it.

    Returns
    -------
    argparse.ArgumentParser
        The subcommand's parser.
    """
    p = subparsers.add_parser(
        "sweep",
        help="Monte Carlo robustness sweep of any scenario file (or a paper preset)",
        description=(
            "Run a scenario many times with parameters drawn uniformly from the given ranges, "
            "in parallel (threads, a local Dask cluster or a Dask scheduler), and write "
            "sweep.csv and sweep.png. A scenario file's ranges are named by its TOML keys "
            "(--range plant.A[0][0]=-0.9:-0.7); a preset's by its arguments (--range "
            "eta=1:3). With no range given: steering eta 1..3 and current 0..1; diving eta "
            "1..3 and da11 -0.1..0.1."
        ),
    )
    p.add_argument(
        "file",
        nargs="?",
        default=None,
        metavar="FILE.toml",
        help="the scenario file to sweep (the same as --scenario FILE.toml)",
    )
    p.add_argument(
        "--scenario",
        default=None,
        help="a scenario TOML file, or the paper's preset steering or diving (default: steering)",
    )
    p.add_argument(
        "--range",
        action="append",
        default=[],
        metavar="KEY=LO:HI",
        dest="ranges",
        help="a uniform range; repeat for more (KEY: a TOML key of the file, 0-based indices, "
        "e.g. plant.A[0][0], controller.boundary_layer, disturbances[0].amplitude; or an "
        "argument of the preset, e.g. eta)",
    )
    p.add_argument(
        "--uncertainty",
        choices=("default",),
        default=None,
        help="vehicle files only: draw the robustness study's vehicle uncertainty "
        "(frsmc.vehicles.VehicleUncertainty(): current 0-1 m/s in any direction, mass and "
        "added mass +-10 %%, CG height +-25 %%, fin lift +-20 %%, trim speed 1-2.5 m/s with "
        "the design kept at its nominal speed) instead of --range",
    )
    p.add_argument("-n", type=int, default=200, help="number of runs (default: 200)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default: 0)")
    for name, what in (
        ("eta", "speed ratio of the true plant"),
        ("da11", "delta a11 of eq. (2), diving only"),
        ("current", "ocean current Vc of eq. (1), steering only"),
    ):
        p.add_argument(
            f"--{name}",
            nargs=2,
            type=float,
            metavar=("LO", "HI"),
            help=f"preset only: range of {what} (the same as --range {name}=LO:HI)",
        )
    p.add_argument("--t-final", type=float, default=None, help="run length (s)")
    p.add_argument(
        "--workers",
        type=int,
        default=None,
        help="threads (default: one per core); with Dask, threads per chunk (default 1)",
    )
    p.add_argument(
        "--chunk-size",
        type=int,
        default=None,
        help="runs per chunk (default: ~0.1 s of work in-process, 32 with Dask)",
    )
    where = p.add_mutually_exclusive_group()
    where.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        default=None,
        help="run on a running Dask cluster, e.g. tcp://HOST:8786 (needs frsmc[dask])",
    )
    where.add_argument(
        "--dask-local",
        type=int,
        metavar="N",
        default=None,
        help="start a local Dask cluster of N worker processes for the sweep (frsmc[dask])",
    )
    p.add_argument("--out", default="frsmc-sweep", help="output folder (default: frsmc-sweep)")
    p.add_argument(
        "--force", action="store_true", help="replace output files that exist (never via links)"
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar, no summary")
    p.set_defaults(func=run)
    return p


def _ranges(args: argparse.Namespace, preset: str | None) -> dict[str, tuple[float, float]]:
    ranges: dict[str, tuple[float, float]] = {}
    for text in args.ranges:
        key, rng = parse_range(text)
        if key in ranges:
            raise ConfigError(f"--range {key}: given twice", field=key)
        ranges[key] = rng
    for name, only in _PRESET_OPTIONS.items():
        value = getattr(args, name, None)
        if value is None:
            continue
        if preset is None:
            raise ConfigError(
                f"--{name}: applies to the paper's presets; a scenario file's ranges are "
                "named by its TOML keys, e.g. --range plant.A[0][0]=-0.9:-0.7",
                field=name,
            )
        if only is not None and only != preset:
            raise ConfigError(
                f"--{name}: the {preset} scenario has no {name} ({only} only)", field=name
            )
        if name in ranges:
            raise ConfigError(f"--{name}: also given as --range {name}=...", field=name)
        ranges[name] = (float(value[0]), float(value[1]))
        _range_ok(name, ranges[name])
    return ranges


def _range_ok(name: str, rng: tuple[float, float]) -> None:
    lo, hi = rng
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
        raise ConfigError(f"--{name}: expected finite LO <= HI, got {lo:g} {hi:g}", field=name)


#: The files a sweep writes (``sweep.json`` for a vehicle scenario only).
SWEEP_FILES = ("sweep.csv", "sweep.png", "sweep.json")


def _spec(args: argparse.Namespace) -> str:
    """What to sweep: the positional ``FILE.toml`` or ``--scenario`` (steering if neither)."""
    file = getattr(args, "file", None)
    if file is not None and args.scenario is not None:
        raise ConfigError(
            f"--scenario: give the scenario once, as FILE.toml or as --scenario, got {file!r} "
            f"and --scenario {args.scenario!r}",
            field="scenario",
        )
    return file or args.scenario or "steering"


def _factory(spec: str) -> tuple[str, Callable[..., Any], str | None]:
    """The sweep's label, factory and preset name (None for a scenario file)."""
    if spec in _PRESETS:
        return spec, _PRESETS[spec], spec
    path = Path(spec)
    if not path.is_file():
        raise ConfigError(
            f"--scenario: expected steering, diving or a scenario file, got {spec!r} "
            "(no such file)",
            field="scenario",
        )
    return path.stem, ScenarioFileFactory.from_file(path), None


@contextlib.contextmanager
def _executor(args: argparse.Namespace) -> Iterator[Any]:
    if args.scheduler:
        with connect(args.scheduler) as client:
            yield client
    elif args.dask_local is not None:
        if args.dask_local < 1:
            raise ConfigError(
                f"--dask-local: expected a number of workers >= 1, got {args.dask_local}",
                field="dask_local",
            )
        with local_cluster(args.dask_local, log_level=logging.CRITICAL) as client:
            yield client
    else:
        yield None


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
    # Many points: smaller and fainter, so that 1e5 runs show their density, not a blot.
    ms, alpha = (3, 0.6) if len(result) <= 2000 else (1, 0.15)
    for c, pname in enumerate(params):
        xs = result.parameters.get(pname, np.arange(len(result), dtype=float))
        for r, mname in enumerate(metrics):
            ax = axes[r, c]
            ys = result.metrics[mname][ok]
            ax.plot(xs[ok], ys, ".", ms=ms, alpha=alpha, label="ok", rasterized=len(ys) > 2000)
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
    """Run the sweep described by parsed arguments.

    Parameters
    ----------
    args : argparse.Namespace
        As parsed by the parser of :func:`add_parser`.

    Returns
    -------
    int
        Exit status: 0 ok (failed runs are reported in the table and the plot, not as an
        error), 2 bad input (also a missing ``frsmc[dask]``), 130 interrupted by Ctrl-C
        (the outstanding work cancelled, a cluster started here closed, nothing written).
    """
    from ._files import refuse_existing

    study = None
    try:
        spec = _spec(args)
        label, factory, preset = _factory(spec)
        overrides: dict[str, Any] = {}
        if args.t_final is not None:
            overrides["t_final"] = args.t_final
        if getattr(args, "uncertainty", None) is not None:
            study = _uncertainty_study(args, factory, overrides)
        else:
            ranges = _ranges(args, preset)
            if not ranges:
                if preset is None:
                    raise ConfigError(_no_range_message(factory), field="range")
                ranges = dict(DEFAULT_RANGES[preset])
            if isinstance(factory, ScenarioFileFactory):
                factory.check(list(ranges))
        out = Path(args.out)
        # a sweep of channels (a vehicle's) writes each channel's metrics and their summary
        nominal = _nominal(factory)
        per_channel = study is not None or (nominal is not None and _has_channels(nominal))
        names = SWEEP_FILES if per_channel else SWEEP_FILES[:2]
        # every output checked once the arguments are, before the sweep runs
        refuse_existing([out / n for n in names], getattr(args, "force", False))
        t0 = time.perf_counter()
        with _executor(args) as executor:
            if study is not None:
                result = study(executor)
            else:
                result = monte_carlo(
                    factory,
                    args.n,
                    ranges=ranges,
                    seed=args.seed,
                    executor=executor,
                    workers=args.workers,
                    chunk_size=args.chunk_size,
                    progress=not args.quiet,
                    **overrides,
                )
        elapsed = time.perf_counter() - t0
    except (FrsmcError, ValueError, MissingDaskError) as exc:
        print(f"frsmc sweep: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # a scheduler that cannot be reached
        print(f"frsmc sweep: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        # the outstanding chunks are cancelled and a cluster started here is closed by now
        print("\nfrsmc sweep: interrupted", file=sys.stderr)
        return 130

    if per_channel:
        return _write_vehicle_sweep(result, args, label, elapsed, nominal)
    csv = out / "sweep.csv"
    png = out / "sweep.png"
    axes = plot_robustness(result, title=f"frsmc sweep, {label} (seed {args.seed})")
    try:
        _write(
            [(csv, _csv_text(result.to_csv)), (png, figure_bytes(axes.flat[0].figure, "png", 110))],
            args,
        )
    except (FrsmcError, OSError) as exc:
        print(f"frsmc sweep: error: {exc}", file=sys.stderr)
        return 2
    if not args.quiet:
        where = (
            f"on {args.scheduler}"
            if args.scheduler
            else f"on {args.dask_local} Dask workers"
            if args.dask_local
            else "in-process"
        )
        print(
            f"{len(result)} {label} runs in {elapsed:.2f} s {where}, {result.n_failed} failed; "
            f"wrote {csv} and {png}"
        )
    return 0


def _nominal(factory: Any) -> System | None:
    """The scenario of a file's factory (a preset's is known only with its parameters)."""
    return factory() if isinstance(factory, ScenarioFileFactory) else None


def _has_channels(system: System) -> bool:
    """Whether a system's metrics are per named channel (a vehicle's), not one loop's."""
    return system.metric_channels != ("",)


def _no_range_message(factory: Any) -> str:
    nominal = _nominal(factory)
    if nominal is not None and _has_channels(nominal):
        return (
            "--range: a vehicle scenario file needs --uncertainty default (the robustness "
            "study's vehicle uncertainty) or at least one range, KEY=LO:HI with a TOML key of "
            "the file (e.g. --range vehicle.current_speed=0:1 or --range "
            "channels[0].controller.boundary_layer=0.02:0.1)"
        )
    return (
        "--range: a scenario file needs at least one range, KEY=LO:HI with a TOML key of "
        "the file (e.g. --range plant.A[0][0]=-0.9:-0.7)"
    )


def _csv_text(write: Callable[[Any], None]) -> str:
    import io

    buf = io.StringIO(newline="")
    write(buf)
    return buf.getvalue()


def _write(contents: Sequence[tuple[Path, bytes | str]], args: argparse.Namespace) -> None:
    from ._files import write_files

    write_files(contents, getattr(args, "force", False))


# ---------------------------------------------------------------- vehicle files


@dataclass(frozen=True)
class _FileRun:
    """A vehicle file's scenario flown on a perturbed vehicle from its trim (the
    ``f(vehicle, trim, draw)`` of :func:`frsmc.vehicles.robustness`): the channels keep the
    file's nominal design; only the run is about the perturbed trim, its propeller at the
    trim's rpm (the draw's speed), not the file's held ``rpm``."""

    scenario: VehicleScenario

    def __call__(self, vehicle: Any, trim: Any, draw: Mapping[str, float]) -> VehicleScenario:
        return self.scenario.replace(vehicle=vehicle, trim=trim, rpm=None)


def _uncertainty_study(
    args: argparse.Namespace, factory: Any, overrides: Mapping[str, Any]
) -> Callable[[Any], Any]:
    from .vehicles import Remus100, VehicleUncertainty, robustness

    if args.ranges or any(getattr(args, k, None) is not None for k in _PRESET_OPTIONS):
        raise ConfigError(
            "--uncertainty: draws the vehicle uncertainty itself; give it or --range, not both",
            field="uncertainty",
        )
    nominal: Any = _nominal(factory)
    vehicle = getattr(nominal, "vehicle", None)  # the plant the uncertainty perturbs
    if nominal is None or vehicle is None:
        raise ConfigError(
            "--uncertainty: applies to vehicle scenario files (with [vehicle] and "
            f"[[channels]]), got {_spec(args)!r}",
            field="uncertainty",
        )
    if not isinstance(vehicle, Remus100):
        raise ConfigError(
            "--uncertainty: draws the REMUS 100's parameters; the file's vehicle is "
            f"{vehicle.name!r}",
            field="uncertainty",
        )
    trim = nominal.trim
    heading, depth = float(trim["psi"]), float(trim["z"])

    def study(executor: Any) -> Any:
        return robustness(
            _FileRun(nominal),
            n=args.n,
            seed=args.seed,
            uncertainty=VehicleUncertainty(),
            vehicle=vehicle,
            heading=heading,
            depth=depth,
            executor=executor,
            workers=args.workers,
            chunk_size=args.chunk_size,
            progress=not args.quiet,
            **overrides,
        )

    return study


#: Metrics of each channel in a vehicle sweep's plot and summary.
VEHICLE_SWEEP_METRICS = ("settling_time", "overshoot", "max_abs_fin", "fin_total_variation")


def _vehicle_table(
    parameters: Mapping[str, np.ndarray],
    metrics: Mapping[str, Mapping[str, np.ndarray]],
    errors: Sequence[BaseException | None],
    mission: Mapping[str, np.ndarray] | None = None,
) -> tuple[list[str], list[list[Any]]]:
    names = list(parameters)
    mission = mission or {}  # a mission file's metrics (BatchResult.mission), beside the channels'
    cols = [f"{ch}.{m}" for ch, ms in metrics.items() for m in ms]
    cols += [f"mission.{m}" for m in mission]
    rows = []
    for i, e in enumerate(errors):
        row: list[Any] = [i, *(float(parameters[k][i]) for k in names)]
        row += [float(ms[m][i]) for ms in metrics.values() for m in ms]
        row += [c[i] if isinstance(c[i], str) else float(c[i]) for c in mission.values()]
        row += [e is None, "" if e is None else f"{type(e).__name__}: {e}"]
        rows.append(row)
    return ["run", *names, *cols, "ok", "error"], rows


def vehicle_sweep_summary(
    metrics: Mapping[str, Mapping[str, np.ndarray]], ok: np.ndarray
) -> dict[str, dict[str, Any]]:
    """Per channel: how many runs settled, and the median and extremes of each metric of
    :data:`VEHICLE_SWEEP_METRICS` over the runs that finished.

    Parameters
    ----------
    metrics : mapping
        ``metrics[channel][metric]`` over runs (a vehicle batch's :class:`frsmc.BatchResult`).
    ok : ndarray of bool
        Which runs finished.

    Returns
    -------
    dict
        ``{channel: {"settled": int, "runs": int, metric: {"median", "min", "max"}}}``
        (NaN statistics where no run has a finite value).
    """
    out: dict[str, dict[str, Any]] = {}
    for ch, ms in metrics.items():
        settled = ok & np.isfinite(ms["settling_time"])
        row: dict[str, Any] = {"settled": int(settled.sum()), "runs": int(ok.size)}
        for m in VEHICLE_SWEEP_METRICS:
            v = ms[m][ok]
            v = v[np.isfinite(v)]
            stats = (np.median(v), v.min(), v.max()) if v.size else (math.nan,) * 3
            row[m] = dict(zip(("median", "min", "max"), map(float, stats), strict=True))
        out[ch] = row
    return out


def _write_vehicle_sweep(
    result: Any, args: argparse.Namespace, label: str, elapsed: float, nominal: Any
) -> int:
    import csv as _csv

    from ._json import json_text
    from .run_files import channel_metric_units, plant_units
    from .vehicles import RobustnessResult

    units: dict[str, dict[str, str]] = {}
    for i, c in enumerate(nominal.channels):
        _, fin, output, name = c.resolved(f"channels[{i}]", nominal.trim.vehicle)
        units[name] = channel_metric_units(output, fin, plant_units(nominal))

    out = Path(args.out)
    csv_path, png, json_path = (out / n for n in SWEEP_FILES)
    if isinstance(result, RobustnessResult):
        params, metrics = result.draws, result.metrics["frsmc"]
        errors = result.errors["frsmc"]
        ok = np.fromiter((e is None for e in errors), dtype=bool, count=len(errors))
        fig = result.plot_metrics()
        fig = getattr(fig, "figure", fig)
        if isinstance(fig, np.ndarray):
            fig = fig.flat[0].figure
        json_doc = result.to_json() + "\n"
    else:
        params, metrics, errors, ok = result.parameters, result.metrics, result.errors, result.ok
        fig = plot_vehicle_sweep(
            result, title=f"frsmc sweep, {label} (seed {args.seed})", units=units
        )
        summary = vehicle_sweep_summary(metrics, ok)
        json_doc = json_text({"runs": len(result), "failed": result.n_failed, "channels": summary})
    header, rows = _vehicle_table(params, metrics, errors, getattr(result, "mission", {}))

    def write_csv(fh: Any) -> None:
        w = _csv.writer(fh)
        w.writerow(header)
        for row in rows:
            w.writerow([repr(v) if isinstance(v, float) else v for v in row])

    try:
        _write(
            [
                (csv_path, _csv_text(write_csv)),
                (png, figure_bytes(fig, "png", 110)),
                (json_path, json_doc),
            ],
            args,
        )
    except (FrsmcError, OSError) as exc:
        print(f"frsmc sweep: error: {exc}", file=sys.stderr)
        return 2
    if not args.quiet:
        n_failed = int((~ok).sum())
        print(
            f"{len(errors)} {label} runs in {elapsed:.2f} s, {n_failed} failed; wrote "
            f"{csv_path}, {png} and {json_path}"
        )
        for ch, stats in vehicle_sweep_summary(metrics, ok).items():
            ts, os_, fin = stats["settling_time"], stats["overshoot"], stats["max_abs_fin"]
            y = units.get(ch, {}).get("overshoot", "")
            print(
                f"  {ch}: settled in {stats['settled']}/{stats['runs']}; settling time median "
                f"{ts['median']:.4g} s (max {ts['max']:.4g}), overshoot median "
                f"{os_['median']:.3g} {y} (max {os_['max']:.3g}), max |fin| median "
                f"{fin['median']:.3g} rad (max {fin['max']:.3g})"
            )
    return 0


def plot_vehicle_sweep(
    result: BatchResult,
    metrics: Sequence[str] = VEHICLE_SWEEP_METRICS,
    *,
    fig: Any = None,
    title: str | None = None,
    units: Mapping[str, Mapping[str, str]] | None = None,
) -> Any:
    """Each channel's metrics against each varied parameter (rows: channel and metric).

    Parameters
    ----------
    result : frsmc.BatchResult
        A :func:`frsmc.monte_carlo` result of vehicle scenarios.
    metrics : sequence of str
        Metric names (the core's, per channel).
    fig : matplotlib Figure, optional
        Drawn into (a new one when omitted).
    title : str, optional
        Put before the run count in the figure's title.
    units : mapping, optional
        ``units[channel][metric]``, for the axis labels
        (:func:`frsmc.run_files.channel_metric_units`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    from .plot import no_offset

    params = list(result.parameters) or ["run"]
    rows = [(ch, m) for ch in result.metrics for m in metrics]
    if fig is None:
        fig = Figure(figsize=(3.6 * len(params) + 0.6, 2.2 * len(rows) + 0.6), layout="constrained")
    axes = np.atleast_2d(fig.subplots(len(rows), len(params), squeeze=False))
    ok = result.ok
    for c, pname in enumerate(params):
        xs = result.parameters.get(pname, np.arange(len(result), dtype=float))
        for r, (ch, m) in enumerate(rows):
            ax = axes[r, c]
            ax.plot(xs[ok], result.metrics[ch][m][ok], ".", ms=3)
            for xf in xs[~ok]:
                ax.axvline(xf, color="tab:red", lw=0.6, alpha=0.5)
            if r == len(rows) - 1:
                ax.set_xlabel(pname)
            if c == 0:
                unit = (units or {}).get(ch, {}).get(m, "")
                ax.set_ylabel(f"{ch}\n{m}" + (f" ({unit})" if unit else ""), fontsize="small")
            ax.grid(True, alpha=0.3)
            no_offset(ax)
    text = f"{len(result)} runs" + (
        f", {result.n_failed} failed (red lines)" if result.n_failed else ""
    )
    fig.suptitle(f"{title}: {text}" if title else text)
    return fig
