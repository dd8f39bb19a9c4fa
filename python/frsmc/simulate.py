"""``simulate``: scenario -> core configuration -> core run -> result."""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from typing import Any

from . import _frsmc
from .errors import ConfigError, DivergenceError, FrsmcWarning
from .result import SimulationResult
from .scenario import Scenario, apply_overrides, in_scenario_terms, to_config
from .schema import user_message

__all__ = ["simulate", "run_warnings", "run_check_messages"]

# The bits of the core's ``warning_flags`` metric, with what each says.
_WARNINGS = (
    (1, "the actuator was at its limit for {sat:.3g} s, more than half the run"),
    (2, "the fuzzy switching gain ended pinned at its upper clamp k_max"),
    (4, "the output is still outside the settling band at the end of the run"),
)


def run_warnings(metrics: Mapping[str, float]) -> list[str]:
    """What a run's ``warning_flags`` metric says, one sentence per problem.

    Parameters
    ----------
    metrics : mapping of str to float
        A run's metrics (``SimulationResult.metrics()``).

    Returns
    -------
    list of str
        Empty for a run with no warning.
    """
    flags = int(metrics.get("warning_flags", 0.0))
    sat = metrics.get("saturation_time", 0.0)
    return [text.format(sat=sat) for bit, text in _WARNINGS if flags & bit]


def run_check_messages(result: Any) -> list[str]:
    """The run checks of a finished run, one line per loop that failed one: what
    :func:`simulate` warns of, and what ``frsmc run`` prints.

    Parameters
    ----------
    result : SimulationResult or frsmc.vehicles.VehicleResult
        The run; a vehicle run is checked channel by channel (each channel's own
        ``warning_flags``, its fin pinned or chattering: ``frsmc.vehicles.run_checks``).

    Returns
    -------
    list of str
        Each ``"run check: NAME: problem; problem"``; empty when every check passed.
    """
    from .vehicles.run_checks import channel_problems
    from .vehicles.scenario import VehicleResult

    name = result.scenario.name
    if isinstance(result, VehicleResult):
        t_final = float(result.t[-1])
        loops = [
            (f"{name}, channel {c}", channel_problems(ch.metrics, t_final))
            for c, ch in result.channels.items()
        ]
    else:
        loops = [(name, run_warnings(result.metrics()))]
    return [f"run check: {label}: " + "; ".join(problems) for label, problems in loops if problems]


def simulate(scenario: Scenario, **overrides: Any) -> SimulationResult:
    """Run one closed-loop simulation in the Rust core (the GIL is released while it runs).

    Parameters
    ----------
    scenario : Scenario or frsmc.vehicles.VehicleScenario
        What to run, e.g. ``frsmc.paper.paper_steering(eta=3)``; a vehicle scenario (FRSMC
        channels on the 6-DOF model) is run by :func:`frsmc.vehicles.simulate_vehicle`.
    **overrides
        Any :class:`Scenario` field, e.g. ``dt``, ``t_final``, ``gain`` (a number is a fixed
        switching gain, which turns the tuner off; ``gain=0.0`` leaves the nominal law alone),
        ``switching``, ``record_every``; and the old keywords ``tuner``, ``k0``, ``k_min``,
        ``k_max``, ``boundary_layer``.

    Returns
    -------
    SimulationResult
        Or a :class:`frsmc.vehicles.VehicleResult` for a vehicle scenario.

    Raises
    ------
    ConfigError
        A bad value or an unknown keyword (the message names it as the scenario does:
        ``dt``, ``gain.k_max``, ``Plant.A[1][2]``).
    DivergenceError
        The closed loop diverged (with the time and the state).

    Warns
    -----
    FrsmcWarning
        The run ended with its actuator limited for most of the run, its fuzzy gain at its
        clamp, or its output outside the settling band (the ``warning_flags`` metric); for a
        vehicle run, one warning per channel that failed a check, among them a fin at its stop
        for more than 10 % of the run or chattering after settling
        (``frsmc.vehicles.run_checks``). The message starts with
        ``run check:`` (``frsmc.simulate.run_check_messages``), so a filter can single these out.
    """
    from .vehicles.scenario import VehicleScenario, simulate_vehicle

    if isinstance(scenario, VehicleScenario):
        # Typed for the single loop, the common case; a vehicle run is a VehicleResult.
        result: Any = simulate_vehicle(scenario, **overrides)
    else:
        result = _simulate_linear(scenario, overrides)
    for message in run_check_messages(result):
        warnings.warn(message, FrsmcWarning, stacklevel=2)
    return result


def _simulate_linear(scenario: Scenario, overrides: dict[str, Any]) -> SimulationResult:
    s = apply_overrides(scenario, overrides)
    try:
        out = _frsmc.simulate(to_config(s))
    except ConfigError as exc:
        raise in_scenario_terms(exc) from exc
    except DivergenceError as exc:
        # The core names its own path (solver.divergence_bound); say it as the Scenario does.
        raise DivergenceError(user_message(str(exc), "python"), t=exc.t, state=exc.state) from exc
    return SimulationResult._from_native(out, s)
