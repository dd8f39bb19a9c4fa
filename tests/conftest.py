"""Shared test set-up: a display-less matplotlib backend and a session cache of paper runs."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import matplotlib

matplotlib.use("Agg")

import frsmc  # noqa: E402
import pytest  # noqa: E402
from frsmc.paper import paper_diving, paper_steering  # noqa: E402

_SCENARIOS = {"steering": paper_steering, "diving": paper_diving}


@pytest.fixture(scope="session")
def paper_run() -> Callable[..., frsmc.SimulationResult]:
    """``paper_run(kind, *, overrides=None, **scenario_args)``: a cached ``frsmc.simulate`` of
    ``paper_steering`` / ``paper_diving`` (each paper-scale run is shared by every test)."""
    cache: dict[Any, frsmc.SimulationResult] = {}

    def run(
        kind: str, *, overrides: dict[str, Any] | None = None, **scenario_args: Any
    ) -> frsmc.SimulationResult:
        ov = overrides or {}
        key = (kind, tuple(sorted(scenario_args.items())), tuple(sorted(ov.items())))
        if key not in cache:
            cache[key] = frsmc.simulate(_SCENARIOS[kind](**scenario_args), **ov)
        return cache[key]

    return run
