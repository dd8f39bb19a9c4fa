"""The vehicle path's limits (issue 25): every number that cannot describe a vehicle, a sensor
or a run is refused with a ``ConfigError`` naming the field as the caller wrote it, before
anything is allocated or run; nothing aborts the process, leaks an ``OverflowError`` or ends
as a divergence caused by a typo."""

from __future__ import annotations

import dataclasses
import math
import warnings
from pathlib import Path

import frsmc
import frsmc.vehicles as fv
import pytest
import tomllib
from frsmc import _frsmc
from frsmc.paper import paper_steering
from frsmc.scenario import to_config
from frsmc.vehicles.scenario_file import vehicle_scenario_from_dict

ROOT = Path(__file__).resolve().parents[1]
DEG = math.pi / 180.0


def refused(call, field: str, *parts: str) -> frsmc.ConfigError:
    with pytest.raises(frsmc.ConfigError) as err:
        call()
    assert err.value.field == field, str(err.value)
    for p in parts:
        assert p in str(err.value), str(err.value)
    assert "OverflowError" not in str(err.value)
    return err.value


@pytest.fixture(scope="module")
def heading():
    auv = fv.Remus100()
    trim = auv.trim(rpm=1525)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        steering = fv.linearize(auv, trim).steering()
        design = frsmc.root_locus_design(steering, zeta=0.9, wn=0.5)
    channel = fv.VehicleChannel(steering, design, frsmc.RaisedSine(25 * DEG, 25.0))
    return fv.VehicleScenario(auv, trim, [channel], t_final=1.0), channel


# --------------------------------------------------------------- item 1: crossflow_strips


@pytest.mark.parametrize("strips", [1001, 4294967295, 2**63 - 1])
def test_crossflow_strips_beyond_the_bound_are_refused_by_name(strips):
    # 4294967295 passed "a whole number >= 1" and aborted allocating 137 GB (exit 134).
    refused(lambda: fv.Remus100(crossflow_strips=strips), "crossflow_strips", "1000", str(strips))


def test_crossflow_strips_at_the_bound_build_a_vehicle():
    assert fv.Remus100(crossflow_strips=1000).parameters()["crossflow_strips"] == 1000


@pytest.mark.parametrize("strips", [1001, 4294967295])
def test_a_vehicle_file_names_its_own_crossflow_strips_key(strips):
    data = tomllib.loads((ROOT / "examples" / "remus100_baseline.toml").read_text())
    data.setdefault("vehicle", {})["crossflow_strips"] = strips
    refused(lambda: vehicle_scenario_from_dict(data), "vehicle.crossflow_strips", "1000")


# --------------------------------------------------------------- item 5: the digital law's gain


def _digital(k: float) -> float:
    cfg = to_config(paper_steering(), trajectory=False)
    cfg["law"]["gain"] = {"type": "fixed", "k": k}
    cfg["law"].update(sampled=True, discretization="digital")
    cfg["solver"]["t_final"] = 2.0
    return float(_frsmc.simulate(cfg)["metrics"]["iae"])


def test_a_switching_gain_near_the_float_limit_is_not_the_run_of_gain_zero():
    # 2 k T overflowed to inf above ~9e307: the layer became infinite and the run was
    # bit-identical to gain 0. Past 2 k T > Phi the reaching target no longer depends on k.
    saturated = _digital(1e200)
    assert saturated != _digital(0.0)
    assert _digital(1e308) == saturated
    assert _digital(1.7e308) == saturated


# --------------------------------------------------------------- item 17: the overflow's cause


def test_an_overflowing_anti_windup_term_names_the_gain_not_the_integral():
    cfg = to_config(paper_steering(), trajectory=False)
    cfg["law"]["gain"] = {"type": "fixed", "k": 1e308}
    cfg["law"]["actuator"]["max_abs"] = 0.5
    cfg["law"].update(anti_windup="back_calculation", tracking_time=0.001)
    cfg["solver"]["t_final"] = 2.0
    with pytest.raises(frsmc.DivergenceError) as err:
        _frsmc.simulate(cfg)
    message = str(err.value)
    assert "switching gain k = 1e308" in message and "tracking_time" in message
    assert "tracking-error integral" not in message


# --------------------------------------------------------------- items 7, 11: run sizes


def test_an_open_loop_run_of_more_steps_than_the_bound_is_refused():
    auv = fv.Remus100()
    # 1e12 steps were accepted (and could not be interrupted).
    refused(lambda: fv.run_open_loop(auv, 1e10, record_every=10**9), "t_final", "1e9")
    refused(
        lambda: fv.fly(auv, z_ref=1.0, psi_ref=0.0, rpm=1000.0, t_final=1e8, record_every=10**9),
        "t_final",
        "1e9",
    )


def test_the_vehicle_record_limit_names_the_vehicle_runs_fields():
    auv = fv.Remus100()
    # 1e8 steps of 152 bytes: beyond the one record limit of every run (4 GiB).
    exc = refused(lambda: fv.run_open_loop(auv, 1e6), "record_every", "max_record_bytes")
    assert "record.max_bytes" not in str(exc) and "record.every" not in str(exc)


def _mem_total_bytes() -> int:
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


@pytest.mark.skipif(
    not 0 < _mem_total_bytes() < 100 * 2**30,
    reason="needs a machine that cannot hold a 120 GB allocation (Linux, < 100 GB of RAM)",
)
def test_records_beyond_the_machine_are_a_config_error_not_an_abort():
    # With the record limit raised, the records were allocated infallibly and the process
    # aborted ("memory allocation of 800000000008 bytes failed").
    auv = fv.Remus100()
    cfg = fv.run_config(auv, 1e7)  # 1e9 steps: 152 GB
    cfg["record"]["max_bytes"] = 2**64 - 1
    refused(lambda: _frsmc.run_vehicle(cfg), "record_every", "152000000152 bytes")


# --------------------------------------------------------------- item 13: the caller's fields


def test_whole_numbers_that_do_not_fit_are_config_errors(heading):
    sc, channel = heading
    auv = fv.Remus100()
    refused(lambda: fv.run_open_loop(auv, 1.0, record_every=-1), "record_every", ">= 1")
    refused(lambda: fv.run_open_loop(auv, 1.0, record_every=2**70), "record_every", "too large")
    late = dataclasses.replace(channel, sampled=True, delay=2**70)
    refused(lambda: frsmc.simulate(sc, channels=[late]), "channels[0].delay", "too large")
    runs = [fv.run_config(auv, 0.1)]
    for workers in (2**64, -1, 0, True):
        refused(lambda w=workers: fv.run_open_loop_batch(runs, workers=w), "workers")
        refused(lambda w=workers: _frsmc.simulate_batch([], w), "workers")
    assert len(fv.run_open_loop_batch(runs, workers=2**64 - 1)) == 1


def test_a_mass_far_from_the_hulls_water_names_the_mass():
    # mass=1e-300 was accepted and the trim then blamed trim.rpm.
    refused(lambda: fv.Remus100(mass=1e-300), "mass", "1e-300", "displaces")
    refused(lambda: fv.Remus100(mass=1e6), "mass", "displaces")
    assert fv.Remus100(mass=40.0).derived["mass"] == 40.0


def test_a_sensor_level_no_sensor_has_is_refused_not_a_divergence(heading):
    sc, channel = heading
    noisy = dataclasses.replace(channel, sampled=True, noise_std=[1e308] * 3)
    refused(lambda: frsmc.simulate(sc, channels=[noisy]), "channels[0].noise_std[0]", "1e6")
    coarse = dataclasses.replace(channel, sampled=True, quantization=[0.0, 2e6, 0.0])
    refused(lambda: frsmc.simulate(sc, channels=[coarse]), "channels[0].quantization[1]", "1e6")
    fine = dataclasses.replace(channel, sampled=True, noise_std=[1e-4] * 3)
    assert frsmc.simulate(sc, channels=[fine]).t.size > 0


def test_a_range_whose_width_overflows_names_the_range(heading):
    sc, _ = heading
    refused(
        lambda: frsmc.monte_carlo(lambda **kw: sc, 2, ranges={"current": (-1e308, 1e308)}, seed=1),
        "ranges.current",
        "width",
    )


def test_a_natural_frequency_that_swamps_the_plant_zeros_names_wn():
    # ChannelDesign(wn=1e6) blamed the plant's zero at -2.5e-5 instead of heading.wn.
    auv = fv.Remus100()
    with pytest.raises(frsmc.DesignError) as err:
        fv.design_autopilot(auv, heading=fv.ChannelDesign(zeta=0.9, wn=1e6))
    assert err.value.field == "heading.wn" and "lower wn" in str(err.value)
