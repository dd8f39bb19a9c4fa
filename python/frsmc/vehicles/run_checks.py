"""The run checks of a vehicle channel: what a run that "worked" must not do to its fin.

A vehicle channel is judged on the core's metrics (``frsmc.metrics``), with two thresholds of
its own on top of the core's ``warning_flags`` (decoded by :func:`frsmc.simulate.run_warnings`):

* **pinned fin**: the command limited at the fin's stop for more than :data:`PINNED_SHARE` of
  the run (``saturation_time / t_final``). It replaces the core's "more than half the run"
  bit for a vehicle, which it always implies. 10 % is the success criterion of issue 21's
  robustness study: a stern plane at its stop for a tenth of a dive is flying open loop.
* **chattering fin**: the fin travel per second after settling (``settled_fin_rate``) above
  :data:`CHATTER_RATE`. A settled loop holds its fin nearly still; one that keeps moving it
  wears the servo for nothing (docs/vehicles.md, "Run checks", gives the numbers behind it).

A channel whose reference is a mission's guidance (``guided``) is not judged on settling: its
reference moves on every leg, so "outside the settling band at the end of the run" (measured
against the last leg's heading) says nothing about the loop. Its tracking is the mission's
cross-track error and status (:func:`mission_problems`); the fin checks above still apply.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

__all__ = ["PINNED_SHARE", "CHATTER_RATE", "channel_problems", "mission_problems"]

#: Largest share of the run a fin may spend with its command at the stop.
PINNED_SHARE = 0.10
#: Largest fin travel per second after settling (rad/s): one degree per second, 270x the
#: settled stern plane of the reference manoeuvre (6.4e-5 rad/s), below the least of the runs
#: with sensor noise (0.047 rad/s of rudder; docs/vehicles.md, "Run checks").
CHATTER_RATE = math.radians(1.0)

_SATURATED = 1  # the core's bit: limited for more than half the run
_UNSETTLED = 4  # the core's bit: outside the settling band at the end


def channel_problems(
    metrics: Mapping[str, float], t_final: float, guided: bool = False
) -> list[str]:
    """What a vehicle channel's metrics say is wrong, one sentence per problem.

    Parameters
    ----------
    metrics : mapping of str to float
        The channel's metrics (``ChannelResult.metrics``).
    t_final : float
        The run's length (s).
    guided : bool, default False
        Whether the channel's reference is a mission's guidance: no settling check.

    Returns
    -------
    list of str
        Empty for a channel that passes every check.
    """
    from ..simulate import run_warnings

    flags = int(metrics.get("warning_flags", 0.0))
    # the core's half-run bit is implied by the share check below: not said twice
    drop = _SATURATED | (_UNSETTLED if guided else 0)
    problems = run_warnings({**metrics, "warning_flags": float(flags & ~drop)})
    sat = float(metrics.get("saturation_time", 0.0))
    if t_final > 0.0 and sat > PINNED_SHARE * t_final:
        problems.insert(
            0,
            f"the fin was at its stop for {sat:.3g} s, {100.0 * sat / t_final:.3g} % of the "
            f"run (more than {100.0 * PINNED_SHARE:g} %)",
        )
    rate = float(metrics.get("settled_fin_rate", 0.0))
    if math.isfinite(rate) and rate > CHATTER_RATE:
        problems.append(
            f"the fin chatters: {rate:.3g} rad/s of fin travel after settling (more than "
            f"{CHATTER_RATE:.3g} rad/s, 1 deg/s)"
        )
    return problems


def mission_problems(guidance: Any) -> list[str]:
    """What a mission's guidance says is wrong: a leg not acquired, or the run over before
    the mission; empty for a completed mission.

    Parameters
    ----------
    guidance : frsmc.guidance.GuidanceResult
        The mission's record, metrics and status.

    Returns
    -------
    list of str
        One sentence per problem.
    """
    if guidance.status == "completed":
        return []
    legs = guidance.metrics["legs"]
    k = int(guidance.leg[-1]) if len(guidance.leg) else 0
    if guidance.status == "not_acquired":
        return [
            f"the mission ended at t = {guidance.status_time:.6g} s: leg {k} was not acquired "
            "within guidance.acquire_time"
        ]
    return [
        f"the mission did not complete: {guidance.metrics['legs_completed']} of {len(legs)} "
        f"legs at the end of the run (t_final), on leg {k}"
    ]
