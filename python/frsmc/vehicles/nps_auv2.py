"""The NPS AUV II (Healey & Lienard 1993, the paper's reference [5]) as a Python object: the
17-state model of Fossen's MSS (``npsauv.m``) computed by the Rust core, with names, units
and limits."""

from __future__ import annotations

from typing import Any

from .. import _frsmc
from .model import VehicleModel, finite_real

__all__ = ["NpsAuv2", "NPS_AUV2_STATE_NAMES", "NPS_AUV2_COMMAND_NAMES"]

#: State names, in the core's order (position and attitude first; the reference's names).
NPS_AUV2_STATE_NAMES: tuple[str, ...] = tuple(_frsmc.NPS_AUV2_STATE_NAMES)
#: Command names, in the core's order.
NPS_AUV2_COMMAND_NAMES: tuple[str, ...] = tuple(_frsmc.NPS_AUV2_COMMAND_NAMES)

_FIN = ("delta_r", "delta_s", "delta_bp", "delta_bs")
_UNITS: dict[str, str] = {
    **{k: "m" for k in ("x", "y", "z")},
    **{k: "rad" for k in ("phi", "theta", "psi", *_FIN)},
    **{k: "m/s" for k in ("u", "v", "w")},
    **{k: "rad/s" for k in ("p", "q", "r")},
    "n": "rpm",
}


class NpsAuv2(VehicleModel):
    """The NPS AUV II: 5.3 m, 5443 kg, a rudder, a stern plane, two bow planes, a propeller.

    The state (17) is ``x, y, z`` (NED position, z = depth, m), ``phi, theta, psi`` (zyx
    Euler angles, rad), ``u, v, w`` (body velocity over ground, m/s), ``p, q, r`` (body rates,
    rad/s), ``delta_r, delta_s, delta_bp, delta_bs`` (actual rudder, stern plane, port and
    starboard bow planes, rad), ``n`` (actual propeller speed, rpm). The command (5) is
    ``delta_r_c, delta_s_c, delta_bp_c, delta_bs_c`` (rad) and ``n_c`` (rpm). The fins travel
    +-20 deg, the propeller +-1500 rpm; all five follow their commands with one 0.1 s lag.
    The hull is the published one: only the current is a parameter.

    Parameters
    ----------
    current_speed : float, default 0.0
        Speed of the constant ocean current (m/s), >= 0.
    current_direction : float, default 0.0
        Direction the current flows to, in NED (rad).

    Raises
    ------
    ConfigError
        A negative or non-finite current; ``field`` names the parameter.
    """

    name = "nps_auv2"
    state_names: tuple[str, ...] = NPS_AUV2_STATE_NAMES
    command_names: tuple[str, ...] = NPS_AUV2_COMMAND_NAMES
    state_units: dict[str, str] = {k: _UNITS[k] for k in NPS_AUV2_STATE_NAMES}
    command_units: dict[str, str] = {f"{k}_c": _UNITS[k] for k in (*_FIN, "n")}

    def __init__(self, *, current_speed: float = 0.0, current_direction: float = 0.0) -> None:
        config = {
            "current_speed": finite_real("current_speed", current_speed),
            "current_direction": finite_real("current_direction", current_direction),
        }
        self._bind(_frsmc.NativeNpsAuv2(config))

    @staticmethod
    def defaults() -> dict[str, Any]:
        """The NPS AUV II's parameters with their defaults."""
        return dict(_frsmc.default_nps_auv2_config())

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self._config.items() if v != 0.0)
        return f"NpsAuv2({args})"
