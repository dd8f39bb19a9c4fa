"""The two-channel FRSMC autopilot against the conventional baseline on the same manoeuvre, the
same vehicle, current, start and integration: both are channels of a :class:`VehicleScenario`
run by :func:`frsmc.simulate` (the baseline through :func:`frsmc.vehicles.baseline_scenario`),
and both are scored by the core's one metrics accumulator
(``crates/frsmc-core/src/sim/metrics.rs``), at every RK4 step.

The comparison's ``iae`` is the core's ``iae_final``, the integral of the error against the
set point (where the output should end), not the core's ``iae`` against the channel's own
reference: FRSMC's is the shaped reference, the baseline's its set point, and the two would
not compare.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._json import json_value
from ..errors import ConfigError
from ..simulate import run as run_system
from ..vehicles.autopilot import FLY_METRICS, BaselineAutopilot
from ..vehicles.baseline import baseline_scenario
from ..vehicles.design_autopilot import REFERENCE_MANOEUVRE, Manoeuvre, design_autopilot
from ..vehicles.model import STATE_NAMES, Remus100
from ..vehicles.scenario import VehicleResult, VehicleScenario
from ..vehicles.trim import Trim

__all__ = [
    "METRIC_NAMES",
    "METRIC_UNITS",
    "CORE_METRIC",
    "CHANNELS",
    "OVERSHOOT_GOAL",
    "comparison_metrics",
    "fly_baseline",
    "AutopilotComparison",
    "compare_autopilots",
]

#: The per-channel metrics of a comparison, in order: those :func:`frsmc.vehicles.fly` reports.
METRIC_NAMES: tuple[str, ...] = FLY_METRICS
#: The core metric (``frsmc.metrics.METRICS``) each comparison metric is: all the same name
#: but ``iae``, which is the error against the set point (``iae_final``).
CORE_METRIC: dict[str, str] = {name: name for name in METRIC_NAMES} | {"iae": "iae_final"}
#: The channels (output state, fin command, actual fin).
CHANNELS: dict[str, tuple[str, str, str]] = {
    "heading": ("psi", "delta_r_c", "delta_r"),
    "depth": ("z", "delta_s_c", "delta_s"),
}
#: Units of each metric, per channel.
METRIC_UNITS: dict[str, dict[str, str]] = {
    ch: {
        "settling_time": "s",
        "overshoot": unit,
        "iae": f"{unit} s",
        "max_abs_fin": "rad",
        "fin_total_variation": "rad",
        "saturation_time": "s",
        "final_value": unit,
    }
    for ch, unit in (("heading", "rad"), ("depth", "m"))
}
#: The goal's bound on the overshoot, as a fraction of the set-point change.
OVERSHOOT_GOAL = 0.02

_I = {name: i for i, name in enumerate(STATE_NAMES)}


def comparison_metrics(result: VehicleResult) -> dict[str, dict[str, float]]:
    """The comparison's metrics of a two-channel run, read from the core's per-channel
    metrics (``CORE_METRIC``): the same accumulator for an FRSMC and a baseline channel.

    Parameters
    ----------
    result : VehicleResult
        A run with channels named ``"heading"`` and ``"depth"``.

    Returns
    -------
    dict
        ``{"heading": {...}, "depth": {...}}`` with the keys of ``METRIC_NAMES``:
        ``settling_time`` (s, into the band for good; inf when outside at the end),
        ``overshoot`` (beyond the set point in the direction of travel, >= 0), ``iae``
        (integral of ``|y - set point|``), ``max_abs_fin`` (actual fin, absolute, rad),
        ``fin_total_variation`` (the actual fin's travel, rad), ``saturation_time`` (s, a
        limit changing the command) and ``final_value`` (absolute).
    """
    out = {}
    for ch in CHANNELS:
        core = result.channel(ch).metrics
        out[ch] = {name: float(core[CORE_METRIC[name]]) for name in METRIC_NAMES}
    return out


def _set_points(manoeuvre: Manoeuvre) -> dict[str, float]:
    return {"heading": manoeuvre.heading, "depth": manoeuvre.depth}


def fly_baseline(
    manoeuvre: Manoeuvre = REFERENCE_MANOEUVRE,
    *,
    vehicle: Remus100 | None = None,
    autopilot: BaselineAutopilot | None = None,
    trim: Trim | None = None,
    sample_time: float = 0.02,
    dt: float = 0.01,
    record_every: int = 2,
    sensors: Any = None,
    estimator: Any = None,
    seed: Any = None,
    blocks: dict[str, Any] | None = None,
) -> tuple[VehicleResult, dict[str, dict[str, float]]]:
    """The baseline autopilot on a manoeuvre, as channels of a :class:`VehicleScenario`
    (:func:`frsmc.vehicles.baseline_scenario`) run by :func:`frsmc.simulate`: RK4 at ``dt``,
    the manoeuvre's start, current and rpm, about the FRSMC design's trim.

    Parameters
    ----------
    manoeuvre : Manoeuvre, default REFERENCE_MANOEUVRE
        What to fly.
    vehicle : Remus100, optional
        The vehicle (default: the REMUS 100); it carries the manoeuvre's current.
    autopilot : BaselineAutopilot, optional
        The gains (default: the published ones).
    trim : Trim, optional
        The operating point the run is written about and, when ``manoeuvre.start ==
        "trim"``, the start (default: the trim of the vehicle without current at the
        manoeuvre's rpm, the FRSMC design's).
    sample_time : float, default 0.02
        The autopilot's T (s).
    dt : float, default 0.01
        RK4 step (s).
    record_every : int, default 2
        Recording decimation (2: at the autopilot's samples; the metrics use every step).
    sensors : frsmc.SensorSuite, optional
        The instruments the autopilots read (default: none, the states exactly).
    estimator : str or frsmc.Raw, frsmc.Kalman, frsmc.Complementary, optional
        What they read of ``sensors`` (default ``"raw"``).
    seed : int, optional
        Seed of the instruments' noise.
    blocks : dict, optional
        The estimators' blocks, ``{"heading": ..., "depth": ...}`` (default: the steering and
        diving blocks at ``trim``, :func:`frsmc.vehicles.baseline_scenario`).

    Returns
    -------
    (VehicleResult, dict)
        The run and its :func:`comparison_metrics`.
    """
    flying = manoeuvre.vehicle(vehicle)
    if trim is None:
        trim = Remus100(**{**flying.parameters(), "current_speed": 0.0}).trim(rpm=manoeuvre.rpm)
    scenario = baseline_scenario(
        flying,
        trim,
        depth=manoeuvre.depth,
        heading=manoeuvre.heading,
        t_final=manoeuvre.t_final,
        x0=manoeuvre.x0(trim),
        rpm=manoeuvre.rpm,
        autopilot=autopilot,
        sample_time=sample_time,
        dt=dt,
        record_every=record_every,
        name="baseline",
        sensors=sensors,
        estimator=estimator,
        blocks=blocks,
        **({} if seed is None else {"seed": seed}),
    )
    result = run_system(scenario, {})
    return result, comparison_metrics(result)


def _fmt(v: float) -> str:
    from .._format import fmt_number

    return fmt_number(v, 4)


@dataclass(frozen=True, eq=False)
class AutopilotComparison:
    """FRSMC and the baseline autopilot on one manoeuvre.

    Attributes
    ----------
    manoeuvre : Manoeuvre
        What both flew.
    scenario : VehicleScenario
        The FRSMC autopilot's run (from :func:`frsmc.vehicles.design_autopilot`).
    frsmc : VehicleResult
        Its result.
    baseline : VehicleResult
        The baseline's run (:func:`fly_baseline`).
    metrics : dict
        ``{"frsmc": {"heading": {...}, "depth": {...}}, "baseline": {...}}``, each channel
        with the keys of ``METRIC_NAMES`` (SI units and radians, ``METRIC_UNITS``), by
        :func:`comparison_metrics` for both.
    """

    manoeuvre: Manoeuvre
    scenario: VehicleScenario
    frsmc: VehicleResult
    baseline: VehicleResult
    metrics: dict[str, dict[str, dict[str, float]]]

    def goal(self) -> dict[str, dict[str, bool]]:
        """The goal's inequalities, per channel: ``settles_sooner`` (FRSMC's settling time
        below the baseline's), ``overshoot`` (FRSMC's at most ``OVERSHOOT_GOAL`` of the
        set-point change), ``fin_travel`` (FRSMC's fin total variation at most the
        baseline's).

        Returns
        -------
        dict
            Channel to the three booleans.
        """
        out = {}
        start = self.manoeuvre.x0(self.scenario.trim)
        for ch, (state, _, _) in CHANNELS.items():
            f, b = self.metrics["frsmc"][ch], self.metrics["baseline"][ch]
            travel = abs(_set_points(self.manoeuvre)[ch] - start[_I[state]])
            out[ch] = {
                "settles_sooner": f["settling_time"] < b["settling_time"],
                "overshoot": bool(f["overshoot"] <= OVERSHOOT_GOAL * travel),
                "fin_travel": f["fin_total_variation"] <= b["fin_total_variation"],
            }
        return out

    def to_dict(self) -> dict[str, Any]:
        """``{"autopilots": metrics}``, JSON-ready (an infinite settling time as None).

        Returns
        -------
        dict
        """
        return {"autopilots": json_value(self.metrics)}

    def to_json(self, path: str | Path) -> Path:
        """Writes :meth:`to_dict` as JSON (``vehicle.json`` of ``frsmc reproduce``).

        Parameters
        ----------
        path : str or Path
            The file.

        Returns
        -------
        Path
        """
        p = Path(path)
        p.write_text(json.dumps(self.to_dict(), indent=2) + "\n", encoding="utf-8")
        return p

    def table(self) -> list[tuple[str, str, str, str, str]]:
        """The metrics as rows, channel by channel.

        Returns
        -------
        list of tuple
            ``(channel, metric, unit, frsmc, baseline)`` as text.
        """
        rows = []
        for ch in CHANNELS:
            for m in METRIC_NAMES:
                rows.append(
                    (
                        ch,
                        m,
                        METRIC_UNITS[ch][m],
                        _fmt(self.metrics["frsmc"][ch][m]),
                        _fmt(self.metrics["baseline"][ch][m]),
                    )
                )
        return rows

    def _title(self) -> str:
        m = self.manoeuvre
        return (
            f"AutopilotComparison: {m.depth:g} m, {math.degrees(m.heading):g} deg at "
            f"{m.rpm:g} rpm, {m.t_final:g} s, current {m.current_speed:g} m/s towards "
            f"{math.degrees(m.current_direction):g} deg, from {m.start}, on {self.reading}"
        )

    @property
    def reading(self) -> str:
        """What the autopilots read: ``"the exact states"``, or ``"instruments through
        Kalman"`` (the FRSMC channels' estimator; the baseline's is the same in a
        comparison made by :func:`compare_autopilots`)."""
        if all(getattr(c, "sensors", None) is None for c in self.scenario.channels):
            return "the exact states"
        est = {getattr(c, "estimator", None) for c in self.scenario.channels}
        names = {e if isinstance(e, str) else type(e).__name__ for e in est if e is not None}
        return f"instruments through {', '.join(sorted(names)) or 'Raw'}"

    def __repr__(self) -> str:
        rows = self.table()
        lines = [f"<{self._title()}>"]
        lines.append(f"  {'channel':8} {'metric':20} {'unit':6} {'FRSMC':>12} {'baseline':>12}")
        for ch, m, unit, f, b in rows:
            lines.append(f"  {ch:8} {m:20} {unit:6} {f:>12} {b:>12}")
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        from .._html import table

        return table(
            self._title(), ("channel", "metric", "unit", "FRSMC", "baseline"), self.table()
        )


def compare_autopilots(
    manoeuvre: Manoeuvre = REFERENCE_MANOEUVRE,
    *,
    frsmc: VehicleScenario | None = None,
    baseline: BaselineAutopilot | None = None,
    vehicle: Remus100 | None = None,
    sensors: Any = None,
    estimator: Any = None,
    seed: Any = None,
) -> AutopilotComparison:
    """Flies the FRSMC autopilot and the baseline through one manoeuvre and scores both,
    like with like: both on the exact states (the default), or both on the same instruments
    through the same estimator on the same blocks, with the same noise (``sensors=``).

    The three settings of docs/estimation.md: ``compare_autopilots()`` (exact states),
    ``compare_autopilots(sensors=REMUS100_SENSORS, estimator="raw", seed=1)`` (the
    instruments' latest readings) and ``compare_autopilots(sensors=REMUS100_SENSORS,
    seed=1)`` (the Kalman filter). FRSMC is then ``design_autopilot(sensors=...,
    estimator=..., seed=...)``, the noise-aware design; the baseline keeps its published
    gains and reads the same instruments through the same estimator, on the FRSMC
    channels' blocks. Every metric is of the true states.

    Parameters
    ----------
    manoeuvre : Manoeuvre, default REFERENCE_MANOEUVRE
        What both fly (set points, rpm, current, start).
    frsmc : VehicleScenario, optional
        The FRSMC run; default ``design_autopilot(vehicle, manoeuvre=manoeuvre)``.
    baseline : BaselineAutopilot, optional
        The baseline's gains (default: the published ones).
    vehicle : Remus100, optional
        The vehicle (default: the REMUS 100), carrying the manoeuvre's current.
    sensors : frsmc.SensorSuite, optional
        The instruments both read (``frsmc.vehicles.REMUS100_SENSORS``); default none.
        With ``frsmc=`` given, that scenario flies as it is and only the baseline is given
        these instruments: give the FRSMC channels the same ones for a like comparison.
    estimator : str or frsmc.Raw, frsmc.Kalman, frsmc.Complementary, optional
        What both read of ``sensors`` (default ``"kalman"``); refused without them.
    seed : int, optional
        Seed of the instruments' noise, the same for both runs.

    Returns
    -------
    AutopilotComparison

    Raises
    ------
    ConfigError
        A bad argument (named), or a run the core refuses.
    DivergenceError
        A run diverged.
    """
    if not isinstance(manoeuvre, Manoeuvre):
        raise ConfigError(
            f"manoeuvre: expected a frsmc.vehicles.Manoeuvre, got {type(manoeuvre).__name__}",
            field="manoeuvre",
        )
    for key, value in (("estimator", estimator), ("seed", seed)):
        if sensors is None and value is not None:
            raise ConfigError(
                f"{key}: needs the instruments (sensors=), got {key}={value!r} without them",
                field=key,
            )
    if estimator is None:
        estimator = "kalman"
    if frsmc is None:
        noise = {"sensors": sensors, "estimator": estimator, "seed": seed}
        frsmc = design_autopilot(vehicle, manoeuvre=manoeuvre, **({} if sensors is None else noise))
    elif type(frsmc) is not VehicleScenario:  # nor a single loop (a Scenario)
        raise ConfigError(
            f"frsmc: expected a VehicleScenario (design_autopilot(...)), got "
            f"{type(frsmc).__name__}",
            field="frsmc",
        )
    names = set(frsmc.channel_names)
    if names != set(CHANNELS):
        raise ConfigError(
            f"frsmc: the scenario's channels must be heading and depth, got {sorted(names)}",
            field="frsmc.channels",
        )
    result = run_system(frsmc, {})
    f_metrics = comparison_metrics(result)
    flying = frsmc.vehicle if vehicle is None else vehicle
    if not isinstance(flying, Remus100):
        raise ConfigError(
            "vehicle: the baseline's own runner (the reference implementation's stepping) "
            f"flies the REMUS 100 only, got {type(flying).__name__}",
            field="vehicle",
        )
    run, b_metrics = fly_baseline(
        manoeuvre,
        vehicle=flying,
        autopilot=baseline,
        trim=frsmc.trim,
        sample_time=frsmc.channels[0].sample_time,
        dt=frsmc.dt,
        record_every=frsmc.record_every,
        sensors=sensors,
        estimator=None if sensors is None else estimator,
        seed=None if sensors is None else frsmc.seed if seed is None else seed,
        blocks=None
        if sensors is None
        else {n: c.plant for n, c in zip(frsmc.channel_names, frsmc.channels, strict=True)},
    )
    return AutopilotComparison(
        manoeuvre=manoeuvre,
        scenario=frsmc,
        frsmc=result,
        baseline=run,
        metrics={"frsmc": f_metrics, "baseline": b_metrics},
    )
