"""frsmc: FRSMC heading and depth autopilots for underwater vehicles.

Sliding-mode control whose integral sliding surface is placed by root locus so that all
closed-loop poles are assigned, with a fuzzy-tuned switching gain and a boundary layer
(Kuo, Huang & Yu, J. Marine Science and Technology 17(1), 2009). The simulator is a Rust
core; this package designs surfaces, builds scenarios and shows results.
"""

from __future__ import annotations

from . import errors, metrics, vehicles
from ._frsmc import __version__
from .batch import BatchResult, monte_carlo, simulate_batch
from .design import (
    DesignStep,
    SurfaceDesign,
    classic_surface,
    explicit_surface,
    place_surface,
    root_locus_design,
)
from .errors import ConfigError, DesignError, DivergenceError, FrsmcError, FrsmcWarning
from .estimators import Complementary, Kalman, Raw
from .law import BoundaryLayer, BoundGain, FixedGain, FuzzyGain, Sign
from .plant import LtiPlant, Plant
from .result import SimulationResult
from .scenario import Scenario
from .sensors import Compass, DepthSensor, Dvl, Gyro, RpmSensor, Sensor, SensorSuite
from .signals import (
    ConstantDisturbance,
    ConstantProfile,
    ConstantReference,
    OceanCurrent,
    ProfileDisturbance,
    Pulse,
    RaisedSine,
    ReferenceModel,
    Sine,
    StepProfile,
    StepReference,
    SumOfSines,
    TableProfile,
    TableReference,
)
from .simulate import simulate
from .system import System
from .tuner import FuzzyTuner

__all__ = [
    "__version__",
    "errors",
    "metrics",
    "vehicles",
    "FrsmcError",
    "ConfigError",
    "DesignError",
    "DivergenceError",
    "FrsmcWarning",
    "SensorSuite",
    "Compass",
    "Gyro",
    "DepthSensor",
    "Dvl",
    "RpmSensor",
    "Sensor",
    "Kalman",
    "Complementary",
    "Raw",
    "root_locus_design",
    "place_surface",
    "classic_surface",
    "explicit_surface",
    "SurfaceDesign",
    "DesignStep",
    "Plant",
    "LtiPlant",
    "Scenario",
    "FixedGain",
    "BoundGain",
    "FuzzyGain",
    "Sign",
    "BoundaryLayer",
    "FuzzyTuner",
    "simulate",
    "SimulationResult",
    "System",
    "simulate_batch",
    "monte_carlo",
    "BatchResult",
    "RaisedSine",
    "StepReference",
    "ConstantReference",
    "TableReference",
    "ReferenceModel",
    "ConstantProfile",
    "StepProfile",
    "Pulse",
    "Sine",
    "SumOfSines",
    "TableProfile",
    "ProfileDisturbance",
    "OceanCurrent",
    "ConstantDisturbance",
]


# The applications (frsmc.paper, frsmc.studies) sit on the library and are imported by name
# (`import frsmc.paper`); the library never imports them (tests/test_layers.py). Until the
# next release `frsmc.paper` and `frsmc.scenarios` are still reached from here, with a
# DeprecationWarning.
def __getattr__(name: str) -> object:
    if name in ("paper", "scenarios"):
        import importlib
        import warnings

        warnings.warn(
            f"frsmc.{name} without `import frsmc.paper` is deprecated: the library no longer "
            "imports the paper's application; write `import frsmc.paper` (the scenarios are "
            "frsmc.paper.paper_steering, ...)",
            DeprecationWarning,
            stacklevel=2,
        )
        return importlib.import_module(f"frsmc.{name}")
    raise AttributeError(f"module 'frsmc' has no attribute {name!r}")
