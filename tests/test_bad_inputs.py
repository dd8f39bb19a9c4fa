"""The one catalogue of bad inputs over the whole public API.

Every case must raise :class:`frsmc.ConfigError` (a ``ValueError``) whose ``field`` is the
field as the caller wrote it (``dt``, ``gain.k_max``, ``Plant.A[0][1]`` from Python;
``simulation.dt``, ``plant.A[0][1]`` from a TOML file), whose message starts with that name
and shows the value. None may give a ``PanicException`` (pyo3's, which derives from
``BaseException`` and slips past ``except Exception``), another exception type, a crash, a hang
or a result (a run that "succeeds" on bad input is how silent NaNs are born).

The cases are grouped by entry point: surface designs, ``Plant``, ``FuzzyTuner``, scenarios and
``simulate``, the paper's scenarios, the native ``validate``, TOML scenario files,
``simulate_batch`` and the CLI.
"""

from __future__ import annotations

import math
import re
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any

import control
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
    scenario_file,
)
from frsmc.paper import paper_diving, paper_steering, steering_matrix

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
    """``fn()`` must raise ConfigError whose ``field`` is ``field``, whose message starts with
    it and shows every value (case-blind, so that Rust's ``NaN`` and Python's ``nan`` both
    count), and which prints no number longer than 40 digits."""
    with pytest.raises(ConfigError) as info:
        no_panic(fn)
    exc = info.value
    assert isinstance(exc, ValueError)
    msg = str(exc)
    assert exc.field == field, f"field {exc.field!r}, expected {field!r}: {msg}"
    head = field.split(".", 1)[0] if field.startswith("scenarios[") else field
    assert msg.startswith((f"{head}:", "<string>:")), msg
    for v in values:
        assert v.lower() in msg.lower(), f"value {v!r} not shown in: {msg}"
    assert not re.search(r"\d{41}", msg), f"a huge number in: {msg}"
    assert "config." not in msg, f"an untranslated core path in: {msg}"
    return exc


def native_refused(fn: Callable[[], Any], field: str, *values: str) -> ConfigError:
    """The native module's own errors: a ConfigError naming the core's path (``field`` a part
    of the message) and showing every value."""
    with pytest.raises(ConfigError) as info:
        no_panic(fn)
    msg = str(info.value)
    assert field in msg, f"field {field!r} not named in: {msg}"
    for v in values:
        assert v.lower() in msg.lower(), f"value {v!r} not shown in: {msg}"
    return info.value


def _deep(depth: int) -> list[Any]:
    v: list[Any] = [1.0]
    for _ in range(depth):
        v = [v]
    return v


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
        "plant (A, b, c)",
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
    # issue 15: a specification too close to the imaginary axis is the spec's fault, not the
    # plant's
    ("zeta 1e-300", lambda: rld(A2, B, C, zeta=1e-300, wn=7.0), "zeta, wn", ["1e-300"]),
    ("wn 1e-300", lambda: rld(A2, B, C, zeta=0.5, wn=1e-300), "zeta, wn", ["1e-300"]),
    (
        "zeta a numpy complex",
        lambda: rld(A2, B, C, zeta=np.complex128(0.9 + 0.1j), wn=7.0),
        "zeta",
        ["j"],
    ),
    ("wn a numeric string", lambda: rld(A2, B, C, zeta=0.9, wn="7"), "wn", ["'7'"]),
    ("wn a numpy bool", lambda: rld(A2, B, C, zeta=0.9, wn=np.bool_(True)), "wn", ["True"]),
    ("wn a 400-digit integer", lambda: rld(A2, B, C, zeta=0.9, wn=10**400), "wn", ["1e+400"]),
    (
        "explicit: g orthogonal to b",
        lambda: frsmc.explicit_surface(A2, B, C, g=[1.25, 1.0, 0.0], lam=1.0),
        "g",
        ["g^T b"],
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
    ("c missing", lambda: Plant(A2, B), "c", ["None"]),
    (
        "StateSpace and b",
        lambda: Plant(control.ss(A2, B.reshape(3, 1), C.reshape(1, 3), 0.0), B, C),
        "b",
        ["StateSpace"],
    ),
    (
        "StateSpace with D",
        lambda: Plant(control.ss(A2, B.reshape(3, 1), C.reshape(1, 3), 0.5)),
        "A.D",
        ["0.5"],
    ),
    (
        "StateSpace two inputs",
        lambda: Plant(control.ss(A2, np.ones((3, 2)), C.reshape(1, 3), 0.0)),
        "A.B",
        ["single-input", "(3, 2)"],
    ),
    # numpy's complex scalars would lose their imaginary part in float() (issue 15)
    ("A with a numpy complex", lambda: Plant(A2.astype(complex) * (1 + 1e-3j), B, C), "A", ["j"]),
    ("b of strings", lambda: Plant(A2, ["0.12", "-0.15", "0"], C), "b", ["'0.12'"]),
    ("b of bools", lambda: Plant(A2, [True, False, False], C), "b", ["True"]),
    ("A nested 100 000 deep", lambda: Plant(_deep(100_000), B, C), "A", []),
]


@pytest.mark.parametrize(
    ("fn", "field", "values"), [pytest.param(f, fld, v, id=i) for i, f, fld, v in PLANT_CASES]
)
def test_bad_plant(fn, field, values):
    refused(fn, field, *values)


# Non-finite plant values are the core's to refuse (one place checks values); they must be
# refused before a run starts, naming the matrix entry.
PLANT_VALUE_CASES = [
    ("NaN in A", dict(A=with_entry(A2, 0, 1, NAN)), "Plant.A[0][1]", ["nan"]),
    ("inf in A", dict(A=with_entry(A2, 2, 1, -INF)), "Plant.A[2][1]", ["-inf"]),
    (
        "NaN in A_nominal",
        dict(A_nominal=with_entry(A2, 1, 1, NAN)),
        "Plant.A_nominal[1][1]",
        ["nan"],
    ),
    ("inf in b", dict(b=with_item(B, 0, INF)), "Plant.b[0]", ["inf"]),
    ("NaN in c", dict(c=with_item(C, 2, NAN)), "Plant.c[2]", ["nan"]),
    ("b all zero", dict(b=np.zeros(3)), "Plant.b", ["0.0, 0.0, 0.0"]),
    # 1/(g^T b) ~ 1e186: u ~ 1e188 would overflow u^2 in the metrics while b u stays moderate.
    ("b badly scaled", dict(b=[0.0, 0.0, 1.7e-188]), "design.g", ["badly scaled", "e-186"]),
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
    with pytest.raises(ConfigError) as info:  # the core names its own paths (plant.a[0][1])
        frsmc._frsmc.validate(config)
    assert frsmc.schema.user_field(info.value.field, "python") == field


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
        "tuner.rules",
        ["4 rows", "2 rows"],
    ),
    (
        "rules: ragged",
        lambda: FuzzyTuner(rules=[PAPER_RULES[0][:3], *PAPER_RULES[1:]]),
        "tuner.rules[0]",
        ["3"],
    ),
    (
        "rules: index out of range",
        lambda: FuzzyTuner(rules=rules_with(1, 2, 9)),
        "tuner.rules[1][2]",
        ["9"],
    ),
    (
        "rules: negative index",
        lambda: FuzzyTuner(rules=rules_with(0, 4, -1)),
        "tuner.rules[0][4]",
        ["-1"],
    ),
    (
        "rules: fractional index",
        lambda: FuzzyTuner(rules=rules_with(3, 0, 2.5)),
        "tuner.rules[3][0]",
        ["2.5"],
    ),
    (
        "rules: not numbers",
        lambda: FuzzyTuner(rules=rules_with(2, 2, "PB")),
        "tuner.rules[2][2]",
        ["'PB'"],
    ),
    ("rules: NaN", lambda: FuzzyTuner(rules=rules_with(2, 1, NAN)), "tuner.rules[2][1]", ["nan"]),
    ("g_sets: NaN", lambda: FuzzyTuner(g_sets=[[NAN, 0.0, 0.3]] * 4), "tuner.g_sets[0]", ["nan"]),
    (
        "dk_sets: inf",
        lambda: FuzzyTuner(dk_sets=[[0.0, 0.5, INF]] * 7),
        "tuner.dk_sets[0]",
        ["inf"],
    ),
    (
        "dg_sets: unordered triangle",
        lambda: FuzzyTuner(dg_sets=[[0.5, 0.0, 1.0]] * 5),
        "tuner.dg_sets[0]",
        ["0.5, 0, 1"],
    ),
    ("g_sets: (m, 2)", lambda: FuzzyTuner(g_sets=[[0.0, 1.0]] * 4), "tuner.g_sets", ["(4, 2)"]),
    (
        "g_sets: too many",
        lambda: FuzzyTuner(g_sets=[[0.0, 0.5, 1.0]] * 10, rules=[[3] * 5] * 10),
        "tuner.g_sets",
        ["10"],
    ),
    ("g_sets: empty", lambda: FuzzyTuner(g_sets=[]), "tuner.g_sets", ["(0,)"]),
    (
        "g_universe: reversed",
        lambda: FuzzyTuner(g_universe=(1.0, 0.0)),
        "tuner.g_universe",
        ["1, 0"],
    ),
    ("dg_universe: NaN", lambda: FuzzyTuner(dg_universe=(NAN, 1.0)), "tuner.dg_universe", ["nan"]),
    (
        "dk_universe: 3 numbers",
        lambda: FuzzyTuner(dk_universe=(0.0, 1.0, 2.0)),
        "tuner.dk_universe",
        ["3"],
    ),
    ("dk_scale: NaN", lambda: FuzzyTuner(dk_scale=NAN), "tuner.dk_scale", ["nan"]),
    ("sigma_scale: negative", lambda: FuzzyTuner(sigma_scale=-2.0), "tuner.sigma_scale", ["-2"]),
    ("dsigma_scale: zero", lambda: FuzzyTuner(dsigma_scale=0.0), "tuner.dsigma_scale", ["0"]),
    ("dk_scale: a string", lambda: FuzzyTuner(dk_scale="x"), "tuner.dk_scale", ["'x'"]),
    ("defuzzifier: unknown", lambda: FuzzyTuner(defuzzifier="mean"), "tuner.defuzzifier", ["mean"]),
    ("evaluate: not numbers", lambda: FuzzyTuner().evaluate("a", 0.0), "g", ["'a'"]),
    (
        "evaluate: shapes do not broadcast",
        lambda: FuzzyTuner().evaluate(np.ones(3), np.ones(2)),
        "dg",
        ["(2,)", "(3,)"],
    ),
    # issue 9: NaN is no input; the rule base answered 0.0 for it
    ("evaluate: NaN", lambda: FuzzyTuner().evaluate(NAN, 0.0), "g", ["nan"]),
    ("evaluate: NaN in dg", lambda: FuzzyTuner().evaluate([0.1, 0.2], [0.0, NAN]), "dg", ["nan"]),
    (
        "evaluate: numpy complex",
        lambda: FuzzyTuner().evaluate(np.complex128(0.5 + 1j), 0.0),
        "g",
        ["j"],
    ),
    ("evaluate: strings", lambda: FuzzyTuner().evaluate(["0.5"], [0.0]), "g", ["'0.5'"]),
    ("delta_k: None", lambda: FuzzyTuner().delta_k(None, 0.0), "abs_sigma", ["None"]),
    ("delta_k: NaN", lambda: FuzzyTuner().delta_k(0.1, NAN), "delta_abs_sigma", ["nan"]),
    (
        "rules: a 400-digit index",
        lambda: FuzzyTuner(rules=rules_with(0, 0, 10**400)),
        "tuner.rules[0][0]",
        ["1e+400"],
    ),
    (
        "dk_scale: numpy bool",
        lambda: FuzzyTuner(dk_scale=np.bool_(True)),
        "tuner.dk_scale",
        ["True"],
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
    native_refused(lambda: frsmc._frsmc.simulate(config), "law.gain.tuner.rules[1][1]", "42")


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
    ("fixed gain negative", dict(gain=-0.75), "gain.k", ["-0.75"]),
    ("fixed gain NaN", dict(gain=NAN), "gain.k", ["nan"]),
    ("fixed gain inf", dict(gain=INF), "gain.k", ["inf"]),
    ("bound gain alpha NaN", dict(gain=BoundGain([0.1, NAN, 0.0])), "gain.alpha[1]", ["nan"]),
    (
        "bound gain alpha negative",
        dict(gain=BoundGain([0.1, 0.2, -0.3])),
        "gain.alpha[2]",
        ["-0.3"],
    ),
    ("bound gain alpha wrong length", dict(gain=BoundGain([0.1, 0.2])), "gain.alpha", ["2"]),
    (
        "bound gain alpha_w negative",
        dict(gain=BoundGain([0, 0, 0], alpha_w=-1.25)),
        "gain.alpha_w",
        ["-1.25"],
    ),
    (
        "bound gain alpha_0 NaN",
        dict(gain=BoundGain([0, 0, 0], alpha_0=NAN)),
        "gain.alpha_0",
        ["nan"],
    ),
    ("k_min > k_max", dict(k_min=7.5, k_max=2.5), "gain.k_max", ["7.5", "2.5"]),
    ("k_min negative", dict(k_min=-1.5), "gain.k_min", ["-1.5"]),
    ("k_min NaN", dict(k_min=NAN), "gain.k_min", ["nan"]),
    ("k_max NaN", dict(k_max=NAN), "gain.k_max", ["nan"]),
    ("k_max inf", dict(k_max=INF), "gain.k_max", ["inf"]),
    ("k0 NaN", dict(k0=NAN), "gain.k0", ["nan"]),
    ("k0 above k_max", dict(k0=75.0), "gain.k0", ["75"]),
    ("no tuner for a fuzzy gain", dict(tuner=None), "tuner", ["gain="]),
    ("tuner of the wrong type", dict(tuner="paper"), "tuner", ["str"]),
    # switching and actuator
    ("boundary layer negative", dict(boundary_layer=-0.1), "switching.phi", ["-0.1"]),
    ("boundary layer zero", dict(boundary_layer=0.0), "switching.phi", ["0"]),
    ("boundary layer NaN", dict(boundary_layer=NAN), "switching.phi", ["nan"]),
    ("max_abs_u negative", dict(max_abs_u=-2.5), "max_abs_u", ["-2.5"]),
    ("max_rate_u NaN", dict(max_rate_u=NAN), "max_rate_u", ["nan"]),
    # initial state
    ("x0 NaN", dict(x0=[0.0, NAN, 0.0]), "x0[1]", ["nan"]),
    ("x0 inf", dict(x0=[0.0, 0.0, -INF]), "x0[2]", ["-inf"]),
    ("x0 wrong length", dict(x0=[0.0, 0.0]), "x0", ["length 2"]),
    ("x0 empty", dict(x0=[]), "x0", ["(0,)"]),
    ("x0 2-D", dict(x0=np.zeros((3, 3))), "x0", ["(3, 3)"]),
    # references
    (
        "reference amplitude NaN",
        dict(reference=RaisedSine(NAN, 35.0)),
        "reference.amplitude",
        ["nan"],
    ),
    ("reference duration zero", dict(reference=RaisedSine(1.0, 0.0)), "reference.duration", ["0"]),
    (
        "reference duration negative",
        dict(reference=RaisedSine(1.0, -35.0)),
        "reference.duration",
        ["-35"],
    ),
    (
        "reference hold inf",
        dict(reference=RaisedSine(1.0, 35.0, hold=INF)),
        "reference.hold",
        ["inf"],
    ),
    ("reference step value inf", dict(reference=StepReference(INF)), "reference.value", ["inf"]),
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
        "disturbances[0].amplitude",
        ["nan"],
    ),
    (
        "current state out of range",
        dict(disturbances=[OceanCurrent([0.54, 0.1, 0.0], 0.5, state=5)]),
        "disturbances[0].state",
        ["5"],
    ),
    (
        "current state negative",
        dict(disturbances=[OceanCurrent([0.54, 0.1, 0.0], 0.5, state=-1)]),
        "disturbances[0].state",
        ["-1"],
    ),
    (
        "pulse end inf",
        dict(disturbances=[ProfileDisturbance([0.05, 0, 0], Pulse(100.0, INF))]),
        "disturbances[0].profile.end",
        ["inf"],
    ),
    (
        "pulse ends before it starts",
        dict(disturbances=[ProfileDisturbance([0.05, 0, 0], Pulse(120.0, 100.0))]),
        "disturbances[0].profile.end",
        ["100", "120"],
    ),
    (
        "sum of sines lengths differ",
        dict(disturbances=[ProfileDisturbance([0.05, 0, 0], SumOfSines([1.0, 2.0], [1.0]))]),
        "disturbances[0].profile.omegas",
        ["length 1"],
    ),
    ("disturbance of the wrong type", dict(disturbances=[3]), "disturbances[0]", ["3"]),
    # designs handed to a scenario
    ("g orthogonal to b", dict(design=ORTHOGONAL), "design.g", ["g^T b", "1.25"]),
    (
        "design g NaN",
        dict(design=types.SimpleNamespace(g=np.array([NAN, 1.0, 0.0]), lam=1.0)),
        "design.g[0]",
        ["nan"],
    ),
    (
        "design lambda inf",
        dict(design=types.SimpleNamespace(g=np.array([0.0, 1.0, -1.0]), lam=INF)),
        "design.lam",
        ["inf"],
    ),
    (
        "design g wrong length",
        dict(design=types.SimpleNamespace(g=np.array([1.0, 1.0]), lam=0.0)),
        "design.g",
        ["length 2"],
    ),
    (
        "design kind unknown",
        dict(design=types.SimpleNamespace(g=np.array([0.0, -1.0, 0.0]), lam=0.0, kind="foo")),
        "design.kind",
        ["foo"],
    ),
    (
        "classic design with lambda",
        dict(design=types.SimpleNamespace(g=np.array([0.0, -1.0, 0.0]), lam=2.5, kind="classic")),
        "design.lam",
        ["2.5"],
    ),
    ("design of the wrong type", dict(design="root locus"), "design", ["str"]),
    # keywords and types
    ("unknown override", dict(t_finale=10.0), "t_finale", ["unknown"]),
    ("gain a string", dict(gain="big"), "gain", ["'big'"]),
    ("gain a bool", dict(gain=True), "gain", ["True"]),
    ("gain a numpy bool", dict(gain=np.bool_(True)), "gain", ["True"]),
    ("plant an array", dict(plant=np.eye(3)), "plant", ["ndarray"]),
    ("design None", dict(design=None), "design", ["NoneType"]),
    ("reference None", dict(reference=None), "reference", ["None"]),
    ("disturbances a number", dict(disturbances=3), "disturbances", ["3"]),
    ("disturbances a string", dict(disturbances="current"), "disturbances", ["'current'"]),
    # issue 15: strings, numpy bools and complex numbers are not numbers; "False" is no flag
    ("dt a numeric string", dict(dt="0.001"), "dt", ["'0.001'"]),
    ("dt a numpy bool", dict(dt=np.bool_(True)), "dt", ["True"]),
    ("dt a numpy complex", dict(dt=np.complex128(1e-3 + 1e-4j)), "dt", ["j"]),
    ("sampled a string", dict(sampled="False"), "sampled", ["'False'"]),
    ("sampled a number", dict(sampled=1), "sampled", ["1"]),
    ("x0 complex", dict(x0=np.array([0.0, 0.0, 1j])), "x0", ["j"]),
    ("x0 of strings", dict(x0=["0", "0", "0"]), "x0", ["'0'"]),
    # issue 15: numbers beyond a float, or a counter, are refused without a 300-digit message
    ("dt a 400-digit integer", dict(dt=10**400), "dt", ["1e+400"]),
    ("record_every beyond 2**63", dict(record_every=10**30), "record_every", ["1e+30"]),
    ("max_record_bytes of 300 digits", dict(max_record_bytes=10**300), "max_record_bytes", []),
    (
        "state index beyond 2**63",
        dict(disturbances=[OceanCurrent([0, 0, 0], 0.5, state=2**70)]),
        "disturbances[0].state",
        [],
    ),
    # issue 15: labels of the wrong length are refused, not padded
    ("state_names too short", dict(state_names=("v", "r")), "state_names", ["2"]),
    ("state_units too long", dict(state_units=("a", "b", "c", "d")), "state_units", ["4"]),
    ("state_names not strings", dict(state_names=(1, 2, 3)), "state_names", ["1"]),
    ("name not a string", dict(name=3), "name", ["3"]),
    # issue 9: the sum types; an old keyword that would be ignored is refused
    ("tuner with a fixed gain", dict(gain=2.0, tuner=FuzzyTuner()), "tuner", ["FixedGain"]),
    ("k_max with a bound gain", dict(gain=BoundGain([0, 0, 0]), k_max=5.0), "k_max", ["BoundGain"]),
    ("FuzzyGain with a bad k_max", dict(gain=frsmc.FuzzyGain(k_max=-1.0)), "gain.k_max", ["-1"]),
    ("FixedGain a string", dict(gain=frsmc.FixedGain("2")), "gain.k", ["'2'"]),
    ("BoundaryLayer zero", dict(switching=frsmc.BoundaryLayer(0.0)), "switching.phi", ["0"]),
    ("switching a number", dict(switching="sgn"), "switching.phi", ["'sgn'"]),
    (
        "both spellings of the switching",
        dict(switching=frsmc.Sign(), boundary_layer=0.1),
        "boundary_layer",
        ["switching="],
    ),
    # issue 15: a to_config() that nests without bound would exhaust the native stack
    (
        "a reference nested 20 000 deep",
        dict(reference=types.SimpleNamespace(to_config=lambda: _deep(20_000))),
        "reference",
        ["deeper"],
    ),
]


@pytest.mark.parametrize(
    ("overrides", "field", "values"), [pytest.param(o, fld, v, id=i) for i, o, fld, v in SIM_CASES]
)
def test_bad_simulation(short, overrides, field, values):
    refused(lambda: frsmc.simulate(short, **overrides), field, *values)


def test_a_run_too_long_to_hold_is_refused_at_once_with_the_size_it_needs(short):
    """1e7 s at 1 ms recorded at every step is 1e10 + 1 samples of 12 values (t, 3 states,
    8 signals): 960 GB. The core's record.max_bytes check must refuse it before allocating
    anything (an attempt would exhaust memory, or run for hours)."""
    samples = 10**10 + 1
    need = samples * (1 + 3 + 8) * 8
    exc = refused(
        lambda: frsmc.simulate(short, t_final=1e7, dt=1e-3, record_every=1),
        "record_every",
        str(samples),
        str(need),
        str(4 << 30),
    )
    assert "960000000096" in str(exc)
    # The native check is the same one, before anything runs.
    config = frsmc.scenario.to_config(short.replace(t_final=1e7))
    native_refused(lambda: frsmc._frsmc.validate(config), "record", str(need))


def test_a_scenario_needs_a_plant():
    refused(
        lambda: frsmc.Scenario(plant=A2, design=None, reference=RaisedSine(1.0, 35.0)),
        "plant",
        "ndarray",
    )


def test_simulate_needs_a_scenario():
    refused(lambda: frsmc.simulate({"plant": None}), "scenario", "dict")


# ------------------------------------------------------------------ the paper's scenarios

# issue 9: accepted on main, they failed later naming plant.a[0][0] or
# disturbances[0].amplitude, or (eta = -1, a vehicle going backwards) diverged at t = 47 s.
PAPER_CASES = [
    ("eta NaN", lambda: paper_steering(eta=NAN), "eta", ["nan"]),
    ("eta inf", lambda: paper_steering(eta=INF), "eta", ["inf"]),
    ("eta -1: backwards, outside the model", lambda: paper_steering(eta=-1.0), "eta", ["-1"]),
    ("eta 0", lambda: paper_steering(eta=0.0), "eta", ["0"]),
    ("eta a string", lambda: paper_steering(eta="2"), "eta", ["'2'"]),
    ("current inf", lambda: paper_steering(current=INF), "current", ["inf"]),
    ("current NaN", lambda: paper_steering(current=NAN), "current", ["nan"]),
    ("current negative", lambda: paper_steering(current=-0.5), "current", ["-0.5"]),
    ("diving da11 NaN", lambda: paper_diving(da11=NAN), "da11", ["nan"]),
    ("diving da11 inf", lambda: paper_diving(da11=-INF), "da11", ["-inf"]),
    ("diving eta -1", lambda: paper_diving(eta=-1.0), "eta", ["-1"]),
    ("diving eta NaN", lambda: paper_diving(eta=NAN), "eta", ["nan"]),
]


@pytest.mark.parametrize(
    ("fn", "field", "values"), [pytest.param(f, fld, v, id=i) for i, f, fld, v in PAPER_CASES]
)
def test_bad_paper_scenario(fn, field, values):
    refused(fn, field, *values)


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
    """The native module on its own names the core's paths (there is no user's name)."""
    config = native_config(short)
    edit(config)
    native_refused(lambda: frsmc._frsmc.validate(config), field, *values)
    native_refused(lambda: frsmc._frsmc.simulate(config), field, *values)


@pytest.mark.parametrize(
    ("config", "shown"), [(None, "None"), (3, "int"), ("plant", "str"), ([1, 2], "list")]
)
def test_native_config_of_the_wrong_type(config, shown):
    native_refused(lambda: frsmc._frsmc.validate(config), "config", shown)


# ------------------------------------------------------------------ TOML scenario files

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
        "disturbances[0].vectr",
        [],
    ),
    (
        "unknown simulation key",
        toml_edit("dt = 0.001\n", "dt = 0.001\nstep = 1\n"),
        "simulation.step",
        [],
    ),
    ("dt nan", toml_edit("dt = 0.001\n", "dt = nan\n"), "simulation.dt", ["nan"]),
    ("dt negative", toml_edit("dt = 0.001\n", "dt = -0.002\n"), "simulation.dt", ["-0.002"]),
    ("dt a string", toml_edit("dt = 0.001\n", 'dt = "1 ms"\n'), "simulation.dt", ["1 ms"]),
    (
        "t_final inf",
        toml_edit("t_final = 60.0\n", "t_final = inf\n"),
        "simulation.t_final",
        ["inf"],
    ),
    (
        "t_final not a multiple of dt",
        toml_edit("t_final = 60.0\n", "t_final = 60.0005\n"),
        "simulation.t_final",
        ["60.0005"],
    ),
    (
        "sample time not a multiple of dt",
        toml_edit("sample_time = 0.01 ", "sample_time = 0.0125 "),
        "controller.sample_time",
        ["0.0125"],
    ),
    (
        "A with inf",
        toml_edit("A = [[-0.54, 0.8, 0.0]", "A = [[-0.54, inf, 0.0]"),
        "plant.A[0][1]",
        ["inf"],
    ),
    ("b too short", toml_edit("b = [0.12, -0.15, 0.0]", "b = [0.12, -0.15]"), "plant.b", ["2"]),
    ("zeta above 1", toml_edit("zeta = 0.95", "zeta = 1.2"), "design.zeta", ["1.2"]),
    ("wn zero", toml_edit("wn = 7.0", "wn = 0.0"), "design.wn", ["0"]),
    (
        "unknown design method",
        toml_edit('method = "root_locus"', 'method = "design.method"'),
        "design.method",
        [],
    ),
    ("k_min > k_max", toml_edit("k_min = 0.0", "k_min = 60.0"), "controller.gain.k_max", ["60"]),
    (
        "boundary layer negative",
        toml_edit("boundary_layer = 0.05", "boundary_layer = -0.05"),
        "controller.boundary_layer",
        ["-0.05"],
    ),
    (
        "malformed rule table",
        toml_edit("[tuner]\n", "[tuner]\nrules = [[1, 2, 3], [4]]\n"),
        "tuner.rules",
        [],
    ),
    (
        "rule index out of range",
        toml_edit(
            "[tuner]\n",
            "[tuner]\nrules = [[1, 2, 3, 4, 4], [2, 3, 4, 4, 5], [3, 4, 5, 5, 6], "
            "[4, 5, 5, 5, 60]]\n",
        ),
        "tuner.rules[3][4]",
        ["60"],
    ),
    (
        "current amplitude nan",
        toml_edit("amplitude = 0.5\n", "amplitude = nan\n"),
        "disturbances[0].amplitude",
        ["nan"],
    ),
    (
        "unknown state name",
        toml_edit('state = "psi"', 'state = "yaw"'),
        "disturbances[0].state",
        ["yaw"],
    ),
    ("not TOML", "[plant\nA = ", "file", []),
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
    refused(lambda: scenario_file.load_scenario(missing), "file", "nope.toml")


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
    ("unknown override", dict(t_finale=1.0), "scenarios[0].t_finale", ["unknown"]),
    ("bad override value", dict(dt=-0.0025), "scenarios[0].dt", ["-0.0025"]),
    ("override NaN", dict(boundary_layer=NAN), "scenarios[0].switching.phi", ["nan"]),
    (
        "a run too long to hold",
        dict(record="full", t_final=1e7),
        "scenarios[0].record_every",
        ["960000000096"],
    ),
]


@pytest.mark.parametrize(
    ("kwargs", "field", "values"), [pytest.param(k, fld, v, id=i) for i, k, fld, v in BATCH_CASES]
)
def test_bad_batch_arguments(short, kwargs, field, values):
    refused(lambda: frsmc.simulate_batch([short, short], **kwargs), field, *values)


def test_a_bad_run_in_a_batch_is_named_by_its_index_before_anything_runs(short):
    runs = [short, short, short.replace(x0=[0.0, NAN, 0.0])]
    refused(lambda: frsmc.simulate_batch(runs), "scenarios[2].x0[1]", "nan")
    refused(lambda: frsmc.simulate_batch([short, 3]), "scenarios[1].scenario", "int")
    refused(lambda: frsmc.simulate_batch(short), "scenarios", "one Scenario")
    refused(
        lambda: frsmc.simulate_batch([short, short.replace(design=ORTHOGONAL)]),
        "scenarios[1].design.g",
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


# ------------------------------------------------------------------ fields named as written
# (moved here from the former test_api_errors.py)


def test_a_plant_entry_is_named_as_the_caller_wrote_it(short):
    """NaN in ``Plant(A=...)`` is ``Plant.A[1][2]`` from Python (the core calls it
    ``plant.a[1][2]``), and ``plant.A[1][2]`` from a TOML file."""
    A = A2.copy()
    A[1, 2] = NAN
    refused(lambda: frsmc.simulate(short, plant=Plant(A, B, C, A_nominal=A2)), "Plant.A[1][2]")
    toml = STEERING_TOML.replace("[0.0, 1.0, 0.0]]", "[0.0, 1.0, 0.0]]", 1)
    row = "A = [[-0.54, 0.8, 0.0], [-0.1, -1.08, 0.0]"
    assert row in toml
    text = toml.replace(row, "A = [[-0.54, 0.8, 0.0], [-0.1, -1.08, nan]")
    refused(lambda: scenario_file.loads_scenario(text), "plant.A[1][2]", "nan")


def test_bad_fields_at_construction_are_reported_the_same_way():
    s = paper_diving()
    refused(lambda: frsmc.simulate(s.replace(dt=-1.0)), "dt", "-1")
    refused(
        lambda: frsmc.Scenario(plant="diving", design=s.design, reference=s.reference),
        "plant",
        "str",
    )


def test_bad_signal_values_are_named_by_their_place(short):
    refused(
        lambda: frsmc.simulate(short, reference=RaisedSine("big", 35.0)),
        "reference.amplitude",
        "'big'",
    )
    refused(
        lambda: frsmc.simulate(short, reference=RaisedSine(1.0, -35.0)),
        "reference.duration",
        "-35",
    )
    current = OceanCurrent([0.5, 0.1, 0.0], 0.5, state=1.5)
    refused(lambda: frsmc.simulate(short, disturbances=(current,)), "disturbances[0].state", "1.5")
    refused(
        lambda: frsmc.simulate(
            short,
            disturbances=(ProfileDisturbance([0.05, 0, 0], "pulse"),),  # type: ignore[arg-type]
        ),
        "disturbances[0].profile",
        "'pulse'",
    )


def test_core_cross_references_are_in_the_callers_words(short):
    exc = refused(lambda: frsmc.simulate(short, k_min=10.0, k_max=5.0), "gain.k_max", "5")
    assert "gain.k_min = 10" in str(exc) and "law." not in str(exc)
    exc = refused(lambda: frsmc.simulate(short, sample_time=0.0105), "sample_time", "0.0105")
    assert "of dt = 0.001" in str(exc) and "solver." not in str(exc)


def test_record_memory_limit_names_the_scenario_fields(short):
    s = paper_steering()
    exc = refused(lambda: frsmc.simulate(s, max_record_bytes=1000), "record_every")
    # 60001 samples of t, 3 states and 8 signals, 8 bytes each.
    assert "5760096 bytes" in str(exc) and "max_record_bytes = 1000" in str(exc)
    assert "record.max_bytes" not in str(exc)
    # The same run, decimated, fits.
    assert frsmc.simulate(s, max_record_bytes=10**6, record_every=100).t.shape == (601,)
    refused(lambda: frsmc.simulate(s, max_record_bytes=0), "max_record_bytes", "0")


def test_batch_error_names_the_run_and_the_scenario_field():
    s = paper_steering(t_final=1.0)
    exc = refused(lambda: frsmc.simulate_batch([s, s.replace(dt=-1.0)]), "scenarios[1].dt")
    assert str(exc).startswith("scenarios[1]: dt:") and "-1" in str(exc)


def test_a_diverging_run_under_a_tighter_bound_stops_earlier(short):
    s = unstable(short)
    with pytest.raises(frsmc.DivergenceError) as loose:
        no_panic(lambda: frsmc.simulate(s))
    with pytest.raises(frsmc.DivergenceError) as tight:
        no_panic(lambda: frsmc.simulate(s, divergence_bound=1e3))
    assert type(tight.value) is frsmc.DivergenceError  # not a pyo3 PanicException
    assert tight.value.t < loose.value.t
    assert max(abs(v) for v in tight.value.state) > 1e3
    assert "divergence_bound" in str(loose.value)


def test_a_valid_fast_fourth_order_design_is_not_refused_for_its_large_g():
    """issue 15: g^T b = 1 exactly, but |g| |b| ~ 3e12 made a norm-relative tolerance call it
    zero; the tolerance is the rounding of the dot product itself."""
    A = np.array(
        [
            [-0.78191, -0.61043, 0.0, 0.28206],
            [-4.50289, -1.23627, 0.0, -1.59581],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, -4.0],
        ]
    )
    b, c = np.array([0.0, 0.0, 0.0, 4.0]), np.array([0.0, 0.0, 1.0, 0.0])
    poles = [-1500.0, -1550.0, -1600.0, -1650.0]
    d = frsmc.place_surface(A, b, c, poles=poles)
    assert d.gb == pytest.approx(1.0) and np.linalg.norm(d.g) * np.linalg.norm(b) > 1e12
    # eig() of the cluster is itself sensitive (about 5e-4 here); the characteristic
    # polynomial, normalised by the poles' scale, is what the design checks.
    rho = 1650.0
    np.testing.assert_allclose(
        np.poly(np.linalg.eigvals(d.a_eq) / rho).real, np.poly(np.array(poles) / rho), atol=1e-6
    )


# ------------------------------------------------------------------ the command line, in process


def run_cli(*args: str) -> int:
    from frsmc import cli as cli_mod

    return no_panic(lambda: cli_mod.main(list(args)))


@pytest.fixture()
def small_toml(tmp_path: Path) -> Path:
    path = tmp_path / "small.toml"
    path.write_text(re.sub(r"t_final = [0-9.]+", "t_final = 0.5", STEERING_TOML), encoding="utf-8")
    return path


@pytest.mark.parametrize("dpi", ["0", "9", "100000", "1.5"])
def test_run_and_reproduce_refuse_a_bad_dpi(tmp_path, small_toml, capsys, dpi):
    try:
        code = run_cli("run", str(small_toml), "--out", str(tmp_path / "o"), "--dpi", dpi)
    except SystemExit as exc:  # argparse refuses a non-integer itself
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert "dpi" in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


def test_reproduce_refuses_a_bad_dpi_before_running(tmp_path, capsys):
    assert run_cli("reproduce", "--out", str(tmp_path / "o"), "--dpi", "100000", "--quiet") == 2
    assert "dpi: must be at most 1200" in capsys.readouterr().err


def test_deeply_nested_and_non_utf8_files_are_exit_2(tmp_path, capsys):
    deep = tmp_path / "deep.toml"
    deep.write_text("x = " + "[" * 100_000 + "]" * 100_000 + "\n", encoding="utf-8")
    assert run_cli("run", str(deep), "--out", str(tmp_path / "o"), "--quiet") == 2
    assert "nest too deeply" in capsys.readouterr().err
    latin = tmp_path / "latin1.toml"
    latin.write_bytes(STEERING_TOML.replace('name = "', 'name = "caf\u00e9 ').encode("latin-1"))
    assert run_cli("design", str(latin)) == 2
    assert "not UTF-8" in capsys.readouterr().err


@pytest.mark.parametrize("name", ["a$b", "$\\frac$", "end\\", "x_$^$"])
def test_a_mathtext_breaking_name_is_drawn_as_written(tmp_path, small_toml, name):
    text = small_toml.read_text(encoding="utf-8")
    text = re.sub(r'^name = ".*"$', lambda _: f"name = {json_str(name)}", text, count=1, flags=re.M)
    text = text.replace(
        'state_names = ["v", "r", "psi"]', f'state_names = ["v", {json_str(name)}, "psi"]'
    )
    small_toml.write_text(text, encoding="utf-8")
    assert run_cli("run", str(small_toml), "--out", str(tmp_path / "o"), "--quiet") == 0


def json_str(s: str) -> str:
    import json

    return json.dumps(s)


def test_run_does_not_write_through_planted_links(tmp_path, small_toml, capsys):
    out = tmp_path / "o"
    out.mkdir()
    victim = tmp_path / "victim.txt"
    victim.write_text("precious", encoding="utf-8")
    (out / "timeseries.csv").symlink_to(victim)
    (out / "scenario.toml").symlink_to(victim)
    assert run_cli("run", str(small_toml), "--out", str(out), "--quiet") == 2
    assert "--force" in capsys.readouterr().err
    assert victim.read_text(encoding="utf-8") == "precious"
    assert run_cli("run", str(small_toml), "--out", str(out), "--quiet", "--force") == 0
    assert victim.read_text(encoding="utf-8") == "precious"  # the links were replaced
    assert not (out / "timeseries.csv").is_symlink() and not (out / "scenario.toml").is_symlink()
    assert (out / "scenario.toml").read_text(encoding="utf-8") == small_toml.read_text("utf-8")


def test_csv_header_quotes_names_with_commas_quotes_and_line_breaks(tmp_path, small_toml):
    import csv

    names = ["v, sway", 'r "yaw"', "psi\nheading"]  # the current is seen under state 2
    text = (
        small_toml.read_text(encoding="utf-8")
        .replace(
            'state_names = ["v", "r", "psi"]',
            "state_names = [" + ", ".join(map(json_str, names)) + "]",
        )
        .replace('state = "psi"', "state = 2")
    )
    small_toml.write_text(text, encoding="utf-8")
    assert run_cli("run", str(small_toml), "--out", str(tmp_path / "o"), "--quiet") == 0
    with open(tmp_path / "o" / "timeseries.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    units = ["m/s", "rad/s", "rad"]  # the header carries each column's unit in brackets
    assert rows[0][:4] == ["t [s]", *(f"{n} [{u}]" for n, u in zip(names, units, strict=True))]
    assert all(len(r) == len(rows[0]) for r in rows)


def test_ctrl_c_in_the_cli_is_exit_130_with_one_line(tmp_path, small_toml, capsys, monkeypatch):
    import sys

    simulate_mod = sys.modules["frsmc.simulate"]  # the attribute frsmc.simulate is the function

    def interrupted(*_: Any, **__: Any) -> Any:
        raise KeyboardInterrupt

    monkeypatch.setattr(simulate_mod, "simulate", interrupted)
    assert run_cli("run", str(small_toml), "--out", str(tmp_path / "o"), "--quiet") == 130
    err = capsys.readouterr().err
    assert err == "frsmc run: interrupted\n"


def test_a_tuner_beside_a_fixed_gain_is_refused_not_ignored():
    """issue 9: Scenario(tuner=..., gain=2.0) silently ran the fixed gain."""
    s = paper_steering(t_final=1.0)
    exc = refused(
        lambda: frsmc.Scenario(
            plant=s.plant, design=s.design, reference=s.reference, tuner=FuzzyTuner(), gain=2.0
        ),
        "tuner",
        "FixedGain",
    )
    assert "FuzzyGain(tuner=...)" in str(exc)
    # the new spelling, and the old one without a conflict, both work
    assert (
        frsmc.Scenario(
            plant=s.plant, design=s.design, reference=s.reference, gain=frsmc.FixedGain(2.0)
        ).tuner
        is None
    )
    old = frsmc.Scenario(plant=s.plant, design=s.design, reference=s.reference, k_max=7.0)
    assert old.gain == frsmc.FuzzyGain(k_max=7.0) and old.k_max == 7.0
