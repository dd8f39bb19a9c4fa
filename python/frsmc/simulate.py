"""``simulate``: scenario -> core configuration -> core run -> result."""

from __future__ import annotations

from typing import Any

from . import _frsmc
from .errors import ConfigError
from .result import SimulationResult
from .scenario import Scenario, apply_overrides, in_scenario_terms, to_config

__all__ = ["simulate"]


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
    return SimulationResult._from_native(out, s)
