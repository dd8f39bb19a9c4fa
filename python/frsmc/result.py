"""The result of one run: time series (signals x time, as python-control) and metrics."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ._pickle import reduce_frozen
from .metrics import RunMetrics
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
    """A recorded closed-loop run: of the single loop (:class:`frsmc.Scenario`) or of channels
    flying a plant (:class:`frsmc.vehicles.VehicleScenario`, a vehicle at a trim or an
    :class:`frsmc.LtiPlant`): one class for every :class:`frsmc.System`
    (``frsmc.vehicles.VehicleResult`` is this class).

    Every run has its channels by name (:attr:`channels`, :meth:`channel`); the single loop
    is channel 0, and ``t, y = result`` unpacks the time and channel 0's output for every
    kind. Channel 0's signals are also properties of the result: ``y`` and ``y_ref`` (output
    and reference), ``u_nominal`` (eq. 12), ``u_switch`` (eqs. 13/18), ``sigma`` (the sliding
    function), ``k`` (the switching gain in effect) and ``u_command`` (the command sent to
    the actuator, after its limits, before its servo lag; ``u`` without ``actuator_lag``).

    Attributes
    ----------
    t : ndarray (N,)
        Times (s).
    x : ndarray (n, N)
        States; row i is state i (a vehicle's absolute, in its ``state_names`` order).
    u : ndarray (N,) or (m, N)
        The single loop's applied input (after the actuator's limits and servo lag); on a
        plant with channels, every input the plant receives, in its ``command_names`` order:
        a vehicle's trim command plus each channel's ``u``, clamped to the stops, held inputs
        as given.
    channels : dict of str to ChannelResult
        Each channel's signals and metrics, by name, in order.
    scenario : System
        What was run.
    steps : int
        Integration steps taken.
    guidance : frsmc.guidance.GuidanceResult or None
        The mission's guidance record, metrics and status, when the scenario flew one.
    """

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    channels: dict[str, ChannelResult]
    scenario: Any
    steps: int
    guidance: Any = None  # a frsmc.guidance.GuidanceResult when the scenario flew a mission

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor: the series read-only again (frsmc._pickle)
        return reduce_frozen(self)

    @classmethod
    def of_single_loop(cls, out: dict[str, Any], scenario: Scenario) -> SimulationResult:
        """The single loop's result: its one channel, named by its output."""
        from .metrics import output_unit

        arrays = {name: out[name] for name in ("t", "x", *SIGNALS)}
        for a in arrays.values():
            a.setflags(write=False)
        # with instruments: the estimate and the readings of the one channel
        sc = scenario
        seen: dict[str, Any] = {}
        if getattr(sc, "sensors", None) is not None:
            seen = {k: out[k] if k == "x_hat" else out[k][0] for k in _SEEN if k in out}
            for a in seen.values():
                a.setflags(write=False)
            if "measurements" in seen:
                seen["measurement_names"] = sc.sensors.reading_names(sc.state_names)
        ch = ChannelResult(
            name=sc.output_name,
            input=sc.input_name,
            states=tuple(sc.state_names or ()),
            output=sc.output_name,
            metrics=RunMetrics(out["metrics"]),
            output_unit=output_unit(sc),
            **seen,
            **{k: arrays[k] for k in SIGNALS},
        )
        return cls(
            t=arrays["t"],
            x=arrays["x"],
            u=arrays["u"],
            channels={ch.name: ch},
            scenario=scenario,
            steps=int(out["steps"]),
        )

    @property
    def _flat(self) -> bool:
        """The single loop's result, whose metrics are one flat dict (as a batch keeps them)."""
        return tuple(self.scenario.metric_channels) == ("",)

    # channel 0's signals, the single loop's attributes
    @property
    def y(self) -> np.ndarray:
        """Channel 0's output."""
        return self.channel(0).y

    @property
    def y_ref(self) -> np.ndarray:
        """Channel 0's reference."""
        return self.channel(0).y_ref

    @property
    def u_nominal(self) -> np.ndarray:
        """Channel 0's nominal part (eq. 12)."""
        return self.channel(0).u_nominal

    @property
    def u_switch(self) -> np.ndarray:
        """Channel 0's switching part (eqs. 13/18)."""
        return self.channel(0).u_switch

    @property
    def sigma(self) -> np.ndarray:
        """Channel 0's sliding function."""
        return self.channel(0).sigma

    @property
    def k(self) -> np.ndarray:
        """Channel 0's switching gain in effect."""
        return self.channel(0).k

    @property
    def u_command(self) -> np.ndarray:
        """Channel 0's command sent to its actuator."""
        return self.channel(0).u_command

    @property
    def _metrics(self) -> dict[str, float]:
        return self.channel(0).metrics

    def metrics(self) -> Any:
        """Metrics computed by the core on every integration step (not only the recorded ones).

        Returns
        -------
        dict of str to float
            The single loop's metrics; a run of channels on a plant gives each channel's,
            by channel name (``{"heading": {...}, "depth": {...}}``). Every metric of
            :data:`frsmc.metrics.METRICS` (``iae``, ``ise``,
            ``max_abs_error``, ``overshoot``, ``settling_time``, ``final_error``,
            ``control_energy``, ``total_variation``, ``max_abs_u``, ``max_abs_sigma``,
            ``saturation_time``, ``chattering_index``, ``max_abs_sigma_saturated``,
            ``warning_flags``, ``max_abs_fin``, ``fin_total_variation``, ``final_value``,
            ``iae_final``, ``settled_fin_rate``), in the core's order. Their definitions and
            units are ``frsmc.metrics.METRICS[name].definition`` and ``.unit``, in this
            scenario's units :meth:`metrics_table`, and on the Metrics page of the user guide
            (``docs/guide/metrics.md``).
        """
        if not self._flat:
            return {n: RunMetrics(c.metrics) for n, c in self.channels.items()}
        return RunMetrics(self._metrics)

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
        if not self._flat:
            return self._channel_summary_lines()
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

        if not self._flat:
            from .vehicles.run_checks import mission_problems

            checks = [
                (f"{self.scenario.name}, channel {c}", self._problems(ch))
                for c, ch in self.channels.items()
            ]
            if self.guidance is not None:
                checks.append((f"{self.scenario.name}, mission", mission_problems(self.guidance)))
            return checks
        return [(self.scenario.name, run_warnings(self._metrics))]

    def _problems(self, ch: ChannelResult) -> list[str]:
        """One channel's run checks: a vehicle's fin checks (``frsmc.vehicles.run_checks``),
        or the single loop's on an LTI plant (no stops; the units are the caller's)."""
        from .simulate import run_warnings
        from .vehicles.run_checks import channel_problems

        if getattr(self.scenario.vehicle, "name", "lti") == "lti":
            return run_warnings(ch.metrics)
        return channel_problems(ch.metrics, float(self.t[-1]), self._guided(ch))

    def _guided(self, ch: ChannelResult) -> bool:
        """Whether a channel's reference is the mission's guidance (heading, depth)."""
        return self.guidance is not None and ch.output in ("psi", "z")

    def _channel_summary_lines(self) -> list[str]:
        lines = []
        for name, ch in self.channels.items():
            v = ch.metrics
            if self.scenario.vehicle.name == "lti":  # no fins: the input in its own units
                lines.append(
                    f"{self.scenario.name}, {name}: final {ch.output} = "
                    f"{v['final_value']:.6g}, settling time = {v['settling_time']:.4g} s, "
                    f"overshoot = {v['overshoot']:.3g}, max |u| = {v['max_abs_u']:.4g}, "
                    f"total variation = {v['total_variation']:.4g}"
                )
                continue
            lines.append(
                f"{self.scenario.name}, {name} ({ch.kind}): final {ch.output} = "
                f"{v['final_value']:.6g} {ch.unit}, settling time = {v['settling_time']:.4g} s, "
                f"overshoot = {v['overshoot']:.3g} {ch.unit}, max |fin| = "
                f"{v['max_abs_fin']:.4g} rad, fin travel = {v['fin_total_variation']:.4g} rad, "
                f"fin limited for {v['saturation_time']:.4g} s, fin after settling = "
                f"{v['settled_fin_rate']:.3g} rad/s"
            )
        if self.guidance is not None:
            from .guidance_files import mission_summary

            lines.append(mission_summary(self))
        return lines

    # -- the plant's states and inputs by name

    @property
    def state_names(self) -> tuple[str, ...]:
        """The states' names (the rows of ``x``)."""
        if self._flat:
            return tuple(self.scenario.state_names or ())
        return tuple(self.scenario.vehicle.state_names)

    @property
    def command_names(self) -> tuple[str, ...]:
        """The inputs' names (the rows of ``u``; the single loop's one input)."""
        if self._flat:
            return (self.scenario.input_name,)
        return tuple(self.scenario.vehicle.command_names)

    @property
    def state_units(self) -> dict[str, str]:
        """Units of the states."""
        if self._flat:
            units = self.scenario.state_units or ("",) * len(self.state_names)
            return dict(zip(self.state_names, units, strict=True))
        return dict(self.scenario.vehicle.state_units)

    @property
    def command_units(self) -> dict[str, str]:
        """Units of the inputs."""
        if self._flat:
            return {self.scenario.input_name: self.scenario.input_unit}
        return dict(self.scenario.vehicle.command_units)

    def unit(self, name: str) -> str:
        """The unit of a state or input.

        Parameters
        ----------
        name : str
            A state or input name.

        Returns
        -------
        str
        """
        return {**self.state_units, **self.command_units}[name]

    def __getitem__(self, name: str) -> np.ndarray:
        """A state or input series by name (``result["psi"]``, ``result["delta_r_c"]``)."""
        if name in self.state_names:
            return self.x[self.state_names.index(name)]
        if name in self.command_names:
            return self.u if self.u.ndim == 1 else self.u[self.command_names.index(name)]
        raise KeyError(name)

    @property
    def x_hat(self) -> np.ndarray | None:
        """Channel 0's estimate, with ``sensors`` (docs/estimation.md)."""
        return self.channel(0).x_hat

    @property
    def measurements(self) -> np.ndarray | None:
        """Channel 0's readings (held between deliveries), with ``sensors``."""
        return self.channel(0).measurements

    @property
    def measured(self) -> np.ndarray | None:
        """Where channel 0's readings arrived, with ``sensors``."""
        return self.channel(0).measured

    def channel(self, name: str | int = 0) -> ChannelResult:
        """One channel's result, by name or position.

        Parameters
        ----------
        name : str or int
            The channel's name (the single loop's is its output's: ``"psi"``; a vehicle's
            ``"heading"``, ``"depth"``), or its position 0, 1.

        Returns
        -------
        ChannelResult
        """
        channels = self.channels
        if isinstance(name, int) and not isinstance(name, bool):
            return list(channels.values())[name]
        return channels[str(name)]

    def __iter__(self) -> Iterator[np.ndarray]:
        """``t, y = result``, as python-control's responses (channel 0's output)."""
        return iter((self.t, self.y))

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def to_pandas(self) -> pandas.DataFrame:
        """The time series as a DataFrame indexed by time (pandas imported lazily).

        Returns
        -------
        pandas.DataFrame
            One column per state (named as the scenario's states) and per signal; a run of
            channels on a plant has one per state, per input and per channel's signal
            (``heading.sigma``).

        Raises
        ------
        ModuleNotFoundError
            pandas is not installed (the message names the ``frsmc[pandas]`` extra).
        """
        from ._optional import require

        pd = require("pandas", "SimulationResult.to_pandas()")

        cols: dict[str, np.ndarray] = {}
        names = self.state_names
        for i in range(self.x.shape[0]):
            cols[names[i] if i < len(names) else f"x{i + 1}"] = self.x[i]
        if self._flat:
            for name in SIGNALS:
                cols[name] = getattr(self, name)
        else:
            for i, name in enumerate(self.command_names):
                cols[name] = self.u[i]
            for ch in self.channels.values():
                for name in SIGNALS:
                    cols[f"{ch.name}.{name}"] = getattr(ch, name)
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

        if not self._flat:
            return self._channels_repr()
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

    def _channels_repr(self) -> str:
        from ._format import fmt_number

        t = self.t
        label = "SimulationResult" if self.scenario.vehicle.name == "lti" else "VehicleResult"
        lines = [
            f"<{label} {self.scenario.name!r}: {len(self)} samples, "
            f"t = {fmt_number(t[0])}..{fmt_number(t[-1])} s, {self.steps} steps>"
        ]
        for name, ch in self.channels.items():
            m = ch.metrics
            lines.append(
                f"  {name} ({ch.kind}): settling_time {fmt_number(m['settling_time'], 4)} s, "
                f"final {ch.output} {fmt_number(m['final_value'], 6)} {ch.unit}, max |fin| "
                f"{fmt_number(m['max_abs_fin'], 4)} rad, fin travel "
                f"{fmt_number(m['fin_total_variation'], 4)} rad, fin limited "
                f"{fmt_number(m['saturation_time'], 4)} s"
            )
            # warning_flags decoded, with the vehicle's own checks (as frsmc.simulate warns)
            lines += [f"  run check: {name}: {p}" for p in self._problems(ch)]
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        from ._format import fmt_number
        from ._html import table

        if not self._flat:
            import html

            return f"<pre>{html.escape(repr(self))}</pre>"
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
