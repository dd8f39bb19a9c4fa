"""Stub of the native module ``frsmc._frsmc`` (crates/frsmc-py/src/lib.rs), kept by hand and
checked by ``python -m mypy.stubtest frsmc._frsmc``."""

from typing import Any, Final, final

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "validate",
    "simulate",
    "simulate_batch",
    "default_tuner_config",
    "metric_names",
    "NativeTuner",
    "MAX_ORDER",
    "__version__",
]

#: Largest plant order the core is compiled for.
MAX_ORDER: Final[int]
#: Version of the frsmc-py crate.
__version__: Final[str]

def validate(config: Any) -> dict[str, int]:
    """Checks a configuration without running it; returns the run's sizes
    (``n``, ``steps``, ``steps_per_sample``, ``samples``)."""

def simulate(config: Any) -> dict[str, Any]:
    """Runs one configuration with the GIL released: arrays ``t`` (N,), ``x`` (n, N), ``y``,
    ``y_ref``, ``u``, ``u_nominal``, ``u_switch``, ``sigma``, ``k`` (N,), plus ``steps`` (int)
    and ``metrics`` (dict of float)."""

def simulate_batch(
    configs: list[Any], workers: int | None = None
) -> list[dict[str, Any] | Exception]:
    """Runs many configurations in parallel; one result dict or exception instance each."""

def default_tuner_config() -> dict[str, Any]:
    """The paper's tuner configuration (Table 2) as a plain dict."""

def metric_names() -> list[str]:
    """Metric names, in the core's order."""

@final
class NativeTuner:
    """A validated fuzzy tuner (eqs. 14-16)."""

    def __new__(cls, config: Any) -> NativeTuner: ...
    def evaluate(self, g: NDArray[np.float64], dg: NDArray[np.float64]) -> NDArray[np.float64]:
        """Normalised DK for normalised inputs; 1-D arrays of one length."""
    def delta_k(self, abs_sigma: float, delta_abs_sigma: float) -> float:
        """delta k (physical units) from |sigma| and delta|sigma|."""
