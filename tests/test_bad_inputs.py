"""A catalogue of bad inputs over the whole public API (issue 6).

Every case must raise :class:`frsmc.ConfigError` (a ``ValueError``) whose message names the
field and shows the value. None may give a ``PanicException`` (pyo3's, which derives from
``BaseException`` and slips past ``except Exception``), another exception type, a crash, a hang
or a result (a run that "succeeds" on bad input is how silent NaNs are born).

The cases are grouped by entry point: surface designs, ``Plant``, ``FuzzyTuner``, scenarios and
``simulate``, the native ``validate``, TOML scenario files, ``simulate_batch`` and the CLI.
"""

from __future__ import annotations

import math
import re
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any

import frsmc
import numpy as np
import pytest
from frsmc import (
    BoundGain,
    ConfigError,
    ConstantDisturbance,
    FuzzyTuner,
    OceanCurrent,
    Plant,
    ProfileDisturbance,
    Pulse,
    RaisedSine,
    StepReference,
    SumOfSines,
    TableReference,
)
from frsmc.scenarios import paper_steering, steering_matrix

NAN = float("nan")
INF = float("inf")
A2 = steering_matrix(2.0)
B = np.array([0.12, -0.15, 0.0])
C = np.array([0.0, 0.0, 1.0])
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def no_panic(fn: Callable[[], Any]) -> Any:
    """Call ``fn``; a pyo3 ``PanicException`` (a ``BaseException``) fails the test by name."""
    try:
        return fn()
    except Exception:
        raise
    except BaseException as exc:  # noqa: BLE001 - PanicException is not an Exception
        if type(exc).__name__ == "PanicException":
            pytest.fail(f"the core panicked: {exc!r}")
        raise


def refused(fn: Callable[[], Any], field: str, *values: str) -> ConfigError:
    """``fn()`` must raise ConfigError naming ``field`` and showing every value (case-blind,
    so that Rust's ``NaN`` and Python's ``nan`` both count)."""
    with pytest.raises(ConfigError) as info:
        no_panic(fn)
    exc = info.value
    assert isinstance(exc, ValueError)
    msg = str(exc)
    assert field in msg, f"field {field!r} not named in: {msg}"
    for v in values:
        assert v.lower() in msg.lower(), f"value {v!r} not shown in: {msg}"
    return exc


def with_entry(M: Any, i: int, j: int, v: float) -> np.ndarray:
    M = np.array(M, dtype=float)
    M[i, j] = v
    return M


def with_item(v: Any, i: int, x: float) -> np.ndarray:
    v = np.array(v, dtype=float)
    v[i] = x
    return v


@pytest.fixture(scope="module")
def short() -> frsmc.Scenario:
    """The paper's steering scenario, 1 s long."""
    return paper_steering(t_final=1.0)


# ------------------------------------------------------------------ surface designs

rld = frsmc.root_locus_design

DESIGN_CASES = [
    ("zeta above 1", lambda: rld(A2, B, C, zeta=1.5, wn=7.0), "zeta", ["1.5"]),
    ("zeta negative", lambda: rld(A2, B, C, zeta=-0.25, wn=7.0), "zeta", ["-0.25"]),
    ("zeta exactly 1", lambda: rld(A2, B, C, zeta=1.0, wn=7.0), "zeta", ["1.0"]),
    ("zeta NaN", lambda: rld(A2, B, C, zeta=NAN, wn=7.0), "zeta", ["nan"]),
    ("zeta not a number", lambda: rld(A2, B, C, zeta="x", wn=7.0), "zeta", ["'x'"]),
    ("wn zero", lambda: rld(A2, B, C, zeta=0.9, wn=0.0), "wn", ["0.0"]),
    ("wn negative", lambda: rld(A2, B, C, zeta=0.9, wn=-3.5), "wn", ["-3.5"]),
    ("wn inf", lambda: rld(A2, B, C, zeta=0.9, wn=INF), "wn", ["inf"]),
    ("wn absurdly large", lambda: rld(A2, B, C, zeta=0.9, wn=1e12), "wn", ["1e+12"]),
    (
        "far_factor below 1",
        lambda: rld(A2, B, C, zeta=0.9, wn=7, far_factor=0.5),
        "far_factor",
        ["0.5"],
    ),
    ("A with NaN", lambda: rld(with_entry(A2, 0, 1, NAN), B, C, zeta=0.9, wn=7.0), "A", ["nan"]),
    ("b with inf", lambda: rld(A2, with_item(B, 1, INF), C, zeta=0.9, wn=7.0), "b", ["inf"]),
    ("c with NaN", lambda: rld(A2, B, with_item(C, 2, NAN), zeta=0.9, wn=7.0), "c", ["nan"]),
    ("b zero", lambda: rld(A2, np.zeros(3), C, zeta=0.9, wn=7.0), "b", ["0.0, 0.0, 0.0"]),
    ("A not square", lambda: rld(np.ones((3, 2)), B, C, zeta=0.9, wn=7.0), "A", ["(3, 2)"]),
    ("A empty", lambda: rld(np.zeros((0, 0)), [], [], zeta=0.9, wn=7.0), "A", ["(0, 0)"]),
    (
        "A of strings",
        lambda: rld([["a", "b"], ["c", "d"]], [1, 2], [1, 0], zeta=0.9, wn=7),
        "A",
        ["<U1"],
    ),
    (
        "uncontrollable (A, b)",
        lambda: rld(np.diag([-1.0, -2.0, -3.0]), [1.0, 0.0, 0.0], [1.0, 1.0, 1.0], zeta=0.9, wn=7),
        "(A, b)",
        ["not controllable", "rank", "1 < n = 3"],
    ),
    (
        "relative degree 1",
        lambda: rld(A2, B, [1.0, 0.0, 0.0], zeta=0.9, wn=7.0),
        "relative degree",
        ["n - l = 1 < 2"],
    ),
    (
        "place: too few poles",
        lambda: frsmc.place_surface(A2, B, C, poles=[-1.0, -2.0]),
        "poles",
        ["exactly 3", "got 2"],
    ),
    (
        "place: poles absurdly far",
        lambda: frsmc.place_surface(A2, B, C, poles=[-1e12, -1.0, -2.0]),
        "poles",
        ["1e+12"],
    ),
    ("place: no poles", lambda: frsmc.place_surface(A2, B, C, poles=[]), "poles", ["got 0"]),
    (
        "place: not conjugate pairs",
        lambda: frsmc.place_surface(A2, B, C, poles=[-1.0, -2 + 1j, -2 + 2j]),
        "poles",
        ["conjugate", "-2+1j"],
    ),
    (
        "place: NaN pole",
        lambda: frsmc.place_surface(A2, B, C, poles=[-1.0, NAN, -3.0]),
        "poles",
        ["nan"],
    ),
    (
        "place: poles 2-D",
        lambda: frsmc.place_surface(A2, B, C, poles=[[-1.0, -2.0, -3.0]]),
        "poles",
        ["(1, 3)"],
    ),
    (
        "place: uncontrollable",
        lambda: frsmc.place_surface(
            np.diag([-1.0, -2, -3]), [1.0, 0, 0], [1.0, 1, 1], poles=[-1, -2, -3]
        ),
        "(A, b)",
        ["not controllable"],
    ),
    (
        "classic: too many poles",
        lambda: frsmc.classic_surface(A2, B, poles=[-1.0, -2.0, -3.0]),
        "poles",
        ["exactly 2", "got 3"],
    ),
    (
        "classic: not conjugate pairs",
        lambda: frsmc.classic_surface(A2, B, poles=[-1 + 1j, -1 + 2j]),
        "poles",
        ["conjugate"],
    ),
]


@pytest.mark.parametrize(
    ("fn", "field", "values"), [pytest.param(f, fld, v, id=i) for i, f, fld, v in DESIGN_CASES]
)
def test_bad_design(fn, field, values):
    exc = refused(fn, field, *values)
    assert isinstance(exc, frsmc.DesignError)


# ------------------------------------------------------------------ Plant

PLANT_CASES = [
    ("A not square", lambda: Plant(np.ones((2, 3)), B, C), "A", ["(2, 3)"]),
    ("A 1-D", lambda: Plant(np.ones(3), B, C), "A", ["(3,)"]),
    ("A empty", lambda: Plant(np.zeros((0, 0)), [], []), "A", ["(0, 0)"]),
    ("A ragged", lambda: Plant([[1.0, 2.0], [3.0]], [1.0, 0.0], [0.0, 1.0]), "A", ["[3.0]"]),
    ("A of strings", lambda: Plant("abc", B, C), "A", ["'abc'"]),
    ("A complex", lambda: Plant(A2 + 1j, B, C), "A", ["j"]),
    ("b wrong length", lambda: Plant(A2, B[:2], C), "b", ["(2,)"]),
    ("b empty", lambda: Plant(A2, [], C), "b", ["(0,)"]),
    ("c wrong length", lambda: Plant(A2, B, np.ones(4)), "c", ["(4,)"]),
    ("b missing", lambda: Plant(A2, None, C), "b", ["None"]),
    (
        "A_nominal wrong shape",
        lambda: Plant(A2, B, C, A_nominal=np.eye(2)),
        "A_nominal",
        ["(2, 2)"],
    ),
]


@pytest.mark.parametrize(
    ("fn", "field", "values"), [pytest.param(f, fld, v, id=i) for i, f, fld, v in PLANT_CASES]
)
def test_bad_plant(fn, field, values):
    refused(fn, field, *values)


# Non-finite plant values are the core's to refuse (one place checks values); they must be
# refused before a run starts, naming the matrix entry.
PLANT_VALUE_CASES = [
    ("NaN in A", dict(A=with_entry(A2, 0, 1, NAN)), "a[0][1]", ["nan"]),
    ("inf in A", dict(A=with_entry(A2, 2, 1, -INF)), "a[2][1]", ["-inf"]),
    ("NaN in A_nominal", dict(A_nominal=with_entry(A2, 1, 1, NAN)), "a_nominal[1][1]", ["nan"]),
    ("inf in b", dict(b=with_item(B, 0, INF)), "b[0]", ["inf"]),
    ("NaN in c", dict(c=with_item(C, 2, NAN)), "c[2]", ["nan"]),
    ("b all zero", dict(b=np.zeros(3)), "b", ["0.0, 0.0, 0.0"]),
    # 1/(g^T b) ~ 1e186: u ~ 1e188 would overflow u^2 in the metrics while b u stays moderate.
    ("b badly scaled", dict(b=[0.0, 0.0, 1.7e-188]), "g", ["badly scaled", "e-186"]),
]


@pytest.mark.parametrize(
    ("parts", "field", "values"),
    [pytest.param(p, fld, v, id=i) for i, p, fld, v in PLANT_VALUE_CASES],
)
def test_non_finite_plant_is_refused_before_the_run(short, parts, field, values):
    kw = {"A": A2, "b": B, "c": C, "A_nominal": A2, **parts}
    plant = Plant(kw["A"], kw["b"], kw["c"], A_nominal=kw["A_nominal"])
    refused(lambda: frsmc.simulate(short, plant=plant), field, *values)
    config = frsmc.scenario.to_config(short.replace(plant=plant))
    refused(lambda: frsmc._frsmc.validate(config), field, *values)


# ------------------------------------------------------------------ FuzzyTuner

PAPER_RULES = [list(r) for r in FuzzyTuner().rules]


def rules_with(i: int, j: int, v: Any) -> list[list[Any]]:
    r = [list(row) for row in PAPER_RULES]
    r[i][j] = v
    return r


TUNER_CASES = [
    (
        "rules: too few rows",
        lambda: FuzzyTuner(rules=PAPER_RULES[:2]),
        "rules",
        ["4 rows", "2 rows"],
    ),
    (
        "rules: ragged",
        lambda: FuzzyTuner(rules=[PAPER_RULES[0][:3], *PAPER_RULES[1:]]),
        "rules[0]",
        ["3"],
    ),
    (
        "rules: index out of range",
        lambda: FuzzyTuner(rules=rules_with(1, 2, 9)),
        "rules[1][2]",
        ["9"],
    ),
    (
        "rules: negative index",
        lambda: FuzzyTuner(rules=rules_with(0, 4, -1)),
        "rules[0][4]",
        ["-1"],
    ),
    (
        "rules: fractional index",
        lambda: FuzzyTuner(rules=rules_with(3, 0, 2.5)),
        "rules[3][0]",
        ["2.5"],
    ),
    (
        "rules: not numbers",
        lambda: FuzzyTuner(rules=rules_with(2, 2, "PB")),
        "rules[2][2]",
        ["'PB'"],
    ),
    ("rules: NaN", lambda: FuzzyTuner(rules=rules_with(2, 1, NAN)), "rules[2][1]", ["nan"]),
    ("g_sets: NaN", lambda: FuzzyTuner(g_sets=[[NAN, 0.0, 0.3]] * 4), "g_sets[0]", ["nan"]),
    ("dk_sets: inf", lambda: FuzzyTuner(dk_sets=[[0.0, 0.5, INF]] * 7), "dk_sets[0]", ["inf"]),
    (
        "dg_sets: unordered triangle",
        lambda: FuzzyTuner(dg_sets=[[0.5, 0.0, 1.0]] * 5),
        "dg_sets[0]",
        ["0.5, 0, 1"],
    ),
    ("g_sets: (m, 2)", lambda: FuzzyTuner(g_sets=[[0.0, 1.0]] * 4), "g_sets", ["(4, 2)"]),
    (
        "g_sets: too many",
        lambda: FuzzyTuner(g_sets=[[0.0, 0.5, 1.0]] * 10, rules=[[3] * 5] * 10),
        "g_sets",
        ["10"],
    ),
    ("g_sets: empty", lambda: FuzzyTuner(g_sets=[]), "g_sets", ["(0,)"]),
    ("g_universe: reversed", lambda: FuzzyTuner(g_universe=(1.0, 0.0)), "g_universe", ["1, 0"]),
    ("dg_universe: NaN", lambda: FuzzyTuner(dg_universe=(NAN, 1.0)), "dg_universe", ["nan"]),
    (
        "dk_universe: 3 numbers",
        lambda: FuzzyTuner(dk_universe=(0.0, 1.0, 2.0)),
        "dk_universe",
        ["3"],
    ),
    ("dk_scale: NaN", lambda: FuzzyTuner(dk_scale=NAN), "dk_scale", ["nan"]),
    ("sigma_scale: negative", lambda: FuzzyTuner(sigma_scale=-2.0), "sigma_scale", ["-2"]),
    ("dsigma_scale: zero", lambda: FuzzyTuner(dsigma_scale=0.0), "dsigma_scale", ["0"]),
    ("dk_scale: a string", lambda: FuzzyTuner(dk_scale="x"), "dk_scale", ["'x'"]),
    ("defuzzifier: unknown", lambda: FuzzyTuner(defuzzifier="mean"), "defuzzifier", ["mean"]),
    ("evaluate: not numbers", lambda: FuzzyTuner().evaluate("a", 0.0), "g", ["'a'"]),
    (
        "evaluate: shapes do not broadcast",
        lambda: FuzzyTuner().evaluate(np.ones(3), np.ones(2)),
        "dg",
        ["(2,)", "(3,)"],
    ),
]


@pytest.mark.parametrize(
    ("fn", "field", "values"), [pytest.param(f, fld, v, id=i) for i, f, fld, v in TUNER_CASES]
)
def test_bad_tuner(fn, field, values):
    refused(fn, field, *values)


def test_a_bad_tuner_is_refused_in_a_run_too(short):
    """A tuner built from a configuration dict by hand (bypassing FuzzyTuner) is checked by the
    core when the run is configured."""
    config = frsmc.scenario.to_config(short)
    config["law"]["gain"]["tuner"]["rules"][1][1] = 42
    refused(lambda: frsmc._frsmc.simulate(config), "rules[1][1]", "42")


# ------------------------------------------------------------------ scenarios and simulate

ORTHOGONAL = types.SimpleNamespace(g=np.array([1.25, 1.0, 0.0]), lam=1.0)  # g^T b = 0

SIM_CASES = [
    # solver
    ("dt zero", dict(dt=0.0), "dt", ["0"]),
    ("dt negative", dict(dt=-0.0025), "dt", ["-0.0025"]),
    ("dt NaN", dict(dt=NAN), "dt", ["nan"]),
    ("dt inf", dict(dt=INF), "dt", ["inf"]),
    ("dt a string", dict(dt="fast"), "dt", ["'fast'"]),
    ("t_final NaN", dict(t_final=NAN), "t_final", ["nan"]),
    ("t_final negative", dict(t_final=-3.5), "t_final", ["-3.5"]),
    ("t_final not a multiple of dt", dict(t_final=1.0005), "t_final", ["1.0005", "multiple"]),
    ("t_final / dt beyond 1e15 steps", dict(t_final=1e12), "t_final", ["1000000000000", "1e15"]),
    ("sample_time not a multiple of dt", dict(sample_time=0.0015), "sample_time", ["0.0015"]),
    ("sample_time below dt", dict(sample_time=0.0004), "sample_time", ["0.0004"]),
    ("sample_time NaN", dict(sample_time=NAN), "sample_time", ["nan"]),
    ("divergence_bound NaN", dict(divergence_bound=NAN), "divergence_bound", ["nan"]),
    ("divergence_bound negative", dict(divergence_bound=-1.0), "divergence_bound", ["-1"]),
    ("settling_band negative", dict(settling_band=-0.5), "settling_band", ["-0.5"]),
    ("record_every zero", dict(record_every=0), "record_every", ["0"]),
    ("record_every fractional", dict(record_every=1.5), "record_every", ["1.5"]),
    ("record_every a string", dict(record_every="10"), "record_every", ["'10'"]),
    # gains
    ("fixed gain negative", dict(gain=-0.75), "gain", ["-0.75"]),
    ("fixed gain NaN", dict(gain=NAN), "gain", ["nan"]),
    ("fixed gain inf", dict(gain=INF), "gain", ["inf"]),
    ("bound gain alpha NaN", dict(gain=BoundGain([0.1, NAN, 0.0])), "alpha[1]", ["nan"]),
    ("bound gain alpha negative", dict(gain=BoundGain([0.1, 0.2, -0.3])), "alpha[2]", ["-0.3"]),
    ("bound gain alpha wrong length", dict(gain=BoundGain([0.1, 0.2])), "alpha", ["2"]),
    (
        "bound gain alpha_w negative",
        dict(gain=BoundGain([0, 0, 0], alpha_w=-1.25)),
        "alpha_w",
        ["-1.25"],
    ),
    ("bound gain alpha_0 NaN", dict(gain=BoundGain([0, 0, 0], alpha_0=NAN)), "alpha_0", ["nan"]),
    ("k_min > k_max", dict(k_min=7.5, k_max=2.5), "k_max", ["7.5", "2.5"]),
    ("k_min negative", dict(k_min=-1.5), "k_min", ["-1.5"]),
    ("k_min NaN", dict(k_min=NAN), "k_min", ["nan"]),
    ("k_max NaN", dict(k_max=NAN), "k_max", ["nan"]),
    ("k_max inf", dict(k_max=INF), "k_max", ["inf"]),
    ("k0 NaN", dict(k0=NAN), "k0", ["nan"]),
    ("k0 above k_max", dict(k0=75.0), "k0", ["75"]),
    ("no tuner for a fuzzy gain", dict(tuner=None), "tuner", ["gain="]),
    ("tuner of the wrong type", dict(tuner="paper"), "tuner", ["str"]),
    # switching and actuator
    ("boundary layer negative", dict(boundary_layer=-0.1), "boundary_layer", ["-0.1"]),
    ("boundary layer zero", dict(boundary_layer=0.0), "boundary_layer", ["0"]),
    ("boundary layer NaN", dict(boundary_layer=NAN), "boundary_layer", ["nan"]),
    ("max_abs_u negative", dict(max_abs_u=-2.5), "max_abs_u", ["-2.5"]),
    ("max_rate_u NaN", dict(max_rate_u=NAN), "max_rate_u", ["nan"]),
    # initial state
    ("x0 NaN", dict(x0=[0.0, NAN, 0.0]), "x0[1]", ["nan"]),
    ("x0 inf", dict(x0=[0.0, 0.0, -INF]), "x0[2]", ["-inf"]),
    ("x0 wrong length", dict(x0=[0.0, 0.0]), "x0", ["length 2"]),
    ("x0 empty", dict(x0=[]), "x0", ["(0,)"]),
    ("x0 2-D", dict(x0=np.zeros((3, 3))), "x0", ["(3, 3)"]),
    # references
    ("reference amplitude NaN", dict(reference=RaisedSine(NAN, 35.0)), "amplitude", ["nan"]),
    ("reference duration zero", dict(reference=RaisedSine(1.0, 0.0)), "duration", ["0"]),
    ("reference duration negative", dict(reference=RaisedSine(1.0, -35.0)), "duration", ["-35"]),
    ("reference hold inf", dict(reference=RaisedSine(1.0, 35.0, hold=INF)), "hold", ["inf"]),
    ("reference step value inf", dict(reference=StepReference(INF)), "value", ["inf"]),
    (
        "reference table not increasing",
        dict(reference=TableReference([0.0, 2.0, 1.0], [0.0, 1.0, 2.0])),
        "reference.t[2]",
        ["1"],
    ),
    (
        "reference table NaN",
        dict(reference=TableReference([0.0, 1.0], [0.0, NAN])),
        "reference.y[1]",
        ["nan"],
    ),
    (
        "reference table lengths differ",
        dict(reference=TableReference([0.0, 1.0, 2.0], [0.0, 1.0])),
        "reference.y",
        ["length 2"],
    ),
    ("reference of the wrong type", dict(reference=3.5), "reference", ["3.5"]),
    # disturbances
    (
        "disturbance vector NaN",
        dict(disturbances=[ConstantDisturbance([NAN, 0.0, 0.0])]),
        "disturbances[0].vector[0]",
        ["nan"],
    ),
    (
        "disturbance vector wrong length",
        dict(disturbances=[ConstantDisturbance([0.0, 0.0])]),
        "disturbances[0].vector",
        ["length 2"],
    ),
    (
        "current amplitude NaN",
        dict(disturbances=[OceanCurrent([0.54, 0.1, 0.0], NAN)]),
        "amplitude",
        ["nan"],
    ),
    (
        "current state out of range",
        dict(disturbances=[OceanCurrent([0.54, 0.1, 0.0], 0.5, state=5)]),
        "state",
        ["5"],
    ),
    (
        "current state negative",
        dict(disturbances=[OceanCurrent([0.54, 0.1, 0.0], 0.5, state=-1)]),
        "state",
        ["-1"],
    ),
    (
        "pulse end inf",
        dict(disturbances=[ProfileDisturbance([0.05, 0, 0], Pulse(100.0, INF))]),
        "end",
        ["inf"],
    ),
    (
        "pulse ends before it starts",
        dict(disturbances=[ProfileDisturbance([0.05, 0, 0], Pulse(120.0, 100.0))]),
        "end",
        ["100", "120"],
    ),
    (
        "sum of sines lengths differ",
        dict(disturbances=[ProfileDisturbance([0.05, 0, 0], SumOfSines([1.0, 2.0], [1.0]))]),
        "omegas",
        ["length 1"],
    ),
    ("disturbance of the wrong type", dict(disturbances=[3]), "disturbances[0]", ["3"]),
    # designs handed to a scenario
    ("g orthogonal to b", dict(design=ORTHOGONAL), "g", ["g^T b", "1.25"]),
    (
        "design g NaN",
        dict(design=types.SimpleNamespace(g=np.array([NAN, 1.0, 0.0]), lam=1.0)),
        "g[0]",
        ["nan"],
    ),
    (
        "design lambda inf",
        dict(design=types.SimpleNamespace(g=np.array([0.0, 1.0, -1.0]), lam=INF)),
        "lam",
        ["inf"],
    ),
    (
        "design g wrong length",
        dict(design=types.SimpleNamespace(g=np.array([1.0, 1.0]), lam=0.0)),
        "g",
        ["length 2"],
    ),
    (
        "design kind unknown",
        dict(design=types.SimpleNamespace(g=np.array([0.0, -1.0, 0.0]), lam=0.0, kind="foo")),
        "kind",
        ["foo"],
    ),
    (
        "classic design with lambda",
        dict(design=types.SimpleNamespace(g=np.array([0.0, -1.0, 0.0]), lam=2.5, kind="classic")),
        "lam",
        ["2.5"],
    ),
    ("design of the wrong type", dict(design="root locus"), "design", ["str"]),
    # keywords
    ("unknown override", dict(t_finale=10.0), "t_finale", ["unknown"]),
]


@pytest.mark.parametrize(
    ("overrides", "field", "values"), [pytest.param(o, fld, v, id=i) for i, o, fld, v in SIM_CASES]
)
def test_bad_simulation(short, overrides, field, values):
    refused(lambda: frsmc.simulate(short, **overrides), field, *values)


def test_a_run_too_long_to_hold_is_refused_at_once_with_the_size_it_needs(short):
    """1e7 s at 1 ms recorded at every step is 1e10 + 1 samples of 11 signals: 880 GB. The core's
    record.max_bytes check must refuse it before allocating anything (an attempt would exhaust
    memory, or run for hours)."""
    samples = 10**10 + 1
    need = samples * (3 + 8) * 8
    exc = refused(
        lambda: frsmc.simulate(short, t_final=1e7, dt=1e-3, record_every=1),
        "record",
        str(samples),
        str(need),
        str(4 << 30),
    )
    assert "880000000088" in str(exc)
    # The native check is the same one, before anything runs.
    config = frsmc.scenario.to_config(short.replace(t_final=1e7))
    refused(lambda: frsmc._frsmc.validate(config), "record", str(need))


def test_a_scenario_needs_a_plant():
    refused(
        lambda: frsmc.Scenario(plant=A2, design=None, reference=RaisedSine.eq19()),
        "plant",
        "ndarray",
    )


def test_simulate_needs_a_scenario():
    refused(lambda: frsmc.simulate({"plant": None}), "scenario", "dict")


# ------------------------------------------------------------------ native configurations


def native_config(short: frsmc.Scenario) -> dict[str, Any]:
    return frsmc.scenario.to_config(short)


NATIVE_CASES = [
    ("unknown top-level key", lambda c: c.update(bogus=1), "bogus", []),
    ("unknown solver key", lambda c: c["solver"].update(step=0.1), "step", []),
    ("missing plant", lambda c: c.pop("plant"), "plant", ["missing"]),
    ("plant not a table", lambda c: c.update(plant=3), "plant", ["int"]),
    ("unknown gain type", lambda c: c["law"]["gain"].update(type="magic"), "magic", []),
    ("negative record.every", lambda c: c["record"].update(every=-2), "every", ["-2"]),
    ("dt a string", lambda c: c["solver"].update(dt="1ms"), "dt", ["1ms"]),
    (
        "A entry a string",
        lambda c: c["plant"]["a"][0].__setitem__(1, "x1"),
        "plant.a[0][1]",
        ["'x1'"],
    ),
    ("A row a number", lambda c: c["plant"]["a"].__setitem__(2, 7.5), "plant.a[2]", ["7.5"]),
]


@pytest.mark.parametrize(
    ("edit", "field", "values"), [pytest.param(e, fld, v, id=i) for i, e, fld, v in NATIVE_CASES]
)
def test_bad_native_config(short, edit, field, values):
    config = native_config(short)
    edit(config)
    refused(lambda: frsmc._frsmc.validate(config), field, *values)
    refused(lambda: frsmc._frsmc.simulate(config), field, *values)


@pytest.mark.parametrize(
    ("config", "shown"), [(None, "None"), (3, "int"), ("plant", "str"), ([1, 2], "list")]
)
def test_native_config_of_the_wrong_type(config, shown):
    refused(lambda: frsmc._frsmc.validate(config), "config", shown)


# ------------------------------------------------------------------ TOML scenario files

scenario_file = pytest.importorskip("frsmc.scenario_file")
STEERING_TOML = (EXAMPLES / "paper_steering.toml").read_text(encoding="utf-8")


def toml_edit(old: str, new: str) -> str:
    assert old in STEERING_TOML, old
    return STEERING_TOML.replace(old, new, 1)


TOML_CASES = [
    ("unknown top-level key", 'colour = "yellow"\n' + STEERING_TOML, "colour", []),
    ("unknown plant key", toml_edit("[plant]\n", "[plant]\nAA = 1\n"), "plant.AA", []),
    ("unknown tuner key", toml_edit("[tuner]\n", "[tuner]\nrulez = 1\n"), "tuner.rulez", []),
    (
        "unknown disturbance key",
        toml_edit('type = "ocean_current"\n', 'type = "ocean_current"\nvectr = [1, 0, 0]\n'),
        "vectr",
        [],
    ),
    ("unknown simulation key", toml_edit("dt = 0.001\n", "dt = 0.001\nstep = 1\n"), "step", []),
    ("dt nan", toml_edit("dt = 0.001\n", "dt = nan\n"), "dt", ["nan"]),
    ("dt negative", toml_edit("dt = 0.001\n", "dt = -0.002\n"), "dt", ["-0.002"]),
    ("dt a string", toml_edit("dt = 0.001\n", 'dt = "1 ms"\n'), "dt", ["1 ms"]),
    ("t_final inf", toml_edit("t_final = 60.0\n", "t_final = inf\n"), "t_final", ["inf"]),
    (
        "t_final not a multiple of dt",
        toml_edit("t_final = 60.0\n", "t_final = 60.0005\n"),
        "t_final",
        ["60.0005"],
    ),
    (
        "sample time not a multiple of dt",
        toml_edit("sample_time = 0.01 ", "sample_time = 0.0125 "),
        "sample_time",
        ["0.0125"],
    ),
    (
        "A with inf",
        toml_edit("A = [[-0.54, 0.8, 0.0]", "A = [[-0.54, inf, 0.0]"),
        "A",
        ["inf"],
    ),
    ("b too short", toml_edit("b = [0.12, -0.15, 0.0]", "b = [0.12, -0.15]"), "b", ["2"]),
    ("zeta above 1", toml_edit("zeta = 0.95", "zeta = 1.2"), "zeta", ["1.2"]),
    ("wn zero", toml_edit("wn = 7.0", "wn = 0.0"), "wn", ["0"]),
    ("unknown design method", toml_edit('method = "root_locus"', 'method = "magic"'), "magic", []),
    ("k_min > k_max", toml_edit("k_min = 0.0", "k_min = 60.0"), "k_max", ["60"]),
    (
        "boundary layer negative",
        toml_edit("boundary_layer = 0.05", "boundary_layer = -0.05"),
        "boundary_layer",
        ["-0.05"],
    ),
    (
        "malformed rule table",
        toml_edit("[tuner]\n", "[tuner]\nrules = [[1, 2, 3], [4]]\n"),
        "rules",
        [],
    ),
    (
        "rule index out of range",
        toml_edit(
            "[tuner]\n",
            "[tuner]\nrules = [[1, 2, 3, 4, 4], [2, 3, 4, 4, 5], [3, 4, 5, 5, 6], "
            "[4, 5, 5, 5, 60]]\n",
        ),
        "rules[3][4]",
        ["60"],
    ),
    (
        "current amplitude nan",
        toml_edit("amplitude = 0.5\n", "amplitude = nan\n"),
        "amplitude",
        ["nan"],
    ),
    ("unknown state name", toml_edit('state = "psi"', 'state = "yaw"'), "state", ["yaw"]),
    ("not TOML", "[plant\nA = ", "TOML", []),
]


@pytest.mark.parametrize(
    ("text", "field", "values"), [pytest.param(t, fld, v, id=i) for i, t, fld, v in TOML_CASES]
)
def test_bad_toml(text, field, values):
    refused(lambda: scenario_file.loads_scenario(text), field, *values)


def test_the_unedited_example_loads():
    """The TOML cases are edits of a file that is itself valid."""
    s = scenario_file.loads_scenario(STEERING_TOML)
    assert s.plant.n == 3


def test_a_missing_scenario_file_is_a_config_error(tmp_path):
    missing = tmp_path / "nope.toml"
    refused(lambda: scenario_file.load_scenario(missing), "nope.toml")


def test_nan_metrics_are_never_returned_for_a_finite_scenario(short):
    """The catalogue's counterpart: the same scenario with good values runs and its metrics are
    numbers (settling_time may be inf, never NaN)."""
    m = frsmc.simulate(short).metrics()
    assert all(not math.isnan(v) for v in m.values()), m


# ------------------------------------------------------------------ diverging runs


def unstable(short: frsmc.Scenario) -> frsmc.Scenario:
    """The steering plant made unstable (A + 5 I) under the nominal law alone (gain 0, a weak
    design for it): with u = u_o, x' = (A_eq + 5 I) x + ..., which grows."""
    plant = Plant(A2 + 5.0 * np.eye(3), B, C, A_nominal=A2)
    return short.replace(plant=plant, gain=0.0, t_final=20.0)


def test_a_diverging_run_stops_with_the_time_and_the_state(short):
    s = unstable(short)
    with pytest.raises(frsmc.DivergenceError) as info:
        no_panic(lambda: frsmc.simulate(s))
    exc = info.value
    assert isinstance(exc, frsmc.FrsmcError) and not isinstance(exc, ValueError)
    assert math.isfinite(exc.t) and 0.0 < exc.t <= s.t_final
    assert isinstance(exc.state, list) and len(exc.state) == 3
    assert all(isinstance(v, float) for v in exc.state)
    assert max(abs(v) for v in exc.state) > s.divergence_bound
    assert f"t = {exc.t}" in str(exc)


def test_divergence_is_reported_at_the_first_step_beyond_the_bound(short):
    """With a bound the healthy run crosses (|psi| > 0.5 rad), the run stops at exactly the
    first grid point where a state is beyond it, with exactly that state."""
    s = short.replace(t_final=30.0)
    full = frsmc.simulate(s)
    with pytest.raises(frsmc.DivergenceError) as info:
        no_panic(lambda: frsmc.simulate(s, divergence_bound=0.5))
    beyond = np.flatnonzero((np.abs(full.x) > 0.5).any(axis=0))
    first = int(beyond[0])
    assert info.value.t == full.t[first]
    assert info.value.state == full.x[:, first].tolist()


def test_a_batch_with_diverging_runs_finishes_the_others_and_marks_those(short):
    good = [short, short.replace(x0=[0.0, 0.01, 0.0])]
    bad = unstable(short)
    runs = [good[0], bad, good[1], bad]
    for record in ("metrics", "full"):
        out = no_panic(lambda record=record: frsmc.simulate_batch(runs, workers=2, record=record))
        assert out.ok.tolist() == [True, False, True, False]
        assert out.n_failed == 2
        for i in (1, 3):
            err = out.errors[i]
            assert isinstance(err, frsmc.DivergenceError)
            assert math.isfinite(err.t) and len(err.state) == 3
            assert all(math.isnan(v[i]) for v in out.metrics.values())
            if record == "full":
                assert out.results[i] is None
        for i, s in ((0, good[0]), (2, good[1])):
            assert out.errors[i] is None
            want = frsmc.simulate(s).metrics()
            assert {k: v[i] for k, v in out.metrics.items()} == want
            if record == "full":
                assert np.array_equal(out.results[i].x, frsmc.simulate(s).x)


# ------------------------------------------------------------------ simulate_batch

BATCH_CASES = [
    ("workers zero", dict(workers=0), "workers", ["0"]),
    ("workers negative", dict(workers=-2), "workers", ["-2"]),
    ("workers fractional", dict(workers=2.5), "workers", ["2.5"]),
    ("workers a bool", dict(workers=True), "workers", ["True"]),
    ("record unknown", dict(record="everything"), "record", ["'everything'"]),
    ("chunk_size zero", dict(chunk_size=0), "chunk_size", ["0"]),
    ("unknown override", dict(t_finale=1.0), "t_finale", ["unknown"]),
    ("bad override value", dict(dt=-0.0025), "scenarios[0]", ["dt", "-0.0025"]),
    ("override NaN", dict(boundary_layer=NAN), "scenarios[0]", ["boundary_layer", "nan"]),
    ("a run too long to hold", dict(record="full", t_final=1e7), "scenarios[0]", ["880000000088"]),
]


@pytest.mark.parametrize(
    ("kwargs", "field", "values"), [pytest.param(k, fld, v, id=i) for i, k, fld, v in BATCH_CASES]
)
def test_bad_batch_arguments(short, kwargs, field, values):
    refused(lambda: frsmc.simulate_batch([short, short], **kwargs), field, *values)


def test_a_bad_run_in_a_batch_is_named_by_its_index_before_anything_runs(short):
    runs = [short, short, short.replace(x0=[0.0, NAN, 0.0])]
    refused(lambda: frsmc.simulate_batch(runs), "scenarios[2]", "x0[1]", "nan")
    refused(lambda: frsmc.simulate_batch([short, 3]), "scenarios[1]", "int")
    refused(lambda: frsmc.simulate_batch(short), "scenarios", "one Scenario")
    refused(
        lambda: frsmc.simulate_batch([short, short.replace(design=ORTHOGONAL)]),
        "scenarios[1]",
        "g^T b",
    )


# ------------------------------------------------------------------ the command line


def cli(*args: str, cwd: Path) -> tuple[int, str]:
    """Run ``python -m frsmc ARGS`` in a subprocess (a crash would show as a signal)."""
    import subprocess
    import sys

    p = subprocess.run(
        [sys.executable, "-m", "frsmc", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    return p.returncode, p.stderr


# The steering plant made unstable (a11 = -0.54 + 5) under the nominal law alone (k = 0).
DIVERGING_TOML = re.sub(
    r"\[tuner\].*?(?=\[reference\])",
    "",
    toml_edit("A = [[-0.54, 0.8, 0.0]", "A = [[4.46, 0.8, 0.0]").replace(
        'type = "fuzzy"          # eq. (17), clamped to [k_min, k_max]\nk0 = 0.0\nk_min = 0.0\n'
        "k_max = 50.0\n",
        'type = "fixed"\nk = 0.0\n',
    ),
    flags=re.DOTALL,
)

CLI_CASES = [
    ("unknown key", 'colour = "yellow"\n' + STEERING_TOML, "run", 2, ["colour"]),
    ("dt nan", toml_edit("dt = 0.001\n", "dt = nan\n"), "run", 2, ["dt", "nan"]),
    ("zeta above 1", toml_edit("zeta = 0.95", "zeta = 1.2"), "design", 2, ["zeta", "1.2"]),
    (
        "malformed rule table",
        toml_edit("[tuner]\n", "[tuner]\nrules = [[1, 2, 3], [4]]\n"),
        "run",
        2,
        ["rules"],
    ),
    ("diverging run", DIVERGING_TOML, "run", 3, ["diverged", "t = "]),
]


@pytest.mark.parametrize(
    ("text", "command", "status", "shown"),
    [pytest.param(t, c, s, v, id=i) for i, t, c, s, v in CLI_CASES],
)
def test_bad_scenario_files_on_the_command_line(tmp_path, text, command, status, shown):
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    args = [command, str(path)] + (
        ["--out", str(tmp_path / "out"), "--quiet"] if command == "run" else []
    )
    code, err = cli(*args, cwd=tmp_path)
    assert code == status, (code, err)
    assert "Traceback" not in err and "PanicException" not in err, err
    for v in shown:
        assert v.lower() in err.lower(), (v, err)


def test_a_missing_scenario_file_on_the_command_line(tmp_path):
    code, err = cli("run", str(tmp_path / "nope.toml"), "--quiet", cwd=tmp_path)
    assert code == 2 and "nope.toml" in err and "Traceback" not in err, err


@pytest.mark.parametrize(
    ("args", "shown"),
    [
        (["-n", "0"], ["0"]),
        (["--eta", "3", "1"], ["eta", "3"]),
        (["--eta", "nan", "2"], ["eta", "nan"]),
        (["--workers", "0"], ["workers", "0"]),
        (["--t-final", "-5"], ["t_final", "-5"]),
    ],
)
def test_bad_sweep_arguments_on_the_command_line(tmp_path, args, shown):
    code, err = cli("sweep", *args, "--out", str(tmp_path / "out"), "--quiet", cwd=tmp_path)
    assert code == 2, (code, err)
    assert "Traceback" not in err and "PanicException" not in err, err
    for v in shown:
        assert v.lower() in err.lower(), (v, err)
