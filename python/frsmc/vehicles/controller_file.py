"""The controller file: every number a vehicle's computer needs to fly a designed autopilot.

:func:`export_controller` writes the file of a :class:`VehicleScenario` (each channel's
digital FRSMC law: the surface, the discretised equivalent control, the gain law and the
fuzzy tuner's tables, the boundary layer, the limits, the anti-windup, the sample time, the
trim and the reference model; its estimator with its instruments' pattern of arrivals, and
its speed schedule; a mission scenario's waypoint guidance: the waypoints, every guidance
setting and the channels it feeds), in the versioned binary (format version 3) with a
CRC-32 that the core writes and ``frsmc-law`` reads
(``crates/frsmc-law/src/controller/mod.rs`` documents the layout). The C runtime
(``crates/frsmc-law-ffi``, header ``frsmc_law.h``) loads it and runs the simulator's own
law (and guidance), bit for bit. :func:`read_controller` reads a file back as that
runtime does and refuses another version, a bad checksum or a truncated file, naming what is
wrong.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import _frsmc
from .._files import new_file, refuse_existing
from ..errors import ConfigError
from ..schema import user_error

if TYPE_CHECKING:
    from .scenario import VehicleScenario


def export_controller(
    scenario: VehicleScenario, path: str | os.PathLike[str], *, force: bool = False
) -> Path:
    """Writes the controller file of a vehicle scenario's FRSMC channels.

    Parameters
    ----------
    scenario : VehicleScenario
        A scenario whose channels run the digital law (``sampled=True``, as
        :func:`design_autopilot` builds them) on the integral surface of eq. (5).
    path : str or PathLike
        The file to write (conventionally ``*.frsmc``).
    force : bool, default False
        Replace a file that exists.

    Returns
    -------
    Path
        The file written.

    Raises
    ------
    ConfigError
        A setting the file cannot carry (a continuous law, the classic surface, a baseline
        channel, schedules on different speeds), named as the core names it
        (``channels[0].law.sampled``); or ``path`` exists (field ``out``) and ``force`` is
        not given.
    """
    out = Path(path)
    refuse_existing([out], force)
    try:
        data = _frsmc.export_controller(scenario.to_config(trajectory=False))
    except ConfigError as exc:
        raise user_error(exc) from exc
    with new_file(out, binary=True, force=force) as fh:
        fh.write(data)
    return out


def read_controller(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Reads a controller file as the vehicle's runtime does.

    Parameters
    ----------
    path : str or PathLike
        The file.

    Returns
    -------
    dict
        ``version`` (3), ``sample_time`` (s), ``states_per_channel`` (3, or 4 for the
        diving block with heave: a 3-state channel beside it is padded to 4 as the core runs
        it) and ``channels``: per channel its plant
        ``input``, the vehicle ``states`` it measures, their trim ``x_trim``, the trim
        command ``u_trim``, its ``estimator`` (``"kalman"``, ``"complementary"``,
        ``"raw"`` or None: the law reads the states), the ``measurements`` a step takes for
        it (its instruments, or its states) and its ``schedule_speeds`` (None unscheduled);
        ``guidance``: None, or a mission's ``sample_time``, ``heading_channel``,
        ``depth_channel``, ``waypoints`` as (north, east, depth, rpm), ``lookahead`` and
        ``sets_rpm``.

    Raises
    ------
    ConfigError
        The file is truncated, corrupted (its checksum), of another format version (a
        version 1 or 2 file is refused: the message names both versions), of channels of
        another size than 3 or 4 states, or not a controller file: the message says which.
    """
    return _frsmc.read_controller(Path(path).read_bytes())
