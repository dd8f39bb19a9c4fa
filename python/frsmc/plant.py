"""The linear plants: the single loop's ``x' = A x + b u + w(t, x)``, ``y = c^T x`` (paper
eq. 3, :class:`Plant`), and the general form ``x' = A x + B u``, ``y = C x`` with named states,
inputs and outputs (:class:`LtiPlant`) that channels fly as they fly a vehicle."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._coerce import array, is_state_space, state_space_parts
from ._format import show
from ._pickle import reduce_frozen
from .errors import ConfigError

__all__ = ["Plant", "LtiPlant"]


@dataclass(frozen=True, eq=False)
class Plant:
    """A single-input single-output LTI plant with a nominal model.

    Parameters
    ----------
    A : array_like (n, n), StateSpace or TransferFunction
        True system matrix. A continuous-time single-input single-output python-control
        ``StateSpace`` (``D = 0``) or strictly proper ``TransferFunction`` may be given
        instead, with ``b`` and ``c`` left out. A transfer function is realised in
        controllable canonical form (``x = (z, z', ...)``, ``b = e_n``, output ``c^T x`` with
        ``c`` the numerator's coefficients, ascending; a common root of numerator and
        denominator is refused), so its states are not the vehicle's.
    b : array_like (n,)
        Input vector.
    c : array_like (n,)
        Output vector.
    A_nominal : array_like (n, n), optional
        The nominal ``A_o`` that the controller is designed on (``A = A_o + delta A``);
        ``A`` when omitted. A system (as for ``A``) is accepted when its ``b`` and ``c`` are
        those of the plant (the model of eq. 3 has one ``b`` and one ``c``).

    Raises
    ------
    ConfigError
        A bad shape or value; a discrete-time, MIMO or feed-through system.
    """

    A: np.ndarray
    b: np.ndarray = field(default=None)  # type: ignore[arg-type]
    c: np.ndarray = field(default=None)  # type: ignore[arg-type]
    A_nominal: np.ndarray = field(default=None, kw_only=True)  # type: ignore[arg-type]

    def __post_init__(self) -> None:
        A, b, c = self.A, self.b, self.c
        if is_state_space(A):
            if b is not None or c is not None:
                raise ConfigError("b: leave b and c out when A is a StateSpace", field="b")
            A, b, c = state_space_parts(A)
        elif b is None and c is None and _is_control_object(A):
            raise ConfigError(
                f"A: expected a matrix, a StateSpace or a TransferFunction, got {type(A).__name__}",
                field="A",
            )
        for name, vec in (("b", b), ("c", c)):
            if vec is None:
                raise ConfigError(f"{name}: required with a matrix A, got None", field=name)
        A = array(A, "A", ndim=2)
        n = A.shape[0]
        if A.shape != (n, n):
            raise ConfigError(f"A: expected a square matrix, got shape {A.shape}", field="A")
        b = array(b, "b", ndim=1)
        c = array(c, "c", ndim=1)
        for name, vec in (("b", b), ("c", c)):
            if vec.shape != (n,):
                raise ConfigError(f"{name}: expected shape ({n},), got {vec.shape}", field=name)
        An = A.copy() if self.A_nominal is None else _nominal(self.A_nominal, b, c)
        if An.shape != (n, n):
            raise ConfigError(
                f"A_nominal: expected shape ({n}, {n}), got {An.shape}", field="A_nominal"
            )
        for arr in (A, b, c, An):
            arr.setflags(write=False)
        object.__setattr__(self, "A", A)
        object.__setattr__(self, "b", b)
        object.__setattr__(self, "c", c)
        object.__setattr__(self, "A_nominal", An)

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor: validated again, arrays read-only (frsmc._pickle)
        return reduce_frozen(self)

    @property
    def n(self) -> int:
        """Plant order."""
        return int(self.A.shape[0])

    def to_config(self) -> dict[str, Any]:
        """The core's ``plant`` section.

        Returns
        -------
        dict
            ``a``, ``a_nominal`` (rows), ``b``, ``c``.
        """
        return {
            "a": self.A.tolist(),
            "a_nominal": self.A_nominal.tolist(),
            "b": self.b.tolist(),
            "c": self.c.tolist(),
        }


def _is_control_object(obj: Any) -> bool:
    return type(obj).__module__.split(".")[0] == "control"


def _nominal(value: Any, b: np.ndarray, c: Any) -> np.ndarray:
    """``A_nominal`` as a matrix; a system's ``b`` and ``c`` must be the plant's."""
    if not is_state_space(value):
        return array(value, "A_nominal", ndim=2)
    An, bn, cn = state_space_parts(value, field="A_nominal")
    b = array(b, "b", ndim=1)
    c = array(c, "c", ndim=1)
    for name, mine, theirs in (("B", b, bn), ("C", c, cn)):
        if mine.shape != theirs.shape or not np.array_equal(mine, theirs):
            raise ConfigError(
                f"A_nominal: its {name} {show(theirs.tolist())} differs from the plant's "
                f"{show(mine.tolist())}; only A may differ (A = A_o + delta A, eq. 3)",
                field="A_nominal",
            )
    return An


def _labels(value: Any, count: int, prefix: str, field: str) -> tuple[str, ...]:
    """``count`` distinct names (``prefix1``, ``prefix2``, ... when ``value`` is None)."""
    if value is None:
        return tuple(f"{prefix}{i + 1}" for i in range(count))
    if isinstance(value, str) or not all(isinstance(x, str) for x in value):
        raise ConfigError(f"{field}: expected {count} strings, got {show(value)}", field=field)
    names = tuple(value)
    if len(names) != count:
        raise ConfigError(
            f"{field}: expected {count} names, got {len(names)}: {show(names)}", field=field
        )
    twice = sorted({x for x in names if names.count(x) > 1})
    if twice:
        raise ConfigError(f"{field}: {twice[0]!r} given twice", field=field)
    return names


@dataclass(frozen=True, eq=False)
class LtiPlant:
    """A multi-input LTI plant ``x' = A x + B u``, ``y = C x``, with named states, inputs and
    outputs: the plant of a :class:`frsmc.vehicles.VehicleScenario` whose channels name its
    states and inputs as they name a vehicle's (``VehicleChannel(states=..., input=...)``).

    Parameters
    ----------
    A : array_like (n, n)
        True system matrix.
    B : array_like (n, m)
        Input matrix (a vector is one input).
    C : array_like (p, n), optional
        Output matrix (the identity when omitted: every state an output).
    state_names, input_names, output_names : sequence of str, optional
        ``x1..xn``, ``u1..um``, ``y1..yp`` when omitted.
    A_nominal : array_like (n, n), optional
        The model the channels are designed on (``A = A_o + delta A``, eq. 3); ``A`` when
        omitted. A channel's block (:meth:`subsystem`) is cut from it.
    disturbances : tuple of Disturbance, optional
        Additive terms of ``w(t, x)`` (``x' = A x + B u + w``), as a :class:`frsmc.Scenario`'s.

    Raises
    ------
    ConfigError
        A bad shape or value, a name given twice, as the field is written here.
    """

    # Filled in by __post_init__ (C the identity, the names x1.., u1.., y1..): typed as held.
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray = None  # type: ignore[assignment]
    state_names: tuple[str, ...] = None  # type: ignore[assignment]
    input_names: tuple[str, ...] = None  # type: ignore[assignment]
    output_names: tuple[str, ...] = None  # type: ignore[assignment]
    A_nominal: np.ndarray = field(default=None, kw_only=True)  # type: ignore[arg-type]
    disturbances: tuple[Any, ...] = field(default=(), kw_only=True)

    #: The core's ``plant.type`` (``VehicleModel.name`` of a vehicle).
    name = "lti"

    def __post_init__(self) -> None:
        A = array(self.A, "A", ndim=2, finite=True)
        n = A.shape[0]
        if A.shape != (n, n) or n == 0:
            raise ConfigError(f"A: expected a square matrix, got shape {A.shape}", field="A")
        B = array(self.B, "B", finite=True)
        if B.ndim == 1:
            B = B.reshape(-1, 1)
        if B.ndim != 2 or B.shape[0] != n or B.shape[1] == 0:
            raise ConfigError(f"B: expected shape ({n}, m), got {B.shape}", field="B")
        C = np.eye(n) if self.C is None else array(self.C, "C", finite=True)
        if C.ndim == 1:
            C = C.reshape(1, -1)
        if C.ndim != 2 or C.shape[1] != n:
            raise ConfigError(f"C: expected shape (p, {n}), got {C.shape}", field="C")
        An = A.copy() if self.A_nominal is None else array(self.A_nominal, "A_nominal", ndim=2)
        if An.shape != (n, n):
            raise ConfigError(
                f"A_nominal: expected shape ({n}, {n}), got {An.shape}", field="A_nominal"
            )
        for arr in (A, B, C, An):
            arr.setflags(write=False)
        labels = {
            "state_names": _labels(self.state_names, n, "x", "state_names"),
            "input_names": _labels(self.input_names, B.shape[1], "u", "input_names"),
            "output_names": _labels(self.output_names, C.shape[0], "y", "output_names"),
        }
        clash = sorted(set(labels["state_names"]) & set(labels["input_names"]))
        if clash:
            raise ConfigError(
                f"input_names: {clash[0]!r} is also a state's name", field="input_names"
            )
        dist = self.disturbances
        if hasattr(dist, "to_config"):  # a single term
            dist = (dist,)
        if isinstance(dist, (str, bytes)) or not hasattr(dist, "__iter__"):
            raise ConfigError(
                f"disturbances: expected a tuple of disturbance terms, got {show(dist)}",
                field="disturbances",
            )
        values = {"A": A, "B": B, "C": C, "A_nominal": An, "disturbances": tuple(dist), **labels}
        for k, v in values.items():
            object.__setattr__(self, k, v)

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor: validated again, arrays read-only (frsmc._pickle)
        return reduce_frozen(self)

    @property
    def n(self) -> int:
        """Plant order."""
        return int(self.A.shape[0])

    # -- what a scenario reads of its plant, as of a vehicle (VehicleModel)

    @property
    def command_names(self) -> tuple[str, ...]:
        """The inputs' names (a vehicle's commands)."""
        return self.input_names

    @property
    def limits(self) -> np.ndarray:
        """No limit on an input (a channel's ``max_abs_u`` sets one)."""
        return np.full(len(self.command_names), np.inf)

    @property
    def state_units(self) -> dict[str, str]:
        """No units: the plant's are the caller's."""
        return dict.fromkeys(self.state_names, "")

    @property
    def command_units(self) -> dict[str, str]:
        """No units."""
        return dict.fromkeys(self.command_names, "")

    @property
    def layout(self) -> dict[str, Any]:
        """Its names as the core's vehicle layouts give a vehicle's (no actuator states, no
        roles)."""
        return {
            "state_names": list(self.state_names),
            "command_names": list(self.command_names),
            "actuators": [],
            "command_roles": {},
            "state_roles": {},
        }

    def to_config(self) -> dict[str, Any]:
        """The core's general-form ``plant`` section (``type = "lti"``; the nominal models
        are the channels')."""
        from .scenario import signal_config  # the one reader of reference and disturbance terms

        return {
            "type": "lti",
            "a": self.A.tolist(),
            "b": self.B.tolist(),
            "disturbances": [
                signal_config(d, f"disturbances[{i}]") for i, d in enumerate(self.disturbances)
            ],
        }

    def operating_point(self) -> Any:
        """The origin, as the trim a vehicle's channels are designed about (deviations are
        the states themselves)."""
        from .vehicles.trim import Trim

        zero = np.zeros(self.n)
        u = np.zeros(len(self.command_names))
        zero.setflags(write=False)
        u.setflags(write=False)
        return Trim(state=zero, command=u, residual=0.0, iterations=0, vehicle=self)

    def subsystem(self, states: Sequence[str], input: str, output: str) -> Any:  # noqa: A002
        """The single-input block a channel is designed on: ``A_nominal[states, states]``
        (and ``A`` there), ``b`` the input's column on those rows, ``c`` selecting the output.

        Parameters
        ----------
        states : sequence of str
            State names, in the block's order.
        input : str
            An input's name.
        output : str
            One of ``states`` or of ``output_names`` (a row of ``C`` on those states only).

        Returns
        -------
        frsmc.vehicles.VehiclePlant
            A :class:`Plant` with the names.
        """
        from .vehicles.linearize import VehiclePlant

        names = self.state_names
        idx = []
        for k, s in enumerate(states):
            if s not in names:
                raise ConfigError(
                    f"states[{k}]: unknown state {s!r} (the plant's states: {', '.join(names)})",
                    field=f"states[{k}]",
                )
            idx.append(names.index(s))
        if len(set(idx)) != len(idx) or not idx:
            raise ConfigError(f"states: distinct names, got {show(list(states))}", field="states")
        if input not in self.command_names:
            raise ConfigError(
                f"input: unknown input {input!r} (the plant's inputs: "
                f"{', '.join(self.command_names)})",
                field="input",
            )
        c = self.output_row(output, tuple(states))
        b = self.B[idx, self.command_names.index(input)]
        sub = np.ix_(idx, idx)
        return VehiclePlant(
            self.A[sub],
            b,
            c,
            A_nominal=self.A_nominal[sub],
            states=tuple(states),
            input=input,
            output=output,
        )

    def output_row(self, output: str, states: tuple[str, ...]) -> np.ndarray:
        """``c`` over ``states`` of an output: a state's name, or an output's (its row of
        ``C``, which must be zero off ``states``)."""
        names = self.state_names
        if output in states:
            c = np.zeros(len(states))
            c[states.index(output)] = 1.0
            return c
        outputs = self.output_names
        if output not in outputs:
            raise ConfigError(
                f"output: {output!r} is neither a state of the channel ({', '.join(states)}) "
                f"nor an output of the plant ({', '.join(outputs)})",
                field="output",
            )
        row = self.C[outputs.index(output)]
        idx = [names.index(s) for s in states]
        off = np.delete(row, idx)
        if np.any(off != 0.0):
            raise ConfigError(
                f"output: {output!r} reads states the channel does not measure (its row of C "
                f"on them is {show(off.tolist())})",
                field="output",
            )
        return np.asarray(row[idx], dtype=float)
