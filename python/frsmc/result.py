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

__all__ = ["SimulationResult", "ChannelResult"]

#: The recorded signals besides ``t`` and ``x``, in the core's order: the one list of them on
#: the Python side (the core's output keys; ``tests/test_schema.py`` holds the two together
#: until the binding exports its own list).
SIGNALS = ("y", "y_ref", "u", "u_nominal", "u_switch", "sigma", "k", "u_command")


#: What a loop with instruments records of them: the estimate and the readings.
_SEEN = ("x_hat", "measurements", "measured")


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
        Applied input (after the actuator's limits and servo lag), nominal part (eq. 12),
        switching part (13/18).
    sigma, k : ndarray (N,)
        Sliding function and the switching gain in effect.
    u_command : ndarray (N,)
        The command sent to the actuator (after its limits, before its servo lag); equal to
        ``u`` without ``actuator_lag``.
    scenario : Scenario
        What was run.
    steps : int
        Integration steps taken.
    x_hat : ndarray (n, N), optional
        The estimate the law read, with ``sensors`` (docs/estimation.md).
    measurements, measured : ndarray (m, N), optional
        With ``sensors``: what its m readings delivered (held) and where each arrived, as
        :class:`ChannelResult`'s (``channel(0).measurement_names`` names the rows).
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
    u_command: np.ndarray
    scenario: Scenario
    steps: int
    _metrics: dict[str, float] = field(repr=False)
    x_hat: np.ndarray | None = field(default=None, repr=False)
    measurements: np.ndarray | None = field(default=None, repr=False)
    measured: np.ndarray | None = field(default=None, repr=False)

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor: the series read-only again (frsmc._pickle)
        return reduce_frozen(self)

    @classmethod
    def _from_native(cls, out: dict[str, Any], scenario: Scenario) -> SimulationResult:
        arrays = {name: out[name] for name in ("t", "x", *SIGNALS)}
        for a in arrays.values():
            a.setflags(write=False)
        # with instruments: the estimate and the readings of the one channel
        seen: dict[str, Any] = {}
        if getattr(scenario, "sensors", None) is not None:
            seen = {k: out[k] if k == "x_hat" else out[k][0] for k in _SEEN if k in out}
        for a in seen.values():
            a.setflags(write=False)
        return cls(
            **arrays,
            scenario=scenario,
            steps=int(out["steps"]),
            _metrics=dict(out["metrics"]),
            **seen,
        )

    def metrics(self) -> dict[str, float]:
        """Metrics computed by the core on every integration step (not only the recorded ones).

        Returns
        -------
        dict of str to float
            Every metric of :data:`frsmc.metrics.METRICS` (``iae``, ``ise``,
            ``max_abs_error``, ``overshoot``, ``settling_time``, ``final_error``,
            ``control_energy``, ``total_variation``, ``max_abs_u``, ``max_abs_sigma``,
            ``saturation_time``, ``chattering_index``, ``max_abs_sigma_saturated``,
            ``warning_flags``, ``max_abs_fin``, ``fin_total_variation``, ``final_value``,
            ``iae_final``, ``settled_fin_rate``), in the core's order. Their definitions and
            units are ``frsmc.metrics.METRICS[name].definition`` and ``.unit``, in this
            scenario's units :meth:`metrics_table`, and on the Metrics page of the user guide
            (``docs/guide/metrics.md``).
        """
        return dict(self._metrics)

    @property
    def error(self) -> np.ndarray:
        """Tracking error ``y - y_ref``."""
        return self.y - self.y_ref

    def summary_lines(self) -> list[str]:
        """What ``frsmc run`` prints of the run: one line of its main metrics.

        Returns
        -------
        list of str
        """
        m = self._metrics
        return [
            f"{self.scenario.name}: max |e| = {m['max_abs_error']:.4g}, final e = "
            f"{m['final_error']:.3g}, max |u| = {m['max_abs_u']:.4g}, total variation = "
            f"{m['total_variation']:.4g}"
        ]

    def run_checks(self) -> list[tuple[str, list[str]]]:
        """The run checks of the loop: ``(label, problems)`` (what :func:`frsmc.simulate`
        warns of, ``frsmc.simulate.run_check_messages``).

        Returns
        -------
        list of (str, list of str)
        """
        from .simulate import run_warnings

        return [(self.scenario.name, run_warnings(self._metrics))]

    @property
    def channels(self) -> dict[str, ChannelResult]:
        """The one channel, by name (the output's): the single loop as a vehicle run's
        channels are (``result.channel(0)`` is the same)."""
        from .metrics import output_unit

        sc = self.scenario
        ch = ChannelResult(
            name=sc.output_name,
            input=sc.input_name,
            states=tuple(sc.state_names or ()),
            output=sc.output_name,
            metrics=self.metrics(),
            output_unit=output_unit(sc),
            x_hat=self.x_hat,
            measurements=self.measurements,
            measured=self.measured,
            measurement_names=(
                () if self.measurements is None else sc.sensors.reading_names(sc.state_names)
            ),
            **{k: getattr(self, k) for k in SIGNALS},
        )
        return {ch.name: ch}

    def channel(self, name: str | int = 0) -> ChannelResult:
        """The loop's channel, by name or position (0).

        Parameters
        ----------
        name : str or int
            The output's name, or 0.

        Returns
        -------
        ChannelResult
        """
        channels = self.channels
        if isinstance(name, int) and not isinstance(name, bool):
            return list(channels.values())[name]
        return channels[str(name)]

    def __iter__(self) -> Iterator[np.ndarray]:
        """``t, y = result``, as python-control's responses."""
        return iter((self.t, self.y))

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def to_pandas(self) -> pandas.DataFrame:
        """The time series as a DataFrame indexed by time (pandas imported lazily).

        Returns
        -------
        pandas.DataFrame
            One column per state (named as the scenario's states) and per signal.

        Raises
        ------
        ModuleNotFoundError
            pandas is not installed (the message names the ``frsmc[pandas]`` extra).
        """
        from ._optional import require

        pd = require("pandas", "SimulationResult.to_pandas()")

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

    # -- python-control, metrics with units, notebook views (additive) -----------------------

    def to_control(self, outputs: tuple[str, ...] = ("y",)) -> Any:
        """The run as a python-control ``TimeResponseData``: the closed loop's input ``y_d``,
        its output(s) and the plant's states, labelled with the scenario's names.

        Parameters
        ----------
        outputs : tuple of str
            Signals to give as outputs (any name of :func:`frsmc.plot.signal_values`, e.g.
            ``("y", "u")``); ``y`` alone by default, the output of
            :meth:`frsmc.SurfaceDesign.sliding_system`.

        Returns
        -------
        control.TimeResponseData
            ``time``, ``outputs`` (m, N) or (N,) for one, ``states`` (n, N), ``inputs`` (N,)
            the reference.

        Raises
        ------
        ModuleNotFoundError
            python-control is not installed (``pip install 'frsmc[control]'``).
        """
        from ._optional import require
        from .plot import signal_values

        control = require("control", "SimulationResult.to_control()")
        sc = self.scenario
        names = [sc.output_name if o == "y" else o for o in outputs]
        ys = np.array([signal_values(self, o) for o in outputs])
        return control.TimeResponseData(
            self.t,
            ys[0] if len(outputs) == 1 else ys,
            states=self.x,
            inputs=self.y_ref,
            output_labels=names,
            state_labels=list(sc.state_names or ()),
            input_labels=[f"{sc.output_name}_d"],
            title=f"frsmc: {sc.name}",
            sysname=sc.name,
            issiso=len(outputs) == 1,
        )

    def metrics_table(self) -> list[tuple[str, float, str, str]]:
        """The metrics with their units and definitions (:data:`frsmc.metrics.METRICS`).

        Returns
        -------
        list of (name, value, unit, definition)
            In the core's order; units in the scenario's (``rad*s``, ``m``, ...).
        """
        from .metrics import METRICS, metric_units

        units = metric_units(self.scenario)
        m = self._metrics
        return [(k, float(m[k]), units[k], METRICS[k].definition) for k in METRICS if k in m]

    def __repr__(self) -> str:
        from ._format import fmt_number
        from .simulate import run_warnings

        rows = self.metrics_table()
        w = max(len(r[0]) for r in rows) if rows else 0
        lines = [
            f"<SimulationResult {self.scenario.name!r}: {len(self)} samples, "
            f"t = {fmt_number(self.t[0])}..{fmt_number(self.t[-1])} s, {self.steps} steps>"
        ]
        lines += [f"  {n:<{w}}  {fmt_number(v, 6):>12} {u}" for n, v, u, _ in rows]
        # warning_flags is a bit set; say what its bits mean (the run checks of simulate)
        lines += [f"  run check: {p}" for p in run_warnings(self._metrics)]
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        from ._format import fmt_number
        from ._html import table

        rows = [(n, fmt_number(v, 6), u, d) for n, v, u, d in self.metrics_table()]
        return table(
            f"SimulationResult {self.scenario.name}: {len(self)} samples, "
            f"t_final = {fmt_number(self.t[-1])} s, {self.steps} steps",
            ("metric", "value", "unit", "definition"),
            rows,
        )


@dataclass(frozen=True, eq=False)
class ChannelResult:
    """What one channel did: a vehicle's channel, or the single loop of a
    :class:`SimulationResult` (its channel 0).

    Attributes
    ----------
    name : str
        The channel's label.
    input : str
        The command it drives (``delta_r_c`` or ``delta_s_c``).
    states : tuple of str
        Its measured states.
    output : str
        Its output state.
    y, y_ref : ndarray (S,)
        Output and reference, as deviations from the trim (rad or m).
    u, u_nominal, u_switch : ndarray (S,)
        The channel's command (deviation from the trim command, after its limit), its nominal
        part (eq. 12) and switching part (eqs. 13/18), rad. For a :class:`BaselineChannel`,
        ``u_nominal`` is the autopilot's command before the fin's stop and ``u_switch`` 0.
    sigma, k : ndarray (S,)
        Sliding function and switching gain. For a :class:`BaselineChannel`: the heading
        autopilot's sliding variable (0 for depth), and 0.
    u_command : ndarray (S,)
        The command the law sent (as ``u``: the vehicle's fin servo is its own state).
    metrics : dict
        The core's metrics of the channel (as :meth:`frsmc.SimulationResult.metrics`),
        accumulated at every step, the same for either kind of channel: among them
        ``settling_time``, ``overshoot``, ``iae``, ``max_abs_fin`` (actual fin, absolute),
        ``fin_total_variation``, ``saturation_time`` and ``final_value`` (absolute).
    kind : str
        ``"frsmc"`` or ``"baseline"``.
    x_hat : ndarray (len(states), S), optional
        What the law read of its measured states (deviations from the trim): the estimate of
        the channel's estimator, held between its samples, when the channel has ``sensors``
        (``None`` otherwise). The true states are ``VehicleResult.x``.
    measurements : ndarray (m, S), optional
        What the channel's m instruments delivered (deviations from the trim, as ``x_hat``):
        at each sample the latest reading of each, held between its deliveries (before the
        first, the initial state), when the channel has ``sensors`` (``None`` otherwise).
    measured : ndarray of bool (m, S), optional
        Whether each reading arrived (was delivered, not dropped) since the previous recorded
        sample: with every step recorded, exactly at the samples an instrument delivered.
    measurement_names : tuple of str
        The rows of ``measurements``: the instrument and the state it reads (``compass.psi``).
    output_unit : str
        The unit of ``y`` (:attr:`unit`).
    """

    name: str
    input: str  # noqa: A003
    states: tuple[str, ...]
    output: str
    y: np.ndarray
    y_ref: np.ndarray
    u: np.ndarray
    u_nominal: np.ndarray
    u_switch: np.ndarray
    sigma: np.ndarray
    k: np.ndarray
    u_command: np.ndarray
    metrics: dict[str, float]
    kind: str = "frsmc"
    output_unit: str = ""
    x_hat: np.ndarray | None = None
    measurements: np.ndarray | None = None
    measured: np.ndarray | None = None
    measurement_names: tuple[str, ...] = ()

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor: the series read-only again (frsmc._pickle)
        return reduce_frozen(self)

    @property
    def error(self) -> np.ndarray:
        """Tracking error ``y - y_ref``."""
        return self.y - self.y_ref

    @property
    def unit(self) -> str:
        """The unit of ``y`` (and ``y_ref``)."""
        return self.output_unit
