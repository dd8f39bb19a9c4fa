"""The per-sample measurements a run records (what each channel's instruments delivered, a
sample mask beside the held value): the arrivals against the instruments' rates computed
here, the readings' statistics against the instruments' noise, the raw estimator's estimate
equal to the held readings, and the run files holding them."""

from __future__ import annotations

import dataclasses
import math
import warnings

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest
from frsmc import FrsmcWarning

SHORT = dataclasses.replace(fv.REFERENCE_MANOEUVRE, t_final=30.0)
RATES = {"compass": 20.0, "gyro": 50.0, "depth": 10.0, "dvl": 5.0}
STD = {
    "compass.psi": math.radians(0.5),
    "compass.theta": math.radians(0.1),
    "gyro.r": math.radians(0.1),
    "gyro.q": math.radians(0.1),
    "depth.z": 0.05,
    "dvl.v": 0.01,
}


def _run(s: fv.VehicleScenario) -> fv.VehicleResult:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        return frsmc.simulate(s)  # type: ignore[return-value]


@pytest.fixture(scope="module")
def designed() -> fv.VehicleScenario:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        return fv.design_autopilot(manoeuvre=SHORT, sensors=fv.REMUS100_SENSORS, seed=3)


@pytest.fixture(scope="module")
def result(designed) -> fv.VehicleResult:
    return _run(designed)


def _true(r: fv.VehicleResult, s: fv.VehicleScenario, state: str) -> np.ndarray:
    i = fv.STATE_NAMES.index(state)
    return r.x[i] - s.trim.state[i]


def test_each_reading_arrives_at_the_first_law_sample_after_its_instrument_sampled(
    result,
) -> None:
    t = result.t
    period = 0.02  # the law's sample time; every grid point of this record is a sample
    np.testing.assert_allclose(np.diff(t), period, rtol=1e-9)
    for ch in result.channels.values():
        assert ch.measurements is not None and ch.measured is not None
        assert ch.measurements.shape == ch.measured.shape == (3, len(t))
        assert ch.measured.dtype == bool
        assert np.isfinite(ch.measurements).all()
        for name, got in zip(ch.measurement_names, ch.measured, strict=True):
            f = RATES[name.split(".")[0]]
            taken = np.arange(0.0, t[-1] + 1e-9, 1.0 / f)
            # available at the first sample at or after the instant it was taken
            want = np.zeros(len(t), dtype=bool)
            want[np.ceil(taken / period - 1e-9).astype(int)] = True
            np.testing.assert_array_equal(got, want, err_msg=name)


def test_the_readings_are_the_true_state_plus_the_instrument_noise_held_between(
    designed, result
) -> None:
    for ch in result.channels.values():
        assert ch.measurements is not None and ch.measured is not None
        for name, row, got in zip(ch.measurement_names, ch.measurements, ch.measured, strict=True):
            state = name.split(".")[1]
            noise = (row - _true(result, designed, state))[got]
            n = noise.size
            # mean within 5 standard errors of 0, standard deviation within 5 of its own
            assert abs(noise.mean()) < 5 * STD[name] / math.sqrt(n), name
            assert abs(noise.std() / STD[name] - 1) < 5 / math.sqrt(2 * n), name
            held = ~got[1:]
            np.testing.assert_array_equal(row[1:][held], row[:-1][held], err_msg=name)


def test_the_raw_estimate_is_the_held_reading(designed) -> None:
    raw = designed.replace(
        channels=[dataclasses.replace(c, estimator="raw") for c in designed.channels]
    )
    r = _run(raw)
    for ch in r.channels.values():
        assert ch.x_hat is not None and ch.measurements is not None
        for name, row in zip(ch.measurement_names, ch.measurements, strict=True):
            np.testing.assert_array_equal(ch.x_hat[ch.states.index(name.split(".")[1])], row)


def test_a_dvl_that_drops_out_delivers_fewer_samples(designed) -> None:
    lossy = dataclasses.replace(
        fv.REMUS100_SENSORS, dvl=dataclasses.replace(fv.REMUS100_SENSORS.dvl, dropout=0.5)
    )
    r = _run(
        designed.replace(
            channels=[dataclasses.replace(c, sensors=lossy) for c in designed.channels]
        )
    )
    ch = r.channels["heading"]
    assert ch.measured is not None
    dvl = ch.measured[ch.measurement_names.index("dvl.v")]
    due = 151  # 30 s at 5 Hz, and the sample at 0
    assert 0.3 * due < dvl.sum() < 0.7 * due


def test_a_run_without_sensors_records_none() -> None:
    r = _run(fv.design_autopilot(manoeuvre=SHORT))
    for ch in r.channels.values():
        assert ch.measurements is None and ch.measured is None and ch.measurement_names == ()


def test_the_run_files_hold_the_measurements(result, tmp_path) -> None:
    from frsmc.run_files import write_vehicle_run

    write_vehicle_run(result, tmp_path / "run")
    ch = result.channels["depth"]
    header = (tmp_path / "run" / "timeseries.csv").read_text().splitlines()[0]
    assert "depth.measurements.depth.z [m]" in header and "depth.measured.depth.z" in header
    npz = np.load(tmp_path / "run" / "timeseries.npz")
    np.testing.assert_array_equal(npz["depth.measurements"], ch.measurements)
    np.testing.assert_array_equal(npz["depth.measured"], ch.measured)
    assert tuple(npz["depth.measurement_names"]) == ch.measurement_names


def test_the_measurements_pickle_with_the_result(result) -> None:
    import pickle

    again = pickle.loads(pickle.dumps(result))
    for name, ch in result.channels.items():
        other = again.channels[name]
        np.testing.assert_array_equal(other.measurements, ch.measurements)
        np.testing.assert_array_equal(other.measured, ch.measured)
        assert other.measurement_names == ch.measurement_names
        assert other.measurements is not None and not other.measurements.flags.writeable
