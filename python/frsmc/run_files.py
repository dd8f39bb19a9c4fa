"""What ``frsmc run`` writes for a run, the one writer of run files (``write_run``), for
every kind of scenario: the time series (CSV and NPZ), ``metrics.json`` with units, the
design, the plots.

* A single loop (:class:`frsmc.Scenario`): ``RUN_FILES``, the plots ``response``, ``states``
  and ``control``.
* A vehicle scenario: ``VEHICLE_RUN_FILES``, every state and command absolute, each
  channel's signals and metrics, the plots of the vehicle's states, each channel's y,
  y_ref, u, sigma, k, and the 3-D path.

Each scenario says which writer is its own (:meth:`frsmc.System.write_run`); the units of a
channel's signals (:func:`channel_units`) are shared with the studies.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .vehicles.registry import VEHICLES

__all__ = [
    "RUN_FILES",
    "VEHICLE_RUN_FILES",
    "CSV_EVERY",
    "write_run",
    "write_single_loop_run",
    "write_vehicle_run",
    "channel_units",
    "channel_metric_units",
    "csv_text",
    "npz_bytes",
    "design_text",
    "vehicle_design_text",
]


def write_run(
    result: Any,
    out: str | Path,
    *,
    fmt: str = "png",
    dpi: int = 110,
    force: bool = False,
    csv_every: int | None = None,
) -> list[Path]:
    """Write one run's files into ``out``: the scenario's own set (:attr:`frsmc.System.run_files`;
    :func:`write_single_loop_run` and :func:`write_vehicle_run` say what each holds).

    Parameters
    ----------
    result : SimulationResult or frsmc.vehicles.VehicleResult
        The run.
    out : str or Path
        Output folder (created if needed).
    fmt : {"png", "pdf"}
        Plot format.
    dpi : int
        PNG resolution.
    force : bool
        Replace files that exist; without it an existing file is an error and nothing is
        written. Either way a file is created new, never written through a link.
    csv_every : int, optional
        Write every ``csv_every``-th recorded sample (and the last) to the CSV (``CSV_EVERY``
        = 10 by default; 1 for every sample). The NPZ has every sample.

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    ConfigError
        An output file exists and ``force`` is not given.
    """
    every = CSV_EVERY if csv_every is None else csv_every
    files: list[Path] = result.scenario.write_run(
        result, out, fmt=fmt, dpi=dpi, force=force, csv_every=every
    )
    return files


#: The files :func:`write_vehicle_run` writes, ``{fmt}`` the plot format.
VEHICLE_RUN_FILES = (
    "timeseries.csv",
    "timeseries.npz",
    "metrics.json",
    "design.txt",
    "states.{fmt}",
    "channels.{fmt}",
    "path.{fmt}",
)

# A channel's recorded signals, in the order the CSV writes them.
_SIGNALS = ("y", "y_ref", "u", "u_nominal", "u_switch", "sigma", "k", "u_command")
# Units by name, over every vehicle: a name means the same quantity on each (the REMUS 100's
# delta_r and the NPS AUV II's are both rudder angles in rad).
STATE_UNITS = {k: v for cls in VEHICLES.values() for k, v in cls.state_units.items()}
COMMAND_UNITS = {k: v for cls in VEHICLES.values() for k, v in cls.command_units.items()}


def _index(result: Any) -> dict[str, int]:
    """The row of each state of the run's vehicle."""
    return {name: i for i, name in enumerate(result.state_names)}


#: The files :func:`write_vehicle_run` writes for channels on an LTI plant (no path).
LTI_RUN_FILES = tuple(name for name in VEHICLE_RUN_FILES if not name.startswith("path."))


def plant_units(scenario: Any) -> tuple[Any, Any]:
    """The units of a channel scenario's states and inputs: a vehicle's, or an LTI plant's
    own (none).

    Parameters
    ----------
    scenario : frsmc.vehicles.VehicleScenario
        The scenario.

    Returns
    -------
    (dict, dict)
        State name to unit, input name to unit.
    """
    if scenario.vehicle.name == "lti":
        return scenario.vehicle.state_units, scenario.vehicle.command_units
    return STATE_UNITS, COMMAND_UNITS


def _units(result: Any) -> tuple[Any, Any]:
    return plant_units(result.scenario)


def channel_units(channel: Any, units: tuple[Any, Any] | None = None) -> dict[str, str]:
    """The unit of each signal of a :class:`frsmc.vehicles.ChannelResult`.

    Parameters
    ----------
    channel : ChannelResult
        One channel of a :class:`frsmc.vehicles.VehicleResult`.
    units : (mapping, mapping), optional
        The units of the plant's states and inputs (a vehicle's by default; an LTI plant's
        own, empty, for its channels).

    Returns
    -------
    dict of str to str
        ``y``, ``y_ref`` in the output's unit; ``u``, ``u_nominal``, ``u_switch``,
        ``u_command`` in rad (fin angles); for an FRSMC channel ``sigma`` in rad*s and ``k``
        in rad, for depth as for heading (:func:`frsmc.plot.signal_units`, the one source);
        the baseline heading autopilot's sigma in rad/s, its k 0 (no unit).
    """
    from .plot import signal_units

    states, commands = units or (STATE_UNITS, COMMAND_UNITS)
    unit = states[channel.output] if channel.output in states else getattr(channel, "unit", "")
    out = signal_units(commands[channel.input], unit)
    del out["error"]
    if channel.kind != "frsmc":
        # Fossen's heading SMC: its sliding variable is a rate error (rad/s); no gain k
        out.update(sigma="rad/s" if channel.output == "psi" else "", k="")
    return out


def channel_metric_units(
    output: str, fin: str, units: tuple[Any, Any] | None = None
) -> dict[str, str]:
    """Each metric's unit for a channel of this output and fin (the linear scenario's units,
    :func:`frsmc.metrics.metric_units`, with the channel's).

    Parameters
    ----------
    output : str
        The channel's output state (``"psi"``, ``"z"``).
    fin : str
        The command it drives (``"delta_r_c"``, ``"delta_s_c"``) or the fin's name.

    units : (mapping, mapping), optional
        The units of the plant's states and inputs, as for :func:`channel_units`.

    Returns
    -------
    dict of str to str
    """
    from .metrics import metric_units

    states, commands = units or (STATE_UNITS, COMMAND_UNITS)

    class _Names:  # what metric_units reads of a scenario, for this channel
        state_names = (*states, output) if output not in states else tuple(states)
        state_units = (*states.values(), "") if output not in states else tuple(states.values())
        output_name = output
        input_unit = commands.get(fin, states.get(fin, ""))

    return metric_units(_Names())


def _files_to_write(
    out: Path, names: Sequence[str], fmt: str, force: bool, csv_every: Any
) -> tuple[list[Path], int]:
    """A run's files (``names``, ``{fmt}`` the figures' format) in ``out``, refused when one
    exists and not ``force``, before anything is drawn; and the CSV's decimation, checked."""
    from ._coerce import count
    from ._files import refuse_existing

    paths = [out / name.format(fmt=fmt) for name in names]
    refuse_existing(paths, force)
    return paths, count(csv_every, "csv_every")


def _head(name: str, unit: str) -> str:
    """A CSV column's header: the name, then its unit in brackets where it has one."""
    return f"{name} [{unit}]" if unit else name


def _vehicle_columns(result: Any) -> list[tuple[str, Any]]:
    cols: list[tuple[str, Any]] = [(_head("t", "s"), result.t)]
    names, commands = result.state_names, result.command_names
    plant_units = _units(result)

    cols += [(_head(n, plant_units[0][n]), row) for n, row in zip(names, result.x, strict=True)]
    cols += [(_head(n, plant_units[1][n]), row) for n, row in zip(commands, result.u, strict=True)]
    for name, ch in result.channels.items():
        units = channel_units(ch, plant_units)
        for sig in _SIGNALS:
            unit = units[sig]
            cols.append((_head(f"{name}.{sig}", unit), getattr(ch, sig)))
        if ch.x_hat is not None:
            # The estimator's estimate of each measured state (docs/estimation.md).
            for state, row in zip(ch.states, ch.x_hat, strict=True):
                cols.append((_head(f"{name}.x_hat.{state}", plant_units[0][state]), row))
        if ch.measurements is not None:
            # What the instruments delivered, held, and whether each arrived (1) at the sample.
            for reading, row, got in zip(
                ch.measurement_names, ch.measurements, ch.measured, strict=True
            ):
                unit = plant_units[0][reading.rsplit(".", 1)[-1]]
                cols.append((_head(f"{name}.measurements.{reading}", unit), row))
                cols.append((f"{name}.measured.{reading}", got.astype(float)))
    return cols


def vehicle_design_text(scenario: Any) -> str:
    """The designs of a vehicle scenario's channels: ``design.txt`` of ``frsmc run``, what
    ``frsmc design`` prints.

    Parameters
    ----------
    scenario : frsmc.vehicles.VehicleScenario
        The scenario.

    Returns
    -------
    str
    """
    from ._format import fmt_value
    from .vehicles.scenario import VehicleChannel

    lines = [f"{scenario.name}: {len(scenario.channels)} channels", ""]
    for i, c in enumerate(scenario.channels):
        states, fin, output, name = c.resolved(f"channels[{i}]", scenario.trim.vehicle)
        if not isinstance(c, VehicleChannel):
            gains = c.autopilot.to_config()[c.kind]
            lines.append(f"{name}: baseline {c.kind} autopilot on {fin}, set point {c.setpoint:g}")
            lines.append("  gains: " + ", ".join(f"{k} = {v:g}" for k, v in gains.items()))
            lines.append("")
            continue
        d = c.design
        lines.append(
            f"{name}: FRSMC on ({', '.join(states)}; {fin}) -> {output}, design by "
            f"{getattr(d, 'method', 'explicit')}"
        )
        table = getattr(d, "table", None)
        if callable(table):
            lines += ["", table(), ""]
        lines.append(f"  surface (eq. 5): g = {fmt_value(d.g)}, lambda = {d.lam:.6g}")
        poles = getattr(d, "poles", None)
        if poles is not None:
            lines.append(f"  sliding poles eig(A_eq), eq. (8): {fmt_value(poles)}")
            lines += [f"  note: {text}" for text in _design_notes(d)]
        lines.append("")
    return "\n".join(lines).rstrip()


def _design_notes(design: Any) -> list[str]:
    """What :func:`frsmc.vehicles.linearize.design_check` warns of in Python (a nearly
    marginal sliding pole, such as the steering block's 40 000 s one), as lines of text."""
    import warnings

    from .errors import FrsmcWarning
    from .vehicles.linearize import design_check

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", FrsmcWarning)
        design_check(design)
    return [
        f"{w.message} (see docs/vehicles.md)"
        for w in caught
        if issubclass(w.category, FrsmcWarning)
    ]


def write_vehicle_run(
    result: Any,
    out: str | Path,
    *,
    fmt: str = "png",
    dpi: int = 110,
    force: bool = False,
    csv_every: int = 10,
) -> list[Path]:
    """Write one vehicle run: ``timeseries.csv``, ``timeseries.npz``, ``metrics.json``,
    ``design.txt`` and the plots ``states``, ``channels`` and ``path``.

    Parameters
    ----------
    result : VehicleResult
        The run.
    out : str or Path
        Output folder (created if needed).
    fmt : {"png", "pdf"}
        Plot format.
    dpi : int
        PNG resolution.
    force : bool
        Replace files that exist; without it an existing file is an error and nothing is
        written. Either way a file is created new, never written through a link.
    csv_every : int
        Write every ``csv_every``-th recorded sample (and the last) to the CSV.

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    ConfigError
        An output file exists and ``force`` is not given.

    Notes
    -----
    The CSV's columns are ``t``, every state and every command (absolute, the unit in
    brackets: ``z [m]``, ``delta_s_c [rad]``), then per channel ``NAME.y``, ``NAME.y_ref``,
    ``NAME.u``, ``NAME.u_nominal``, ``NAME.u_switch``, ``NAME.sigma``, ``NAME.k``,
    ``NAME.u_command`` (the channel's signals: deviations from the trim, as
    :class:`frsmc.vehicles.ChannelResult` has them) and, for a channel with sensors,
    ``NAME.x_hat.STATE`` (its estimator's estimate) and, per reading of its instruments,
    ``NAME.measurements.READING`` (what it delivered, held) and ``NAME.measured.READING``
    (1 where it arrived), 17 significant digits. The NPZ has every sample: ``t``, ``x``
    (15, N), ``u`` (3, N), ``state_names``, ``command_names`` and the channels' signals as
    ``NAME.SIGNAL`` (with sensors ``NAME.x_hat``, (3, N), ``NAME.measurements``, (m, N),
    ``NAME.measured``, bool (m, N), and ``NAME.measurement_names``).
    ``metrics.json`` has, per channel, its kind, fin, output, metrics and their units.
    """
    from matplotlib.figure import Figure

    from ._files import figure_bytes, write_files
    from ._json import json_text
    from .metrics import METRICS
    from .plot import tex_safe

    out = Path(out)
    names = result.scenario.run_files
    paths, csv_every = _files_to_write(out, names, fmt, force, csv_every)
    arrays: dict[str, Any] = {
        "t": result.t,
        "x": result.x,
        "u": result.u,
        "state_names": np.array(result.state_names),
        "command_names": np.array(result.command_names),
    }
    for name, ch in result.channels.items():
        arrays.update({f"{name}.{sig}": getattr(ch, sig) for sig in _SIGNALS})
        if ch.x_hat is not None:
            arrays[f"{name}.x_hat"] = ch.x_hat
        if ch.measurements is not None:
            arrays[f"{name}.measurements"] = ch.measurements
            arrays[f"{name}.measured"] = ch.measured
            arrays[f"{name}.measurement_names"] = np.array(ch.measurement_names)
    report = {
        "scenario": result.scenario.name,
        "steps": result.steps,
        "channels": {
            name: {
                "kind": ch.kind,
                "input": ch.input,
                "output": ch.output,
                "states": list(ch.states),
                "metrics": ch.metrics,
                "units": channel_metric_units(ch.output, ch.input, _units(result)),
                "signal_units": channel_units(ch, _units(result)),
            }
            for name, ch in result.channels.items()
        },
        "definitions": {k: m.definition for k, m in METRICS.items()},
        "csv_every": csv_every,
    }
    # Every figure is drawn before the first file is written: a name matplotlib cannot
    # draw must not leave a half-written folder.
    title = tex_safe(result.scenario.name)
    lti = names == LTI_RUN_FILES
    # looked up here, not bound at import (a test replaces one to see nothing is written)
    makers = (
        (_lti_states_figure, _channels_figure)
        if lti
        else (_states_figure, _channels_figure, _path_figure)
    )
    figures = [figure_bytes(make(result, title, Figure), fmt, dpi) for make in makers]
    contents: list[bytes | str] = [
        csv_text(_vehicle_columns(result), _rows(len(result), csv_every)),
        npz_bytes(arrays),
        json_text(report),
        vehicle_design_text(result.scenario) + "\n",
        *figures,
    ]
    files = list(zip(paths, contents, strict=True))
    if result.guidance is not None:  # a mission: its path, errors, metrics
        from .guidance_files import mission_files

        files += mission_files(result, out, fmt, dpi)
    return write_files(files, force)


def _lti_states_figure(result: Any, title: str, Figure: Any) -> Any:
    """An LTI plant's states and inputs against time."""
    fig = Figure(figsize=(10.0, 7.0), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    for name, row in zip(result.state_names, result.x, strict=True):
        top.plot(result.t, row, label=name)
    for name, row in zip(result.command_names, result.u, strict=True):
        bottom.plot(result.t, row, label=name)
    top.set_ylabel("states")
    bottom.set_ylabel("inputs")
    bottom.set_xlabel("time t (s)")
    for a in (top, bottom):
        a.legend(fontsize="small")
        a.grid(True, alpha=0.3)
    fig.suptitle(f"{title}: plant states and inputs")
    return fig


def _states_figure(result: Any, title: str, Figure: Any) -> Any:
    deg = np.degrees
    fig = Figure(figsize=(13.0, 9.0), layout="constrained")
    ax = fig.subplots(3, 3)
    for a in ax.flat[1:8]:  # every panel against time; the last is the path
        a.sharex(ax[0, 0])
    t, x, u = result.t, result.x, result.u
    row = _index(result)
    command = {name: k for k, name in enumerate(result.command_names)}
    panels = (
        (ax[0, 0], (("z", 1.0, "depth z"),), "depth (m, down)", True),
        (ax[0, 1], (("psi", deg, "heading psi"),), "heading (deg)", False),
        (ax[0, 2], (("theta", deg, "pitch theta"), ("phi", deg, "roll phi")), "(deg)", False),
        (
            ax[1, 0],
            (("u", 1.0, "surge u"), ("v", 1.0, "sway v"), ("w", 1.0, "heave w")),
            "(m/s)",
            False,
        ),
        (ax[1, 1], (("p", deg, "p"), ("q", deg, "q"), ("r", deg, "r")), "rates (deg/s)", False),
        (ax[1, 2], (("n", 1.0, "propeller n"),), "(rpm)", False),
    )
    for a, series, label, invert in panels:
        for name, scale, text in series:
            v = scale(x[row[name]]) if callable(scale) else x[row[name]]
            a.plot(t, v, label=text)
        a.set_ylabel(label)
        if invert:
            a.invert_yaxis()
        a.legend(fontsize="small")
    a = ax[1, 2]
    a.plot(t, u[command["n_c"]], "--", lw=0.8, label="command n_c")
    a.legend(fontsize="small")
    for col, (fin, text) in enumerate((("delta_r", "rudder"), ("delta_s", "stern plane"))):
        a = ax[2, col]
        k = command[f"{fin}_c"]
        a.plot(t, deg(u[k]), lw=0.8, alpha=0.7, label=f"command {fin}_c")
        a.plot(t, deg(x[row[fin]]), label=f"actual {fin}")
        a.set_ylabel(f"{text} (deg)")
        a.legend(fontsize="small")
    a = ax[2, 2]
    a.plot(x[row["y"]], x[row["x"]])
    a.set_xlabel("east y (m)")
    a.set_ylabel("north x (m)")
    a.set_title("horizontal path", fontsize="small")
    for a in ax[2, :2]:
        a.set_xlabel("time t (s)")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.suptitle(f"{title}: vehicle states")
    return fig


def _readings_of(ch: Any, state: str) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """A channel's readings of ``state`` (name, value, where it arrived); none without
    instruments."""
    if ch.measurements is None:
        return []
    return [
        (name, value, np.asarray(got, dtype=bool))
        for name, value, got in zip(ch.measurement_names, ch.measurements, ch.measured, strict=True)
        if name.rsplit(".", 1)[-1] == state
    ]


def _channels_figure(result: Any, title: str, Figure: Any) -> Any:
    from .plot import tex_safe

    chans = list(result.channels.values())
    fig = Figure(figsize=(14.0, 3.2 * len(chans) + 0.6), layout="constrained")
    ax = np.atleast_2d(fig.subplots(len(chans), 4, sharex=True, squeeze=False))
    t = result.t
    lti = result.scenario.vehicle.name == "lti"  # no trim, no fins, the caller's units
    trim = "" if lti else " - trim"

    def scaled(unit: str) -> tuple[Any, str]:
        """Angles in degrees; other units as they are."""
        return (np.degrees, "deg") if unit == "rad" else ((lambda v: v), unit or "-")

    for r, ch in enumerate(chans):
        units = channel_units(ch, _units(result))
        ys, yu = scaled(units["y"])
        us, uu = scaled(units["u"])
        a = ax[r, 0]
        a.plot(t, ys(ch.y), label=f"{ch.output}{trim} (true)")
        for reading, value, got in _readings_of(ch, ch.output):
            a.plot(t[got], ys(value[got]), ".", ms=1.5, alpha=0.5, label=f"measured ({reading})")
        if ch.x_hat is not None:
            out = ch.states.index(ch.output)
            a.plot(t, ys(ch.x_hat[out]), lw=0.7, alpha=0.8, label="estimated")
        a.plot(t, ys(ch.y_ref), "--", label="reference y_ref")
        label = tex_safe(ch.name)  # a user's name, drawn as written, never as mathtext
        a.set_ylabel(f"{label}: y ({yu})")
        a.legend(fontsize="small")
        a = ax[r, 1]
        a.plot(t, us(ch.u_command), lw=0.8, alpha=0.7, label="u command")
        a.plot(t, us(ch.u), label="u (limited)")
        a.plot(t, us(ch.u_nominal), ":", lw=0.8, label="u_nominal")
        a.set_ylabel(f"{label}: {'input' if lti else 'fin'} {ch.input}{trim} ({uu})")
        a.legend(fontsize="small")
        a = ax[r, 2]
        a.plot(t, ch.sigma)
        a.set_ylabel(f"{label}: sigma ({units['sigma'] or '-'})")
        a = ax[r, 3]
        a.plot(t, ch.k)
        a.set_ylabel(f"{label}: k ({units['k'] or '-'})")
        if ch.kind != "frsmc":
            a.set_title("baseline: no switching gain", fontsize="small")
    for a in ax[-1]:
        a.set_xlabel("time t (s)")
    for a in ax.flat:
        a.grid(True, alpha=0.3)
    fig.suptitle(f"{title}: channels" + ("" if lti else " (deviations from the trim)"))
    return fig


def _path_figure(result: Any, title: str, Figure: Any) -> Any:
    x, row = result.x, _index(result)
    fig = Figure(figsize=(9.0, 7.0), layout="constrained")
    a = fig.add_subplot(projection="3d")
    north, east, down = x[row["x"]], x[row["y"]], x[row["z"]]
    a.plot(east, north, down)
    a.plot(east[:1], north[:1], down[:1], "ks", label="start")
    a.plot(east[-1:], north[-1:], down[-1:], "o", label="end")
    a.invert_zaxis()
    a.set_xlabel("east y (m)")
    a.set_ylabel("north x (m)")
    a.set_zlabel("depth z (m, down)")
    a.legend()
    a.set_title(f"{title}: path over {result.t[-1]:g} s")
    return fig


# ---------------------------------------------------------------- a single loop


def _columns(result: Any) -> list[tuple[str, Any]]:
    from .plot import signal_unit
    from .result import SIGNALS

    sc = result.scenario

    def head(name: str, signal: str) -> str:
        return _head(name, signal_unit(sc, signal))

    cols: list[tuple[str, Any]] = [(head("t", "t"), result.t)]
    for name, row in zip(sc.state_names, result.x, strict=True):
        col = f"x_{name}" if name in SIGNALS or name == "t" else name
        cols.append((head(col, name), row))
    cols += [(head(name, name), getattr(result, name)) for name in SIGNALS]
    return cols


#: ``frsmc run``'s default decimation of ``timeseries.csv``: every 10th recorded sample (with
#: the default dt = 1e-3 s, 100 samples per second; 60 s of a 3-state plant is about 1.3 MB
#: instead of 13 MB). ``--csv-every 1`` writes every sample; the NPZ always has all of them.
CSV_EVERY = 10


def _rows(n: int, every: int) -> Any:
    import numpy as np

    idx = np.arange(0, n, every)
    if idx[-1] != n - 1:  # the final sample always: it is where the run ended
        idx = np.append(idx, n - 1)
    return idx


#: The files :func:`write_run` writes, ``{fmt}`` the plot format.
RUN_FILES = (
    "timeseries.csv",
    "timeseries.npz",
    "metrics.json",
    "design.txt",
    "response.{fmt}",
    "states.{fmt}",
    "control.{fmt}",
)


def _csv_header(names: Sequence[str]) -> str:
    """The header row, quoted as CSV needs (a state name may hold a comma, a quote or a
    line break)."""
    buf = io.StringIO()
    # The terminator must be "\n" for csv to quote a name holding one; it is cut off after.
    csv.writer(buf, lineterminator="\n").writerow(names)
    return buf.getvalue()[:-1]


def write_single_loop_run(
    result: Any,
    out: str | Path,
    *,
    fmt: str = "png",
    dpi: int = 110,
    force: bool = False,
    csv_every: int = CSV_EVERY,
) -> list[Path]:
    """Write one run: ``timeseries.csv``, ``timeseries.npz``, ``metrics.json``,
    ``design.txt`` and the plots ``response``, ``states`` and ``control``.

    Parameters
    ----------
    result : SimulationResult
        The run of a single loop.
    out : str or Path
        Output folder (created if needed).
    fmt : {"png", "pdf"}
        Plot format.
    dpi : int
        PNG resolution.
    force : bool
        Replace files that exist; without it an existing file is an error and nothing is
        written. Either way a file is created new, never written through a link.
    csv_every : int
        Write every ``csv_every``-th recorded sample (and the last) to the CSV
        (``CSV_EVERY`` = 10 by default; 1 for every sample). The NPZ has every sample.

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    ConfigError
        An output file exists and ``force`` is not given.

    Notes
    -----
    The CSV has a header row (``t``, the state names, ``y``, ``y_ref``, ``u``,
    ``u_nominal``, ``u_switch``, ``sigma``, ``k``, ``u_command``, each followed by its unit in
    brackets where the scenario gives one, e.g. ``psi [rad]``; quoted where CSV needs it) and every
    value with 17 significant digits, so it reads back to the same floats. The NPZ holds
    every recorded sample, with ``x`` as one (n, N) array and the state names.
    ``metrics.json`` has the metrics, their ``units`` and ``definitions``
    (:data:`frsmc.metrics.METRICS`).
    """
    import numpy as np
    from matplotlib.figure import Figure

    from ._files import figure_bytes, write_files
    from ._json import json_text
    from .metrics import METRICS, metric_units
    from .plot import no_offset, plot_control, plot_response, plot_signal, tex_safe
    from .result import SIGNALS

    out = Path(out)
    paths, csv_every = _files_to_write(out, RUN_FILES, fmt, force, csv_every)
    sc = result.scenario
    cols = _columns(result)
    arrays = {"t": result.t, "x": result.x, **{name: getattr(result, name) for name in SIGNALS}}
    report = {
        "scenario": sc.name,
        "steps": result.steps,
        "metrics": result.metrics(),
        "units": metric_units(sc),
        "definitions": {k: m.definition for k, m in METRICS.items()},
        "csv_every": csv_every,
    }

    name = tex_safe(sc.name)
    fig = Figure(figsize=(8, 7), layout="constrained")
    ax1, ax2 = fig.subplots(2, 1)
    plot_response(result, ax1, label=tex_safe(sc.output_name), max_points=4000)
    ax1.set_title(f"{name}: output and reference")
    ax1.grid(True, alpha=0.3)
    plot_signal(result, "error", ax2)
    ax2.set_title("tracking error")
    ax2.grid(True, alpha=0.3)
    no_offset(ax2)
    response = figure_bytes(fig, fmt, dpi)

    n = result.x.shape[0]
    fig = Figure(figsize=(8, 2.4 * n), layout="constrained")
    axes = fig.subplots(n, 1, squeeze=False)
    loop = result.channel(0)
    for i, state in enumerate(sc.state_names):
        plot_signal(result, state, axes[i, 0])
        # with instruments: what they measured and what the law read (docs/estimation.md)
        for reading, value, got in _readings_of(loop, state):
            axes[i, 0].plot(result.t[got], value[got], ".", ms=1.5, label=f"measured ({reading})")
        if loop.x_hat is not None:
            axes[i, 0].plot(result.t, loop.x_hat[i], lw=0.7, label="estimated")
            axes[i, 0].legend(fontsize="small")
        axes[i, 0].grid(True, alpha=0.3)
    axes[0, 0].set_title(f"{name}: states")
    states = figure_bytes(fig, fmt, dpi)

    fig = Figure(figsize=(10, 10), layout="constrained")
    plot_control(result, fig.subplots(4, 1, sharex=True))
    control = figure_bytes(fig, fmt, dpi)

    contents = (
        csv_text(cols, _rows(len(result), csv_every)),
        npz_bytes(arrays, state_names=np.array(list(sc.state_names))),
        json_text(report),
        design_text(sc) + "\n",
        response,
        states,
        control,
    )
    return write_files(list(zip(paths, contents, strict=True)), force)


def csv_text(cols: Sequence[tuple[str, Any]], rows: Any) -> str:
    """The CSV of ``frsmc run``: a header row of the column names, then the selected
    ``rows`` of the columns' values with 17 significant digits (they read back exactly).

    Parameters
    ----------
    cols : sequence of (str, array)
        Each column's header and values.
    rows : array of int
        The samples to write.

    Returns
    -------
    str
    """
    import numpy as np

    buf = io.StringIO()
    np.savetxt(
        buf,
        np.column_stack([c for _, c in cols])[rows],
        delimiter=",",
        header=_csv_header([n for n, _ in cols]),
        comments="",
        fmt="%.17g",
    )
    return buf.getvalue()


def npz_bytes(arrays: dict[str, Any], **more: Any) -> bytes:
    """The arrays as an uncompressed ``.npz`` file's bytes.

    Parameters
    ----------
    arrays : dict of str to array
        The arrays, by name.
    **more
        More arrays (the names of the states, ...).

    Returns
    -------
    bytes
    """
    import numpy as np

    buf = io.BytesIO()
    np.savez(buf, **arrays, **more)
    return buf.getvalue()


def design_text(scenario: Any) -> str:
    """The design of a single loop: ``design.txt`` of ``frsmc run``, what ``frsmc design``
    prints (Steps 1-6, the surface, the nominal and switching laws, the sliding poles).

    Parameters
    ----------
    scenario : Scenario
        The single loop.

    Returns
    -------
    str
    """
    from ._format import fmt_value

    d = scenario.design
    lines = [f"{scenario.name}: design by {d.method}", "", d.table(), ""]
    gs = fmt_value(d.g)
    y, yd = scenario.output_name, f"{scenario.output_name}_d"
    if d.kind == "integral":
        lines.append(
            f"surface (eq. 5): sigma = {gs} (x - x0) + ({d.lam:.6g}) * int_0^t ({y} - {yd}) dt"
        )
        lines.append(
            f"nominal control (eq. 12): u_o = {fmt_value(d.u_gains + 0.0)} x "  # + 0.0: no -0
            f"+ ({d.u_error_gain:.6g}) ({y} - {yd})"
        )
    else:
        gc = float(d.g @ scenario.plant.c)
        lines.append(f"surface (eq. 4, tracking form): sigma = {gs} x - ({gc:.6g}) {yd}")
    phi = scenario.boundary_layer
    lines.append(
        "switching control (eqs. 13, 18): u_s = -|g^T b|^-1 k sgn(g^T b) "
        + ("sgn(sigma)" if phi is None else f"sat(sigma / {phi:g})")
    )
    lines.append(f"sliding poles eig(A_eq), eq. (8): {fmt_value(d.poles)}")
    return "\n".join(lines)
