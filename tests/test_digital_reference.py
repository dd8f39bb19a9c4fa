"""The shaped references of issue 11: Fossen's (2021, ch. 12) 3rd-order reference model with
velocity and acceleration saturation, and the wrapped heading demand."""

from __future__ import annotations

import math
import warnings

import frsmc
import numpy as np
import pytest
from frsmc import ConfigError, FrsmcWarning, ReferenceModel
from frsmc.paper import paper_steering
from scipy.signal import lsim


def test_a_heading_demand_turns_the_shortest_way() -> None:
    m = ReferenceModel(math.radians(10.0), initial=math.radians(350.0), wrap=True)
    assert math.degrees(m.target - m.initial) == pytest.approx(20.0)
    m = ReferenceModel(math.radians(350.0), initial=math.radians(10.0), wrap=True)
    assert math.degrees(m.target - m.initial) == pytest.approx(-20.0)
    assert ReferenceModel(math.radians(350.0), initial=math.radians(10.0)).target == pytest.approx(
        math.radians(350.0)
    )


def test_unsaturated_model_is_the_linear_filter() -> None:
    m = ReferenceModel(1.0, omega=0.5, zeta=0.8, t_final=40.0, dt=0.01)
    t, y, _, _ = m.trajectory()
    w, z = 0.5, 0.8
    den = [1.0, (2 * z + 1) * w, (2 * z + 1) * w**2, w**3]
    _, want, _ = lsim(([w**3], den), np.ones_like(t), t)
    np.testing.assert_allclose(y, want, atol=1e-6)


def test_saturations_hold_and_the_demand_is_reached() -> None:
    m = ReferenceModel(1.0, omega=1.0, max_rate=0.05, max_accel=0.01, t_final=200.0)
    _, y, v, a = m.trajectory()
    assert np.max(np.abs(v)) <= 0.05 and np.max(np.abs(a)) <= 0.01
    assert np.max(np.abs(v)) > 0.049  # the rate limit binds
    assert y[-1] == pytest.approx(1.0, abs=1e-3)


def test_shaped_step_keeps_the_rudder_within_its_limit_where_a_raw_step_does_not() -> None:
    base = paper_steering(eta=2.0).replace(disturbances=(), t_final=150.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        raw = frsmc.simulate(base.replace(reference=frsmc.StepReference(0.5))).metrics()
    shaped = frsmc.simulate(
        base.replace(
            reference=ReferenceModel(0.5, omega=0.2, max_rate=0.02, max_accel=0.005, t_final=150.0)
        )
    ).metrics()
    assert raw["max_abs_u"] > 10.0  # the "163 rad of rudder"
    assert shaped["max_abs_u"] < math.radians(15.0)
    assert abs(shaped["final_error"]) < 1e-3


@pytest.mark.parametrize("field", ["omega", "zeta", "dt", "max_rate"])
def test_bad_reference_model_values_name_the_field(field: str) -> None:
    with pytest.raises(ConfigError) as info:
        ReferenceModel(1.0, **{field: -1.0})
    assert info.value.field == f"reference.{field}"
