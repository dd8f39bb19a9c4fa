"""``frsmc.System``: one closed loop to run, a plant, its channels and the run's settings.

Every scenario is a :class:`System`: the paper's single loop on an LTI plant
(:class:`frsmc.Scenario`, the one-channel case with its flat keywords) and channels flying a
vehicle from a trim or a multi-input :class:`frsmc.LtiPlant`
(:class:`frsmc.vehicles.VehicleScenario`). Every run's result is one class,
:class:`frsmc.SimulationResult`. :func:`frsmc.simulate`,
:func:`frsmc.simulate_batch`, :func:`frsmc.monte_carlo`, ``frsmc run`` and ``frsmc sweep``
and the scenario files reach a scenario through the methods below only, so that the data
flow is one path whatever the plant::

    system.with_overrides(...) -> system.to_config() -> core run -> system.result_of(out)

and a core error is named in the caller's words by one table (:func:`frsmc.schema.user_error`).
A new kind of plant is a new subclass; nothing downstream tests which kind it has.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ConfigError, DivergenceError
from .schema import user_message

__all__ = ["System", "as_system", "channel_metrics", "user_divergence"]


class System:
    """The interface of every closed loop frsmc runs (see the module's docstring).

    Attributes
    ----------
    name : str
        Label for plots and reports.
    """

    __slots__ = ()

    name: str

    def __init__(self) -> None:
        raise TypeError(
            "frsmc.System is the interface of every scenario: make a frsmc.Scenario (the "
            "single loop) or a frsmc.vehicles.VehicleScenario"
        )

    @property
    def channel_names(self) -> tuple[str, ...]:
        """The channels' names, in order (the single loop's is its output's name)."""
        raise NotImplementedError

    @property
    def run_files(self) -> tuple[str, ...]:
        """The files ``frsmc run`` writes for it (``{fmt}`` the figures' format)."""
        raise NotImplementedError

    @property
    def metric_channels(self) -> tuple[str, ...]:
        """How a batch keys the metrics of this loop's channels: ``("",)`` for a single loop
        whose metrics a :class:`frsmc.BatchResult` keeps flat, else the channels' names."""
        return self.channel_names

    @classmethod
    def field_names(cls) -> set[str]:
        """Every field a scenario of any kind has (what a batch may override before it knows
        the kind a factory returns)."""
        out: set[str] = set()
        todo = list(cls.__subclasses__())
        while todo:
            sub = todo.pop()
            out |= set(getattr(sub, "__dataclass_fields__", ()))
            todo += sub.__subclasses__()
        return out

    def with_overrides(self, overrides: Mapping[str, Any]) -> System:
        """A copy with keyword overrides (``dt=``, ``t_final=``...), an unknown keyword refused.

        Parameters
        ----------
        overrides : mapping
            Fields of the scenario.

        Returns
        -------
        System
        """
        raise NotImplementedError

    def to_config(self, *, trajectory: bool = True) -> dict[str, Any]:
        """The core's configuration (validated by the core when it runs).

        Parameters
        ----------
        trajectory : bool
            Record the time series (False keeps only the metrics).

        Returns
        -------
        dict
        """
        raise NotImplementedError

    def result_of(self, out: dict[str, Any]) -> Any:
        """The result of the core's output of this system's run.

        Parameters
        ----------
        out : dict
            What ``frsmc._frsmc.simulate`` returned for :meth:`to_config`.

        Returns
        -------
        SimulationResult
        """
        raise NotImplementedError

    def design_text(self) -> str:
        """The ``design.txt`` of ``frsmc run`` and what ``frsmc design`` prints."""
        raise NotImplementedError

    def write_run(self, result: Any, out: Any, **options: Any) -> list[Any]:
        """Writes a run of this system: its own files (``frsmc.run_files.write_run``).

        Parameters
        ----------
        result : SimulationResult or frsmc.vehicles.VehicleResult
            The run.
        out : str or Path
            The folder.
        **options
            ``fmt``, ``dpi``, ``force``, ``csv_every``.

        Returns
        -------
        list of Path
        """
        raise NotImplementedError

    def to_toml(self) -> str:
        """The system as the text of a scenario file (``frsmc.scenario_file.dumps_scenario``)."""
        raise NotImplementedError

    def export_controller(self, path: str | os.PathLike[str], *, force: bool = False) -> Path:
        """Writes the controller file (docs/deploy.md) and returns its path; a system without
        one (the single loop) refuses.

        Raises
        ------
        ConfigError
            ``scenario``: this system has no controller file.
        """
        raise ConfigError(
            "scenario: the controller file is written for a vehicle scenario ([vehicle]); "
            "this file is a single-loop scenario",
            field="scenario",
        )


def as_system(value: Any, field: str, *, returned: bool = False) -> System:
    """``value`` if it is a :class:`System` (any kind), else a :class:`frsmc.ConfigError`.

    Parameters
    ----------
    value : object
        What the caller gave as a scenario.
    field : str
        How to name it (``scenario``, ``scenarios[3]``, ``factory``).
    returned : bool
        ``value`` is what the factory ``field`` returned.

    Returns
    -------
    System
    """
    if isinstance(value, System):
        return value
    what = "a callable returning a frsmc.Scenario or a frsmc.vehicles.VehicleScenario"
    if not returned:
        what = "a frsmc.Scenario"
    raise ConfigError(f"{field}: expected {what}, got {type(value).__name__}", field=field)


def channel_metrics(out: Mapping[str, Any], count: int) -> list[dict[str, float]]:
    """Each channel's metrics in the core's output of a run of ``count`` channels.

    Parameters
    ----------
    out : mapping
        The core's output.
    count : int
        Channels of the run.

    Returns
    -------
    list of dict
    """
    from .metrics import RunMetrics

    if count == 1:
        return [RunMetrics(out["metrics"])]
    return [RunMetrics(m) for m in out["channel_metrics"]]


def user_divergence(exc: DivergenceError, config: Mapping[str, Any]) -> DivergenceError:
    """The core's divergence in the caller's terms: the core paths of its message in the
    scenario's words, and its state in the caller's coordinates (a plant about a trim reports
    deviations; the caller gave absolute states).

    Parameters
    ----------
    exc : DivergenceError
        As the core raised it.
    config : mapping
        The run's core configuration.

    Returns
    -------
    DivergenceError
    """
    state = list(exc.state)
    offset = config.get("plant", {}).get("trim", {}).get("state")
    if offset is not None and len(state) == len(offset):
        state = (np.asarray(state) + np.asarray(offset, dtype=float)).tolist()
    new = DivergenceError(user_message(str(exc), "python"), t=exc.t, state=state)
    new.__cause__ = exc
    return new
