"""The native module's own contract (issue 9 step 3, issue 15): the core's signal names, the
general multi-channel form through the binding, deep nesting refused before deserialisation,
and records the machine cannot hold reported as a ``ConfigError``."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from frsmc import _frsmc
from frsmc.errors import ConfigError
from frsmc.paper import paper_diving, paper_steering
from frsmc.scenario import to_config


def _short(cfg: dict) -> dict:
    cfg = copy.deepcopy(cfg)
    cfg["solver"]["t_final"] = 5.0
    return cfg


def test_signal_names_are_the_result_keys() -> None:
    out = _frsmc.simulate(_short(to_config(paper_steering())))
    names = _frsmc.signal_names()
    assert names[:2] == ["t", "x"]
    assert names[2:] == _frsmc.channel_signal_names()
    assert set(names) | {"metrics", "steps"} == set(out)


def _channel(cfg: dict, inp: int, states: list[int]) -> dict:
    p = cfg["plant"]
    nominal = {"a": p.get("a_nominal") or p["a"], "b": p["b"], "c": p["c"]}
    keys = ("surface", "law", "reference")
    return {"input": inp, "states": states, "nominal": nominal, **{k: cfg[k] for k in keys}}


def test_the_general_form_runs_two_channels_as_two_single_loops() -> None:
    s = _short(to_config(paper_steering(eta=2.0)))
    d = _short(to_config(paper_diving(eta=2.0)))
    s["disturbances"], d["disturbances"] = [], []
    a = np.zeros((6, 6))
    b = np.zeros((6, 2))
    a[:3, :3], a[3:, 3:] = s["plant"]["a"], d["plant"]["a"]
    b[:3, 0], b[3:, 1] = s["plant"]["b"], d["plant"]["b"]
    general = {
        "plant": {"type": "lti", "a": a.tolist(), "b": b.tolist()},
        "channels": [_channel(s, 0, [0, 1, 2]), _channel(d, 1, [3, 4, 5])],
        "solver": s["solver"],
    }
    assert _frsmc.validate(general)["n"] == 6
    out = _frsmc.simulate(general)
    assert out["u"].shape == (2, out["t"].size)
    assert out["x"].shape == (6, out["t"].size)
    for j, single in enumerate([s, d]):
        alone = _frsmc.simulate(single)
        assert out["channel_metrics"][j] == alone["metrics"]
        np.testing.assert_array_equal(out["sigma"][j], alone["sigma"])
    bad = copy.deepcopy(general)
    bad["channels"][1]["input"] = 0
    with pytest.raises(ConfigError) as e:
        _frsmc.validate(bad)
    assert e.value.field == "channels[1].input"


def _nested(depth: int) -> list:
    v: list = []
    for _ in range(depth):
        v = [v]
    return v


@pytest.mark.parametrize("call", ["validate", "simulate", "simulate_batch"])
def test_a_config_nested_20000_deep_is_refused_before_it_is_read(call: str) -> None:
    cfg = to_config(paper_steering())
    cfg["reference"] = {"type": "table", "t": _nested(20_000), "y": [0.0]}
    with pytest.raises(ConfigError, match="nested more than"):
        if call == "simulate_batch":
            _frsmc.simulate_batch([cfg])
        else:
            getattr(_frsmc, call)(cfg)


def test_records_the_machine_cannot_hold_are_a_config_error() -> None:
    cfg = to_config(paper_steering())
    cfg["solver"].update(dt=1e-9, t_final=1e5)  # 1e14 steps
    cfg["record"]["max_bytes"] = 2**64 - 1
    with pytest.raises(ConfigError, match="could not reserve") as e:
        _frsmc.simulate(cfg)
    assert e.value.field == "record"
