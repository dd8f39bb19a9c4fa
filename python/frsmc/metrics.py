"""The metrics of a run, defined on the Python side: what each of
:meth:`frsmc.SimulationResult.metrics` is, and its unit in a scenario's units.

The core accumulates them at every integration step (trapezoidal rule on the step grid for
the integrals); ``e = y - y_d``, ``u`` the applied input after actuator limits. ``[y]`` and
``[u]`` stand for the output's and the input's units (:func:`metric_units` puts in a
scenario's). The definitions are those of ``docs/guide/metrics.md``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

__all__ = ["Metric", "METRICS", "RunMetrics", "metric_units", "output_unit"]


@dataclass(frozen=True)
class Metric:
    """One metric: its definition and its unit in terms of ``[y]`` and ``[u]``.

    Parameters
    ----------
    name : str
        The key in :meth:`frsmc.SimulationResult.metrics`.
    definition : str
        What it is, in one sentence.
    unit : str
        Its unit, with ``[y]`` the output's unit and ``[u]`` the input's.
    """

    name: str
    definition: str
    unit: str


_ROWS = (
    Metric("iae", "integral of |e| dt over the run", "[y]*s"),
    Metric("ise", "integral of e^2 dt over the run", "[y]^2*s"),
    Metric("max_abs_error", "largest |e| at any step", "[y]"),
    Metric(
        "overshoot",
        "peak excursion of y beyond the final reference y_d(t_f) in the direction of travel "
        "(0 if none); in output units, not %",
        "[y]",
    ),
    Metric(
        "settling_time",
        "first time after which |y - y_d(t_f)| stays within settling_band x |y_d(t_f) - "
        "y(0)| (the band relative to the travel to the final reference); inf if outside at "
        "the end",
        "s",
    ),
    Metric("final_error", "e at the end of the run, signed", "[y]"),
    Metric("control_energy", "integral of u^2 dt over the run", "[u]^2*s"),
    Metric(
        "total_variation",
        "sum of |u(t_i) - u(t_i-1)| over the steps, the chattering measure",
        "[u]",
    ),
    Metric("max_abs_u", "largest |u| at any step", "[u]"),
    Metric(
        "max_abs_sigma",
        "largest |sigma| at any step, how far the loop left the sliding surface (eq. 5); "
        "the unit holds for g^T b = 1",
        "[u]*s",
    ),
    Metric(
        "saturation_time",
        "total time during which an actuator limit changed the commanded input",
        "s",
    ),
    Metric(
        "chattering_index",
        "total_variation per second of run, comparable across run lengths",
        "[u]/s",
    ),
    Metric(
        "max_abs_sigma_saturated",
        "largest |sigma| while an actuator limit binds, the wind-up measure (0 if never "
        "limited); the unit holds for g^T b = 1",
        "[u]*s",
    ),
    Metric(
        "warning_flags",
        "bits of the run checks: 1 actuator limited for more than half the run, 2 fuzzy gain "
        "ended at k_max, 4 not settled at the end (frsmc.simulate warns on each)",
        "1",
    ),
    Metric(
        "max_abs_fin",
        "largest |actual actuator position|, absolute: the plant's actuator state where it "
        "has one (the vehicle's fin angle after its servo), else the applied input u",
        "[u]",
    ),
    Metric(
        "fin_total_variation",
        "sum of |changes| of that actual actuator position over the steps, the fin travel",
        "[u]",
    ),
    Metric(
        "final_value",
        "y at the end of the run, absolute (a vehicle's trim output added back)",
        "[y]",
    ),
    Metric(
        "iae_final",
        "integral of |y - y_d(t_f)| dt over the run: the error against where the output "
        "should end, not the shaped reference (a set point held from the start for the "
        "vehicle's baseline autopilot, for which it equals iae)",
        "[y]*s",
    ),
    Metric(
        "settled_fin_rate",
        "fin_total_variation from settling_time to the end, per second of that time: the "
        "fin's travel once the output has settled, the chatter measure (0 if it never "
        "settles)",
        "[u]/s",
    ),
)

#: Every metric of :meth:`frsmc.SimulationResult.metrics`, by name, in the core's order.
METRICS: Mapping[str, Metric] = MappingProxyType({m.name: m for m in _ROWS})


def output_unit(scenario: Any) -> str:
    """The unit of a scenario's output (the unit of the state named ``output_name``).

    Parameters
    ----------
    scenario : Scenario
        Supplies ``state_names``, ``state_units`` and ``output_name``.

    Returns
    -------
    str
        ``""`` when the scenario gives none.
    """
    names = tuple(scenario.state_names or ())
    units = tuple(scenario.state_units or ())
    if scenario.output_name in names and len(units) == len(names):
        return str(units[names.index(scenario.output_name)])
    return ""


def metric_units(scenario: Any) -> dict[str, str]:
    """Each metric's unit in ``scenario``'s units (``[y]`` / ``[u]`` kept where it gives none).

    Parameters
    ----------
    scenario : Scenario
        Supplies the output and input units.

    Returns
    -------
    dict of str to str
        E.g. ``{"iae": "rad*s", "max_abs_u": "rad", "settling_time": "s", ...}``.
    """
    y = output_unit(scenario) or "[y]"
    u = str(scenario.input_unit) or "[u]"
    return {m.name: m.unit.replace("[y]", y).replace("[u]", u) for m in _ROWS}


class RunMetrics(dict):  # type: ignore[type-arg]
    """The metrics of one channel of a run, by name (a dict): the ones it accumulated.

    A run given ``metrics=`` (a selection) accumulates only those; asking for another is a
    :class:`KeyError` that names the setting, not a NaN.
    """

    def __missing__(self, key: str) -> float:
        if key in METRICS:
            raise KeyError(
                f"{key!r}: not accumulated by this run: its metrics= selection leaves it out "
                f"(it has {', '.join(self) or 'none'}); add {key!r} to metrics="
            )
        raise KeyError(key)
