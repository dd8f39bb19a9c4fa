"""Issue 22, item 1: a ``ReferenceModel`` travels to the core as its parameters and the core
integrates it. Its table must be the one Python built before, bit for bit (every golden run
with a shaped reference depends on it): the oracle below is that Python loop, verbatim."""

from __future__ import annotations

import math
from typing import Any

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest
from frsmc import ConfigError, ReferenceModel, _frsmc
from frsmc.paper import paper_steering


def python_table(m: ReferenceModel) -> tuple[Any, Any, Any, Any]:
    """``ReferenceModel._integrate`` as it was in Python (commit f245431), unchanged."""
    w, z, r = float(m.omega), float(m.zeta), m.target
    vmax = np.inf if m.max_rate is None else float(m.max_rate)
    amax = np.inf if m.max_accel is None else float(m.max_accel)
    n = int(np.ceil(m.t_final / m.dt))
    h = float(m.dt)

    c2, c1 = (2 * z + 1) * w**2, (2 * z + 1) * w

    def f(x: float, v: float, a: float) -> tuple[float, float, float]:
        return v, a, w**3 * (r - x) - c2 * v - c1 * a

    out = np.empty((n + 1, 3))
    x, v, a = float(m.initial), 0.0, 0.0
    out[0] = (x, v, a)
    hh, h6 = 0.5 * h, h / 6.0
    for i in range(n):
        k1 = f(x, v, a)
        k2 = f(x + hh * k1[0], v + hh * k1[1], a + hh * k1[2])
        k3 = f(x + hh * k2[0], v + hh * k2[1], a + hh * k2[2])
        k4 = f(x + h * k3[0], v + h * k3[1], a + h * k3[2])
        x, v, a = (
            x + h6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]),
            min(max(v + h6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]), -vmax), vmax),
            min(max(a + h6 * (k1[2] + 2 * k2[2] + 2 * k3[2] + k4[2]), -amax), amax),
        )
        out[i + 1] = (x, v, a)
    t = float(m.time) + h * np.arange(n + 1)
    return t, out[:, 0], out[:, 1], out[:, 2]


def _autopilot_models() -> list[ReferenceModel]:
    s = fv.design_autopilot()
    return [c.reference for c in s.channels]


MODELS = [
    ReferenceModel(1.0, omega=0.5, zeta=0.8, t_final=40.0, dt=0.01),
    ReferenceModel(1.0, omega=1.0, max_rate=0.05, max_accel=0.01, t_final=200.0),
    ReferenceModel(-3.7, initial=2.1, time=12.5, omega=0.31, zeta=1.7, t_final=90.0, dt=0.02),
    ReferenceModel(math.radians(10.0), initial=math.radians(350.0), wrap=True, omega=0.13),
    ReferenceModel(0.5, omega=0.2, max_rate=0.02, max_accel=0.005, t_final=150.0, dt=0.003),
]


@pytest.mark.parametrize("m", MODELS + _autopilot_models(), ids=repr)
def test_the_core_integrates_the_python_table_bit_for_bit(m: ReferenceModel) -> None:
    assert isinstance(m, ReferenceModel)
    want = python_table(m)
    got = m.trajectory()
    for w, g in zip(want, got, strict=True):
        assert g.shape == w.shape
        np.testing.assert_array_equal(g.view(np.uint64), w.view(np.uint64))


def test_a_run_reads_the_model_as_the_table_it_was() -> None:
    # the same run with the model and with the table Python handed the core before
    m = ReferenceModel(0.5, time=3.0, omega=0.2, max_rate=0.02, max_accel=0.005, t_final=60.0)
    t, y, _, _ = python_table(m)
    table = frsmc.TableReference([0.0, *t.tolist()], [float(m.initial), *y.tolist()])
    base = paper_steering(eta=2.0).replace(t_final=60.0)
    a = frsmc.simulate(base.replace(reference=m)).metrics()
    b = frsmc.simulate(base.replace(reference=table)).metrics()
    assert {k: np.float64(v).tobytes() for k, v in a.items()} == {
        k: np.float64(v).tobytes() for k, v in b.items()
    }


def test_the_model_travels_as_its_parameters() -> None:
    cfg = fv.design_autopilot().to_config(trajectory=False)
    for c in cfg["channels"]:
        ref = c["reference"]
        assert ref["type"] == "reference_model" and "t" not in ref and "y" not in ref


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"omega": -1.0}, "reference.omega"),
        ({"dt": 0.0}, "reference.dt"),
        ({"t_final": 1e9}, "reference.dt"),
        ({"max_accel": float("nan")}, "reference.max_accel"),
        ({"value": float("inf")}, "reference.value"),
    ],
)
def test_the_core_names_a_bad_parameter(change: dict[str, float], field: str) -> None:
    cfg = {**MODELS[0].to_config(), **change}
    with pytest.raises(ConfigError) as e:
        _frsmc.reference_model_trajectory(cfg)
    assert e.value.field == field and field in str(e.value)
