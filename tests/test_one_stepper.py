"""The vehicle runs on the core's one stepper: the turning circle and the zigzag on both
vehicles (the NPS AUV II as the REMUS 100), the open-loop run's profiles as recorded, and the
zigzag's relay switching where the heading passes the check angle."""

from __future__ import annotations

import math

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest


@pytest.mark.parametrize("vehicle", [fv.Remus100(), fv.NpsAuv2()], ids=["remus100", "nps_auv2"])
def test_turning_circle_and_zigzag_fly_both_vehicles(vehicle):
    tc = fv.turning_circle(vehicle, math.radians(10.0), rpm=1000.0, t_final=120.0)
    n, m = len(vehicle.state_names), len(vehicle.command_names)
    assert tc.run.x.shape == (n, 12_001) and tc.run.u.shape == (m, 12_001)
    for key in ("advance", "transfer", "tactical_diameter", "steady_diameter"):
        assert math.isfinite(tc.metrics[key]) and tc.metrics[key] > 0.0, (key, tc.metrics)
    # The rudder held where it was put; the other commands at the trim's.
    assert np.all(tc.run["delta_r_c"] == math.radians(10.0))
    held = [k for k, name in enumerate(vehicle.command_names) if name != "delta_r_c"]
    for k in held:
        assert np.all(tc.run.u[k] == tc.trim.command[k])
    zz = fv.zigzag(vehicle, math.radians(10.0), rpm=1000.0, t_final=60.0)
    sw = zz.run.switches
    assert len(sw) >= 3 and zz.metrics["switches"] == len(sw)
    psi = zz.run["psi"] - zz.run["psi"][0]
    first = np.sign(psi[int(round(sw[0] / 0.01))])
    for i, t in enumerate(sw):
        k = int(round(t / 0.01))
        side = first if i % 2 == 0 else -first
        # the heading change passed the check at the switch, not one step before
        assert side * psi[k] >= math.radians(10.0) > side * psi[k - 1]
        # the rudder changed side there
        assert zz.run["delta_r_c"][k] == -zz.run["delta_r_c"][k - 1]
    assert math.isfinite(zz.metrics["first_overshoot"]) and zz.metrics["first_overshoot"] > 0.0


def test_the_nps_auv2_commands_are_named_as_its_own():
    auv = fv.NpsAuv2()
    run = fv.run_open_loop(
        auv, 1.0, n=1000.0, commands={"delta_bp_c": 0.05}, x0=auv.trim(rpm=1000.0).state
    )
    assert run.state_names == auv.state_names and run["n"].shape == (101,)
    assert np.all(run["delta_bp_c"] == 0.05) and np.all(run["n_c"] == 1000.0)
    with pytest.raises(frsmc.ConfigError) as err:
        fv.run_open_loop(auv, 1.0, commands={"delta_q_c": 0.0})
    assert err.value.field == "commands"
