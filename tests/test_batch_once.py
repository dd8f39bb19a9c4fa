"""Issue 22, item 1: a batch converts and checks each scenario once (it used to build every
run's configuration twice, once for the pre-run check and once in its chunk, and the core
read it twice). In this process the core reads each configuration once, into a PreparedRun
that its chunk runs; the chunk reads nothing again."""

from __future__ import annotations

from collections import Counter
from typing import Any

import frsmc
import frsmc.vehicles as fv
import pytest
from frsmc import _frsmc
from frsmc.paper import paper_steering


@pytest.fixture
def counts(monkeypatch: pytest.MonkeyPatch) -> Counter[str]:
    seen: Counter[str] = Counter()

    def counting(name: str, fn: Any) -> Any:
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            if name == "checks":
                seen["check"] += len(args[0])
            elif name == "native batch":
                # every entry already read by the core: nothing is parsed again
                assert all(isinstance(c, _frsmc.PreparedRun) for c in args[0])
                seen[name] += len(args[0])
            else:
                seen[name] += 1
            return fn(*args, **kwargs)

        return wrapper

    monkeypatch.setattr(_frsmc, "validate", counting("check", _frsmc.validate))
    monkeypatch.setattr(_frsmc, "prepare", counting("check", _frsmc.prepare))
    monkeypatch.setattr(_frsmc, "prepare_batch", counting("checks", _frsmc.prepare_batch))
    monkeypatch.setattr(_frsmc, "simulate_batch", counting("native batch", _frsmc.simulate_batch))
    monkeypatch.setattr(
        _frsmc, "simulate_batch_metrics", counting("native batch", _frsmc.simulate_batch_metrics)
    )
    monkeypatch.setattr(
        fv.VehicleScenario, "to_config", counting("config", fv.VehicleScenario.to_config)
    )
    monkeypatch.setattr(frsmc.Scenario, "to_config", counting("config", frsmc.Scenario.to_config))
    return seen


@pytest.mark.parametrize("chunk_size", [None, 2])
def test_each_vehicle_scenario_is_converted_and_checked_once(
    counts: Counter[str], chunk_size: int | None
) -> None:
    base = fv.design_autopilot().replace(t_final=2.0)
    runs = [base.replace(vehicle=fv.Remus100(current_speed=0.1 * i)) for i in range(5)]
    out = frsmc.simulate_batch(runs, workers=2, chunk_size=chunk_size)
    assert out.ok.all()
    assert counts == {"config": 5, "check": 5, "native batch": 5}


def test_each_linear_scenario_is_converted_and_checked_once(counts: Counter[str]) -> None:
    runs = [paper_steering(eta=1.0 + 0.5 * i).replace(t_final=1.0) for i in range(4)]
    out = frsmc.simulate_batch(runs, workers=1, chunk_size=3)
    assert out.ok.all()
    assert counts == {"config": 4, "check": 4, "native batch": 4}


def test_a_bad_run_past_the_first_slice_of_checks_is_named(counts: Counter[str]) -> None:
    # The core checks the runs in slices (frsmc.batch._PREPARE_SLICE) on the batch's threads:
    # a bad run in a later slice is still named by its index, and nothing runs.
    runs = [paper_steering().replace(t_final=1.0) for _ in range(40)]
    runs[35] = runs[35].replace(dt=-1e-3)
    with pytest.raises(frsmc.ConfigError) as info:
        frsmc.simulate_batch(runs, workers=2)
    assert info.value.field is not None and info.value.field.startswith("scenarios[35]")
    assert counts["native batch"] == 0
    assert counts["check"] == 40  # each once: the bad one's slice is checked whole
