"""Property-based tests of the Python API (issue 6), with hypothesis.

Random finite and non-finite floats go into ``Plant``, ``simulate`` (steps, lengths, gains,
boundary layer, initial state, references, disturbances), the surface designs and
``FuzzyTuner``. Each call must end in exactly one of:

- a result whose metrics are numbers (``settling_time`` may be ``inf``, nothing is NaN) and
  whose arrays are finite;
- a :class:`frsmc.ConfigError` (a ``ValueError``) with a message that names a field;
- a :class:`frsmc.DivergenceError` with a finite time and the state.

Anything else (a ``PanicException``, another exception, a warning, a NaN in a result) fails.

Every example first draws ``bad``: when False all values come from sensible ranges (so that
about half of the examples run or design something), when True NaN, infinities and
out-of-range values are mixed in. ``FRSMC_HYPOTHESIS_EXAMPLES`` sets the number of examples
(50 by default; docs/robustness.md has the long run).
"""

from __future__ import annotations

import math
import os
import shutil
import tempfile
from typing import Any

import frsmc
import frsmc.paper
import numpy as np
import pytest
from frsmc import ConfigError, DivergenceError, FuzzyTuner
from frsmc.paper import paper_diving, paper_steering, steering_matrix
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.configuration import set_hypothesis_home_dir

# No example database: tests write nothing outside tmp_path.
SETTINGS = settings(
    max_examples=int(os.environ.get("FRSMC_HYPOTHESIS_EXAMPLES", "50")),
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)


# Hypothesis caches constants under ./.hypothesis even without an example database (from
# collection on); keep that in a temporary directory, removed when the module is done.
_HOME = tempfile.mkdtemp(prefix="frsmc-hypothesis-")
set_hypothesis_home_dir(_HOME)


@pytest.fixture(autouse=True, scope="module")
def _hypothesis_home() -> Any:
    yield
    shutil.rmtree(_HOME, ignore_errors=True)


NON_FINITE = st.sampled_from([math.nan, math.inf, -math.inf])
ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True)
DT = st.sampled_from([1e-3, 2e-3, 5e-3])
A2 = steering_matrix(2.0)
B2 = [0.12, -0.15, 0.0]
C2 = [0.0, 0.0, 1.0]


def mostly(strategy: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    """Usually a value from ``strategy``, sometimes NaN or an infinity, sometimes any float."""
    return st.one_of(strategy, strategy, NON_FINITE, ANY_FLOAT)


class Values:
    """Draws from sensible strategies, or (``bad``) from :func:`mostly` of them."""

    def __init__(self, draw: st.DrawFn) -> None:
        self.draw = draw
        self.bad = draw(st.booleans())

    def __call__(self, good: st.SearchStrategy[Any]) -> Any:
        return self.draw(mostly(good) if self.bad else good)


def outcome(fn: Any) -> str:
    """Run ``fn`` and check its outcome is one of the three allowed; return which."""
    try:
        result = fn()
    except ConfigError as exc:
        assert isinstance(exc, ValueError)
        msg = str(exc)
        assert ":" in msg and msg.split(":", 1)[0].strip(), msg
        return "refused"
    except DivergenceError as exc:
        assert math.isfinite(exc.t) and exc.t > 0.0, exc.t
        assert isinstance(exc.state, list) and len(exc.state) > 0
        assert str(exc)
        return "diverged"
    except Exception:
        raise
    except BaseException as exc:  # noqa: BLE001 - PanicException is a BaseException
        if type(exc).__name__ == "PanicException":
            raise AssertionError(f"the core panicked: {exc!r}") from None
        raise
    if isinstance(result, frsmc.SimulationResult):
        for name, v in result.metrics().items():
            assert not math.isnan(v), (name, v)
            if name != "settling_time":
                assert math.isfinite(v), (name, v)
        for name in ("t", "x", "y", "y_ref", "u", "u_nominal", "u_switch", "sigma", "k"):
            assert np.isfinite(getattr(result, name)).all(), name
    return "ok"


# ------------------------------------------------------------------ simulate


@st.composite
def run_settings(draw: st.DrawFn) -> dict[str, Any]:
    """Overrides of a short paper scenario."""
    value = Values(draw)
    dt = value(DT)
    steps = draw(st.integers(1, 3000))
    t_final = dt * steps if math.isfinite(dt) and dt > 0 else 1.0
    kw: dict[str, Any] = {"dt": dt, "t_final": value(st.just(t_final))}
    if draw(st.booleans()):
        kw["boundary_layer"] = value(st.floats(0.01, 1.0))
    if draw(st.booleans()):
        kw["gain"] = value(st.floats(0.0, 20.0))
    else:
        k_min = value(st.floats(0.0, 5.0))
        kw.update(k_min=k_min, k0=k_min, k_max=value(st.floats(5.0, 60.0)))
    if draw(st.booleans()):
        kw["x0"] = [value(st.floats(-1.0, 1.0)) for _ in range(3)]
    if draw(st.booleans()):
        kw["sample_time"] = value(st.just(dt * draw(st.integers(1, 10))))
    if draw(st.booleans()):
        kw["max_abs_u"] = value(st.floats(0.05, 2.0))
    if draw(st.booleans()):
        kw["divergence_bound"] = value(st.floats(1.0, 1e6))
    kw["record_every"] = draw(st.integers(1, 50))
    return kw


@SETTINGS
@given(
    diving=st.booleans(),
    eta=st.one_of(st.floats(1.0, 3.0), mostly(st.floats(1.0, 3.0))),
    overrides=run_settings(),
)
def test_simulate_gives_a_result_or_a_named_error(diving, eta, overrides):
    def run() -> Any:
        base = paper_diving(eta=eta) if diving else paper_steering(eta=eta)
        return frsmc.simulate(base, **overrides)

    outcome(run)


@st.composite
def signals(draw: st.DrawFn) -> dict[str, Any]:
    value = Values(draw)
    start = value(st.floats(0.0, 1.5))
    vector = [value(st.floats(-1.0, 1.0)) for _ in range(3)]
    return {
        "reference": frsmc.RaisedSine(value(st.floats(-2.0, 2.0)), value(st.floats(0.5, 50.0))),
        "disturbances": (
            frsmc.OceanCurrent(vector, value(st.floats(0.0, 2.0))),
            frsmc.ProfileDisturbance(
                vector, frsmc.Pulse(start, start + value(st.floats(0.0, 1.0)))
            ),
            frsmc.ProfileDisturbance(
                vector, frsmc.Sine(value(st.floats(-1.0, 1.0)), value(st.floats(0.0, 10.0)))
            ),
        ),
    }


@SETTINGS
@given(overrides=signals())
def test_references_and_disturbances_give_a_result_or_a_named_error(overrides):
    import warnings

    with warnings.catch_warnings():  # a heading beyond 2 pi rad warns (degrees?): legal here
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        outcome(lambda: frsmc.simulate(paper_steering(current=0.0, t_final=2.0), **overrides))


# ------------------------------------------------------------------ Plant


@st.composite
def plants(draw: st.DrawFn) -> tuple[np.ndarray, list[float], bool]:
    value = Values(draw)
    A = A2.copy()
    for _ in range(draw(st.integers(1, 3))):
        A[draw(st.integers(0, 2)), draw(st.integers(0, 2))] = value(st.floats(-3.0, 3.0))
    b = [value(st.floats(-0.3, 0.3)) for _ in range(3)]
    return A, b, draw(st.booleans())


@SETTINGS
@given(plant=plants())
def test_plants_give_a_result_or_a_named_error(plant):
    A, b, nominal = plant

    def run() -> Any:
        p = frsmc.Plant(A, b, C2, A_nominal=A2 if nominal else None)
        return frsmc.simulate(paper_steering(t_final=2.0), plant=p)

    outcome(run)


# ------------------------------------------------------------------ designs


@st.composite
def specs(draw: st.DrawFn) -> tuple[float, float, float]:
    value = Values(draw)
    return value(st.floats(0.05, 0.99)), value(st.floats(0.1, 50.0)), value(st.floats(1.0, 20.0))


@SETTINGS
@given(spec=specs(), diving=st.booleans())
def test_root_locus_design_gives_a_surface_or_a_named_error(spec, diving):
    zeta, wn, far = spec
    plant = (frsmc.paper.diving_matrix(2.0), [0.035, 0.0, 0.0], C2) if diving else (A2, B2, C2)

    def run() -> Any:
        return frsmc.root_locus_design(*plant, zeta=zeta, wn=wn, far_factor=far)

    if outcome(run) == "ok":
        d = run()
        assert 0.0 < zeta < 1.0 and wn > 0.0 and far >= 1.0
        assert np.isfinite(d.g).all() and math.isfinite(d.lam)
        assert (np.real(d.poles) < 0).all()


@st.composite
def pole_sets(draw: st.DrawFn) -> list[complex]:
    value = Values(draw)
    if draw(st.booleans()):
        return [value(st.floats(-20.0, -0.1)) for _ in range(draw(st.integers(2, 4)))]
    re, im = value(st.floats(-20.0, -0.1)), value(st.floats(0.1, 10.0))
    return [complex(re, im), complex(re, -im), value(st.floats(-20.0, -0.1))]


@SETTINGS
@given(poles=pole_sets())
def test_place_surface_gives_a_surface_or_a_named_error(poles):
    def run() -> Any:
        return frsmc.place_surface(A2, B2, C2, poles=poles)

    if outcome(run) == "ok":
        d = run()
        assert len(poles) == 3
        assert np.isfinite(d.g).all() and math.isfinite(d.lam)
        assert np.allclose(np.sort_complex(d.poles), np.sort_complex(np.array(poles)), rtol=1e-6)


# ------------------------------------------------------------------ FuzzyTuner

FLOAT_ARRAYS = st.lists(ANY_FLOAT, min_size=1, max_size=20)


@SETTINGS
@given(g=FLOAT_ARRAYS, dg=FLOAT_ARRAYS, centroid=st.booleans())
def test_tuner_output_is_in_its_universe_for_any_input(g, dg, centroid):
    tuner = FuzzyTuner(defuzzifier="centroid" if centroid else "center_average")
    n = min(len(g), len(dg))
    if np.isnan(g[:n]).any() or np.isnan(dg[:n]).any():
        # NaN is no input: refused, never answered with a number.
        with pytest.raises(ConfigError):
            tuner.evaluate(np.array(g[:n]), np.array(dg[:n]))
    else:
        out = tuner.evaluate(np.array(g[:n]), np.array(dg[:n]))
        assert out.shape == (n,)
        assert np.isfinite(out).all()
        assert ((out >= -1.0) & (out <= 1.0)).all(), out
    for a, b in zip(g[:n], dg[:n], strict=True):
        if math.isnan(a) or math.isnan(b):
            with pytest.raises(ConfigError):
                tuner.evaluate(a, b)
            with pytest.raises(ConfigError):
                tuner.delta_k(a, b)
            continue
        assert -1.0 <= tuner.evaluate(a, b) <= 1.0
        assert abs(tuner.delta_k(a, b)) <= tuner.dk_scale


@st.composite
def tuner_parts(draw: st.DrawFn) -> tuple[list[float], float, float]:
    value = Values(draw)
    centres = [value(st.floats(0.0, 1.0)) for _ in range(draw(st.integers(1, 9)))]
    if value.bad and draw(st.booleans()):
        centres = centres + [0.5] * draw(st.integers(0, 3))  # 10 or more sets
    return centres, value(st.floats(0.05, 1.0)), value(st.floats(0.1, 2.0))


@SETTINGS
@given(parts=tuner_parts())
def test_random_tuners_are_built_or_refused_by_name(parts):
    """Random G sets and scaling gains: a ConfigError, or a tuner whose output stays in its
    DK universe for any input."""
    centres, width, scale = parts

    def build() -> Any:
        sets = [[c - width, c, c + width] for c in sorted(centres)]
        return FuzzyTuner(g_sets=sets, rules=[[3, 4, 4, 5, 6]] * len(sets), sigma_scale=scale)

    if outcome(build) == "ok":
        t = build()
        x = np.array([-math.inf, -1.0, 0.0, 0.3, 1.0, math.inf])
        out = t.evaluate(x, x[::-1])
        assert np.isfinite(out).all() and ((out >= -1.0) & (out <= 1.0)).all()
