"""The result of one run: time series (signals x time, as python-control) and metrics."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ._pickle import reduce_frozen
from .scenario import Scenario

if TYPE_CHECKING:
    import pandas

__all__ = ["SimulationResult"]

#: The recorded signals besides ``t`` and ``x``, in the core's order: the one list of them on
#: the Python side (the core's output keys; ``tests/test_schema.py`` holds the two together
#: until the binding exports its own list).
SIGNALS = ("y", "y_ref", "u", "u_nominal", "u_switch", "sigma", "k")


@dataclass(frozen=True, eq=False)
class SimulationResult:
    """Time series of a closed-loop run.

    Attributes
    ----------
    t : ndarray (N,)
        Times (s).
    x : ndarray (n, N)
        States; row i is state i.
    y, y_ref : ndarray (N,)
        Output and reference.
    u, u_nominal, u_switch : ndarray (N,)
        Applied input (after actuator limits), nominal part (eq. 12), switching part (13/18).
    sigma, k : ndarray (N,)
        Sliding function and the switching gain in effect.
    scenario : Scenario
        What was run.
    steps : int
        Integration steps taken.
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    y_ref: np.ndarray
    u: np.ndarray
    u_nominal: np.ndarray
    u_switch: np.ndarray
    sigma: np.ndarray
    k: np.ndarray
    scenario: Scenario
    steps: int
    _metrics: dict[str, float] = field(repr=False)

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor: the series read-only again (frsmc._pickle)
        return reduce_frozen(self)

    @classmethod
    def _from_native(cls, out: dict[str, Any], scenario: Scenario) -> SimulationResult:
        arrays = {name: out[name] for name in ("t", "x", *SIGNALS)}
        for a in arrays.values():
            a.setflags(write=False)
        return cls(
            **arrays, scenario=scenario, steps=int(out["steps"]), _metrics=dict(out["metrics"])
        )

    def metrics(self) -> dict[str, float]:
        """Metrics computed by the core on every integration step (not only the recorded ones):
        ``iae``, ``ise``, ``max_abs_error``, ``overshoot``, ``settling_time``, ``final_error``,
        ``control_energy``, ``total_variation``, ``max_abs_u``, ``max_abs_sigma``,
        ``saturation_time``."""
        return dict(self._metrics)

    @property
    def error(self) -> np.ndarray:
        """Tracking error ``y - y_ref``."""
        return self.y - self.y_ref

    def __iter__(self) -> Iterator[np.ndarray]:
        """``t, y = result``, as python-control's responses."""
        return iter((self.t, self.y))

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def to_pandas(self) -> pandas.DataFrame:
        """The time series as a DataFrame indexed by time (pandas imported lazily)."""
        import pandas as pd

        cols: dict[str, np.ndarray] = {}
        names = self.scenario.state_names or ()
        for i in range(self.x.shape[0]):
            cols[names[i] if i < len(names) else f"x{i + 1}"] = self.x[i]
        for name in SIGNALS:
            cols[name] = getattr(self, name)
        return pd.DataFrame(cols, index=pd.Index(self.t, name="t"))

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Output and reference against time; see :func:`frsmc.plot.plot_response`."""
        from .plot import plot_response

        return plot_response(self, ax=ax, **kwargs)
