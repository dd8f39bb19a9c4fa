"""A scenario factory whose runs can diverge, for the batch and distributed tests.

``paper_steering`` refuses ``eta <= 0`` (a vehicle going backwards is outside the model of
eq. (1)); these tests need runs that fail among good ones, so this factory builds the steering
loop with eq. (1)'s true plant and current at any ``eta``: ``eta < 0`` flips the sign of the
damping terms, an unstable true plant that diverges within seconds. It lives in a module of
its own so that worker processes (a ``ProcessPoolExecutor``, a Dask ``LocalCluster``) can
import it by name.
"""

from __future__ import annotations

import math

import frsmc
from frsmc.paper import paper_steering, steering_matrix


def steering_any_eta(eta: float, current: float = 0.5, **changes: object) -> frsmc.Scenario:
    """``paper_steering(current=current, **changes)`` with its true plant at any ``eta``."""
    s = paper_steering(current=current, **changes)
    plant = frsmc.Plant(steering_matrix(eta), s.plant.b, s.plant.c, A_nominal=s.plant.A_nominal)
    ocean = frsmc.OceanCurrent([0.27 * eta, 0.05 * eta, 0.0], current, math.pi / 2, 2)
    return s.replace(plant=plant, disturbances=(ocean,))
