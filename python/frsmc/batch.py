"""Many runs at once: :func:`simulate_batch` runs a list of scenarios in the Rust core across
threads (the GIL released), and :func:`monte_carlo` draws the uncertain parameters of a
scenario family (the speed ratio ``eta``, the ``delta a11`` of eq. (2), the current ``Vc`` of
eq. (1)) and runs them, returning the parameters beside the metrics.

Every run is computed by the same sequential code on one thread, so its numbers are
bit-for-bit those of :func:`frsmc.simulate`, whatever the worker count and the chunking.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from . import _frsmc
from .errors import ConfigError
from .result import SimulationResult
from .scenario import Scenario, apply_overrides, in_scenario_terms, to_config

if TYPE_CHECKING:
    import pandas

__all__ = ["BatchResult", "simulate_batch", "monte_carlo"]

_RECORDS = ("metrics", "full")


@dataclass(frozen=True, eq=False)
class BatchResult:
    """The outcome of many runs.

    Attributes
    ----------
    metrics : dict of str to ndarray (runs,)
        Every metric of :meth:`SimulationResult.metrics` (names in the core's order,
        ``frsmc._frsmc.metric_names()``) as an array over runs. **NaN marks a failed run**
        (one that diverged): an ok run never has a NaN metric (``settling_time`` may be
        ``inf``, meaning "not settled by the end"). Use :attr:`ok` to select the ok runs.
    errors : tuple of (Exception or None)
        One entry per run: None for an ok run, else the exception that stopped it (a
        :class:`frsmc.DivergenceError` with the time and the state).
    scenarios : tuple of Scenario
        What was run (overrides applied), one per run.
    results : tuple of (SimulationResult or None), or None
        With ``record="full"``: the full result of each ok run (equal to
        :func:`frsmc.simulate` of the same scenario) and None for a failed run (its exception
        is in :attr:`errors`). With ``record="metrics"``: None, nothing but the metrics is kept.
    parameters : dict of str to ndarray (runs,)
        The drawn parameters of :func:`monte_carlo` (empty for :func:`simulate_batch`).
    """

    metrics: dict[str, np.ndarray]
    errors: tuple[BaseException | None, ...]
    scenarios: tuple[Scenario, ...]
    results: tuple[SimulationResult | None, ...] | None = None
    parameters: dict[str, np.ndarray] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.errors)

    @property
    def ok(self) -> np.ndarray:
        """Boolean mask over runs: True where the run finished."""
        return np.array([e is None for e in self.errors], dtype=bool)

    @property
    def n_failed(self) -> int:
        """Number of failed runs."""
        return sum(e is not None for e in self.errors)

    def to_pandas(self) -> pandas.DataFrame:
        """One row per run: the parameters, the metrics, ``ok`` and ``error`` (the failed
        run's message, missing for an ok run). pandas is imported lazily."""
        import pandas as pd

        cols: dict[str, Any] = {}
        cols.update(self.parameters)
        cols.update(self.metrics)
        cols["ok"] = self.ok
        cols["error"] = [None if e is None else str(e) for e in self.errors]
        return pd.DataFrame(cols, index=pd.RangeIndex(len(self), name="run"))

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Write the table of :meth:`to_pandas` as CSV (no pandas needed): a ``run`` column,
        the parameters, the metrics (``repr`` precision, so the file round-trips exactly;
        empty for a failed run's NaN), ``ok`` and ``error``."""
        import csv

        names = [*self.parameters, *self.metrics]
        columns = [*self.parameters.values(), *self.metrics.values()]
        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(["run", *names, "ok", "error"])
            for i, err in enumerate(self.errors):
                row: list[Any] = [i]
                row += ["" if math.isnan(c[i]) else repr(float(c[i])) for c in columns]
                row += [err is None, "" if err is None else str(err)]
                w.writerow(row)


# ------------------------------------------------------------------------- checking input


def _check_record(record: Any) -> str:
    if record not in _RECORDS:
        raise ConfigError(f"record: expected 'metrics' or 'full', got {record!r}", field="record")
    return str(record)


def _check_count(value: Any, name: str, *, optional: bool) -> int | None:
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ConfigError(f"{name}: expected a whole number >= 1, got {value!r}", field=name)
    return int(value)


def _indexed(i: int, exc: ConfigError) -> ConfigError:
    """``exc`` with the run's index in front of its message and field."""
    sub = f".{exc.field}" if exc.field else ""
    new = type(exc)(f"scenarios[{i}]: {exc}", field=f"scenarios[{i}]{sub}")
    new.__cause__ = exc
    return new


def _configs(runs: Sequence[Scenario], trajectory: bool) -> list[dict[str, Any]]:
    """Core configurations of every run, each checked by the core before anything runs, so that
    a bad value raises (naming the run) instead of being reported as a failed run."""
    configs = []
    for i, s in enumerate(runs):
        try:
            cfg = to_config(s, trajectory=trajectory)
            _frsmc.validate(cfg)
        except ConfigError as exc:
            raise _indexed(i, in_scenario_terms(exc)) from exc
        configs.append(cfg)
    return configs


def _progress_bar(total: int, enabled: bool) -> Any:
    """A tqdm bar, or None when disabled or tqdm is not installed (an optional dependency)."""
    if not enabled:
        return None
    try:
        from tqdm.auto import tqdm  # type: ignore[import-untyped]
    except ImportError:
        return None
    return tqdm(total=total, unit="run", desc="frsmc", leave=False)


def _chunk(n: int, workers: int | None, bar: bool, chunk_size: int | None) -> int:
    if chunk_size is not None:
        return chunk_size
    if not bar:
        return max(n, 1)
    w = workers or os.cpu_count() or 1
    # Small enough for the bar to move about once per 1% of the runs, large enough to keep
    # every worker busy between updates.
    return max(4 * w, math.ceil(n / 100))


# ------------------------------------------------------------------------- simulate_batch


def simulate_batch(
    scenarios: Iterable[Scenario],
    *,
    workers: int | None = None,
    progress: bool = False,
    record: str = "metrics",
    chunk_size: int | None = None,
    **overrides: Any,
) -> BatchResult:
    """Run many scenarios in the Rust core, in parallel, with the GIL released.

    Parameters
    ----------
    scenarios : iterable of Scenario
        The runs.
    workers : int, optional
        Threads (default: one per core).
    progress : bool
        Show a tqdm progress bar (if tqdm is installed; otherwise nothing is shown). The runs
        are then handed to the core in chunks, the bar moving between chunks.
    record : {"metrics", "full"}
        ``"metrics"`` keeps only the metrics of each run (the core records no trajectory, so
        memory is O(runs), not O(steps)); ``"full"`` also returns every run's
        :class:`SimulationResult` in :attr:`BatchResult.results`, all held in memory at once
        (``(n + 8) * 8`` bytes per recorded step per run; decimate with ``record_every=``).
    chunk_size : int, optional
        Runs per call into the core (default: all at once, or about 1% of them with a
        progress bar). The numbers do not depend on it. Ctrl-C is honoured between chunks.
    **overrides
        :class:`Scenario` fields applied to every run (``t_final``, ``dt``, ...).

    Returns
    -------
    BatchResult
        Failed runs (divergence) do not stop the others; they have NaN metrics and their
        exception in :attr:`BatchResult.errors`.

    Raises
    ------
    ConfigError
        A bad argument, or a scenario the core refuses (raised before anything runs; the
        message starts with ``scenarios[i]``).
    """
    full = _check_record(record) == "full"
    workers = _check_count(workers, "workers", optional=True)
    chunk_size = _check_count(chunk_size, "chunk_size", optional=True)
    if isinstance(scenarios, Scenario):
        raise ConfigError(
            "scenarios: expected an iterable of frsmc.Scenario, got one Scenario "
            "(use frsmc.simulate, or pass [scenario])",
            field="scenarios",
        )
    runs: list[Scenario] = []
    for i, s in enumerate(scenarios):
        try:
            runs.append(apply_overrides(s, overrides))
        except ConfigError as exc:
            raise _indexed(i, exc) from exc
    configs = _configs(runs, trajectory=full)

    n = len(configs)
    names = list(_frsmc.metric_names())
    values = np.full((len(names), n), np.nan)
    errors: list[BaseException | None] = [None] * n
    results: list[SimulationResult | None] | None = [None] * n if full else None
    bar = _progress_bar(n, progress)
    step = _chunk(n, workers, bar is not None, chunk_size)
    try:
        for start in range(0, n, step):
            outs = _frsmc.simulate_batch(configs[start : start + step], workers)
            for j, out in enumerate(outs, start):
                if isinstance(out, BaseException):
                    if isinstance(out, ConfigError):  # validated above; should not happen
                        raise _indexed(j, out)
                    errors[j] = out
                    continue
                m = out["metrics"]
                for r, name in enumerate(names):
                    values[r, j] = m[name]
                if results is not None:
                    results[j] = SimulationResult._from_native(out, runs[j])
            if bar is not None:
                bar.update(len(outs))
    finally:
        if bar is not None:
            bar.close()
    metrics = {name: values[r] for r, name in enumerate(names)}
    for a in metrics.values():
        a.setflags(write=False)
    return BatchResult(
        metrics=metrics,
        errors=tuple(errors),
        scenarios=tuple(runs),
        results=None if results is None else tuple(results),
    )


# ------------------------------------------------------------------------- monte_carlo


def _range(value: Any, name: str) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ConfigError(
            f"{name}: expected a range (lo, hi) of two numbers, got {value!r}", field=name
        ) from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi):
        raise ConfigError(f"{name}: expected finite lo <= hi, got ({lo!r}, {hi!r})", field=name)
    return lo, hi


def _keywords(factory: Callable[..., Any]) -> set[str] | None:
    """Named keyword parameters of ``factory`` (None when it cannot be inspected)."""
    try:
        sig = inspect.signature(factory)
    except (TypeError, ValueError):
        return None
    kinds = (inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
    return {p.name for p in sig.parameters.values() if p.kind in kinds}


def _same(a: Any, b: Any) -> bool:
    """Value equality of scenario fields (plants, signals and tuners by their configuration,
    arrays by value, dataclasses field by field)."""
    if a is b:
        return True
    if type(a) is not type(b):
        return False
    if hasattr(a, "to_config"):
        try:
            return bool(a.to_config() == b.to_config())
        except Exception:  # noqa: BLE001 - an object that cannot say is "different"
            return False
    if isinstance(a, np.ndarray):
        return a.shape == b.shape and bool(np.array_equal(a, b))
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, Mapping):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if dataclasses.is_dataclass(a):
        return all(_same(getattr(a, f.name), getattr(b, f.name)) for f in dataclasses.fields(a))
    try:
        return bool(a == b)
    except Exception:  # noqa: BLE001
        return False


def _call(factory: Callable[..., Any], kwargs: dict[str, float], what: str) -> Scenario:
    try:
        s = factory(**kwargs)
    except ConfigError as exc:
        raise type(exc)(f"{what} {kwargs}: {exc}", field=exc.field) from exc
    if not isinstance(s, Scenario):
        raise ConfigError(
            f"factory: expected a callable returning a frsmc.Scenario, got "
            f"{type(s).__name__} from {what} {kwargs}",
            field="factory",
        )
    return s


def monte_carlo(
    base: Scenario | Callable[..., Scenario],
    *,
    n: int,
    seed: int | None,
    eta: tuple[float, float] | None = None,
    da11: tuple[float, float] | None = None,
    current: tuple[float, float] | None = None,
    ranges: Mapping[str, tuple[float, float]] | None = None,
    factory: Callable[..., Scenario] | None = None,
    workers: int | None = None,
    progress: bool = False,
    record: str = "metrics",
    chunk_size: int | None = None,
    **overrides: Any,
) -> BatchResult:
    """Draw uncertain parameters uniformly, run every draw, and return them beside the metrics.

    A scenario family is a *factory*: a callable whose keyword arguments are the parameters,
    returning a :class:`Scenario`, such as :func:`frsmc.scenarios.paper_steering` (``eta`` in
    the true plant A of eq. (1) and in the current vector, ``current`` = ``Vc``) or
    :func:`frsmc.scenarios.paper_diving` (``eta`` and ``da11`` of eq. (2)). Each range is handed
    to the factory's keyword of the same name, so ``current=`` with ``paper_diving`` is refused.

    Parameters
    ----------
    base : callable or Scenario
        The factory itself, e.g. ``monte_carlo(frsmc.scenarios.paper_steering, n=1000,
        seed=1, eta=(1, 3), current=(0, 1))``; fix other factory arguments with
        :func:`functools.partial`. Or a :class:`Scenario` together with ``factory=``: each run
        is then built by the factory, and every field that the varied parameters do not touch
        is taken from ``base`` (so a changed tuner, boundary layer, step or length of ``base``
        is kept). The touched fields are found by building the factory at two different
        values of every parameter and comparing the fields by value; for ``paper_steering``
        varying ``eta`` they are ``plant``, ``disturbances``, ``name`` and ``sources``.
    n : int
        Number of runs.
    seed : int or None
        Seed of :func:`numpy.random.default_rng` (None: fresh entropy, not reproducible).
    eta, da11, current : (lo, hi), optional
        Uniform ranges of those factory keywords.
    ranges : mapping of str to (lo, hi), optional
        Ranges of any other factory keywords.
    factory : callable, optional
        The factory, when ``base`` is a Scenario.
    workers, progress, record, chunk_size
        As :func:`simulate_batch`.
    **overrides
        :class:`Scenario` fields applied to every run after it is built (``t_final=100.0``).

    Returns
    -------
    BatchResult
        With :attr:`BatchResult.parameters` holding the drawn value of each parameter per run.

    Notes
    -----
    The parameters are drawn in the order ``eta``, ``da11``, ``current``, then ``ranges`` in
    its order, each as one ``rng.uniform(lo, hi, n)`` vector: the same seed gives the same
    draws, and adding a parameter does not change the draws of those before it.

    Raises
    ------
    ConfigError
        A bad range (naming it), a parameter the factory does not take, a bad ``n`` or
        ``seed``, or a scenario the core refuses.
    """
    template: Scenario | None = None
    if isinstance(base, Scenario):
        if factory is None:
            raise ConfigError(
                "factory: a Scenario base needs factory=, the callable that builds a scenario "
                "from the varied parameters (e.g. frsmc.scenarios.paper_steering)",
                field="factory",
            )
        template = base
    elif callable(base):
        if factory is not None:
            raise ConfigError(
                "factory: give the factory either as base or as factory=, not both",
                field="factory",
            )
        factory = base
    else:
        raise ConfigError(
            f"base: expected a scenario factory or a frsmc.Scenario, got {type(base).__name__}",
            field="base",
        )
    if not callable(factory):
        raise ConfigError(
            f"factory: expected a callable, got {type(factory).__name__}", field="factory"
        )
    n_runs = _check_count(n, "n", optional=False)
    assert n_runs is not None
    if seed is not None and (
        isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0
    ):
        raise ConfigError(f"seed: expected a whole number >= 0 or None, got {seed!r}", field="seed")

    spec: dict[str, tuple[float, float]] = {}
    for name, value in (("eta", eta), ("da11", da11), ("current", current)):
        if value is not None:
            spec[name] = _range(value, name)
    for name, value in (ranges or {}).items():
        if name in spec:
            raise ConfigError(
                f"ranges: {name!r} is also given as a keyword", field=f"ranges.{name}"
            )
        spec[str(name)] = _range(value, f"ranges.{name}")
    accepted = _keywords(factory)
    label = getattr(factory, "__name__", type(factory).__name__)
    if accepted is not None:
        for name in spec:
            if name not in accepted:
                raise ConfigError(
                    f"{name}: the factory {label} has no parameter {name!r}; "
                    f"it takes {sorted(accepted)}",
                    field=name,
                )

    rng = np.random.default_rng(seed)
    params = {name: rng.uniform(lo, hi, n_runs) for name, (lo, hi) in spec.items()}
    for a in params.values():
        a.setflags(write=False)

    keep: dict[str, Any] = {}
    if template is not None and spec:
        probe_a = _call(factory, {k: lo for k, (lo, _) in spec.items()}, label)
        probe_b = _call(
            factory, {k: (hi if hi != lo else lo + 1.0) for k, (lo, hi) in spec.items()}, label
        )
        for f in dataclasses.fields(Scenario):
            if _same(getattr(probe_a, f.name), getattr(probe_b, f.name)):
                keep[f.name] = getattr(template, f.name)
    elif template is not None:
        keep = {f.name: getattr(template, f.name) for f in dataclasses.fields(Scenario)}

    scenarios = []
    for i in range(n_runs):
        s = _call(factory, {k: float(v[i]) for k, v in params.items()}, label)
        scenarios.append(s.replace(**keep) if keep else s)
    result = simulate_batch(
        scenarios,
        workers=workers,
        progress=progress,
        record=record,
        chunk_size=chunk_size,
        **overrides,
    )
    return dataclasses.replace(result, parameters=params)
