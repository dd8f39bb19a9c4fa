"""The baseline autopilot on instruments and an estimator (issue 20, item 4): the same stages
as an FRSMC channel. Perfect instruments read raw at every sample give today's baseline bit
for bit; the estimate is recorded and is what the law read; with the REMUS 100 suite, the
filter moves the fins less than the raw readings; bad channels are named by their field."""

from __future__ import annotations

import dataclasses
import math
import warnings

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest
from frsmc.errors import ConfigError, FrsmcWarning

T_FINAL = 60.0


def _scenario(t_final: float = T_FINAL, **kw) -> fv.VehicleScenario:
    auv = fv.Remus100(current_speed=0.5, current_direction=math.radians(170.0))
    return fv.baseline_scenario(
        auv,
        fv.Remus100().trim(rpm=1525.0),
        depth=30.0,
        heading=math.radians(50.0),
        t_final=t_final,
        x0=np.zeros(15),
        rpm=1525.0,
        **kw,
    )


#: Noise-free instruments on every state of both blocks, read at every 50 Hz sample.
PERFECT = frsmc.SensorSuite(
    compass=frsmc.Compass(rate=50.0),
    gyro=frsmc.Gyro(rate=50.0),
    depth=frsmc.DepthSensor(rate=50.0),
    dvl=frsmc.Dvl(rate=50.0),
)


def _quiet(s: fv.VehicleScenario) -> fv.VehicleResult:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)  # the run check's chatter notes
        return frsmc.simulate(s)


@pytest.fixture(scope="module")
def exact() -> fv.VehicleResult:
    return frsmc.simulate(_scenario())


def test_perfect_instruments_read_raw_are_todays_baseline_bit_for_bit(exact):
    run = _quiet(_scenario(sensors=PERFECT, estimator="raw"))
    assert np.array_equal(run.x, exact.x)
    for ch in ("heading", "depth"):
        assert np.array_equal(run.channel(ch).u, exact.channel(ch).u)
        # the estimate is recorded, and it is the true block (the instruments are exact)
        x_hat = run.channel(ch).x_hat
        assert x_hat is not None and x_hat.shape[0] == 3


def test_noisy_instruments_reach_the_law_and_the_filter_smooths_them(exact):
    raw = _quiet(_scenario(sensors=fv.REMUS100_SENSORS, estimator="raw", seed=3))
    kalman = _quiet(_scenario(sensors=fv.REMUS100_SENSORS, estimator="kalman", seed=3))
    for ch, psi_or_z in (("heading", "psi"), ("depth", "z")):
        tv = {
            name: r.channel(ch).metrics["fin_total_variation"]
            for name, r in (("exact", exact), ("raw", raw), ("kalman", kalman))
        }
        # noise moves the fins (the law reads the instruments), the filter much less
        assert tv["raw"] > 10 * tv["exact"], (ch, tv)
        assert tv["kalman"] < tv["raw"] / 3, (ch, tv)
        c = kalman.channel(ch)
        k = c.states.index(psi_or_z)
        truth = (
            kalman.x[fv.Remus100().state_names.index(psi_or_z)]
            - kalman.x[fv.Remus100().state_names.index(psi_or_z), 0]
        )
        err = c.x_hat[k] - (truth - truth[0])
        assert 0 < np.abs(err).max() < (0.2 if ch == "heading" else 1.0), (ch, np.abs(err).max())


def test_the_same_seed_gives_the_same_run_and_another_seed_another():
    one = _quiet(_scenario(t_final=10.0, sensors=fv.REMUS100_SENSORS, seed=5))
    two = _quiet(_scenario(t_final=10.0, sensors=fv.REMUS100_SENSORS, seed=5))
    other = _quiet(_scenario(t_final=10.0, sensors=fv.REMUS100_SENSORS, seed=6))
    assert np.array_equal(one.x, two.x)
    assert not np.array_equal(one.x, other.x)


def test_a_block_the_instruments_cannot_estimate_is_refused_naming_v():
    no_dvl = frsmc.SensorSuite(compass=frsmc.Compass(), gyro=frsmc.Gyro())
    with pytest.raises(ConfigError, match=r"cannot estimate the state v") as e:
        frsmc.simulate(_scenario(t_final=1.0, sensors=no_dvl, estimator="kalman"))
    assert e.value.field == "channels[0].estimator"


def _steering():
    auv = fv.Remus100()
    return fv.linearize(auv, auv.trim(rpm=1525.0)).steering(warn=False)


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"estimator": "kalman"}, "channels[0].estimator"),
        ({"plant": "steering"}, "channels[0].plant"),
        ({"sensors": fv.REMUS100_SENSORS}, "channels[0].plant"),
        ({"sensors": fv.REMUS100_SENSORS, "plant": np.eye(3)}, "channels[0].plant"),
        (
            {"sensors": fv.REMUS100_SENSORS, "plant": "steering", "estimator": "median"},
            "channels[0].estimator",
        ),
        (
            {
                "sensors": frsmc.SensorSuite(gyro=frsmc.Gyro(noise_std=-1.0), dvl=frsmc.Dvl()),
                "plant": "steering",
            },
            "channels[0].sensors.gyro.noise_std",
        ),
    ],
)
def test_bad_channels_are_named(kw, field):
    auv = fv.Remus100()
    if isinstance(kw.get("plant"), str):
        kw = {**kw, "plant": _steering()}
    ch = fv.BaselineChannel("heading", 0.5, **kw)
    s = fv.VehicleScenario(auv, auv.trim(rpm=1525.0), [ch], t_final=1.0)
    with pytest.raises(ConfigError) as e:
        frsmc.simulate(s)
    assert e.value.field == field, str(e.value)


def test_compare_autopilots_gives_both_the_same_instruments_and_filter():
    from frsmc.studies import compare_autopilots

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        c = compare_autopilots(sensors=fv.REMUS100_SENSORS, seed=2)
    for run in (c.frsmc, c.baseline):
        for ch in ("heading", "depth"):
            assert run.channel(ch).x_hat is not None
    # the same blocks, estimator and seed in both
    assert c.baseline.scenario.seed == c.scenario.seed == 2
    for f, b in zip(c.scenario.channels, c.baseline.scenario.channels, strict=True):
        assert b.plant is f.plant and b.sensors is f.sensors
        assert type(frsmc.estimators.as_estimator(b.estimator)) is type(f.estimator)
    assert "through Kalman" in repr(c)
    for key in ("seed", "estimator"):
        with pytest.raises(ConfigError) as e:
            compare_autopilots(**{key: 2 if key == "seed" else "raw"})
        assert e.value.field == key


def test_the_comparison_figure_on_sensors_draws_true_and_estimated():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from frsmc.studies import compare_autopilots, plot_comparison_sensors

    m = dataclasses.replace(fv.REFERENCE_MANOEUVRE, t_final=20.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        c = compare_autopilots(m, sensors=fv.REMUS100_SENSORS, seed=1)
    fig = plot_comparison_sensors(c)
    top = fig.axes[0]
    lines = {line.get_label(): line for line in top.lines}
    for label in ("FRSMC estimate", "FRSMC true", "baseline estimate", "baseline true"):
        assert label in lines, list(lines)
    est = lines["FRSMC estimate"].get_ydata()
    true = lines["FRSMC true"].get_ydata()
    assert 0 < np.abs(est - true).max() < 1.0  # degrees: the estimate is close, not the truth
    # the compass's readings, at its 20 Hz (the run records every 0.02 s sample)
    measured = lines["FRSMC measured (compass.psi)"]
    t = np.asarray(measured.get_xdata())
    assert np.allclose(np.diff(t), 0.05, atol=0.011)
    reading_error = np.asarray(measured.get_ydata()) - np.interp(t, c.frsmc.t, true)
    assert 0.5 * 0.5 < np.std(reading_error) < 2.0 * 0.5  # degrees: its 0.5 deg noise
    plt.close(fig)
    with pytest.raises(ConfigError, match="exact states"):
        plot_comparison_sensors(compare_autopilots(m))
