"""Figures of the digital law and the anti-windup (issue 11, ``docs/digital.md``), drawn by
``frsmc reproduce`` and marked as not in the paper: the continuous law, the held law and the
digital law at 20 Hz on the paper's steering and diving runs, a saturated step with and
without anti-windup, and the digital law at the paper's T on realistic instruments, read raw
and through a Kalman filter with the noise-aware design (docs/estimation.md)."""

from __future__ import annotations

import math
import warnings
from typing import Any

import numpy as np

from ..errors import FrsmcWarning
from ..sensors import Sensor, SensorSuite
from ..signals import StepReference
from ..simulate import simulate
from .scenarios import paper_diving, paper_steering

__all__ = [
    "DIGITAL_FIGURES",
    "SAMPLE_TIME",
    "SENSOR_NOISE",
    "SENSOR_RATES",
    "paper_sensors",
    "digital_figure_tasks",
]

#: The digital figures' stems, in the order ``frsmc reproduce`` draws them.
DIGITAL_FIGURES = ("digital_vs_held_20hz", "anti_windup_step", "sensor_noise")

#: The sample period of the comparison (20 Hz).
SAMPLE_TIME = 0.05

#: Standard deviations of the measurement noise of the noise figure, per state, and what each
#: stands for on a small AUV: steering (v, r, psi) a DVL's 1 cm/s, a MEMS gyro's 0.1 deg/s
#: and a compass's 0.5 deg; diving (q, theta, z) the gyro's 0.1 deg/s, an attitude filter's
#: 0.1 deg and a pressure sensor's 2 cm.
SENSOR_NOISE = {
    "steering": (0.01, math.radians(0.1), math.radians(0.5)),
    "diving": (math.radians(0.1), math.radians(0.1), 0.02),
}


#: The instruments' sample rates (Hz), per state, as ``REMUS100_SENSORS``: the DVL at 5 Hz,
#: the gyro at 50 Hz, the compass and attitude at 20 Hz, the depth sensor at 10 Hz.
SENSOR_RATES = {"steering": (5.0, 50.0, 20.0), "diving": (50.0, 20.0, 10.0)}


def paper_sensors(loop: str, states: tuple[str, ...]) -> SensorSuite:
    """The instruments of the noise figure on a paper loop's named ``states``: one
    :class:`frsmc.Sensor` per state, with the noise of ``SENSOR_NOISE`` at the rate of
    ``SENSOR_RATES``.

    Parameters
    ----------
    loop : {"steering", "diving"}
    states : tuple of str
        The loop's state names.

    Returns
    -------
    SensorSuite
    """
    return SensorSuite(
        others=[
            Sensor(state, std, rate)
            for state, std, rate in zip(states, SENSOR_NOISE[loop], SENSOR_RATES[loop], strict=True)
        ]
    )


def _quiet(scenario: Any, **overrides: Any) -> Any:
    # The held law and the wound-up step are shown *because* they fail the run checks.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        return simulate(scenario, **overrides)


def _digital_vs_held() -> Any:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11.0, 6.8), layout="constrained")
    axes = fig.subplots(2, 2, sharex="col")
    for col, (name, scenario, unit) in enumerate(
        (("steering", paper_steering(eta=2.0), "rad"), ("diving", paper_diving(eta=2.0), "m"))
    ):
        cont = _quiet(scenario)
        held = _quiet(scenario, sampled=True, sample_time=SAMPLE_TIME, discretization="held")
        dig = _quiet(scenario, sampled=True, sample_time=SAMPLE_TIME)
        top, bottom = axes[0, col], axes[1, col]
        top.plot(cont.t, cont.y_ref, color="0.6", linestyle=":", label="y_d")
        top.plot(cont.t, cont.y, color="tab:blue", label="continuous (paper)")
        top.plot(dig.t, dig.y, color="tab:green", linestyle="--", label="digital, 20 Hz")
        top.set_ylabel(f"{scenario.output_name} ({unit})")
        top.set_title(f"{name}, eta = 2")
        top.legend(loc="lower right", fontsize=8)
        bottom.plot(held.t, held.u, color="tab:red", linewidth=0.5, label="held, 20 Hz")
        bottom.plot(cont.t, cont.u, color="tab:blue", label="continuous")
        bottom.plot(dig.t, dig.u, color="tab:green", linestyle="--", label="digital, 20 Hz")
        lim = 1.5 * float(np.max(np.abs(cont.u)))
        bottom.set_ylim(-lim, lim)
        peak = float(np.max(np.abs(held.u)))
        bottom.set_title(f"{scenario.input_name}: the held law peaks at {peak:.0f} rad (clipped)")
        bottom.set_ylabel(f"{scenario.input_name} (rad)")
        bottom.set_xlabel("t (s)")
        bottom.legend(loc="lower right", fontsize=8)
    fig.suptitle("Not in the paper: continuous vs held vs digital FRSMC at T = 0.05 s (20 Hz)")
    return fig


def _anti_windup_step() -> Any:
    from matplotlib.figure import Figure

    limit = np.radians(15.0)
    scenario = paper_steering(eta=2.0).replace(
        reference=StepReference(1.0), disturbances=(), max_abs_u=limit, t_final=120.0
    )
    fig = Figure(figsize=(8.0, 6.4), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    styles = {
        "none": {"color": "tab:red"},
        "conditional": {"color": "tab:blue"},
        "back_calculation": {"color": "tab:green", "linestyle": "--"},
    }
    for method, style in styles.items():
        r = _quiet(scenario, anti_windup=method)
        m = r.metrics()
        # The overshoot metric sees only excursions past the set point; conditional
        # integration in the continuous law dips back below it after arriving, so the label
        # also gives the largest deviation once the heading has first reached the set point.
        arrived = np.flatnonzero(r.y >= 1.0)
        after = float(np.max(np.abs(r.y[arrived[0] :] - 1.0))) if arrived.size else float("nan")
        label = (
            f"{method}: overshoot {m['overshoot']:.3f} rad, "
            f"largest |psi - 1| after arrival {after:.3f} rad"
        )
        top.plot(r.t, r.y, label=label, **style)
        bottom.plot(r.t, r.u, label=method, **style)
    top.axhline(1.0, color="0.6", linestyle=":")
    top.set_ylabel("psi (rad)")
    top.legend(loc="lower right", fontsize=8)
    bottom.axhline(limit, color="0.6", linestyle=":")
    bottom.axhline(-limit, color="0.6", linestyle=":")
    bottom.set_ylabel("delta_r (rad)")
    bottom.set_xlabel("t (s)")
    bottom.legend(loc="upper right", fontsize=8)
    fig.suptitle("Not in the paper: 1 rad heading step, rudder limited to +-15 deg, eta = 2")
    return fig


def _sensor_noise() -> Any:
    from matplotlib.figure import Figure

    from ..noise_aware import noise_aware_scenario

    fig = Figure(figsize=(12.0, 9.0), layout="constrained")
    axes = fig.subplots(3, 2, sharex="col")
    for col, (name, scenario, unit) in enumerate(
        (("steering", paper_steering(eta=2.0), "rad"), ("diving", paper_diving(eta=2.0), "m"))
    ):
        t_sample = scenario.sample_time
        suite = paper_sensors(name, scenario.state_names or ())
        clean = _quiet(scenario, sampled=True)
        raw = _quiet(scenario, sampled=True, sensors=suite, estimator="raw", seed=1)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", FrsmcWarning)
            aware = noise_aware_scenario(scenario, suite, "kalman", seed=1)
        filtered = _quiet(aware)
        k = (scenario.state_names or ()).index(scenario.output_name)
        y_ax, u_ax, e_ax = axes[:, col]
        y_ax.plot(clean.t, clean.y_ref, color="0.6", linestyle=":", label="y_d")
        runs = (
            (raw, "instruments read raw", {"color": "tab:orange", "linewidth": 0.6}),
            (filtered, "Kalman filter, noise-aware design", {"color": "tab:green"}),
            (clean, "no noise", {"color": "tab:blue", "linestyle": "--"}),
        )
        for r, label, style in runs:
            m = r.metrics()
            text = (
                f"{label}: max|e| {m['max_abs_error']:.3g} {unit}, "
                f"TV(u) {m['total_variation']:.3g} rad"
            )
            y_ax.plot(r.t, r.y, label=text, **style)
            u_ax.plot(r.t, r.u, label=label, **style)
        for r, label, style in runs[:2]:
            # what the law read of its output against the truth: the held reading, the estimate
            seen = r.channel(0).x_hat[k]
            e_ax.plot(r.t, seen - r.x[k], label=label, **{**style, "linewidth": 0.6})
        lim = 3.0 * float(np.max(np.abs(clean.u)))
        u_ax.set_ylim(-lim, lim)
        peak = float(np.max(np.abs(raw.u)))
        steps = aware.design.steps
        std = ", ".join(
            f"{n} {v:.3g} at {f:g} Hz"
            for n, v, f in zip(
                scenario.state_names or (), SENSOR_NOISE[name], SENSOR_RATES[name], strict=True
            )
        )
        y_ax.set_title(
            f"{name}, eta = 2, digital law at T = {t_sample:g} s\ninstruments: {std}\n"
            f"noise-aware: wn {steps.wn:.3g} rad/s (paper {scenario.design.steps.wn:g}), "
            f"layer {aware.switching.phi:.3g}, k_max {aware.gain.k_max:.3g}"
        )
        y_ax.title.set_fontsize(8)
        y_ax.set_ylabel(f"{scenario.output_name} ({unit})")
        y_ax.legend(loc="lower right", fontsize=7)
        u_ax.set_ylabel(f"{scenario.input_name} (rad)")
        u_ax.set_title(f"raw readings: peaks of {peak:.3g} rad (clipped)", fontsize=8)
        u_ax.legend(loc="upper right", fontsize=7)
        e_ax.set_ylabel(f"{scenario.output_name} read - true ({unit})")
        e_ax.set_xlabel("t (s)")
        e_ax.legend(loc="upper right", fontsize=7)
    fig.suptitle(
        "Not in the paper: the digital law on instruments, read raw and through a Kalman filter"
    )
    return fig


def digital_figure_tasks() -> list[tuple[str, Any]]:
    """The figures of :data:`DIGITAL_FIGURES` as ``(stem, make)``.

    Returns
    -------
    list of (str, callable)
    """
    return [
        ("digital_vs_held_20hz", _digital_vs_held),
        ("anti_windup_step", _anti_windup_step),
        ("sensor_noise", _sensor_noise),
    ]
