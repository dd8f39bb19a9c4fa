"""Every bad input of the public API is a frsmc.ConfigError (a ValueError) whose message starts
with the field the user set and shows the value; a diverging run is a frsmc.DivergenceError
with the time and the state, never a PanicException."""

from __future__ import annotations

import math

import control
import frsmc
import numpy as np
import pytest
from frsmc import BoundGain, ConfigError, DivergenceError, FrsmcError, FuzzyTuner, Plant
from frsmc.scenarios import paper_diving, paper_steering, steering_matrix

A2 = steering_matrix(2.0)
B = np.array([0.12, -0.15, 0.0])
C = np.array([0.0, 0.0, 1.0])
NAN = float("nan")


def with_nan(M: np.ndarray, i: int, j: int) -> np.ndarray:
    M = M.copy()
    M[i, j] = NAN
    return M


@pytest.fixture(scope="module")
def short() -> frsmc.Scenario:
    return paper_steering(t_final=1.0)


def check(exc: ConfigError, field: str, *shown: str) -> None:
    assert isinstance(exc, ValueError) and isinstance(exc, FrsmcError)
    assert exc.field == field, (exc.field, str(exc))
    msg = str(exc)
    assert msg.startswith(f"{field}:"), msg
    for s in shown:
        assert s in msg, (s, msg)


# --- Plant --------------------------------------------------------------------------------------

PLANT_CASES = {
    "A not square": (lambda: Plant(np.ones((2, 3)), B, C), "A", ["(2, 3)"]),
    "A not 2-D": (lambda: Plant(np.ones(3), B, C), "A", ["(3,)"]),
    "A not numbers": (lambda: Plant("abc", B, C), "A", ["'abc'"]),
    "A ragged": (lambda: Plant([[1.0, 2.0], [3.0]], B, C), "A", ["[[1.0, 2.0], [3.0]]"]),
    "b wrong length": (lambda: Plant(A2, B[:2], C), "b", ["(3,)", "(2,)"]),
    "c wrong length": (lambda: Plant(A2, B, np.ones(4)), "c", ["(3,)", "(4,)"]),
    "b missing": (lambda: Plant(A2, None, C), "b", ["None"]),
    "c missing": (lambda: Plant(A2, B), "c", ["None"]),
    "A_nominal shape": (lambda: Plant(A2, B, C, A_nominal=np.eye(2)), "A_nominal", ["(2, 2)"]),
    "StateSpace and b": (
        lambda: Plant(control.ss(A2, B.reshape(3, 1), C.reshape(1, 3), 0.0), B, C),
        "b",
        ["StateSpace"],
    ),
    "StateSpace with D": (
        lambda: Plant(control.ss(A2, B.reshape(3, 1), C.reshape(1, 3), 0.5)),
        "A",
        ["D", "0.5"],
    ),
    "StateSpace two inputs": (
        lambda: Plant(control.ss(A2, np.ones((3, 2)), C.reshape(1, 3), 0.0)),
        "A",
        ["single-input", "(3, 2)"],
    ),
}


@pytest.mark.parametrize("case", list(PLANT_CASES))
def test_bad_plant(case):
    make, field, shown = PLANT_CASES[case]
    with pytest.raises(ConfigError) as info:
        make()
    check(info.value, field, *shown)


@pytest.mark.parametrize(
    ("plant", "field"),
    [
        (Plant(with_nan(A2, 1, 2), B, C, A_nominal=A2), "plant.a[1][2]"),
        (Plant(A2, B, C, A_nominal=with_nan(A2, 0, 1)), "plant.a_nominal[0][1]"),
        (Plant(A2, [0.12, NAN, 0.0], C), "plant.b[1]"),
    ],
)
def test_nan_in_the_plant_is_refused_by_the_core_at_simulate_time(short, plant, field):
    with pytest.raises(ConfigError) as info:
        frsmc.simulate(short, plant=plant)
    check(info.value, field, "NaN")


# --- simulate's fields and overrides ----------------------------------------------------------

OVERRIDE_CASES = [
    ({"dt": 0.0}, "dt", ["got 0"]),
    ({"dt": -1e-3}, "dt", ["-0.001"]),
    ({"dt": NAN}, "dt", ["NaN"]),
    ({"t_final": 1.0005}, "t_final", ["1.0005", "multiple"]),
    ({"t_final": 0.0}, "t_final", ["got 0"]),
    ({"sample_time": 0.0105}, "sample_time", ["0.0105", "multiple"]),
    ({"sample_time": 0.0}, "sample_time", ["got 0"]),
    ({"boundary_layer": -0.05}, "boundary_layer", ["-0.05"]),
    ({"boundary_layer": 0.0}, "boundary_layer", ["got 0"]),
    ({"k_min": 10.0, "k_max": 5.0}, "k_max", ["k_min = 10", "got 5"]),
    ({"k_min": -1.0}, "k_min", ["-1"]),
    ({"k0": 60.0}, "k0", ["60", "[0, 50]"]),
    ({"record_every": 0}, "record_every", ["got 0"]),
    ({"record_every": 1.5}, "record_every", ["1.5"]),
    ({"record_every": True}, "record_every", ["True"]),
    ({"gain": -1.0}, "gain", ["-1"]),
    ({"gain": NAN}, "gain", ["NaN"]),
    ({"gain": "big"}, "gain", ["'big'"]),
    ({"gain": True}, "gain", ["True"]),
    ({"gain": BoundGain([1.0, 2.0])}, "gain.alpha", ["length 3", "length 2"]),
    ({"gain": BoundGain([1.0, -2.0, 0.0])}, "gain.alpha[1]", ["-2"]),
    ({"max_abs_u": -1.0}, "max_abs_u", ["-1"]),
    ({"max_rate_u": 0.0}, "max_rate_u", ["got 0"]),
    ({"divergence_bound": 0.0}, "divergence_bound", ["got 0"]),
    ({"settling_band": -0.1}, "settling_band", ["-0.1"]),
    ({"x0": [0.0, 0.0]}, "x0", ["length 3", "length 2"]),
    ({"x0": [0.0, 0.0, NAN]}, "x0[2]", ["NaN"]),
    ({"tuner": None}, "tuner", ["gain="]),
    ({"tuner": "paper"}, "tuner", ["str"]),
    ({"k0": -1.0}, "k0", ["-1", "[0, 50]"]),
    ({"plant": np.eye(3)}, "plant", ["ndarray"]),
    ({"design": None}, "design", ["NoneType"]),
    ({"reference": None}, "reference", ["None"]),
    ({"disturbances": (1.0,)}, "disturbances[0]", ["1.0"]),
    ({"disturbances": 3}, "disturbances", ["3"]),
    ({"dtt": 1e-3}, "dtt", ["unknown", "'dtt'"]),
]


@pytest.mark.parametrize(
    ("overrides", "field", "shown"),
    OVERRIDE_CASES,
    ids=[f"{f}={list(o.values())[0]!r}" for o, f, _ in OVERRIDE_CASES],
)
def test_bad_override(short, overrides, field, shown):
    with pytest.raises(ConfigError) as info:
        frsmc.simulate(short, **overrides)
    check(info.value, field, *shown)


def test_bad_fields_at_construction_are_reported_the_same_way():
    s = paper_diving()
    with pytest.raises(ConfigError) as info:
        frsmc.simulate(s.replace(dt=-1.0))
    check(info.value, "dt", "-1")
    with pytest.raises(ConfigError) as info:
        frsmc.Scenario(plant="diving", design=s.design, reference=s.reference)
    check(info.value, "plant", "str")


def test_bad_signals():
    s = paper_steering(t_final=1.0)
    with pytest.raises(ConfigError) as info:
        frsmc.simulate(s, reference=frsmc.RaisedSine("big", 35.0))
    check(info.value, "reference.amplitude", "'big'")
    with pytest.raises(ConfigError) as info:
        frsmc.simulate(s, reference=frsmc.RaisedSine(1.0, -35.0))
    check(info.value, "reference.duration", "-35")
    with pytest.raises(ConfigError) as info:
        frsmc.simulate(s, disturbances=(frsmc.OceanCurrent([0.5, 0.1, 0.0], 0.5, state=1.5),))
    check(info.value, "disturbance.state", "1.5")


def test_bad_tuner_inputs():
    t = FuzzyTuner()
    with pytest.raises(ConfigError) as info:
        t.evaluate(np.zeros(3), np.zeros(4))
    check(info.value, "dg", "(4,)", "(3,)")
    with pytest.raises(ConfigError) as info:
        t.evaluate("a", 0.0)
    check(info.value, "g", "'a'")
    with pytest.raises(ConfigError) as info:
        t.delta_k(None, 0.0)
    check(info.value, "abs_sigma", "None")


def test_bad_design_spec_is_a_config_error():
    with pytest.raises(ConfigError) as info:
        frsmc.root_locus_design(A2, B, C, zeta=1.5, wn=7.0)
    assert isinstance(info.value, ValueError)
    assert str(info.value).startswith("zeta")
    assert "1.5" in str(info.value)


# --- divergence ---------------------------------------------------------------------------------


def test_divergence_is_a_divergence_error_with_time_and_state():
    # +2 on the diagonal of the true A: with u = u_o designed on A_o the sliding poles move
    # right by 2 (-0.62 -> 1.38), so the loop is unstable; gain = 0 leaves nothing to stop it.
    s = paper_steering(plant=Plant(A2 + 2.0 * np.eye(3), B, C, A_nominal=A2))
    with pytest.raises(DivergenceError) as info:
        frsmc.simulate(s, gain=0.0)
    err = info.value
    assert isinstance(err, FrsmcError) and isinstance(err, Exception)
    assert type(err) is DivergenceError  # not a pyo3 PanicException (a BaseException)
    assert 0.0 < err.t < s.t_final and math.isfinite(err.t)
    assert len(err.state) == 3 and all(math.isfinite(v) for v in err.state)
    assert max(abs(v) for v in err.state) > s.divergence_bound
    assert "divergence_bound" in str(err) and f"t = {err.t}" in str(err)
    # A tighter bound stops it earlier.
    with pytest.raises(DivergenceError) as tight:
        frsmc.simulate(s, gain=0.0, divergence_bound=1e3)
    assert tight.value.t < err.t
    assert max(abs(v) for v in tight.value.state) > 1e3


# --- memory limit and batch errors in the scenario's terms ----------------------------------


def test_record_memory_limit_names_the_scenario_fields():
    s = paper_steering()
    with pytest.raises(ConfigError) as info:
        frsmc.simulate(s, max_record_bytes=1000)
    msg = str(info.value)
    assert info.value.field == "record_every"
    # 60001 samples of 3 states + 8 signals, 8 bytes each.
    assert "5280088 bytes" in msg and "max_record_bytes = 1000" in msg
    assert "record.max_bytes" not in msg.split("(core field")[0]
    # The same run, decimated, fits.
    assert frsmc.simulate(s, max_record_bytes=10**6, record_every=100).t.shape == (601,)
    with pytest.raises(ConfigError, match="max_record_bytes"):
        frsmc.simulate(s, max_record_bytes=0)


def test_batch_error_names_the_run_and_the_scenario_field():
    s = paper_steering()
    with pytest.raises(ConfigError) as info:
        frsmc.simulate_batch([s, s.replace(dt=-1.0)])
    assert info.value.field == "scenarios[1].dt"
    assert str(info.value).startswith("scenarios[1]: dt:") and "-1" in str(info.value)
