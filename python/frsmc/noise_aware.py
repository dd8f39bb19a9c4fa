"""The noise-aware design of a single loop (docs/estimation.md, "The paper's loops on
instruments"): the rules of :mod:`frsmc.vehicles.noise_design` applied to a
:class:`frsmc.Scenario` that reads instruments through a Kalman filter on its nominal model.

The paper's loops have surfaces of the order of 10^3 rad of fin per rad of heading error, so
whatever noise the filter leaves reaches the fin amplified. As for a vehicle channel, the
filter's steady statistics predict that noise, and the design then takes, in turn:

1. the boundary layer that holds sigma's noise (``LAYER_SIGMAS`` of its standard deviation);
2. the reaching rate whose noise travel is at most ``REACHING_SHARE`` times the equivalent
   control's (the fuzzy gain's ``k_max``);
3. for a surface of the root-locus Steps 1-6 (``design.steps.wn``), the dominant poles'
   ``wn`` lowered through ``LOOP_BANDWIDTH_FACTORS`` of the design's until the predicted
   noise travel is at most ``TRAVEL_BUDGET`` times the loop's noise-free fin travel (one
   noise-free run of the first candidate). A design of another kind keeps its surface.
"""

from __future__ import annotations

import types
import warnings
from typing import Any

import numpy as np

from .design import RootLocusSteps, root_locus_design
from .errors import ConfigError, FrsmcWarning
from .estimators import Kalman, as_estimator
from .sensors import SensorSuite
from .vehicles.noise_design import TRAVEL_BUDGET, filter_statistics, noise_knobs

__all__ = ["LOOP_BANDWIDTH_FACTORS", "noise_aware_scenario"]

#: Rule 3 on a single loop: the dominant poles' ``wn`` tried, as factors of the design's.
LOOP_BANDWIDTH_FACTORS = (1.0, 0.7, 0.5, 0.35, 0.25, 0.15)


def noise_aware_scenario(
    scenario: Any, sensors: SensorSuite, estimator: Any = "kalman", *, seed: int | None = None
) -> Any:
    """``scenario`` on ``sensors`` through ``estimator``, its digital law's boundary layer,
    reaching rate and (for a root-locus surface) bandwidth chosen from the noise.

    Parameters
    ----------
    scenario : Scenario
        The loop (made ``sampled=True``: the estimator feeds the digital law).
    sensors : SensorSuite
        Instruments on the plant's named states (``frsmc.Sensor(state, ...)``).
    estimator : str or Kalman, Complementary, Raw, default "kalman"
        What the law reads; the rules use the Kalman filter's statistics whatever it is.
    seed : int, optional
        Seed of the instruments' noise (the scenario's when omitted).

    Returns
    -------
    Scenario

    Raises
    ------
    ConfigError
        Sensors that are not a suite, or a loop the filter cannot estimate.

    Warns
    -----
    FrsmcWarning
        When no bandwidth tried meets the travel budget, with the numbers.
    """
    from .scenario import Scenario
    from .simulate import simulate

    if not isinstance(scenario, Scenario):
        raise ConfigError(
            f"scenario: expected a frsmc.Scenario, got {type(scenario).__name__}",
            field="scenario",
        )
    if not isinstance(sensors, SensorSuite):
        raise ConfigError(
            f"sensors: expected a frsmc.SensorSuite, got {type(sensors).__name__}",
            field="sensors",
        )
    est = as_estimator(estimator, "estimator")
    s = scenario.replace(sampled=True)
    p, t = s.plant, float(s.sample_time)
    block = types.SimpleNamespace(states=s.state_names, A=p.A_nominal, b=p.b, c=p.c)
    stats = filter_statistics(block, est if isinstance(est, Kalman) else Kalman(), sensors, t, "")
    steps = getattr(s.design, "steps", None)
    factors = LOOP_BANDWIDTH_FACTORS if isinstance(steps, RootLocusSteps) else (1.0,)
    noise_free = travel = float("nan")
    chosen = s
    for f in factors:
        design = s.design
        if f != 1.0 and isinstance(steps, RootLocusSteps):
            design = root_locus_design(
                p.A_nominal, p.b, p.c, zeta=steps.zeta, wn=f * steps.wn, far_factor=steps.far_factor
            )
        g, lam = np.asarray(design.g, dtype=float), float(design.lam)
        switching, gain, pred = noise_knobs(stats, g, lam, p.c, t, s.switching, s.gain)
        chosen = s.replace(design=design, switching=switching, gain=gain)
        if f == factors[0]:
            noise_free = float(simulate(chosen).metrics()["total_variation"])
        travel = pred.travel_rate * float(s.t_final)
        if travel <= TRAVEL_BUDGET * noise_free:
            break
    else:
        warnings.warn(
            f"noise_aware_scenario: the command is predicted to travel {travel:.3g} rad from the "
            f"sensors' noise, {travel / noise_free:.3g} times its noise-free travel "
            f"({noise_free:.3g} rad), at the lowest bandwidth tried",
            FrsmcWarning,
            stacklevel=2,
        )
    return chosen.replace(
        sensors=sensors, estimator=est, **({} if seed is None else {"seed": seed})
    )
