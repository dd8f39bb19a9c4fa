"""Issue 24, the DVL-fed ALOS on what the DVL measures: with instruments the guidance reads the
heading channel's DVL reading of ``v`` (held between its samples, ``u`` at the trim), the
plant's true ``u``, ``v`` only on a run without instruments; the result says which."""

from __future__ import annotations

import dataclasses
import math
import warnings
from functools import cache

import frsmc
import numpy as np
import pytest
from frsmc import vehicles
from frsmc.guidance import ALOS, Mission, lawnmower
from frsmc.sensors import Dvl

LAWN = lawnmower(leg_length=200.0, spacing=50.0, legs=4, depth=20.0)


def _mission() -> Mission:
    return Mission(
        LAWN, guidance=ALOS(lookahead=20.0, gain=0.001, crab="dvl"), rpm=1525.0,
        current_speed=0.5, current_direction=math.pi / 2, t_final=700.0, metrics_from=80.0,
    )  # fmt: skip


@cache
def _run(dvl: Dvl | None, estimator: str = "kalman") -> vehicles.VehicleResult:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        sensors = None
        if dvl is not None:
            sensors = dataclasses.replace(vehicles.REMUS100_SENSORS, dvl=dvl)
        sc = vehicles.design_autopilot(
            manoeuvre=_mission(), sensors=sensors, estimator=estimator, seed=3
        )
        return frsmc.simulate(sc)  # type: ignore[no-any-return]


def _true_crab(run: vehicles.VehicleResult) -> np.ndarray:
    g = run.guidance
    assert g is not None
    return np.arctan2(run["v"], run["u"])[: len(g.crab)]


def test_without_instruments_the_crab_angle_is_the_true_states() -> None:
    run = _run(None)
    g = run.guidance
    assert g is not None and g.crab_source == "true_states"
    # The guidance samples with the law at every recorded sample: the same state.
    np.testing.assert_allclose(g.crab, _true_crab(run), rtol=0, atol=1e-12)


@pytest.mark.parametrize("estimator", ["kalman", "raw"])
def test_a_noise_free_dvl_gives_the_true_crab_angle_to_the_trim_speed(estimator: str) -> None:
    # A noise-free DVL (the Kalman filter needs some noise: 1e-6 m/s) at the law's rate: the
    # guidance's crab angle differs from atan2(v, u) of the run's true states only by u taken
    # at the trim (over the ground it is the speed through the water plus the current's
    # along-body part: up to 0.5 m/s in the turns, 0.1-0.25 m/s on the legs: 0.028 rad with
    # the Kalman filter, whose mission design flies this near-noise-free DVL with more sideslip,
    # v up to 0.7 m/s) and by the one sample the reading is late (the guidance samples before
    # the channels).
    run = _run(Dvl(noise_std=1e-6, rate=50.0), estimator)
    g = run.guidance
    assert g is not None and g.crab_source == "dvl_reading"
    err = g.crab - _true_crab(run)
    on_legs = g.along >= 80.0
    u, v = run["u"][: len(g.crab)], run["v"][: len(g.crab)]
    trim_only = np.arctan2(v, 2.5536) - np.arctan2(v, u)
    assert np.max(np.abs(err[on_legs])) < 0.035
    assert np.max(np.abs(err - trim_only)) < 0.01
    assert g.status == "completed"


def test_the_remus_dvl_differs_from_the_truth_and_completes() -> None:
    run = _run(vehicles.REMUS100_SENSORS.dvl)
    g = run.guidance
    assert g is not None and g.crab_source == "dvl_reading"
    err = g.crab - _true_crab(run)
    # 0.01 m/s of noise on v at 2.55 m/s: 0.004 rad, held for 0.2 s between samples.
    assert np.sqrt(np.mean(err**2)) > 2e-3
    # Held: the reading changes at the DVL's 5 Hz, not at the law's 50 Hz.
    assert np.count_nonzero(np.diff(g.crab)) < 0.2 * len(g.crab)
    assert g.status == "completed"
    assert g.metrics["legs_completed"] == 7
    # the mission's summary (frsmc run's) says where the crab angle came from
    from frsmc.guidance_files import mission_summary

    assert "crab angle from: dvl_reading" in mission_summary(run)


def test_instruments_without_a_dvl_do_not_fly_on_the_true_v() -> None:
    # The heading channel's filter refuses first (v unobservable from the compass and the
    # gyro); the guidance's own refusal (guidance.law) is the core's test.
    sensors = dataclasses.replace(vehicles.REMUS100_SENSORS, dvl=None)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        with pytest.raises(frsmc.ConfigError, match="Measure v"):
            vehicles.design_autopilot(manoeuvre=_mission(), sensors=sensors, seed=3)


def _survey_rms(run: vehicles.VehicleResult) -> float:
    # The survey legs (0, 2, 4, 6) from 80 m along each, pooled: docs/guidance.md's measure.
    assert run.guidance is not None
    legs = [run.guidance.metrics["legs"][k] for k in (0, 2, 4, 6)]
    n = sum(leg["samples"] for leg in legs)
    return math.sqrt(sum(leg["cross_track_rms"] ** 2 * leg["samples"] for leg in legs) / n)


def test_the_mission_design_on_the_remus_instruments_meets_half_a_metre() -> None:
    # Rule 4 of noise_design (a mission's heading channel): 0.48 m on seed 3; rules 1-3 alone
    # (a set-point manoeuvre's clamp, 0.013) gave 2.28 m, the noise-free clamp 0.45 m at four
    # times the rudder travel (docs/guidance.md's sweep).
    from frsmc.vehicles import noise_design

    run = _run(vehicles.REMUS100_SENSORS.dvl)
    assert run.guidance is not None and run.guidance.status == "completed"
    assert _survey_rms(run) <= 0.5
    assert run.metrics()["heading"]["fin_total_variation"] < 10.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        sc = vehicles.design_autopilot(manoeuvre=_mission(), sensors=vehicles.REMUS100_SENSORS)
        setpoint = vehicles.design_autopilot(sensors=vehicles.REMUS100_SENSORS)
    heading = sc.channels[0]
    assert heading.gain.k_max == pytest.approx(
        noise_design.MISSION_REACHING_RATE * heading.switching.phi
    )
    # A set-point manoeuvre keeps rule 2's clamp, far below the mission's reaching rate.
    sp = setpoint.channels[0]
    assert sp.gain.k_max < 0.1 * noise_design.MISSION_REACHING_RATE * sp.switching.phi
