"""Jacobians of a vehicle at a trim, and the single-input single-output blocks that the
paper's design works on: steering (v, r, psi; delta_r) and diving (q, theta, z; delta_s)."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .. import _coerce
from .._pickle import reduce_frozen
from ..errors import ConfigError, FrsmcWarning
from ..plant import Plant
from .model import VehicleModel
from .trim import Trim, plant_layout

__all__ = ["Linearization", "VehiclePlant", "linearize", "slow_zeros", "design_check"]

# Step scales of the differences by unit: the size of a "small" change of a state or command.
_SCALE_BY_UNIT = {"m": 1.0, "m/s": 1.0, "rad": 0.1, "rad/s": 0.1, "rpm": 100.0}
_LEVELS = 10  # step sizes h0, h0/2, ..., h0/512

#: A zero (or sliding pole) with a time constant longer than this, in seconds, is "slow".
SLOW_TIME_CONSTANT = 100.0


def _extrapolate(d: np.ndarray, ratio: float = 2.0) -> tuple[np.ndarray, np.ndarray]:
    """Richardson extrapolation to h -> 0 of difference quotients ``d[i]`` taken at steps
    ``h0 / ratio**i``, eliminating every power h, h^2, ... (odd powers too: at a trim the
    cross-flow drag |v| v is only once differentiable, and its central difference has an
    error linear in h). Returns the estimate with the smallest error estimate for each
    entry (Ridders' choice) and that error estimate."""
    table = [d[0]]
    best = d[0].copy()
    err = np.full(d[0].shape, np.inf)
    for i in range(1, d.shape[0]):
        row = [d[i]]
        for k in range(1, i + 1):
            f = ratio**k
            row.append(row[k - 1] + (row[k - 1] - table[k - 1]) / (f - 1.0))
            e = np.maximum(np.abs(row[k] - row[k - 1]), np.abs(row[k] - table[k - 1]))
            better = e < err
            best = np.where(better, row[k], best)
            err = np.where(better, e, err)
        table = row
    return best, err


@dataclass(frozen=True, eq=False)
class VehiclePlant(Plant):
    """A :class:`frsmc.Plant` cut from a vehicle's linearisation, with the names of its
    states, input and output, and the state-space view ``B`` (n, 1), ``C`` (1, n), ``D`` = 0
    so that ``root_locus_design(plant, ...)`` and python-control take it directly.

    Parameters
    ----------
    A, b, c : ndarray
        As :class:`frsmc.Plant`.
    A_nominal : ndarray, optional
        As :class:`frsmc.Plant`: the model the law is designed on, when it is not ``A``.
    states : tuple of str
        State names of the block.
    input, output : str
        Input and output names.
    """

    states: tuple = ()
    input: str = ""  # noqa: A003
    output: str = ""

    @property
    def B(self) -> np.ndarray:  # noqa: N802 (state-space name)
        """``b`` as a column."""
        return self.b.reshape(-1, 1)

    @property
    def C(self) -> np.ndarray:  # noqa: N802
        """``c`` as a row."""
        return self.c.reshape(1, -1)

    @property
    def D(self) -> np.ndarray:  # noqa: N802
        """Zero feed-through."""
        return np.zeros((1, 1))


@dataclass(frozen=True, eq=False, repr=False)
class Linearization:
    """``dx' = A dx + B du`` of a vehicle about a trim.

    Attributes
    ----------
    A : ndarray, shape (n, n)
        ``df/dx`` at the trim.
    B : ndarray, shape (n, m)
        ``df/du`` at the trim.
    A_error, B_error : ndarray
        Error estimates of every entry (Richardson extrapolation).
    trim : Trim
        The operating point.
    vehicle : Remus100 or NpsAuv2
        The vehicle.
    """

    A: np.ndarray
    B: np.ndarray
    A_error: np.ndarray
    B_error: np.ndarray
    trim: Trim
    vehicle: VehicleModel

    @property
    def state_names(self) -> tuple[str, ...]:
        """The vehicle's state names (the rows of ``A`` and ``B``)."""
        return self.vehicle.state_names

    @property
    def command_names(self) -> tuple[str, ...]:
        """The vehicle's command names (the columns of ``B``)."""
        return self.vehicle.command_names

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor, its arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    def __repr__(self) -> str:
        from ._summary import linearization_summary

        return linearization_summary(self).text()

    def _repr_html_(self) -> str:
        from ._summary import linearization_summary

        return linearization_summary(self).html()

    def subsystem(
        self,
        states: Sequence[str] = ("v", "r", "psi"),
        input: str = "delta_r",  # noqa: A002 (the control engineer's word)
        output: str = "psi",
        *,
        warn: bool = True,
        _stacklevel: int = 2,
    ) -> VehiclePlant:
        """A single-input single-output block as a :class:`frsmc.Plant`.

        Parameters
        ----------
        states : sequence of str
            State names of the block, in order (``("v", "r", "psi")``).
        input : str
            The input: an actuator state (``"delta_r"``, ``"delta_s"``, ``"n"``: the fin
            angle or propeller speed itself, the servo left out, as in the paper's models) or
            a command (``"delta_r_c"``, ...: a column of ``B``).
        output : str
            The measured state, one of ``states``.
        warn : bool, default True
            Emit a :class:`FrsmcWarning` when the block has a slow zero (see
            :func:`slow_zeros`) that ``root_locus_design`` would cancel.

        Returns
        -------
        VehiclePlant
            A :class:`frsmc.Plant`: ``A[states, states]``, ``b`` the input's column on those
            rows, ``c`` selecting the output.

        Raises
        ------
        ConfigError
            Unknown or repeated names, or an output not among the states.
        """
        names, commands = self.state_names, self.command_names
        idx = []
        for s in states:
            if s not in names:
                raise ConfigError(f"states: unknown state {s!r} (known: {names})", field="states")
            if names.index(s) in idx:
                raise ConfigError(f"states: {s!r} given twice", field="states")
            idx.append(names.index(s))
        if not idx:
            raise ConfigError("states: at least one state, got none", field="states")
        if input in names:
            col = self.A[:, names.index(input)]
            if names.index(input) in idx:
                raise ConfigError(f"input: {input!r} is also a state of the block", field="input")
        elif input in commands:
            col = self.B[:, commands.index(input)]
        else:
            raise ConfigError(
                f"input: unknown input {input!r} (a state {names} or a command {commands})",
                field="input",
            )
        if output not in states:
            raise ConfigError(
                f"output: must be one of the states {tuple(states)}, got {output!r}", field="output"
            )
        a = self.A[np.ix_(idx, idx)].copy()
        b = col[idx].copy()
        c = np.zeros(len(idx))
        c[list(states).index(output)] = 1.0
        if warn:
            self._warn_slow(a, b, c, states, input, output, stacklevel=_stacklevel)
        return VehiclePlant(a, b, c, states=tuple(states), input=input, output=output)

    def _warn_slow(self, a, b, c, states, input, output, *, stacklevel):  # noqa: A002
        for z in slow_zeros(a, b, c):
            warnings.warn(
                f"the block ({', '.join(states)}; {input}) -> {output} has a zero at "
                f"s = {z.real:.4g} (time constant {1.0 / abs(z.real):.0f} s): "
                "root_locus_design's Step 1 cancels it with a sliding pole of the same "
                f"{1.0 / abs(z.real):.0f} s, a nearly marginal mode (see docs/vehicles.md; "
                "place_surface puts every pole where you want it)",
                FrsmcWarning,
                stacklevel=stacklevel + 1,
            )

    def steering(self, *, warn: bool = True) -> VehiclePlant:
        """The steering block: states (v, r, psi), input delta_r, output psi.

        Parameters
        ----------
        warn : bool, default True
            See :meth:`subsystem` (the REMUS steering block has a zero near -0.0025).

        Returns
        -------
        VehiclePlant
            The paper's steering form (with this model's sign: a positive rudder angle
            gives a positive yaw rate).
        """
        return self.subsystem(("v", "r", "psi"), "delta_r", "psi", warn=warn, _stacklevel=3)

    def diving(self, *, warn: bool = True, block: str = "q-theta-z") -> VehiclePlant:
        """The diving block: states (q, theta, z), input delta_s, output z; or with the
        heave velocity, (w, q, theta, z).

        Parameters
        ----------
        warn : bool, default True
            See :meth:`subsystem`.
        block : {"q-theta-z", "w-q-theta-z"}, default "q-theta-z"
            ``"q-theta-z"``: the paper's block. ``"w-q-theta-z"``: Fossen's 4-state diving
            block, the heave velocity kept, so the stern plane's heave force (``Z_delta_s``)
            and ``z' = w cos(theta) - U sin(theta)`` linearised are in it; at low speed the
            hull's rise from the fin's own lift is a large part of the fin's effect on z
            (docs/vehicles.md, "The diving block with heave").

        Returns
        -------
        VehiclePlant
            The paper's diving form (eq. 2's structure at 1525 rpm), or the 4-state block.

        Raises
        ------
        ConfigError
            An unknown ``block``.
        """
        return self.subsystem(diving_states(block), "delta_s", "z", warn=warn, _stacklevel=3)


#: The diving blocks a depth channel can be designed on, by name, and their states.
DIVING_BLOCKS: dict[str, tuple[str, ...]] = {
    "q-theta-z": ("q", "theta", "z"),
    "w-q-theta-z": ("w", "q", "theta", "z"),
}


def diving_states(block: str, field: str = "block") -> tuple[str, ...]:
    """The states of a diving block named in :data:`DIVING_BLOCKS` (``ConfigError`` naming
    ``field`` for another name)."""
    try:
        return DIVING_BLOCKS[block]
    except (KeyError, TypeError):
        raise ConfigError(
            f"{field}: must be one of {', '.join(map(repr, DIVING_BLOCKS))}, got {block!r}",
            field=field,
        ) from None


def linearize(vehicle: VehicleModel, trim: Trim, *, step: float = 1e-2) -> Linearization:
    """The Jacobians of the vehicle's derivative at a trim.

    Central differences at six step sizes ``step * scale / 2**k`` (scale: 1 m, 1 m/s,
    0.1 rad, 0.1 rad/s, 100 rpm), extrapolated to zero step by Richardson's method; an
    actuator at its limit (the REMUS propeller at 1525 rpm) is differenced one-sidedly
    into its range, where the model is smooth. Accuracy about 1e-10 relative to the
    largest entry; ``A_error`` and ``B_error`` hold the estimate.

    Parameters
    ----------
    vehicle : Remus100 or NpsAuv2
        The vehicle.
    trim : Trim
        The operating point (from :func:`trim`; any state and command will do).
    step : float, default 1e-2
        The largest relative step.

    Returns
    -------
    Linearization
        ``A`` (n, n), ``B`` (n, m), their error estimates, and the block helpers.

    Raises
    ------
    ConfigError
        ``trim`` is not a Trim or ``step`` is not in (0, 1].
    """
    if not isinstance(trim, Trim):
        raise ConfigError(
            f"trim: must be a Trim (vehicle.trim(...)), got {type(trim).__name__}", field="trim"
        )
    if not 0.0 < _coerce.real(step, "step") <= 1.0:  # True is no step
        raise ConfigError(f"step: must lie in (0, 1], got {step!r}", field="step")
    x0 = np.array(trim.state, dtype=float)
    u0 = np.array(trim.command, dtype=float)
    if trim.vehicle != vehicle.name or x0.shape != (len(vehicle.state_names),):
        raise ConfigError(
            f"trim: a trim of the {trim.vehicle} with {x0.size} states, not of the "
            f"{vehicle.name} ({len(vehicle.state_names)} states)",
            field="trim",
        )
    limits = vehicle.limits
    nx, nu = x0.size, u0.size
    state_scale = [_SCALE_BY_UNIT[vehicle.state_units[k]] for k in vehicle.state_names]
    command_scale = [_SCALE_BY_UNIT[vehicle.command_units[k]] for k in vehicle.command_names]
    actuators = list(plant_layout(vehicle.name)["actuators"])
    # One batch of derivative evaluations for every column and step size.
    xs, us, meta = [], [], []
    for j in range(nx + nu):
        is_state = j < nx
        scale = state_scale[j] if is_state else command_scale[j - nx]
        one_sided = 0.0
        if is_state and j in actuators:
            lim = limits[actuators.index(j)]
            if abs(x0[j]) + step * scale >= lim:
                one_sided = -np.sign(x0[j]) if x0[j] != 0 else -1.0
        for k in range(_LEVELS):
            h = step * scale / 2.0**k
            for sgn in (1.0, -1.0) if one_sided == 0.0 else (0.0, one_sided):
                x, u = x0.copy(), u0.copy()
                if is_state:
                    x[j] += sgn * h
                else:
                    u[j - nx] += sgn * h
                xs.append(x)
                us.append(u)
            meta.append((j, k, h, one_sided))
    f = vehicle.rhs(np.array(xs), np.array(us))
    jac = np.zeros((nx, nx + nu))
    err = np.zeros((nx, nx + nu))
    for j in range(nx + nu):
        quotients = []
        for k in range(_LEVELS):
            row = j * _LEVELS + k
            _, _, h, one_sided = meta[row]
            fp, fm = f[2 * row], f[2 * row + 1]
            if one_sided == 0.0:
                quotients.append((fp - fm) / (2.0 * h))
            else:
                quotients.append((fm - fp) / (one_sided * h))
        jac[:, j], err[:, j] = _extrapolate(np.array(quotients))
    A, B, A_error, B_error = jac[:, :nx], jac[:, nx:], err[:, :nx], err[:, nx:]
    for arr in (A, B, A_error, B_error):
        arr.setflags(write=False)
    return Linearization(A=A, B=B, A_error=A_error, B_error=B_error, trim=trim, vehicle=vehicle)


def slow_zeros(A: Any, b: Any, c: Any, *, time_constant: float = SLOW_TIME_CONSTANT) -> np.ndarray:
    """Left-half-plane zeros of ``c^T (sI - A)^-1 b`` slower than ``time_constant``.

    ``root_locus_design`` (Step 1) cancels every zero with a sliding pole, so such a zero
    becomes a nearly marginal sliding mode. On the REMUS steering block the sway mode is
    almost unobservable from the heading: its pole and a zero near -0.0025 nearly coincide
    (400 s).

    Parameters
    ----------
    A : array_like, shape (n, n)
        System matrix.
    b, c : array_like, shape (n,)
        Input and output vectors.
    time_constant : float, default 100.0
        Zeros with ``0 < -Re z < 1 / time_constant`` are returned.

    Returns
    -------
    ndarray of complex
        The slow zeros (possibly empty).
    """
    A = np.asarray(A, dtype=float)
    b = np.asarray(b, dtype=float).reshape(-1)
    c = np.asarray(c, dtype=float).reshape(-1)
    # c^T adj(sI - A) b = det(sI - A + b c^T) - det(sI - A) for a single input and output.
    num = np.poly(A - np.outer(b, c)) - np.poly(A)
    scale = np.max(np.abs(num)) if num.size else 0.0
    if scale == 0.0:
        return np.zeros(0, dtype=complex)
    nz = np.flatnonzero(np.abs(num) > 1e-12 * scale)
    zeros = np.roots(num[nz[0] :]) if nz.size else np.zeros(0)
    zeros = np.asarray(zeros, dtype=complex)
    return zeros[(zeros.real < 0) & (-zeros.real < 1.0 / time_constant)]


def design_check(design: Any, *, time_constant: float = SLOW_TIME_CONSTANT) -> np.ndarray:
    """Warn when a sliding-surface design has a nearly marginal sliding pole.

    Parameters
    ----------
    design : SurfaceDesign
        From ``root_locus_design`` or ``place_surface``.
    time_constant : float, default 100.0
        Sliding poles with ``0 < -Re p < 1 / time_constant`` are reported.

    Returns
    -------
    ndarray of complex
        The slow sliding poles (empty: nothing to report).

    Warns
    -----
    FrsmcWarning
        One or more slow sliding poles, with the cancelled zero when Step 1 made them.
    """
    poles = np.asarray(design.poles, dtype=complex)
    slow = poles[(poles.real < 0) & (-poles.real < 1.0 / time_constant)]
    if slow.size:
        zeros = np.asarray(getattr(design, "zeros", ()), dtype=complex)
        cancelled = [
            p for p in slow if zeros.size and np.min(np.abs(zeros - p)) < 1e-9 * max(1.0, abs(p))
        ]
        why = " (Step 1 of root_locus_design cancelled the plant zero there)" if cancelled else ""
        worst = 1.0 / np.min(np.abs(slow.real))
        warnings.warn(
            f"the sliding surface has {slow.size} pole(s) slower than {time_constant:g} s, the "
            f"slowest at s = {slow.real.max():.4g} (time constant {worst:.0f} s){why}: that "
            "mode of the sliding motion barely decays",
            FrsmcWarning,
            stacklevel=2,
        )
    return slow
