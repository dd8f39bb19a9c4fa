"""Software-in-the-loop (issue 23, docs/deploy.md): the vehicle in the simulator, its FRSMC
law in a separate controller process, one UDP packet each way per channel and sample on the
loopback interface.

:func:`run` exports the scenario's controller file, spawns the controller process, runs the
scenario with every sample's command taken from it (the core's one stepper; latency and loss
simulated on the simulator's side) and runs it in process too, to compare. :func:`replay`
steps a controller file on the records of a run (``frsmc run ... --out DIR``, or its
result) and compares its commands with the recorded ones, bit for bit. Run as
``python -m frsmc.sil --controller FILE --parent ADDR`` this module *is* a controller
process (the default one): the loop of ``frsmc-sil-controller`` (``crates/frsmc-sil``).
"""

from __future__ import annotations

import dataclasses
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from . import _frsmc
from .errors import ConfigError, DivergenceError
from .schema import user_error
from .system import System, as_system, user_divergence

__all__ = ["SilResult", "run", "default_controller", "ChannelReplay", "ReplayResult", "replay"]


def default_controller() -> list[str]:
    """The controller process :func:`run` spawns by default: this Python, as
    ``python -m frsmc.sil`` (the controller loop of the installed native module).

    Returns
    -------
    list of str
        A command line; :func:`run` appends ``--controller FILE --parent ADDR``.
    """
    return [sys.executable, "-m", "frsmc.sil"]


@dataclasses.dataclass(frozen=True)
class SilResult:
    """A SIL run and what the link did.

    Attributes
    ----------
    result : VehicleResult
        The run with the controller process in the loop.
    in_process : VehicleResult
        The same scenario run in process.
    identical : bool
        Whether every recorded signal and metric of ``result`` equals ``in_process``'s,
        bit for bit (lossless and in lock-step, it does).
    samples, lost, missed : dict of str to int
        Per channel (by name): samples taken, packets lost (drawn), and samples that applied
        no fresh command (lost, still under way with a latency, or refused by the
        controller).
    held : dict of str to numpy.ndarray
        Per channel, the numbers of the samples at which the last command was held (0, the
        trim, before the first).
    """

    result: Any
    in_process: Any
    identical: bool
    samples: dict[str, int]
    lost: dict[str, int]
    missed: dict[str, int]
    held: dict[str, np.ndarray]


def run(
    scenario: System,
    *,
    latency: int = 0,
    loss: float = 0.0,
    seed: int = 0,
    timeout: float = 2.0,
    controller: Sequence[str] | None = None,
) -> SilResult:
    """Runs a vehicle scenario with its autopilot in a separate controller process.

    Parameters
    ----------
    scenario : frsmc.vehicles.VehicleScenario
        A vehicle's digital FRSMC autopilot (what ``export_controller`` writes), e.g.
        ``frsmc.vehicles.design_autopilot()``.
    latency : int, default 0
        Samples between a measurement and the use of its command (0: lock-step).
    loss : float, default 0.0
        Probability in [0, 1) that a sample's packet is lost (drawn per channel and sample
        from a stream seeded by ``seed``); the fins then hold the last command.
    seed : int, default 0
        The losses' seed.
    timeout : float, default 2.0
        The longest wait for one answer (s): a controller that does not answer ends the run
        with a :class:`frsmc.ConfigError` on ``sil`` naming the channel and the sample.
    controller : sequence of str, optional
        The controller process's command line (``frsmc-sil-controller`` built by ``cargo
        build --release -p frsmc-sil``, say); :func:`default_controller` when omitted.

    Returns
    -------
    SilResult

    Raises
    ------
    ConfigError
        A scenario without a controller file (named as ``frsmc export`` names it), a bad
        ``loss``, ``latency`` or ``timeout``, a controller that does not start
        (``sil.controller``) or fails mid-run (``sil``).
    DivergenceError
        The run diverged.
    """
    s = as_system(scenario, "scenario")
    if isinstance(latency, bool) or not isinstance(latency, int) or latency < 0:
        raise ConfigError(
            f"latency: must be a whole number of samples >= 0, got {latency!r}", field="latency"
        )
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2**64:
        raise ConfigError(f"seed: must be a whole number in [0, 2**64), got {seed!r}", field="seed")
    if isinstance(loss, bool) or not isinstance(loss, (int, float)):
        raise ConfigError(f"loss: must be a probability in [0, 1), got {loss!r}", field="loss")
    command = list(default_controller() if controller is None else controller)
    config = s.to_config()
    try:
        raw = _frsmc.sil_run(
            config,
            command,
            latency=latency,
            loss=float(loss),
            seed=int(seed),
            timeout=float(timeout),
        )
    except ConfigError as exc:
        raise user_error(exc) from exc
    except DivergenceError as exc:
        raise user_divergence(exc, config) from exc
    names = s.channel_names

    def per_channel(key: str) -> dict[str, int]:
        return {n: int(v) for n, v in zip(names, raw[key], strict=True)}

    return SilResult(
        result=s.result_of(raw["result"]),
        in_process=s.result_of(raw["in_process"]),
        identical=bool(raw["identical"]),
        samples=per_channel("samples"),
        lost=per_channel("lost"),
        missed=per_channel("missed"),
        held={n: np.asarray(v, dtype=np.int64) for n, v in zip(names, raw["held"], strict=True)},
    )


@dataclasses.dataclass(frozen=True)
class ChannelReplay:
    """How one channel's recorded commands compare with the controller file's.

    Attributes
    ----------
    samples : int
        Samples stepped.
    identical : bool
        Every command equals the recorded one, bit for bit.
    first_difference : int or None
        The first sample (its number, from 0) whose command differs, if any.
    max_difference : float
        The largest ``abs(replayed - recorded)`` of the commands (0.0 when identical).
    """

    samples: int
    identical: bool
    first_difference: int | None
    max_difference: float


@dataclasses.dataclass(frozen=True)
class ReplayResult:
    """A replay of a recorded run through a controller file.

    Attributes
    ----------
    channels : dict of str to ChannelReplay
        Per channel, by name.
    sample_time : float
        The controller's sample time T (s).
    """

    channels: dict[str, ChannelReplay]
    sample_time: float

    @property
    def identical(self) -> bool:
        """Whether every channel's commands equal the recorded ones, bit for bit."""
        return all(c.identical for c in self.channels.values())


def _recording(run: Any) -> tuple[dict[str, Any], list[str], int, str]:
    """The recorded arrays, the channels' names in order, the run's integration steps and the
    name of the record's decimation field, of a run folder or a run's result."""
    import json

    if isinstance(run, (str, Path)):
        folder = Path(run)
        for name in ("timeseries.npz", "metrics.json"):
            if not (folder / name).is_file():
                raise ConfigError(
                    f"run: {folder} has no {name} (a vehicle run's folder, as `frsmc run "
                    "SCENARIO --out DIR` or VehicleScenario.write_run writes it)",
                    field="run",
                )
        report = json.loads((folder / "metrics.json").read_text())
        with np.load(folder / "timeseries.npz") as npz:
            arrays = {k: npz[k] for k in npz.files}
        if not isinstance(report.get("channels"), dict) or "x" not in arrays:
            raise ConfigError(f"run: {folder} is not a vehicle run's folder", field="run")
        return arrays, list(report["channels"]), int(report["steps"]), "record_every"
    scenario = getattr(run, "scenario", None)
    if not isinstance(scenario, System) or not hasattr(run, "channels"):
        raise ConfigError(
            f"run: must be a run folder or a vehicle run's result, got {type(run).__name__}",
            field="run",
        )
    arrays = {"t": run.t, "x": run.x, "u": run.u}
    for name, ch in run.channels.items():
        arrays[f"{name}.y_ref"] = ch.y_ref
        arrays[f"{name}.u"] = ch.u
        if ch.measurements is not None:
            arrays[f"{name}.measurements"] = ch.measurements
            arrays[f"{name}.measured"] = ch.measured
    return arrays, list(run.channels), int(run.steps), "record_every"


def replay(controller: str | Path | bytes, run: Any) -> ReplayResult:
    """Steps a controller file on the records of a run and compares its commands with the
    simulator's, bit for bit.

    The controller file's runtime (``frsmc-law``, the code the C ABI and the SIL controller
    step) reads, at each sample, what the run recorded at that integration step: the
    channel's measured states, or its instruments' readings with their arrived flags; its
    reference; the fin its servo applied over the period (the mean of the servo's recorded
    positions at the period's steps); the speed, for a schedule. The trims that make the
    recorded absolute states deviations are the controller file's (docs/deploy.md, "Replay
    of a run").

    Parameters
    ----------
    controller : str, Path or bytes
        A controller file (``frsmc export``, ``export_controller``), or its bytes.
    run : str, Path or VehicleResult
        A vehicle run's folder (``frsmc run SCENARIO --out DIR``, ``write_run``: its
        ``timeseries.npz`` and ``metrics.json``), or a vehicle run's result.

    Returns
    -------
    ReplayResult

    Raises
    ------
    ConfigError
        A controller file that does not load (its reason), a run not recorded at every
        integration step (``record_every``), a channel with an estimator whose readings the
        run did not record (``NAME.measurements``), records that do not fit the controller
        (their name), a sample the controller refuses (its time and reason).
    """
    data = controller if isinstance(controller, bytes) else Path(controller).read_bytes()
    arrays, names, steps, every_field = _recording(run)
    t = np.ascontiguousarray(arrays["t"], dtype=np.float64)
    if len(t) != steps + 1:
        every = round(steps / max(len(t) - 1, 1))
        raise ConfigError(
            f"{every_field}: the replay needs every integration step recorded "
            f"(record_every = 1); the run recorded {len(t)} of its {steps + 1} steps "
            f"(record_every = {every})",
            field=every_field,
        )
    summary = _frsmc.read_controller(data)
    per_sample = round(summary["sample_time"] / (t[1] - t[0])) if len(t) > 1 else 1
    channels = []
    for name in names:
        missing = [k for k in (f"{name}.y_ref", f"{name}.u") if k not in arrays]
        if missing:
            raise ConfigError(
                f"run: the records have no {missing[0]} (not a vehicle run's records)",
                field="run",
            )
        m = arrays.get(f"{name}.measurements")
        a = arrays.get(f"{name}.measured")
        channels.append(
            (
                np.ascontiguousarray(arrays[f"{name}.y_ref"], dtype=np.float64),
                np.ascontiguousarray(arrays[f"{name}.u"], dtype=np.float64),
                None if m is None else np.ascontiguousarray(m, dtype=np.float64),
                None if a is None else np.ascontiguousarray(a, dtype=np.bool_),
            )
        )
    x = np.ascontiguousarray(arrays["x"], dtype=np.float64)
    try:
        raw = _frsmc.replay_controller(
            data, t, x, int(np.shape(arrays["u"])[0]), int(per_sample), channels
        )
    except ConfigError as exc:
        # the native replay names a channel by its index; the caller knows it by name
        message, field = str(exc), getattr(exc, "field", None) or "controller"
        for j, name in enumerate(names):
            message = message.replace(f"channels[{j}]", name)
            field = field.replace(f"channels[{j}]", name)
        raise ConfigError(message, field=field) from exc
    return ReplayResult(
        channels={
            name: ChannelReplay(
                samples=int(r["samples"]),
                identical=bool(r["identical"]),
                first_difference=r["first_difference"],
                max_difference=float(r["max_difference"]),
            )
            for name, r in zip(names, raw, strict=True)
        },
        sample_time=float(summary["sample_time"]),
    )


def _serve(argv: Sequence[str]) -> int:
    """The controller process: ``_frsmc.sil_serve`` with these arguments; 0 when it ends by
    one of its bounds, 2 on an error (said on stderr)."""
    try:
        _frsmc.sil_serve(list(argv))
    except ConfigError as exc:
        print(f"frsmc.sil: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(_serve(sys.argv[1:]))
