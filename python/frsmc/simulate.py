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

__all__ = ["simulate", "run_warnings"]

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
        clamp, or its output outside the settling band (the ``warning_flags`` metric).
    """
    from .vehicles.scenario import VehicleScenario, simulate_vehicle

    if isinstance(scenario, VehicleScenario):
        # Typed for the single loop, the common case; a vehicle run is a VehicleResult.
        result: Any = simulate_vehicle(scenario, **overrides)
        return result
    s = apply_overrides(scenario, overrides)
    try:
        out = _frsmc.simulate(to_config(s))
    except ConfigError as exc:
        raise in_scenario_terms(exc) from exc
    except DivergenceError as exc:
        # The core names its own path (solver.divergence_bound); say it as the Scenario does.
        raise DivergenceError(user_message(str(exc), "python"), t=exc.t, state=exc.state) from exc
    result = SimulationResult._from_native(out, s)
    problems = run_warnings(out["metrics"])
    if problems:
        warnings.warn(f"run check: {s.name}: " + "; ".join(problems), FrsmcWarning, stacklevel=2)
    return result
