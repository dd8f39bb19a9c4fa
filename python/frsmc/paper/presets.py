"""The data of the paper's robustness sweeps: which scenario factory, which parameters and over
which ranges, and which metrics to look at. A sweep tool reads these; they hold no code.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from ..scenario import Scenario
from .scenarios import paper_diving, paper_steering

__all__ = ["SweepPreset", "SWEEP_PRESETS", "METRICS_OF_INTEREST"]

#: Metrics drawn in a robustness plot: tracking, chattering, control effort.
METRICS_OF_INTEREST = ("max_abs_error", "total_variation", "max_abs_u")


@dataclass(frozen=True)
class SweepPreset:
    """A family of scenarios and the uniform ranges of its uncertain parameters.

    Parameters
    ----------
    factory : callable
        Builds a scenario from the parameters (keyword arguments).
    ranges : mapping of str to (float, float)
        The default range of each parameter.
    """

    factory: Callable[..., Scenario]
    ranges: Mapping[str, tuple[float, float]] = field(default_factory=dict)


#: The paper's ``eta`` in [1, 3], its ``|da11| <= 0.1`` (diving) and a current ``Vc`` in
#: [0, 1] (steering; ours, the paper gives no value).
SWEEP_PRESETS: dict[str, SweepPreset] = {
    "steering": SweepPreset(paper_steering, {"eta": (1.0, 3.0), "current": (0.0, 1.0)}),
    "diving": SweepPreset(paper_diving, {"eta": (1.0, 3.0), "da11": (-0.1, 0.1)}),
}
