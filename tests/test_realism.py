"""Actuator and sensor realism (issue 11, item 4): the servo lag, sensor noise (seeded,
reproducible bit for bit, independent of the batch's workers and chunks), quantisation, the
computational delay, their bad input, and the REMUS 100 digital target (item 1)."""

from __future__ import annotations

import math
import warnings

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest
from frsmc import ConfigError, FrsmcWarning
from frsmc.paper import paper_steering

T = 0.01  # the paper's T


def quiet(scenario: frsmc.Scenario, **overrides: object) -> frsmc.SimulationResult:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        return frsmc.simulate(scenario, **overrides)


def short_steering(**overrides: object) -> frsmc.Scenario:
    return paper_steering(eta=2.0).replace(t_final=20.0, **overrides)


def held_nominal(s: frsmc.Scenario, x: np.ndarray, y_ref: np.ndarray) -> np.ndarray:
    """The held law's nominal part (eq. 12) from the states ``x`` (n, N) the controller read:
    ``u_o = -(g^T A_o x + lambda (c^T x - y_d)) / (g^T b)``, independent of the core."""
    p, d = s.plant, s.design
    g, lam = np.asarray(d.g), float(d.lam)
    a_o, b, c = np.asarray(p.A_nominal), np.asarray(p.b), np.asarray(p.c)
    return -(g @ a_o @ x + lam * (c @ x - y_ref)) / (g @ b)


def sample_columns(r: frsmc.SimulationResult, sample_time: float) -> np.ndarray:
    every = round(sample_time / r.scenario.dt)
    return np.arange(0, len(r), every)


# ---------------------------------------------------------------- sensors


def test_noise_statistics_match_the_setting() -> None:
    # The held law's nominal part is linear in what it read: recover the injected noise on
    # psi from it and the true state, and compare its sample statistics with the setting.
    std = 0.01
    s = paper_steering(eta=2.0).replace(
        sampled=True, discretization="held", sample_time=T, noise_std=[0.0, 0.0, std], seed=11
    )
    r = quiet(s)
    k = sample_columns(r, T)
    clean = held_nominal(s, r.x[:, k], r.y_ref[k])
    unit = np.zeros((3, 1))
    unit[2] = 1.0
    per_unit = float(held_nominal(s, unit, np.zeros(1))[0])
    noise = (r.u_nominal[k] - clean) / per_unit
    assert noise.size == 6001
    assert abs(float(np.std(noise)) / std - 1.0) < 0.04, np.std(noise)
    assert abs(float(np.mean(noise))) < 4.0 * std / math.sqrt(noise.size)
    lag1 = float(np.corrcoef(noise[:-1], noise[1:])[0, 1])
    assert abs(lag1) < 4.0 / math.sqrt(noise.size), lag1  # white
    # And the states without noise were read exactly: the residual is all on psi.
    assert float(np.max(np.abs(noise))) > 3.0 * std


def test_noise_is_bit_identical_from_its_seed_and_differs_between_seeds() -> None:
    s = short_steering(sampled=True, sample_time=T, noise_std=[0.001, 0.002, 0.005], seed=3)
    a, b = quiet(s), quiet(s)
    assert np.array_equal(a.u, b.u) and np.array_equal(a.x, b.x)
    c = quiet(s, seed=4)
    assert not np.array_equal(a.u, c.u)
    clean = quiet(s, noise_std=None)
    assert not np.array_equal(a.u, clean.u)


def test_noise_is_independent_of_workers_and_chunks() -> None:
    base = short_steering(sampled=True, sample_time=T, noise_std=[0.001, 0.002, 0.005])
    scenarios = [base.replace(seed=i, name=f"seed {i}") for i in range(6)]
    alone = [quiet(s) for s in scenarios]
    assert not np.array_equal(alone[0].u, alone[1].u)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        for workers, chunk in ((1, None), (2, None), (2, 1), (1, 4)):
            batch = frsmc.simulate_batch(
                scenarios, workers=workers, chunk_size=chunk, record="full"
            )
            assert batch.results is not None
            for ref, got in zip(alone, batch.results, strict=True):
                assert got is not None
                assert got.metrics() == ref.metrics()
                assert np.array_equal(got.u, ref.u) and np.array_equal(got.x, ref.x)


def test_quantisation_is_exact_on_the_samples() -> None:
    q = 0.01
    s = short_steering(
        sampled=True, discretization="held", sample_time=T, quantization=[0.0, 0.0, q]
    )
    r = quiet(s)
    k = sample_columns(r, T)
    read = r.x[:, k].copy()
    read[2] = q * np.round(read[2] / q)
    expect = held_nominal(s, read, r.y_ref[k])
    np.testing.assert_allclose(r.u_nominal[k], expect, rtol=1e-12, atol=1e-12)
    unquantised = held_nominal(s, r.x[:, k], r.y_ref[k])
    assert float(np.max(np.abs(r.u_nominal[k] - unquantised))) > 1e-3


def test_one_sample_delay_applies_each_computed_u_one_sample_later() -> None:
    # Closed loop, the delayed run's applied u at sample m is the u its controller computed
    # from the sample at m - 1: the held law's u_nominal of the state read then.
    s = short_steering(sampled=True, discretization="held", sample_time=T, delay=1)
    r = quiet(s)
    k = sample_columns(r, T)
    computed = held_nominal(s, r.x[:, k], r.y_ref[k])
    np.testing.assert_allclose(r.u_nominal[k][1:], computed[:-1], rtol=1e-12, atol=1e-12)
    assert r.u[0] == 0.0  # nothing goes out before the first result
    undelayed = quiet(s, delay=0)
    assert not np.array_equal(r.u, undelayed.u)


@pytest.mark.parametrize(
    ("overrides", "field"),
    [
        ({"sampled": True, "noise_std": [0.0, -0.1, 0.0]}, "noise_std[1]"),
        ({"sampled": True, "noise_std": [0.1, 0.1]}, "noise_std"),
        ({"sampled": True, "quantization": [0.0, 0.0, -1.0]}, "quantization[2]"),
        ({"sampled": True, "delay": 2}, "delay"),
        ({"sampled": True, "delay": -1}, "delay"),
        ({"noise_std": [0.0, 0.0, 0.01]}, "noise_std"),
        ({"quantization": [0.0, 0.0, 0.01]}, "quantization"),
        ({"delay": 1}, "delay"),
        ({"actuator_lag": 0.0}, "actuator_lag"),
        ({"actuator_lag": -0.1}, "actuator_lag"),
        ({"seed": -1}, "seed"),
    ],
)
def test_bad_realism_settings_are_config_errors_naming_the_field(
    overrides: dict[str, object], field: str
) -> None:
    with pytest.raises(ConfigError) as e:
        quiet(short_steering(**overrides))
    assert e.value.field == field
    assert str(e.value).startswith(field)


def test_continuous_law_refuses_noise_and_says_why() -> None:
    with pytest.raises(ConfigError, match="sampled"):
        quiet(short_steering(noise_std=[0.0, 0.0, 0.01]))


# ---------------------------------------------------------------- actuator


def test_servo_lag_filters_the_command_and_the_metrics_see_the_applied_u() -> None:
    # Under the digital law the command is held over each T, so within a sample the servo
    # answers exactly u_c + (u(kT) - u_c) e^{-(t - kT) / lag}; RK4 must agree to its accuracy.
    tau = 0.1
    r = quiet(short_steering(actuator_lag=tau, sampled=True, sample_time=T))
    k = sample_columns(r, T)
    every = int(k[1])
    worst = 0.0
    for start in k[:-1]:
        span = slice(start, start + every)
        uc = r.u_command[start]
        assert np.all(r.u_command[span] == uc)
        s_ = r.t[span] - r.t[start]
        expect = uc + (r.u[start] - uc) * np.exp(-s_ / tau)
        worst = max(worst, float(np.max(np.abs(r.u[span] - expect))))
    scale = float(np.max(np.abs(r.u_command)))
    assert 0.0 < worst < 1e-9 * scale, (worst, scale)
    assert r.u[0] == 0.0 and float(np.max(np.abs(r.u - r.u_command))) > 1e-3 * scale
    m = r.metrics()
    assert m["max_abs_u"] == float(np.max(np.abs(r.u)))
    tv = float(np.sum(np.abs(np.diff(r.u))))
    assert abs(m["total_variation"] - tv) <= 1e-9 * tv
    plain = quiet(short_steering())
    assert np.array_equal(plain.u, plain.u_command)


def test_vehicle_channel_refuses_a_lag_naming_the_vehicle_fin_servo() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        auv = fv.Remus100()
        trim = auv.trim(rpm=1525)
        lin = fv.linearize(auv, trim)
        steering = lin.steering()
    design = frsmc.root_locus_design(steering, zeta=0.9, wn=0.5)
    channel = fv.VehicleChannel(
        steering, design, frsmc.RaisedSine(math.radians(25.0), 25.0), sample_time=0.02, lag=0.1
    )
    with pytest.raises(ConfigError, match="t_fin") as e:
        frsmc.simulate(fv.VehicleScenario(auv, trim, [channel], t_final=1.0))
    assert e.value.field == "channels[0].lag"


# ---------------------------------------------------------------- the REMUS 100 target

#: The currents the target is checked at (the vehicle's counterpart of the paper's eta).
CURRENTS = (0.5, 1.0, 1.5)


def remus_scenario(current: float, **law: object) -> fv.VehicleScenario:
    """Heading (the 50 deg raised-sine turn of docs/vehicles.md) and depth (a 5 m dive of the
    same shape) together on the REMUS 100 at 1525 rpm, in a current across the track."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        auv = fv.Remus100(current_speed=current, current_direction=math.pi / 2)
        trim = auv.trim(rpm=1525)
        lin = fv.linearize(auv, trim)
        steering, diving = lin.steering(), lin.diving()
    heading = fv.VehicleChannel(
        steering,
        frsmc.root_locus_design(steering, zeta=0.9, wn=0.5),
        frsmc.RaisedSine(math.radians(25.0), 25.0),
        sample_time=0.02,
        **law,  # type: ignore[arg-type]
    )
    depth = fv.VehicleChannel(
        diving,
        frsmc.root_locus_design(diving, zeta=0.9, wn=0.5),
        frsmc.RaisedSine(2.5, 25.0),
        sample_time=0.02,
        **law,  # type: ignore[arg-type]
    )
    return fv.VehicleScenario(auv, trim, [heading, depth], t_final=60.0)


def remus_ratios(current: float) -> dict[str, dict[str, float]]:
    """Digital at T = 0.02 s over continuous, per channel: peak tracking error, peak |u|,
    total variation of u."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        cont = frsmc.simulate(remus_scenario(current))
        dig = frsmc.simulate(remus_scenario(current, sampled=True))
    out = {}
    for name in ("heading", "depth"):
        c, d = cont.channel(name).metrics, dig.channel(name).metrics
        out[name] = {k: d[k] / c[k] for k in ("max_abs_error", "max_abs_u", "total_variation")}
    return out


@pytest.mark.parametrize("current", CURRENTS)
def test_remus_digital_law_at_50_hz_is_within_the_targets_of_the_continuous_law(
    current: float,
) -> None:
    r = remus_ratios(current)
    for name, ratios in r.items():
        assert ratios["max_abs_error"] <= 1.5, (name, ratios)
        assert ratios["max_abs_u"] <= 1.2, (name, ratios)
        assert ratios["total_variation"] <= 3.0, (name, ratios)
