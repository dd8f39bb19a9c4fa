"""Studies built on the library, as applications of it: the two-channel FRSMC autopilot
against the conventional baseline on the REMUS 100's reference manoeuvre
(:func:`~frsmc.studies.compare_autopilots`, its figures :func:`~frsmc.studies.plot_comparison`
and :func:`~frsmc.studies.plot_comparison_path`; on instruments
:func:`~frsmc.studies.plot_comparison_sensors`), and the robustness study of both over
perturbed vehicles (:func:`~frsmc.studies.robustness_study`).

The library (:mod:`frsmc`, :mod:`frsmc.vehicles`) never imports this package; it imports the
library (``docs/architecture.md``, "Layers").
"""

from __future__ import annotations

from .comparison import (
    CHANNELS,
    CORE_METRIC,
    METRIC_NAMES,
    METRIC_UNITS,
    OVERSHOOT_GOAL,
    AutopilotComparison,
    compare_autopilots,
    comparison_metrics,
    fly_baseline,
)
from .comparison_plot import plot_comparison, plot_comparison_path, plot_comparison_sensors
from .robustness_study import (
    BaselineFactory,
    FrsmcFactory,
    SpeedFrsmcFactory,
    SpeedPlan,
    autopilot_factories,
    robustness_study,
)

__all__ = [
    "AutopilotComparison",
    "compare_autopilots",
    "comparison_metrics",
    "fly_baseline",
    "plot_comparison",
    "plot_comparison_path",
    "plot_comparison_sensors",
    "robustness_study",
    "autopilot_factories",
    "FrsmcFactory",
    "SpeedFrsmcFactory",
    "SpeedPlan",
    "BaselineFactory",
    "CHANNELS",
    "CORE_METRIC",
    "METRIC_NAMES",
    "METRIC_UNITS",
    "OVERSHOOT_GOAL",
]
