"""The noise-aware design of the two-channel autopilot (docs/estimation.md, "Noise-aware
design"): ``design_autopilot(..., sensors=..., estimator="kalman")``.

A filter alone does not stop the fins chattering: the digital law's reaching step and the
surface's gains amplify what noise the filter leaves. At design time the filter's steady
error statistics (the core's: the mean a-posteriori covariance ``P+`` and the covariance ``D``
of the error's increment from one sample to the next) predict the noise on sigma and on the
command of a candidate design:

- ``sigma_std = sqrt(g^T P+ g)`` (the surface's integral, a sum of errors, is left out);
- inside the boundary layer the digital law is linear in the estimate,
  ``u = h^T x^ + ...`` with ``h = -((Phi - I)^T g + lambda T c + a g) / (g^T Gamma)`` and
  ``a = 1 - exp(-k T / max(Phi_layer, 2 k T))`` the reaching law's step per sample
  (``model/digital.rs``), so ``command_std = sqrt(h^T P+ h)`` and, the command's increments
  being ``h^T`` times the error's, the expected command travel over a run of ``t`` seconds
  is ``(t / T) sqrt(2 / pi) sqrt(h^T D h)`` (the mean absolute value of a normal increment).

The rules, applied to each channel in turn:

1. **The boundary layer** holds sigma's noise: ``Phi_layer >= LAYER_SIGMAS * sigma_std``.
2. **The reaching rate**: the reaching step ``a`` moves the command by at most as much noise
   as the equivalent control does (``a`` the largest with the predicted travel at most
   ``REACHING_SHARE`` times the travel at ``a = 0``); ``k_max = -Phi_layer ln(1 - a) / T``.
3. **The bandwidth**: ``wn`` is lowered, from the design's, through ``BANDWIDTHS`` until the
   predicted noise travel is at most ``TRAVEL_BUDGET`` times the design's noise-free fin
   travel (measured by one noise-free run); the last is kept otherwise, with a warning.

A design that still predicts sigma outside the layer or a travel over the budget is warned
about with the numbers.

4. **A mission's heading channel** (the manoeuvre a :class:`frsmc.guidance.Mission`): the
   guidance moves the heading reference all the time and the current's yaw moment and sway,
   which the equivalent control's model leaves out, are rejected by the reaching law alone.
   Inside the layer that law is a first-order filter on sigma of bandwidth ``k / Phi``; rule 2
   sets it from the noise (0.26 rad/s on the REMUS 100's instruments, 2.3 m survey RMS), the
   survey needs about eight times the surface's ``wn``. So the heading channel is designed at
   ``wn = MISSION_HEADING_WN`` (rule 3 not lowering it) and its clamp is raised to
   ``k_max = max(rule 2's, MISSION_REACHING_RATE * Phi_layer)``; the layer stays rule 1's.
   The values are the sweep's in docs/guidance.md ("On what the vehicle measures"): the least
   rudder travel with the DVL-fed ALOS's survey RMS under 0.5 m on every seed. The depth
   channel and set-point manoeuvres keep rules 1-3.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _frsmc
from ..errors import ConfigError, FrsmcWarning
from ..estimators import estimator_config
from ..law import BoundaryLayer, FuzzyGain
from ..sensors import SensorSuite

__all__ = [
    "LAYER_SIGMAS",
    "REACHING_SHARE",
    "TRAVEL_BUDGET",
    "BANDWIDTHS",
    "MISSION_HEADING_WN",
    "MISSION_REACHING_RATE",
    "NoisePrediction",
    "predict_noise",
]

#: Rule 1: the layer is this many standard deviations of sigma's noise.
LAYER_SIGMAS = 3.0
#: Rule 2: the reaching step's noise travel, as a share of the equivalent control's.
REACHING_SHARE = 2.0
#: Rule 3: the predicted noise travel of the command, in noise-free fin travels.
TRAVEL_BUDGET = 20.0
#: Rule 3: the bandwidths tried, in rad/s (those below the design's).
BANDWIDTHS = (0.5, 0.4, 0.3, 0.25, 0.2)
#: Rule 4: a mission's heading surface bandwidth, in rad/s (docs/guidance.md's sweep).
MISSION_HEADING_WN = 0.6
#: Rule 4: a mission's least heading reaching rate ``k_max / Phi`` inside the layer, in rad/s.
MISSION_REACHING_RATE = 5.0


@dataclass(frozen=True)
class NoisePrediction:
    """The noise a channel's design is predicted to see, from its filter's statistics.

    Parameters
    ----------
    sigma_std : float
        Standard deviation of the noise on sigma (the channel's sigma units).
    command_std : float
        Standard deviation of the noise on the command inside the layer (rad).
    travel_rate : float
        Expected travel of the command from the noise (rad/s).
    layer : float
        The layer in effect, ``max(Phi, 2 k T)``.
    reaching_step : float
        The reaching law's step per sample inside the layer.
    """

    sigma_std: float
    command_std: float
    travel_rate: float
    layer: float
    reaching_step: float


def filter_statistics(
    plant: Any, estimator: Any, sensors: SensorSuite, sample_time: float, where: str
) -> dict[str, Any]:
    """The core's design of the channel's filter on its block (``p_post``, ``d``, ``phi``,
    ``gamma``); ``ConfigError`` when the block cannot be estimated from ``sensors``."""
    field = f"{where}.estimator" if where else "estimator"
    cfg = estimator_config(estimator, sensors, plant.states, plant.A, plant.b, plant.c, field)
    out = _frsmc.estimator_design(
        cfg, np.asarray(plant.A).tolist(), np.asarray(plant.b).tolist(), sample_time, field
    )
    if out is None or "p_post" not in out:
        raise ConfigError(
            f"{field}: the noise-aware design needs the Kalman filter's statistics, "
            f"got {estimator!r}",
            field=field,
        )
    return out


def predict_noise(
    stats: dict[str, Any], g: Any, lam: float, c: Any, sample_time: float, k: float, layer: float
) -> NoisePrediction:
    """The noise a design sees (the module's equations).

    Parameters
    ----------
    stats : dict
        The filter's statistics (:func:`filter_statistics`).
    g, lam : array_like, float
        The surface.
    c : array_like
        The block's output row.
    sample_time : float
        The law's period T (s).
    k : float
        The switching gain (its largest, for the worst case).
    layer : float
        The boundary layer Phi.

    Returns
    -------
    NoisePrediction
    """
    g = np.asarray(g, dtype=float)
    c = np.asarray(c, dtype=float)
    t = sample_time
    phi, gamma, p, d = stats["phi"], stats["gamma"], stats["p_post"], stats["d"]
    eff = max(layer, 2.0 * k * t)
    a = 1.0 - math.exp(-k * t / eff) if k > 0 else 0.0
    h = -((phi - np.eye(len(g))).T @ g + lam * t * c + a * g) / float(g @ gamma)
    return NoisePrediction(
        sigma_std=float(math.sqrt(g @ p @ g)),
        command_std=float(math.sqrt(h @ p @ h)),
        travel_rate=float(math.sqrt(2.0 / math.pi) * math.sqrt(h @ d @ h) / t),
        layer=eff,
        reaching_step=a,
    )


def reaching_step(stats: dict, g: Any, lam: float, c: Any, t: float) -> float:
    """Rule 2: the largest reaching step whose travel is at most REACHING_SHARE x a = 0's."""
    base = predict_noise(stats, g, lam, c, t, 0.0, 1.0).travel_rate
    # Steps up to 1 - e^{-1/2}, the largest a layer of at least 2 k T allows.
    lo, hi = 0.0, 1.0 - math.exp(-0.5)
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        # The gain whose step inside a layer of 1 is mid.
        k = -math.log(1.0 - mid) / t
        if predict_noise(stats, g, lam, c, t, k, 1.0).travel_rate > REACHING_SHARE * base:
            hi = mid
        else:
            lo = mid
    return lo


def noise_knobs(
    stats: dict,
    g: Any,
    lam: float,
    c: Any,
    t: float,
    switching: Any,
    gain: Any,
    mission: bool = False,
) -> tuple[BoundaryLayer, Any, NoisePrediction]:
    """Rules 1 and 2 for one candidate surface: the boundary layer (at least ``switching``'s
    own), the fuzzy gain's ``k_max`` of the reaching step, and the noise then predicted.

    Parameters
    ----------
    stats : dict
        The filter's statistics (:func:`filter_statistics`).
    g, lam, c : array_like, float, array_like
        The surface and the block's output row.
    t : float
        The law's period T (s).
    switching, gain : Switching, Gain
        The candidate's own (a ``FuzzyGain`` gets the new ``k_max``; another is kept).
    mission : bool, default False
        A mission's heading channel: rule 4's floor on ``k_max`` (``MISSION_REACHING_RATE``
        times the layer).

    Returns
    -------
    (BoundaryLayer, Gain, NoisePrediction)
    """
    a = reaching_step(stats, g, lam, c, t)
    pred0 = predict_noise(stats, g, lam, c, t, 0.0, 1.0)
    layer = max(getattr(switching, "phi", 0.0), LAYER_SIGMAS * pred0.sigma_std)
    k_max = -layer * math.log(1.0 - a) / t if a > 0 else 0.0
    if mission:
        k_max = max(k_max, MISSION_REACHING_RATE * layer)
    if isinstance(gain, FuzzyGain):
        gain = dataclasses.replace(gain, k_max=k_max, k0=min(gain.k0, k_max))
    return BoundaryLayer(layer), gain, predict_noise(stats, g, lam, c, t, k_max, layer)


def noise_aware_autopilot(design: Any, sensors: Any, estimator: Any, seed: Any, **kw: Any) -> Any:
    """``design_autopilot(**kw)`` with the noise-aware rules of this module applied to its
    channel designs, each channel reading ``sensors`` through ``estimator``, seeded by
    ``seed``. ``design`` is :func:`frsmc.vehicles.design_autopilot` (passed in: this module
    extends it)."""
    if not isinstance(sensors, SensorSuite):
        raise ConfigError(
            f"sensors: expected a frsmc.SensorSuite, got {type(sensors).__name__}",
            field="sensors",
        )
    from .sensors import vehicle_estimator

    est = vehicle_estimator(estimator, kw.get("vehicle"), "estimator")
    t = kw.get("sample_time", 0.02)
    chosen = {name: kw[name] for name in ("heading", "depth")}
    plain = design(**kw)
    blocks = {ch.name: ch.plant for ch in plain.channels}
    # The Kalman filter's statistics drive the rules, whatever the run's estimator.
    from ..estimators import Kalman

    stats_est = est if isinstance(est, Kalman) else Kalman()
    stats = {
        n: filter_statistics(blocks[n], stats_est, sensors, t, n) for n in ("heading", "depth")
    }
    from ..guidance import Mission

    mission = isinstance(kw.get("manoeuvre"), Mission)
    for name in ("heading", "depth"):
        base = chosen[name]
        noise_free = None
        rule4 = mission and name == "heading"
        wns = [MISSION_HEADING_WN] if rule4 else [base.wn] + [w for w in BANDWIDTHS if w < base.wn]
        for wn in wns:
            cand = dataclasses.replace(base, wn=wn)
            trial = design(**{**kw, **chosen, name: cand})
            ch = next(c for c in trial.channels if c.name == name)
            g, lam, c = np.asarray(ch.design.g), float(ch.design.lam), np.asarray(ch.plant.c)
            switching, gain, pred = noise_knobs(
                stats[name], g, lam, c, t, base.switching, base.gain, rule4
            )
            cand = dataclasses.replace(cand, switching=switching, gain=gain)
            if noise_free is None:
                from ..simulate import simulate

                metrics: Any = simulate(design(**{**kw, **chosen, name: cand})).metrics()
                noise_free = float(metrics[name]["fin_total_variation"])
            travel = pred.travel_rate * plain.t_final
            chosen[name] = cand
            if rule4 or travel <= TRAVEL_BUDGET * noise_free:
                break
        else:
            warnings.warn(
                f"design_autopilot: the {name} channel's command is predicted to travel "
                f"{travel:.3g} rad from the sensors' noise, {travel / noise_free:.3g} times its "
                f"noise-free travel ({noise_free:.3g} rad), at the lowest bandwidth tried "
                f"({chosen[name].wn} rad/s)",
                FrsmcWarning,
                stacklevel=3,
            )
        if 3.0 * pred.sigma_std > pred.layer:
            warnings.warn(
                f"design_autopilot: the {name} channel's sigma noise ({pred.sigma_std:.3g}) "
                f"would keep sigma outside its layer ({pred.layer:.3g}) {LAYER_SIGMAS:g} sigmas",
                FrsmcWarning,
                stacklevel=3,
            )
    out = design(**{**kw, **chosen})
    channels = [dataclasses.replace(c, sensors=sensors, estimator=est) for c in out.channels]
    return out.replace(channels=channels, **({} if seed is None else {"seed": seed}))
