"""What ``print()`` and a notebook show of a trim, a linearisation and the manoeuvres: named
values with units instead of raw arrays, as text (``__repr__``) and as an HTML table
(``_repr_html_``, every cell escaped by :func:`frsmc._html.table`)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .._format import fmt_number
from .._html import table
from .registry import VEHICLES

if TYPE_CHECKING:
    from .linearize import Linearization
    from .manoeuvres import TurningCircle, ZigzagTest
    from .trim import Trim

__all__ = ["Summary", "trim_summary", "linearization_summary", "manoeuvre_summary", "UNITS"]

#: Units of the manoeuvres' metrics (:class:`TurningCircle`, :class:`ZigzagTest`).
UNITS: dict[str, str] = {
    "advance": "m",
    "transfer": "m",
    "tactical_diameter": "m",
    "steady_diameter": "m",
    "steady_yaw_rate": "rad/s",
    "steady_speed": "m/s",
    "speed_loss": "",  # a fraction of the approach speed
    "time_to_90": "s",
    "time_to_180": "s",
    "depth_change": "m",
    "max_roll": "rad",
    "first_overshoot": "rad",
    "second_overshoot": "rad",
    "initial_turning_time": "s",
    "time_to_first_peak": "s",
    "period": "s",
    "switches": "",  # a count
}
_ANGLES = {"rad", "rad/s"}


class Summary:
    """A title and rows of ``(quantity, value, unit, note)``, as text or HTML.

    Parameters
    ----------
    title : str
        The first line (in ``<...>``) or the table's title.
    rows : sequence of (str, str, str, str)
        Quantity, value (as text), unit, note.
    """

    header = ("quantity", "value", "unit", "note")

    def __init__(self, title: str, rows: Sequence[tuple[str, str, str, str]]) -> None:
        self.title = title
        self.rows = list(rows)

    def text(self) -> str:
        """``<title>`` and one aligned line per row."""
        w = max((len(r[0]) for r in self.rows), default=0)
        # numbers aligned on their right; a long value (a list of poles) just runs on
        v = max((len(r[1]) for r in self.rows if len(r[1]) <= 14), default=0)
        lines = [f"<{self.title}>"]
        for name, value, unit, note in self.rows:
            line = f"  {name:<{w}}  {value:>{v}} {unit}"
            pad = max(w + v + 12, len(line))
            lines.append(f"{line:<{pad}}  {note}".rstrip() if note else line.rstrip())
        return "\n".join(lines)

    def html(self) -> str:
        """The rows as an HTML table under the title."""
        return table(self.title, self.header, self.rows)


def _deg(value: float, unit: str) -> str:
    """An angle's value in degrees, for the note column."""
    if unit not in _ANGLES or not math.isfinite(value):
        return ""
    return f"{math.degrees(value):.4g} deg" + ("/s" if unit == "rad/s" else "")


def _operating_point(trim: Trim) -> str:
    return f"u = {fmt_number(trim.speed, 4)} m/s at {fmt_number(trim.rpm, 5)} rpm"


def trim_summary(trim: Trim) -> Summary:
    """Every state and command of a trim, named, with units.

    Parameters
    ----------
    trim : Trim
        The operating point.

    Returns
    -------
    Summary
    """
    rows = []
    cls = VEHICLES[trim.vehicle]
    for name, value in zip(cls.state_names, np.asarray(trim.state, dtype=float), strict=True):
        unit = cls.state_units[name]
        rows.append((name, fmt_number(value, 6), unit, _deg(float(value), unit)))
    for name, value in zip(cls.command_names, np.asarray(trim.command, dtype=float), strict=True):
        unit = cls.command_units[name]
        rows.append((name, fmt_number(value, 6), unit, "command"))
    title = (
        f"Trim: straight and level, {_operating_point(trim)}; residual max|dx/dt| = "
        f"{fmt_number(trim.residual, 3)} after {trim.iterations} Newton iterations"
    )
    return Summary(title, rows)


def linearization_summary(lin: Linearization) -> Summary:
    """The operating point, the Jacobians' sizes and accuracy, the poles of ``A`` and the
    paper's two blocks (their poles), named.

    Parameters
    ----------
    lin : Linearization
        The Jacobians.

    Returns
    -------
    Summary
    """
    A = np.asarray(lin.A, dtype=float)
    poles = np.linalg.eigvals(A)
    # Largest first; the integrators (x, y, psi: no restoring force) are the zeros.
    poles = poles[np.lexsort((-poles.imag, -poles.real))]
    rows = [
        (
            "A = df/dx",
            f"{A.shape[0]}x{A.shape[1]}",
            "",
            "states: " + ", ".join(lin.vehicle.state_names),
        ),
        (
            "B = df/du",
            f"{lin.B.shape[0]}x{lin.B.shape[1]}",
            "",
            "commands: " + ", ".join(lin.vehicle.command_names),
        ),
        ("max error estimate of A", fmt_number(float(np.max(lin.A_error)), 3), "", "Richardson"),
        ("max error estimate of B", fmt_number(float(np.max(lin.B_error)), 3), "", ""),
        ("poles of A", _poles(poles), "1/s", ""),
    ]
    for name in ("steering", "diving"):
        block = getattr(lin, name)(warn=False)
        rows.append(
            (
                f"{name} block",
                _poles(np.linalg.eigvals(block.A)),
                "1/s",
                f"({', '.join(block.states)}; {block.input}) -> {block.output}",
            )
        )
    return Summary(f"Linearization of {lin.vehicle!r} about {_operating_point(lin.trim)}", rows)


def _poles(p: Any) -> str:
    return "[" + ", ".join(fmt_number(complex(z), 4) for z in p) + "]"


def manoeuvre_summary(m: TurningCircle | ZigzagTest) -> Summary:
    """A turning circle's or a zigzag's metrics, with units (angles in degrees too).

    Parameters
    ----------
    m : TurningCircle or ZigzagTest
        The manoeuvre.

    Returns
    -------
    Summary
    """
    rudder = f"rudder {fmt_number(m.rudder, 4)} rad ({math.degrees(m.rudder):.4g} deg)"
    check = getattr(m, "check", None)
    kind = "ZigzagTest" if check is not None else "TurningCircle"
    if check is not None:
        rudder += f", check {fmt_number(check, 4)} rad ({math.degrees(check):.4g} deg)"
    t = m.run.t
    title = (
        f"{kind}: {rudder} from {_operating_point(m.trim)}; "
        f"{fmt_number(float(t[-1] - t[0]), 6)} s, {len(t)} samples"
    )
    rows = []
    for name, value in m.metrics.items():
        unit = UNITS.get(name, "")
        v = float(value)
        rows.append((name, fmt_number(v, 5), unit, _deg(v, unit)))
    return Summary(title, rows)
