"""A two-channel FRSMC autopilot on the REMUS 100 for the robustness tests, as docs/vehicles.md
builds it (``lin.steering()`` / ``lin.diving()``, ``root_locus_design``, ``VehicleChannel``),
designed once at the nominal 1525 rpm trim. It lives in a module of its own so that worker
processes (a ``ProcessPoolExecutor``) can import the factories by name.
"""

from __future__ import annotations

import functools
import math
import warnings
from collections.abc import Mapping

import frsmc
import frsmc.vehicles as fv

DEG = math.pi / 180.0


@functools.lru_cache(maxsize=1)
def channels() -> tuple[fv.VehicleChannel, fv.VehicleChannel]:
    """Heading (10 deg turn in 5 s) and depth (1 m in 5 s) channels, designed on the nominal
    vehicle at 1525 rpm."""
    auv = fv.Remus100()
    lin = fv.linearize(auv, auv.trim(rpm=1525.0))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", frsmc.FrsmcWarning)
        steering, diving = lin.steering(), lin.diving()
        heading_design = frsmc.root_locus_design(steering, zeta=0.9, wn=0.5)
        depth_design = frsmc.root_locus_design(diving, zeta=0.9, wn=0.3)
    heading = fv.VehicleChannel(steering, heading_design, frsmc.RaisedSine(5 * DEG, 5.0))
    depth = fv.VehicleChannel(
        diving, depth_design, frsmc.RaisedSine(0.5, 5.0), gain=frsmc.FixedGain(0.05)
    )
    return heading, depth


def frsmc_run(vehicle: fv.Remus100, trim: fv.Trim, draw: Mapping[str, float]) -> fv.VehicleScenario:
    """The nominal design flying the perturbed vehicle from its trim, 40 s."""
    return fv.VehicleScenario(vehicle, trim, list(channels()), t_final=40.0)


def diverging_run(
    vehicle: fv.Remus100, trim: fv.Trim, draw: Mapping[str, float]
) -> fv.VehicleScenario:
    """As :func:`frsmc_run`, but a run whose current is above 0.5 m/s is stopped as diverged
    (a divergence bound of 1 m, which the north position passes within a second)."""
    s = frsmc_run(vehicle, trim, draw)
    return s.replace(divergence_bound=1.0) if draw["current_speed"] > 0.5 else s
