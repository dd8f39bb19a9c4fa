"""Software-in-the-loop (issue 23, docs/deploy.md): the vehicle in the simulator, its FRSMC
law in a separate controller process, one UDP packet each way per channel and sample on the
loopback interface.

:func:`run` exports the scenario's controller file, spawns the controller process, runs the
scenario with every sample's command taken from it (the core's one stepper; latency and loss
simulated on the simulator's side) and runs it in process too, to compare. Run as
``python -m frsmc.sil --controller FILE --parent ADDR`` this module *is* a controller
process (the default one): the loop of ``frsmc-sil-controller`` (``crates/frsmc-sil``).
"""

from __future__ import annotations

import dataclasses
import sys
from collections.abc import Sequence
from typing import Any

import numpy as np

from . import _frsmc
from .errors import ConfigError, DivergenceError
from .schema import user_error
from .system import System, as_system, user_divergence

__all__ = ["SilResult", "run", "default_controller"]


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
