"""The paper's single loops on instruments (issue 20, item 5): ``Scenario(sensors=,
estimator=)`` with generic sensors on the plant's named states and the estimator on its
nominal model; the noise-aware design of a single loop (``frsmc.noise_aware``) on the paper's
steering loop, against issue 20's target; the ``sensor_noise`` figure of ``frsmc reproduce``
with the estimator beside the raw instruments; bad input named by its field."""

from __future__ import annotations

import math
import warnings

import frsmc
import numpy as np
import pytest
from frsmc.errors import ConfigError, FrsmcWarning
from frsmc.noise_aware import noise_aware_scenario
from frsmc.paper import paper_steering
from frsmc.paper.claims import steering_claims
from frsmc.paper.digital_figures import paper_sensors


def _steering(**kw):
    return paper_steering(eta=2.0).replace(sampled=True, **kw)


def test_perfect_instruments_read_raw_at_every_sample_are_the_exact_loop_bit_for_bit():
    exact = frsmc.simulate(_steering(t_final=10.0))
    perfect = frsmc.SensorSuite(
        others=[frsmc.Sensor(s, 0.0, 100.0) for s in ("v", "r", "psi")]  # T = 0.01 s
    )
    run = frsmc.simulate(_steering(t_final=10.0, sensors=perfect, estimator="raw"))
    assert np.array_equal(run.x, exact.x) and np.array_equal(run.u, exact.u)
    assert run.x_hat is not None and np.array_equal(run.channel(0).x_hat, run.x_hat)
    # the estimate the law read is the true state at each sample, and so is each reading
    assert np.array_equal(run.x_hat[:, ::10], run.x[:, ::10])
    ch = run.channel(0)
    assert ch.measurement_names == ("others[0].v", "others[1].r", "others[2].psi")
    assert ch.measured[:, ::10].all()
    assert np.array_equal(ch.measurements[:, ::10], run.x[:, ::10])


def test_noisy_instruments_reach_the_law_and_the_filter_reads_them():
    suite = paper_sensors("steering", ("v", "r", "psi"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        raw = frsmc.simulate(_steering(t_final=20.0, sensors=suite, seed=1))
        kalman = frsmc.simulate(_steering(t_final=20.0, sensors=suite, estimator="kalman", seed=1))
    held = raw.x_hat[2] - raw.x[2]
    est = kalman.x_hat[2] - kalman.x[2]
    # the raw reading carries the compass's 0.5 deg; the filter smooths it (its error is
    # the slow lag of a model far from the paper's high-gain loop, not the compass's noise)
    assert 0.5 * math.radians(0.5) < np.std(held) < 2.0 * math.radians(0.5)
    assert np.std(np.diff(est)) < 0.3 * np.std(np.diff(held))


def test_the_noise_aware_steering_loop_meets_issue_20s_target():
    """Rudder travel within 100x of the noise-free run (1.2e5x on raw noise), and the
    35 s turn still made; the heading's own claims at 1e-3 and 1e-4 rad sit below the
    compass's noise and are reported, not asserted (docs/estimation.md)."""
    base = paper_steering(eta=2.0)
    free = frsmc.simulate(base, sampled=True).metrics()["total_variation"]
    suite = paper_sensors("steering", base.state_names)
    s = noise_aware_scenario(base, suite, seed=1)
    assert s.sampled and s.sensors is suite and s.seed == 1
    assert s.design.steps.wn < base.design.steps.wn  # rule 3 lowered the bandwidth
    run = frsmc.simulate(s)
    assert run.metrics()["total_variation"] <= 100.0 * free
    claims = {c.name: c for c in steering_claims({2.0: run})}
    assert claims["steering.turn_in_35s"].passed
    # the paper's design on the same instruments, no filter: thousands of times the travel
    raw = frsmc.simulate(base.replace(sampled=True, sensors=suite, seed=1))
    assert raw.metrics()["total_variation"] > 1000.0 * free


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"estimator": "kalman"}, "estimator"),
        ({"sensors": "compass"}, "sensors"),
        (
            {"sensors": frsmc.SensorSuite(others=[frsmc.Sensor("q", 0.1, 10.0)])},
            "sensors.others[0].state",
        ),
        (
            {"sensors": frsmc.SensorSuite(others=[frsmc.Sensor("psi", -0.1, 10.0)])},
            "sensors.others[0].noise_std",
        ),
        (
            {"sensors": frsmc.SensorSuite(others=[frsmc.Sensor("psi", 0.1, 0.0)])},
            "sensors.others[0].rate",
        ),
        (
            {"sensors": paper_sensors("steering", ("v", "r", "psi")), "noise_std": [0.0] * 3},
            "noise_std",
        ),
        # psi is not observable from v alone
        (
            {
                "sensors": frsmc.SensorSuite(others=[frsmc.Sensor("v", 0.01, 5.0)]),
                "estimator": "kalman",
            },
            "estimator",
        ),
        (
            {"sensors": paper_sensors("steering", ("v", "r", "psi")), "sampled": False},
            "estimator.instruments",
        ),
    ],
)
def test_bad_instruments_are_named_as_written(kw, field):
    s = paper_steering(eta=2.0).replace(t_final=1.0, **{"sampled": True, **kw})
    with pytest.raises(ConfigError) as e:
        frsmc.simulate(s)
    assert e.value.field == field, str(e.value)


def test_the_sensor_noise_figure_draws_raw_and_filtered():
    import matplotlib

    matplotlib.use("Agg")
    from frsmc.paper.digital_figures import _sensor_noise

    fig = _sensor_noise()
    y_ax = fig.axes[0]
    labels = [line.get_label() for line in y_ax.lines]
    assert any(lab.startswith("instruments read raw") for lab in labels)
    assert any(lab.startswith("Kalman filter, noise-aware design") for lab in labels)
    # the third row: what the law read of psi against the truth, raw and filtered
    err = fig.axes[4].lines
    raw_err, est_err = (np.asarray(line.get_ydata()) for line in err[:2])
    assert np.std(est_err) < np.std(raw_err)


def test_a_scenario_file_is_written_with_its_instruments():
    # (the refusal of issue 20's first cut is gone: tests/test_scenario_file_sensors.py)
    from frsmc.scenario_file import loads_scenario

    suite = paper_sensors("steering", ("v", "r", "psi"))
    s = _steering(sensors=suite, estimator="kalman", seed=4)
    back = loads_scenario(s.to_toml())
    assert back.sensors == suite and back.estimator == "kalman" and back.seed == 4
    assert "[plant]" in _steering().to_toml()  # without instruments, as before
