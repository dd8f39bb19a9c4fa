"""The vehicle model: ``x' = A x + b u + w(t, x)``, ``y = c^T x`` (paper eq. 3)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._coerce import array, is_state_space, state_space_parts
from ._format import show
from ._pickle import reduce_frozen
from .errors import ConfigError

__all__ = ["Plant"]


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
