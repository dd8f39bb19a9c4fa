"""The two-channel FRSMC autopilot against the conventional baseline on the same manoeuvre, the
same vehicle, current, start and integration; both scored by one metric function.

The metrics are computed here, from the recorded series at the autopilots' common samples,
by :func:`channel_metrics` for both autopilots: the core's FRSMC channel metrics
(``crates/frsmc-core/src/sim/metrics.rs``) measure the error against the shaped reference and
have no actual-fin peak, so they are not the baseline's (``autopilot/metrics.rs``).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._json import json_value
from ..errors import ConfigError
from .autopilot import AutopilotRun, BaselineAutopilot, fly
from .design_autopilot import REFERENCE_MANOEUVRE, Manoeuvre, design_autopilot
from .model import COMMAND_NAMES, STATE_NAMES, Remus100
from .scenario import VehicleResult, VehicleScenario, simulate_vehicle
from .trim import Trim

__all__ = [
    "METRIC_NAMES",
    "METRIC_UNITS",
    "CHANNELS",
    "OVERSHOOT_GOAL",
    "channel_metrics",
    "fly_baseline",
    "AutopilotComparison",
    "compare_autopilots",
]

#: The per-channel metrics of a comparison, in order.
METRIC_NAMES: tuple[str, ...] = (
    "settling_time",
    "overshoot",
    "iae",
    "max_abs_fin",
    "fin_total_variation",
    "saturation_time",
    "final_value",
)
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


def channel_metrics(
    t: Any,
    y: Any,
    set_point: float,
    fin_command: Any,
    fin: Any,
    limits: tuple[float, float],
    *,
    band: float = 0.02,
) -> dict[str, float]:
    """The metrics of one channel from its recorded series (the same for every autopilot).

    Parameters
    ----------
    t : array_like (S,)
        Sample times (s), increasing.
    y : array_like (S,)
        The output (rad or m).
    set_point : float
        Where it should go.
    fin_command, fin : array_like (S,)
        The fin command in force from each sample on, and the actual fin angle (rad).
    limits : (float, float)
        The lowest and highest command the autopilot can send (rad); a command within 1e-12
        of either counts as saturated.
    band : float, default 0.02
        The settling band, as a fraction of the travel ``|set_point - y[0]|``.

    Returns
    -------
    dict
        ``settling_time`` (s: the sample after the last one outside the band; inf when the
        last is outside, 0 when none is), ``overshoot`` (the largest excursion beyond the
        set point in the direction of travel, >= 0), ``iae`` (trapezoidal integral of
        ``|y - set_point|``), ``max_abs_fin`` (rad), ``fin_total_variation`` (sum of
        ``|changes|`` of the command, rad), ``saturation_time`` (s, the intervals starting
        at a saturated sample), ``final_value`` (``y`` at the end).
    """
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    cmd, act = np.asarray(fin_command, dtype=float), np.asarray(fin, dtype=float)
    travel = set_point - y[0]
    width = band * abs(travel) if travel != 0.0 else band
    direction = 1.0 if travel >= 0.0 else -1.0
    e = y - set_point
    outside = np.flatnonzero(np.abs(e) > width)
    if outside.size == 0:
        settling = 0.0
    elif outside[-1] == t.size - 1:
        settling = math.inf
    else:
        settling = float(t[outside[-1] + 1])
    lo, hi = limits
    saturated = (cmd <= lo + 1e-12) | (cmd >= hi - 1e-12)
    ae = np.abs(e)
    return {
        "settling_time": settling,
        "overshoot": max(0.0, float(np.max(direction * e))),
        "iae": float(np.sum(0.5 * np.diff(t) * (ae[1:] + ae[:-1]))),
        "max_abs_fin": float(np.max(np.abs(act))),
        "fin_total_variation": float(np.sum(np.abs(np.diff(cmd)))),
        "saturation_time": float(np.sum(np.diff(t)[saturated[:-1]])),
        "final_value": float(y[-1]),
    }


def _set_points(manoeuvre: Manoeuvre) -> dict[str, float]:
    return {"heading": manoeuvre.heading, "depth": manoeuvre.depth}


def _metrics_of(
    t: Any, x: Any, u: Any, manoeuvre: Manoeuvre, limits: dict[str, tuple[float, float]]
) -> dict[str, dict[str, float]]:
    out = {}
    for ch, (state, command, actual) in CHANNELS.items():
        out[ch] = channel_metrics(
            t,
            x[_I[state]],
            _set_points(manoeuvre)[ch],
            u[COMMAND_NAMES.index(command)],
            x[_I[actual]],
            limits[ch],
        )
    return out


def fly_baseline(
    manoeuvre: Manoeuvre = REFERENCE_MANOEUVRE,
    *,
    vehicle: Remus100 | None = None,
    autopilot: BaselineAutopilot | None = None,
    trim: Trim | None = None,
    sample_time: float = 0.02,
    dt: float = 0.01,
) -> tuple[AutopilotRun, dict[str, dict[str, float]]]:
    """The baseline autopilot on a manoeuvre: ``fly`` with RK4 at ``dt``, the manoeuvre's
    start, current and rpm, and the metrics of :func:`channel_metrics`.

    Parameters
    ----------
    manoeuvre : Manoeuvre, default REFERENCE_MANOEUVRE
        What to fly.
    vehicle : Remus100, optional
        The vehicle (default: the REMUS 100); it carries the manoeuvre's current.
    autopilot : BaselineAutopilot, optional
        The gains (default: the published ones).
    trim : Trim, optional
        The start when ``manoeuvre.start == "trim"`` (default: the trim of the vehicle
        without current at the manoeuvre's rpm, the FRSMC design's).
    sample_time : float, default 0.02
        The autopilot's T (s).
    dt : float, default 0.01
        RK4 step (s).

    Returns
    -------
    (AutopilotRun, dict)
        The run (at the autopilot's samples) and ``{"heading": {...}, "depth": {...}}``.
    """
    flying = manoeuvre.vehicle(vehicle)
    x0 = None
    if manoeuvre.start == "trim":
        if trim is None:
            trim = Remus100(**{**flying.parameters(), "current_speed": 0.0}).trim(rpm=manoeuvre.rpm)
        x0 = manoeuvre.x0(trim)
    run = fly(
        flying,
        autopilot,
        z_ref=manoeuvre.depth,
        psi_ref=manoeuvre.heading,
        rpm=manoeuvre.rpm,
        t_final=manoeuvre.t_final,
        sample_time=sample_time,
        dt=dt,
        x0=x0,
    )
    lim = flying.limits
    limits = {"heading": (-lim[0], lim[0]), "depth": (-lim[1], lim[1])}
    return run, _metrics_of(run.t, run.x, run.u, manoeuvre, limits)


def _frsmc_limits(scenario: VehicleScenario) -> dict[str, tuple[float, float]]:
    """The commands an FRSMC channel can send: the trim command +- its ``max_abs_u``, within
    the fin's stops (as the scenario hands them to the core)."""
    cfg = scenario.to_config(trajectory=False)
    stops = scenario.vehicle.limits
    trim_u = np.asarray(scenario.trim.command, dtype=float)
    out: dict[str, tuple[float, float]] = {}
    for name, ch in zip(scenario.channel_names, cfg["channels"], strict=True):
        k = ch["input"]
        m = ch["law"]["actuator"].get("max_abs", math.inf)
        out[name] = (max(-stops[k], trim_u[k] - m), min(stops[k], trim_u[k] + m))
    return out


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
    baseline : AutopilotRun
        The baseline's run.
    metrics : dict
        ``{"frsmc": {"heading": {...}, "depth": {...}}, "baseline": {...}}``, each channel
        with the keys of ``METRIC_NAMES`` (SI units and radians, ``METRIC_UNITS``), by
        :func:`channel_metrics` for both.
    """

    manoeuvre: Manoeuvre
    scenario: VehicleScenario
    frsmc: VehicleResult
    baseline: AutopilotRun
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
            f"{math.degrees(m.current_direction):g} deg, from {m.start}"
        )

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
) -> AutopilotComparison:
    """Flies the FRSMC autopilot and the baseline through one manoeuvre and scores both.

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
    if frsmc is None:
        frsmc = design_autopilot(vehicle, manoeuvre=manoeuvre)
    elif not isinstance(frsmc, VehicleScenario):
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
    result = simulate_vehicle(frsmc)
    f_metrics = _metrics_of(result.t, result.x, result.u, manoeuvre, _frsmc_limits(frsmc))
    run, b_metrics = fly_baseline(
        manoeuvre,
        vehicle=frsmc.vehicle if vehicle is None else vehicle,
        autopilot=baseline,
        trim=frsmc.trim,
        sample_time=frsmc.channels[0].sample_time,
        dt=frsmc.dt,
    )
    return AutopilotComparison(
        manoeuvre=manoeuvre,
        scenario=frsmc,
        frsmc=result,
        baseline=run,
        metrics={"frsmc": f_metrics, "baseline": b_metrics},
    )
