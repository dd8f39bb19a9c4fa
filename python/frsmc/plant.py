"""The vehicle model: ``x' = A x + b u + w(t, x)``, ``y = c^T x`` (paper eq. 3)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._coerce import array, is_state_space, state_space_parts
from ._pickle import reduce_frozen
from .errors import ConfigError

__all__ = ["Plant"]


@dataclass(frozen=True, eq=False)
class Plant:
    """A single-input single-output LTI plant with a nominal model.

    Parameters
    ----------
    A : array_like (n, n) or StateSpace
        True system matrix. A python-control ``StateSpace`` (or anything with ``A``, ``B``,
        ``C`` attributes) may be given instead, with ``b`` and ``c`` left out.
    b : array_like (n,)
        Input vector.
    c : array_like (n,)
        Output vector.
    A_nominal : array_like (n, n), optional
        The nominal ``A_o`` that the controller is designed on (``A = A_o + delta A``);
        ``A`` when omitted.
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
        An = A.copy() if self.A_nominal is None else array(self.A_nominal, "A_nominal", ndim=2)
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
