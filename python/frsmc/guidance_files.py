"""The files and the summary of a run that flew a mission (:mod:`frsmc.guidance`): the path
plot (north-east with the waypoints and the legs, equal axes; depth against the distance along
the path), the cross-track error against time, and the mission's metrics.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["MISSION_FILES", "mission_files", "mission_summary", "path_distance"]

#: The files a mission run adds to a vehicle run's (``{fmt}`` the plot format).
MISSION_FILES = ("mission.{fmt}", "cross_track.{fmt}", "mission.json")


def path_distance(result: Any) -> np.ndarray:
    """The distance along the path at each recorded sample (m): the lengths of the legs before
    the active one plus the along-track distance on it.

    Parameters
    ----------
    result : frsmc.vehicles.VehicleResult
        A run that flew a mission.

    Returns
    -------
    ndarray (S,)
    """
    g = result.guidance
    p = result.scenario.guidance.waypoints.points
    lengths = np.hypot(*np.diff(p[:, :2], axis=0).T)
    before = np.concatenate([[0.0], np.cumsum(lengths)])
    return np.asarray(before[g.leg] + g.along)


def _survey_rms(metrics: dict[str, Any]) -> float:
    legs = [leg for leg in metrics["legs"] if leg["samples"]]
    n = sum(leg["samples"] for leg in legs)
    return float(np.sqrt(sum(leg["cross_track_rms"] ** 2 * leg["samples"] for leg in legs) / n))


def mission_summary(result: Any) -> str:
    """One line a leg and the totals, as ``frsmc run`` prints them.

    Parameters
    ----------
    result : frsmc.vehicles.VehicleResult
        A run that flew a mission.

    Returns
    -------
    str
    """
    g = result.guidance
    m = g.metrics
    lines = [
        f"mission: {g.status} at t = {g.status_time:.6g} s, legs completed "
        f"{m['legs_completed']}/{len(m['legs'])}, cross-track max {m['cross_track_max']:.4g} m, "
        f"RMS {m['cross_track_rms']:.4g} m (after acquisition, from metrics_from along each leg)"
    ]
    if g.crab_source != "none":  # the DVL-fed ALOS: where its crab angle came from
        lines.append(f"  crab angle from: {g.crab_source}")
    for k, leg in enumerate(m["legs"]):
        acq = leg["time_to_acquire"]
        lines.append(
            f"  leg {k}: {leg['duration']:.5g} s, acquired "
            + ("never" if acq is None else f"after {acq:.4g} s")
            + f", cross-track max {leg['cross_track_max']:.4g} m, RMS "
            f"{leg['cross_track_rms']:.4g} m, depth error max {leg['vertical_max']:.3g} m"
        )
    return "\n".join(lines)


def _flown(result: Any) -> slice:
    """The samples of the mission: to its completion (the run may go on past it)."""
    g = result.guidance
    if g.status == "completed":
        return slice(0, int(np.searchsorted(result.t, g.status_time)) + 1)
    return slice(None)


def _mission_figure(result: Any, title: str, Figure: Any) -> Any:
    g = result.guidance
    p = result.scenario.guidance.waypoints.points
    on = _flown(result)
    fig = Figure(figsize=(9.0, 8.0), layout="constrained")
    a, b = fig.subplots(2, 1, height_ratios=(3, 1))
    a.plot(p[:, 1], p[:, 0], "k--", lw=0.8, label="legs")
    a.plot(p[:, 1], p[:, 0], "ks", ms=4, label="waypoints")
    for k, (n, e, _) in enumerate(p):
        a.annotate(str(k), (e, n), textcoords="offset points", xytext=(4, 4), fontsize=8)
    a.plot(result["y"][on], result["x"][on], lw=1.2, label="path")
    a.set_aspect("equal", adjustable="datalim")
    a.set_xlabel("east y (m)")
    a.set_ylabel("north x (m)")
    a.legend(loc="best")
    a.set_title(f"{title}: {g.status} at {g.status_time:.5g} s")
    s = path_distance(result)[on]
    b.plot(s, result["z"][on], label="depth z")
    b.plot(s, g.z_d[on], "--", label="depth command z_d")
    b.invert_yaxis()
    b.set_xlabel("distance along the path (m)")
    b.set_ylabel("depth (m, down)")
    b.legend(loc="best")
    return fig


def _cross_track_figure(result: Any, title: str, Figure: Any) -> Any:
    g = result.guidance
    fig = Figure(figsize=(9.0, 4.5), layout="constrained")
    a = fig.subplots()
    on = _flown(result)
    a.plot(result.t[on], g.cross[on], lw=1.0)
    for k in range(1, int(g.leg.max()) + 1):
        a.axvline(result.t[int(np.argmax(g.leg == k))], color="0.7", lw=0.6)
    a.set_xlabel("t (s)")
    a.set_ylabel("cross-track error y_e (m)")
    a.set_title(f"{title}: cross-track error (grey: waypoint switches)")
    return fig


def mission_files(result: Any, out: Path, fmt: str, dpi: int) -> list[tuple[Path, bytes | str]]:
    """The mission's files (:data:`MISSION_FILES`) as (path, content), drawn before any is
    written.

    Parameters
    ----------
    result : frsmc.vehicles.VehicleResult
        A run that flew a mission.
    out : Path
        The output folder.
    fmt : {"png", "pdf"}
        Plot format.
    dpi : int
        PNG resolution.

    Returns
    -------
    list of (Path, bytes or str)
    """
    from matplotlib.figure import Figure

    from ._files import figure_bytes
    from ._json import json_text
    from .plot import tex_safe

    title = tex_safe(result.scenario.name)
    g = result.guidance
    report = {
        "status": g.status,
        "status_time": g.status_time,
        "crab_source": g.crab_source,
        "metrics": g.metrics,
        "units": "m and s; per leg: started, duration, time_to_acquire (s), cross-track and "
        "vertical max and RMS (m), after acquisition and from guidance.metrics_from",
    }
    contents: list[bytes | str] = [
        figure_bytes(_mission_figure(result, title, Figure), fmt, dpi),
        figure_bytes(_cross_track_figure(result, title, Figure), fmt, dpi),
        json_text(report),
    ]
    paths = [out / name.format(fmt=fmt) for name in MISSION_FILES]
    return list(zip(paths, contents, strict=True))
