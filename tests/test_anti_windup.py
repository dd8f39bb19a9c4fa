"""Anti-windup of the integral surface (issue 11): the README's 4th-order AUV example and the
paper's steering design under fin saturation, the run checks (``FrsmcWarning``), and a
property test: random stable plants and designs, saturated, with step demands up to 10 times
what the limit holds statically, never diverge with anti-windup on."""

from __future__ import annotations

import warnings

import frsmc
import numpy as np
import pytest
from frsmc import ConfigError, FrsmcWarning
from frsmc.paper import paper_steering
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

# The README tour's own-vehicle example (a yaw loop with a rudder servo).
A = np.array(
    [
        [-0.78191, -0.61043, 0.0, 0.28206],
        [-4.50289, -1.23627, 0.0, -1.59581],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, -4.0],
    ]
)
B, C = np.array([0.0, 0.0, 0.0, 4.0]), np.array([0.0, 0.0, 1.0, 0.0])


def readme_step(**overrides: object) -> frsmc.Scenario:
    design = frsmc.root_locus_design(A, B, C, zeta=0.9, wn=2.0)
    scenario = frsmc.Scenario(
        plant=frsmc.Plant(A, B, C),
        design=design,
        reference=frsmc.StepReference(0.5),
        t_final=60.0,
        max_abs_u=0.4,
        name="readme step",
    )
    return scenario.replace(**overrides)


def quiet_metrics(scenario: frsmc.Scenario, **overrides: object) -> dict[str, float]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        return frsmc.simulate(scenario, **overrides).metrics()


def test_readme_example_winds_up_and_diverges_without_anti_windup() -> None:
    with pytest.raises(frsmc.DivergenceError):
        quiet_metrics(readme_step(anti_windup="none"))


@pytest.mark.parametrize("method", [None, "conditional", "back_calculation"])
def test_readme_example_tracks_a_saturated_step_with_at_most_5_percent_overshoot(
    method: str | None,
) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error", FrsmcWarning)  # and no run check fires
        m = frsmc.simulate(readme_step(anti_windup=method)).metrics()
    assert m["saturation_time"] > 0.5  # the limit binds
    assert m["overshoot"] <= 0.05 * 0.5
    assert np.isfinite(m["settling_time"]) and abs(m["final_error"]) < 1e-6
    assert m["warning_flags"] == 0.0


def saturated_paper_step(**overrides: object) -> frsmc.Scenario:
    settings = {
        "reference": frsmc.StepReference(1.0),
        "disturbances": (),
        "max_abs_u": np.radians(15.0),
        "t_final": 120.0,
    }
    return paper_steering(eta=2.0).replace(**{**settings, **overrides})


def test_paper_steering_1_rad_step_at_15_deg_settles_without_overshoot() -> None:
    m = quiet_metrics(saturated_paper_step())
    assert m["overshoot"] <= 0.05 and np.isfinite(m["settling_time"]), m
    bad = quiet_metrics(saturated_paper_step(anti_windup="none"))
    assert bad["overshoot"] > 0.1 and not np.isfinite(bad["settling_time"]), bad


def test_a_wound_up_run_warns_and_says_why() -> None:
    with pytest.warns(FrsmcWarning, match="run check: .*settling band") as record:
        r = frsmc.simulate(saturated_paper_step(anti_windup="none"))
    assert "pinned at its upper clamp" in str(record[0].message)
    assert r.metrics()["warning_flags"] == 6.0
    assert frsmc.simulate.__module__ == "frsmc.simulate"


def test_a_rudder_held_against_its_stop_warns() -> None:
    # The case: a 30-deg step with a 0.4 rad rudder that cannot hold it.
    s = saturated_paper_step(reference=frsmc.StepReference(np.radians(30.0)), max_abs_u=0.01)
    with pytest.warns(FrsmcWarning, match="at its limit for"):
        frsmc.simulate(s, t_final=60.0)


@pytest.mark.parametrize(
    ("field", "value"),
    [("anti_windup", "clamp"), ("discretization", "zoh"), ("tracking_time", 0.0)],
)
def test_bad_anti_windup_settings_are_config_errors_naming_the_field(
    field: str, value: object
) -> None:
    with pytest.raises(ConfigError) as info:
        quiet_metrics(saturated_paper_step(**{"anti_windup": "back_calculation", field: value}))
    assert info.value.field == field and str(info.value).startswith(field + ":")
    assert (value if isinstance(value, str) else "got 0") in str(info.value)


@st.composite
def saturated_loops(draw: st.DrawFn) -> tuple[frsmc.Scenario, float]:
    n = draw(st.integers(2, 3))
    poles = draw(st.lists(st.floats(0.2, 3.0), min_size=n, max_size=n))
    coeffs = np.poly(-np.asarray(poles))  # a stable plant in companion form
    a = np.zeros((n, n))
    a[:-1, 1:] = np.eye(n - 1)
    a[-1, :] = -coeffs[1:][::-1]
    b = np.zeros(n)
    b[-1] = draw(st.floats(0.5, 3.0))
    c = np.zeros(n)
    c[0] = 1.0
    sliding = draw(st.lists(st.floats(0.3, 3.0), min_size=n, max_size=n, unique=True))
    design = frsmc.place_surface(a, b, c, poles=[-p for p in sliding])
    limit = draw(st.floats(0.05, 2.0))
    hold = abs(float(-c @ np.linalg.solve(a, b))) * limit  # the output the limit holds
    demand = draw(st.floats(0.1, 10.0)) * hold * draw(st.sampled_from([-1.0, 1.0]))
    method = draw(st.sampled_from(["conditional", "back_calculation"]))
    scenario = frsmc.Scenario(
        plant=frsmc.Plant(a, b, c),
        design=design,
        reference=frsmc.StepReference(demand),
        max_abs_u=limit,
        anti_windup=method,
        t_final=40.0,
        dt=2e-3,
        sample_time=0.01,
        record_every=100,
    )
    return scenario, demand


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(saturated_loops())
def test_saturated_loops_never_diverge_with_anti_windup(case: tuple[frsmc.Scenario, float]) -> None:
    scenario, demand = case
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        r = frsmc.simulate(scenario)
    assert np.all(np.isfinite(r.x)) and np.all(np.isfinite(r.u))
    # Bounded: never beyond what the plant reaches on the limit, with a margin for transients.
    dc = abs(float(-scenario.plant.c @ np.linalg.solve(scenario.plant.A, scenario.plant.b)))
    assert np.max(np.abs(r.y)) <= 10.0 * max(dc * scenario.max_abs_u, abs(demand)) + 1.0
