"""Sliding-surface design for FRSMC (Kuo, Huang & Yu 2009, section III.1).

The integral sliding function of the paper, eq. (5), is

    sigma = g^T (x - x0) + lambda * integral_0^t (y - y_d) dtau,

and in the ideal sliding mode of the nominal plant the closed loop is
``x' = A_eq x + ...`` with (eq. 8)

    A_eq = A - b (g^T b)^-1 (g^T A + lambda c^T).

Three ways of choosing ``(g, lambda)`` are provided:

``root_locus_design``
    The paper's Steps 1-6 (pole-zero cancellation, dominant pair, far poles,
    angle and magnitude conditions on the equivalent open loop G(s) of
    eq. (9), then ``g`` from Step 5 and ``lambda`` from Step 6).
``place_surface``
    The general route (``docs/paper.md``, "Placing any poles"): any ``n``
    poles, Ackermann's state-feedback gain ``K``, then ``(g, lambda)`` from
    ``[A^T c; b^T 0] [g; lambda] = [K^T; 1]``.
``classic_surface``
    The conventional surface ``sigma = g^T x`` of eq. (4), which keeps one
    sliding pole at the origin.
``explicit_surface``
    A surface given by its coefficients ``(g, lambda)``.

Every design records its intermediate values as typed fields of
``design.steps`` (:class:`RootLocusSteps`: ``p1``, ``k``, ``k_hat``,
``dominant_poles``, ...), which also iterate as the rows of :meth:`table`.

Every design is checked before it is returned: ``eig(A_eq)`` must equal the
poles that were designed, and ``root_locus_design`` refuses any design with
a sliding pole that is not strictly in the left half-plane.  All refusals
raise :class:`frsmc.errors.DesignError` (a ``ValueError``) whose message
starts with the name of the offending argument or field and shows the bad
value.

Only numpy is used.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from . import _coerce
from ._format import fmt_number, fmt_value
from ._json import json_value
from ._pickle import reduce_frozen
from .errors import ConfigError, DesignError

__all__ = [
    "DesignStep",
    "SurfaceDesign",
    "RootLocusSteps",
    "PlaceSteps",
    "ClassicSteps",
    "ExplicitSteps",
    "a_eq_matrix",
    "ackermann_gain",
    "classic_surface",
    "explicit_surface",
    "place_surface",
    "root_locus_design",
]

# Numerical tolerances (all relative; documented in the functions using them).
_RANK_RTOL = 1e-10  # controllability: sigma_min / sigma_max of column-scaled C_bar
_MARKOV_RTOL = 1e-10  # |c^T A^k b| <= rtol * |c| |A^k b|  ->  treated as 0
_CONJ_RTOL = 1e-9  # conjugate-pair matching of requested poles
_PLACE_ATOL = 1e-6  # char. poly check on root-normalised coefficients
_COND_MAX = 1e12  # condition number limit of the [A^T c; b^T 0] system
_ZERO_RTOL = 1e-9  # zero with Re >= -rtol * max(|z|, zeta wn): not in the LHP
_FAR_SPREAD = 0.1  # far poles at far_factor*zeta*wn*(1, 1.1, 1.2, ...)
_SCALE_MAX = 1e8  # |pole| / max(1, ||A||): beyond, the designs lose every digit


# ---------------------------------------------------------------------------
# result types
# ---------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class DesignStep:
    """One recorded step of a surface design.

    Parameters
    ----------
    step : int
        Step number (the paper's Step 1-6 for ``root_locus_design``; the
        order of the general route for the other methods).
    name : str
        Short name of the quantity.
    value : object
        The value (float, complex, or ndarray).
    note : str
        How it was obtained (equation / step of the paper).
    """

    step: int
    name: str
    value: Any
    note: str

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor: arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)


def _row(step: int, name: str, value: Any, note: str) -> DesignStep:
    if isinstance(value, np.ndarray):
        value = value.copy()
        value.setflags(write=False)
    return DesignStep(step, name, value, note)


class _Steps:
    """Typed intermediates of a design that also iterate as the rows of its table."""

    def rows(self) -> tuple[DesignStep, ...]:
        """The recorded steps as table rows.

        Returns
        -------
        tuple of DesignStep
        """
        raise NotImplementedError

    def __iter__(self) -> Iterator[DesignStep]:
        return iter(self.rows())

    def __len__(self) -> int:
        return len(self.rows())

    def __getitem__(self, i: int) -> DesignStep:
        return self.rows()[i]

    def _freeze(self) -> None:
        for f in fields(self):  # type: ignore[arg-type]
            v = getattr(self, f.name)
            if isinstance(v, np.ndarray):
                v = v.copy()
                v.setflags(write=False)
                object.__setattr__(self, f.name, v)


@dataclass(frozen=True, eq=False)
class RootLocusSteps(_Steps):
    """The paper's Steps 1-6 (section III.1), as computed by :func:`root_locus_design`.

    Parameters
    ----------
    zeta, wn, far_factor : float
        The specification.
    p_cancel : ndarray
        Step 1: the poles ``p_i`` of G(s) that cancel the plant zeros (at ``-p_i``).
    dominant_poles : ndarray of complex (2,)
        Step 2: ``s_d1, s_d2 = -zeta wn +- j wn sqrt(1 - zeta^2)``.
    far_poles : ndarray
        Step 2: the extra poles ``p_2 .. p_(n-l)`` of G(s) (at ``-p_i``).
    p1 : float
        Step 3: the pole from the angle condition.
    theta : float
        Step 3: ``angle(s_d1 + p1)`` (rad).
    branch : str
        Step 3: which locus the design is on (``k > 0`` or ``k < 0``).
    k : float
        Step 4: the magnitude condition's gain.
    lead : float
        Step 4: the leading coefficient of ``z(s)``.
    k_hat : float
        Step 4: ``k / lead``, the gain of eq. (9).
    p_bar : ndarray
        Step 5: ``[a_hat_1 ... a_hat_(n-1) 1]`` of ``p_hat(s)``.
    g : ndarray
        Step 5: ``g^T = p_bar^T D_bar^-1 C_bar^-1``.
    lam : float
        Step 6: ``lambda = k_hat (g^T b)``.
    gb : float
        ``g^T b``.
    poles : ndarray of complex
        Step 6: the sliding poles ``eig(A_eq)`` of eq. (8).
    """

    zeta: float
    wn: float
    far_factor: float
    p_cancel: np.ndarray
    dominant_poles: np.ndarray
    far_poles: np.ndarray
    p1: float
    theta: float
    branch: str
    k: float
    lead: float
    k_hat: float
    p_bar: np.ndarray
    g: np.ndarray
    lam: float
    gb: float
    poles: np.ndarray

    def __post_init__(self) -> None:
        self._freeze()

    def rows(self) -> tuple[DesignStep, ...]:
        """The Steps 1-6 as table rows.

        Returns
        -------
        tuple of DesignStep
        """
        n_far = self.far_poles.size
        return (
            _row(
                1,
                "poles cancelling zeros p_i",
                self.p_cancel,
                "p_i = z_i; zeros of G_p(s) at -p_i"
                + ("" if self.p_cancel.size else " (none: G_p has no finite zeros)"),
            ),
            _row(
                2,
                "dominant poles s_d1, s_d2",
                self.dominant_poles,
                f"-zeta wn +- j wn sqrt(1-zeta^2), zeta={self.zeta:g}, wn={self.wn:g}",
            ),
            _row(
                2,
                "far poles p_2..p_(n-l)",
                self.far_poles,
                f"{self.far_factor:g} * zeta wn * (1, 1.1, ...)" if n_far else "none (n - l = 2)",
            ),
            _row(
                3,
                "p1 (angle condition)",
                self.p1,
                f"angle(s_d1 + p1) = {self.theta:.6g} rad; branch {self.branch}",
            ),
            _row(
                4,
                "k (magnitude condition)",
                self.k,
                "k = -s(s+p1)prod(s+p_i) at s_d1 (|k| = 1/|G1(s_d1)/k|)",
            ),
            _row(4, "k_hat", self.k_hat, f"k / {self.lead:.6g} (leading coef of z(s))"),
            _row(5, "p_bar", self.p_bar, "[a_hat_1 ... a_hat_(n-1) 1] of p_hat(s)"),
            _row(5, "g", self.g, "g^T = p_bar^T D_bar^-1 C_bar^-1"),
            _row(6, "lambda", self.lam, f"k_hat (g^T b), g^T b = {self.gb:.6g}"),
            _row(6, "sliding poles eig(A_eq)", self.poles, "eq. (8)"),
        )


@dataclass(frozen=True, eq=False)
class PlaceSteps(_Steps):
    """The general route of :func:`place_surface` (``docs/paper.md``, "Placing any poles").

    Parameters
    ----------
    requested_poles : ndarray of complex
        The poles asked for, sorted.
    K : ndarray
        Ackermann's state-feedback gain, ``eig(A - b K)`` = the poles.
    g : ndarray
        From ``[A^T c; b^T 0][g; lambda] = [K^T; 1]``.
    lam : float
        ``lambda`` from the same system.
    gb : float
        ``g^T b``.
    k_hat : float
        ``lambda / (g^T b)``, the gain of eq. (9).
    p_hat : ndarray
        ``phi(s) - k_hat z(s)``, eq. (9).
    poles : ndarray of complex
        The sliding poles ``eig(A_eq)``.
    """

    requested_poles: np.ndarray
    K: np.ndarray
    g: np.ndarray
    lam: float
    gb: float
    k_hat: float
    p_hat: np.ndarray
    poles: np.ndarray

    def __post_init__(self) -> None:
        self._freeze()

    def rows(self) -> tuple[DesignStep, ...]:
        """The steps as table rows.

        Returns
        -------
        tuple of DesignStep
        """
        return (
            _row(1, "requested poles", self.requested_poles, "docs/paper.md, placing any poles"),
            _row(2, "K (Ackermann)", self.K, "K = e_n^T C_bar^-1 phi(A), eig(A - bK)"),
            _row(3, "g", self.g, "[A^T c; b^T 0][g; lambda] = [K^T; 1]"),
            _row(3, "lambda", self.lam, f"g^T b = {self.gb:.6g}"),
            _row(4, "k_hat", self.k_hat, "lambda / (g^T b), eq. (9)"),
            _row(4, "p_hat", self.p_hat, "phi(s) - k_hat z(s), eq. (9)"),
            _row(5, "sliding poles eig(A_eq)", self.poles, "eq. (8)"),
        )


@dataclass(frozen=True, eq=False)
class ClassicSteps(_Steps):
    """The classic surface of :func:`classic_surface` (eq. 4).

    Parameters
    ----------
    requested_poles : ndarray of complex
        The ``n - 1`` poles asked for, sorted.
    g : ndarray
        ``g^T = e_n^T C_bar^-1 q(A)``, ``g^T b = 1``.
    p_hat : ndarray
        ``s q(s)``, the characteristic polynomial of ``A_hat_eq``.
    poles : ndarray of complex
        ``eig(A_hat_eq)``, one at the origin.
    """

    requested_poles: np.ndarray
    g: np.ndarray
    p_hat: np.ndarray
    poles: np.ndarray

    def __post_init__(self) -> None:
        self._freeze()

    def rows(self) -> tuple[DesignStep, ...]:
        """The steps as table rows.

        Returns
        -------
        tuple of DesignStep
        """
        return (
            _row(1, "requested poles", self.requested_poles, "n - 1 poles of eq. (4)"),
            _row(2, "g", self.g, "g^T = e_n^T C_bar^-1 q(A), g^T b = 1"),
            _row(3, "p_hat", self.p_hat, "s q(s): char. poly of A_hat_eq"),
            _row(3, "sliding poles eig(A_hat_eq)", self.poles, "eq. (4), one at 0"),
        )


@dataclass(frozen=True, eq=False)
class ExplicitSteps(_Steps):
    """A surface given by its coefficients (:func:`explicit_surface`).

    Parameters
    ----------
    g : ndarray
        As given.
    lam : float
        As given.
    gb : float
        ``g^T b``.
    poles : ndarray of complex
        The sliding poles ``eig(A_eq)``.
    """

    g: np.ndarray
    lam: float
    gb: float
    poles: np.ndarray

    def __post_init__(self) -> None:
        self._freeze()

    def rows(self) -> tuple[DesignStep, ...]:
        """The given surface and its poles as table rows.

        Returns
        -------
        tuple of DesignStep
        """
        return (
            _row(1, "g (given)", self.g, "coefficients of the sliding function"),
            _row(1, "lambda (given)", self.lam, "integral gain of eq. (5)"),
            _row(2, "g^T b", self.gb, "must not vanish (eq. 6)"),
            _row(2, "sliding poles eig(A_eq)", self.poles, "eq. (8)"),
        )


Steps = RootLocusSteps | PlaceSteps | ClassicSteps | ExplicitSteps


@dataclass(frozen=True, eq=False)
class SurfaceDesign:
    """A designed sliding surface and the data that produced it.

    Attributes
    ----------
    g : ndarray, shape (n,)
        Coefficient vector of the sliding function, eq. (5) (or eq. (4) for
        ``kind == "classic"``).
    lam : float
        Integral gain ``lambda`` of eq. (5); ``0.0`` for the classic surface.
    poles : ndarray of complex, shape (n,)
        Designed closed-loop sliding poles, i.e. ``eig(a_eq)``, sorted by
        real part descending, then imaginary part descending (so a pair is
        listed as ``s_d1`` with positive imaginary part, then ``s_d2``).
    k_hat : float
        Gain of the equivalent open loop ``G(s) = k_hat z(s) / p_hat(s)``,
        eq. (9); equal to ``lam / (g^T b)``.  ``nan`` for the classic surface
        (it has no integral term).
    p_hat : ndarray
        Coefficients of ``p_hat(s)`` (highest power first, ``numpy.poly``
        convention), the characteristic polynomial of ``A_hat_eq`` of eq. (4);
        its last coefficient is 0 (one root at the origin).
    zeros : ndarray of complex
        Finite zeros of the nominal ``G_p(s) = c^T (sI - A)^-1 b`` (empty for
        the classic surface, which takes no ``c``).
    kind : str
        ``"integral"`` (eq. 5) or ``"classic"`` (eq. 4).
    method : str
        ``"root_locus"``, ``"place"``, ``"classic"`` or ``"explicit"``.
    steps : RootLocusSteps, PlaceSteps, ClassicSteps or ExplicitSteps
        The design's intermediate values as typed fields (``steps.p1``, ``steps.k``,
        ``steps.dominant_poles``, ...); iterating gives the rows of :meth:`table`.
    a_eq : ndarray, shape (n, n)
        ``A_eq`` of eq. (8) (``A_hat_eq`` of eq. (4) for the classic surface)
        computed with the nominal ``A``.
    A, b : ndarray
        The nominal plant used for the design.
    c : ndarray or None
        The output vector (``None`` for the classic surface).
    z_poly : ndarray
        Coefficients of ``z(s) = c^T adj(sI - A) b`` (highest power first,
        leading coefficient non-zero); empty for the classic surface.
    """

    g: np.ndarray
    lam: float
    poles: np.ndarray
    k_hat: float
    p_hat: np.ndarray
    zeros: np.ndarray
    kind: str
    method: str
    steps: Steps
    a_eq: np.ndarray
    A: np.ndarray
    b: np.ndarray
    c: np.ndarray | None
    z_poly: np.ndarray

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor: arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    # -- derived quantities ------------------------------------------------

    @property
    def n(self) -> int:
        """Plant order."""
        return int(self.g.shape[0])

    @property
    def gb(self) -> float:
        """``g^T b`` with the nominal ``b`` (1 for every design here)."""
        return float(self.g @ self.b)

    @property
    def u_gains(self) -> np.ndarray:
        """State gains of the nominal control, eq. (12).

        ``u_o = u_gains @ x + u_error_gain * (y - y_d)`` with
        ``u_gains = -(g^T A_o) / (g^T b)``.
        """
        return -(self.g @ self.A) / self.gb

    @property
    def u_error_gain(self) -> float:
        """Gain on ``(y - y_d)`` of the nominal control, ``-lambda/(g^T b)``."""
        return -self.lam / self.gb

    def A_eq(self, A: Any = None) -> np.ndarray:  # noqa: N802 (paper's name)
        """``A_eq`` of eq. (8) for another plant matrix (e.g. another eta).

        Parameters
        ----------
        A : array_like, shape (n, n), optional
            Plant matrix; the nominal ``A`` when omitted.  ``b`` stays the
            nominal one (as in both of the paper's plants).

        Returns
        -------
        ndarray, shape (n, n)
            ``A - b (g^T b)^-1 (g^T A + lambda c^T)``; for the classic
            surface ``A - b (g^T b)^-1 g^T A`` (eq. 4).
        """
        if A is None:
            return self.a_eq.copy()
        Am = _coerce.array(A, "A", error=DesignError, finite=True)
        if Am.shape != (self.n, self.n):
            raise _error(f"A: must have shape ({self.n}, {self.n}), got {Am.shape}")
        return a_eq_matrix(Am, self.b, self.c, self.g, self.lam)

    def G_open_loop(self) -> tuple[np.ndarray, np.ndarray]:  # noqa: N802
        """Equivalent open loop of eq. (9), for root-locus plots.

        Returns
        -------
        num, den : ndarray
            Coefficients (highest power first) of ``k_hat z(s)`` and
            ``p_hat(s)``; the sliding poles are the roots of ``den + num``
            (unity negative feedback).

        Raises
        ------
        DesignError
            For the classic surface, which has no integral term (eq. 4).
        """
        if self.kind != "integral" or self.z_poly.size == 0:
            raise _error(
                "kind: G(s) of eq. (9) needs the integral surface of eq. (5), "
                f"got kind={self.kind!r}"
            )
        return self.k_hat * self.z_poly.copy(), self.p_hat.copy()

    # -- reporting ---------------------------------------------------------

    def table(self) -> str:
        """Printable table of the recorded design steps.

        Returns
        -------
        str
            One row per :class:`DesignStep`: step number, quantity, value
            and note.
        """
        rows = [("step", "quantity", "value", "note")]
        for st in self.steps:
            rows.append((str(st.step), st.name, fmt_value(st.value), st.note))
        widths = [max(len(r[i]) for r in rows) for i in range(4)]
        lines = []
        for i, r in enumerate(rows):
            lines.append(
                f"{r[0]:>{widths[0]}}  {r[1]:<{widths[1]}}  {r[2]:<{widths[2]}}  {r[3]}".rstrip()
            )
            if i == 0:
                lines.append("-" * (sum(widths) + 6))
        return "\n".join(lines)

    def sliding_system(self, A: Any = None) -> Any:
        """The closed loop on the sliding surface as a python-control ``StateSpace``: input
        ``y_d``, output ``y``.

        On the surface of eq. (5), ``sigma' = g^T x' + lambda (c^T x - y_d) = 0``; with
        ``x' = A x + b u`` this gives the equivalent control
        ``u_eq = -(g^T b)^-1 (g^T A x + lambda (c^T x - y_d))`` (the nominal law of eq. 12)
        and so ``x' = A_eq x + b lambda (g^T b)^-1 y_d`` with ``A_eq`` of eq. (8), and
        ``y = c^T x``. Its poles are the design's sliding poles; its DC gain is 1 (the
        integral term drives ``y`` to a constant ``y_d``).

        Parameters
        ----------
        A : array_like (n, n), optional
            Plant matrix (another eta); the nominal ``A`` when omitted (see :meth:`A_eq`).

        Returns
        -------
        control.StateSpace
            ``(A_eq, b lambda / (g^T b), c^T, 0)``, continuous time, with the input named
            ``y_d`` and the output ``y``.

        Raises
        ------
        DesignError
            The classic surface of eq. (4) (its sliding motion depends on ``y_d'``, not
            ``y_d``), or a bad ``A``.
        ModuleNotFoundError
            python-control is not installed (``pip install 'frsmc[control]'``).
        """
        if self.kind != "integral" or self.c is None:
            raise _error(
                "kind: sliding_system() needs the integral surface of eq. (5), "
                f"got kind={self.kind!r}"
            )
        from ._optional import require

        control = require("control", "SurfaceDesign.sliding_system()")
        a_eq = self.A_eq(A)
        b_eq = (self.b * (self.lam / self.gb)).reshape(-1, 1)
        return control.ss(
            a_eq,
            b_eq,
            self.c.reshape(1, -1),
            np.zeros((1, 1)),
            inputs=["y_d"],
            outputs=["y"],
            states=[f"x{i + 1}" for i in range(self.n)],
            name=f"sliding_{self.method}",
        )

    def __str__(self) -> str:
        head = f"SurfaceDesign(method={self.method!r}, kind={self.kind!r}, n={self.n})"
        return head + "\n" + self.table()

    def __repr__(self) -> str:
        return (
            f"<SurfaceDesign method={self.method!r} kind={self.kind!r} n={self.n} "
            f"g={fmt_value(self.g)} lam={fmt_number(self.lam)} "
            f"poles={fmt_value(self.poles)}>\n{self.table()}"
        )

    def _repr_html_(self) -> str:
        from ._html import table

        rows = [(str(st.step), st.name, fmt_value(st.value), st.note) for st in self.steps]
        rows += [
            ("", "g (eq. 5)" if self.kind == "integral" else "g (eq. 4)", fmt_value(self.g), ""),
            ("", "lambda", fmt_number(self.lam), ""),
            ("", "sliding poles eig(A_eq), eq. (8)", fmt_value(self.poles), ""),
        ]
        return table(
            f"SurfaceDesign: method {self.method}, kind {self.kind}, n = {self.n}",
            ("step", "quantity", "value", "note"),
            rows,
        )

    def to_dict(self) -> dict:
        """Plain-Python (JSON-ready) representation.

        Returns
        -------
        dict
            Floats, lists and strings only.  Complex numbers become
            ``[re, im]`` pairs (every element of a complex array too);
            non-finite floats (``k_hat`` of the classic surface) become
            ``None`` so the result is strict JSON.
        """
        return {
            "method": self.method,
            "kind": self.kind,
            "n": self.n,
            "g": _plain(self.g),
            "lam": _plain(self.lam),
            "gb": _plain(self.gb),
            "k_hat": _plain(self.k_hat),
            "poles": _plain(self.poles),
            "zeros": _plain(self.zeros),
            "p_hat": _plain(self.p_hat),
            "z_poly": _plain(self.z_poly),
            "u_gains": _plain(self.u_gains),
            "u_error_gain": _plain(self.u_error_gain),
            "a_eq": _plain(self.a_eq),
            "A": _plain(self.A),
            "b": _plain(self.b),
            "c": None if self.c is None else _plain(self.c),
            "steps": [
                {
                    "step": int(s.step),
                    "name": s.name,
                    "value": _plain(s.value),
                    "note": s.note,
                }
                for s in self.steps
            ],
        }


# ---------------------------------------------------------------------------
# public design functions
# ---------------------------------------------------------------------------


def root_locus_design(
    A: Any,
    b: Any = None,
    c: Any = None,
    *,
    zeta: float,
    wn: float,
    far_factor: float = 10.0,
) -> SurfaceDesign:
    """Integral sliding surface by the paper's root-locus Steps 1-6.

    Parameters
    ----------
    A : array_like, shape (n, n), or state-space object
        Nominal plant matrix ``A_o``.  An object with attributes ``A``,
        ``B``, ``C`` (e.g. a python-control ``StateSpace``, single input and
        single output, ``D == 0``) is accepted instead; ``b`` and ``c`` must
        then be ``None``.
    b, c : array_like, shape (n,), (n, 1) or (1, n)
        Input and output vectors of eq. (3).
    zeta : float
        Damping ratio of the dominant pair, in the open interval (0, 1).
    wn : float
        Natural frequency of the dominant pair, > 0.
    far_factor : float, default 10.0
        Step 2: for relative degree ``n - l >= 3`` the extra poles of G(s)
        go at ``-far_factor * zeta * wn * (1, 1.1, 1.2, ...)`` (the paper's
        "10 times further to the left", spread by 10 % each so they are
        distinct).  Must be finite and >= 1.

    Returns
    -------
    SurfaceDesign
        ``method="root_locus"``, ``kind="integral"``.  The sliding poles are
        the plant zeros (cancelled in Step 1), the dominant pair and the
        remaining roots of ``s (s + p1) prod(s + p_far) + k``.

    Raises
    ------
    DesignError
        Bad shapes or values, uncontrollable ``(A, b)``, relative degree
        below 2 (the paper's prefiltering remedy is then needed, or use
        :func:`place_surface`), a plant zero not strictly in the left
        half-plane (Step 1 would turn it into a sliding pole), no finite
        ``p1`` from the angle condition, or an unstable result.

    Notes
    -----
    Step 3 in closed form: with ``s_d1 = sigma_d + j omega_d`` and
    ``D(s) = s (s + p1) prod(s + p_far)`` the angle condition
    ``angle G1(s_d1) = (2q+1) pi`` (k > 0) or ``2q pi`` (k < 0) says
    ``D(s_d1)`` is real, i.e. ``angle(s_d1 + p1) = theta`` with
    ``theta = -(angle(s_d1) + sum angle(s_d1 + p_far)) mod pi``.  Because
    ``omega_d > 0`` the factor ``s_d1 + p1`` has its angle in (0, pi), so
    exactly one ``theta`` in that interval exists for the union of both
    branches: ``p1 = -sigma_d + omega_d / tan(theta)`` is unique and real,
    and the branch (sign of ``k``) is whichever one ``D(s_d1)`` then falls on
    (``k = -D(s_d1)``, Step 4).  ``theta = 0`` (``p1`` at infinity) is
    refused; ``p1 < 0`` is allowed provided the resulting sliding poles are
    all stable, which is checked.
    """
    A, b, c, names = _plant(A, b, c, need_c=True)
    n = A.shape[0]
    zeta = _scalar(zeta, "zeta")
    wn = _scalar(wn, "wn")
    far_factor = _scalar(far_factor, "far_factor")
    if not 0.0 < zeta < 1.0:
        raise _error(f"zeta: must lie in (0, 1), got {zeta!r}")
    if not wn > 0.0:
        raise _error(f"wn: must be > 0, got {wn!r}")
    if not far_factor >= 1.0:
        raise _error(f"far_factor: must be >= 1, got {far_factor!r}")
    _check_scale(wn, "wn", A)

    ctrb = _controllability(A, b, names)
    z_poly, rel_deg = _zero_poly(A, b, c, ctrb, names)
    n_zeros = n - rel_deg  # l of eq. (9)
    if rel_deg < 2:
        raise _error(
            f"{names['plant']}: relative degree n - l = {rel_deg} < 2 "
            f"(n = {n}, l = {n_zeros} finite zeros); Steps 1-6 assume "
            "n - 1 > l. Use the paper's prefiltering remedy [8] to raise the "
            "relative degree, or place_surface with explicit poles"
        )
    lead = float(z_poly[0])
    z_monic = z_poly / lead
    zeros = _sort_poles(np.roots(z_monic).astype(complex)) if n_zeros else _empty_c()

    sigma_d = -zeta * wn
    omega_d = wn * math.sqrt(1.0 - zeta * zeta)
    s_d = complex(sigma_d, omega_d)

    # Step 1: poles of G(s) cancel the zeros, p_i = z_i (eq. 9).  The closed
    # loop then keeps a pole at every zero, so each must be strictly stable.
    plant_scale = max(1.0, float(np.linalg.norm(A, 2)))
    for z in zeros:
        well_defined = abs(z) > _ZERO_RTOL * plant_scale and z.real < -_ZERO_RTOL * abs(z)
        if well_defined and z.real >= -_ZERO_RTOL * zeta * wn:
            # Stable and clear of the origin on the plant's scale, at the origin on the scale
            # of the design: the cause is wn, so the message names it (issue 25: it blamed
            # the zero).
            raise _error(
                f"wn: the sliding poles at zeta wn = {fmt_number(zeta * wn)} are so far out that "
                f"the plant zero at {fmt_number(z)} (which Step 1 makes a sliding pole) is at the "
                "origin to within the design's rounding; lower wn, got "
                f"{wn!r}"
            )
        if z.real >= -_ZERO_RTOL * max(abs(z), zeta * wn):
            raise _error(
                f"{names['plant']}: G_p(s) has a zero at {fmt_number(z)} in the "
                "closed right half-plane (Re >= 0 up to rounding); Step 1 cancels "
                "it with a pole of G(s), so the sliding mode would have a pole at "
                f"{fmt_number(z)} (not asymptotically stable). Refused: use "
                "place_surface with stable poles instead"
            )
    p_cancel = -zeros  # the paper's p_{n-l}, ..., p_{n-1} (poles at -p_i)

    # Step 2: dominant pair and, for n - l >= 3, far poles at
    # far_factor * zeta * wn (the paper's "10 times further"), spread by
    # _FAR_SPREAD so that they are distinct.
    n_far = rel_deg - 2
    p_far = far_factor * zeta * wn * (1.0 + _FAR_SPREAD * np.arange(n_far))
    _check_scale(p_far, "far_factor", A)

    # Step 3: angle condition, closed form (see Notes).
    known = math.atan2(s_d.imag, s_d.real) + float(np.sum(np.angle(s_d + p_far)) if n_far else 0.0)
    theta = float(np.mod(-known, math.pi))
    if math.sin(theta) <= 1e-9:
        raise _error(
            "zeta, far_factor: the angle condition of Step 3 has no finite p1 for "
            f"zeta={zeta!r}, wn={wn!r}, far_factor={far_factor!r} (needed angle "
            f"of (s_d1 + p1) is {theta:.3g} rad); change zeta or far_factor"
        )
    p1 = -sigma_d + omega_d / math.tan(theta)

    # Step 4: magnitude condition, k = 1 / |G1(s_d1) / k| with the sign of
    # the branch: k = -D(s_d1) (D real by Step 3), k_hat = k / lead(z).
    d_poly = np.array([1.0, 0.0])
    for p in (p1, *p_far):
        d_poly = np.polymul(d_poly, [1.0, p])
    d_at = complex(np.polyval(d_poly, s_d))
    if abs(d_at.imag) > 1e-8 * abs(d_at):
        raise _error(  # pragma: no cover - guarded by construction
            f"zeta: angle condition not met numerically (D(s_d1) = {d_at})"
        )
    k = -d_at.real
    branch = "(2q+1)pi, k > 0" if k > 0 else "2q pi, k < 0"
    k_hat = k / lead

    # Remaining sliding poles: roots of D(s) + k other than s_d1, s_d2.
    r_poly = np.polyadd(d_poly, [k])
    quad = np.array([1.0, -2.0 * sigma_d, sigma_d**2 + omega_d**2])
    quot, _rem = np.polydiv(r_poly, quad)
    others = np.roots(quot).astype(complex) if n_far else _empty_c()
    if np.any(others.real >= 0.0):
        raise _error(
            f"far_factor: Steps 1-4 give unstable sliding poles "
            f"{fmt_value(others)} (roots of s(s+p1)prod(s+p_far) + k with "
            f"p1 = {p1:.6g}, p_far = {fmt_value(p_far)}); got "
            f"far_factor={far_factor!r}, try a larger one or place_surface"
        )
    poles = _sort_poles(np.concatenate([zeros, [s_d, s_d.conjugate()], others]))

    # Step 5: p_hat(s) = s (s + p1) prod(s + p_far) prod(s + z_i)
    #   = s^n + a_hat_{n-1} s^{n-1} + ... + a_hat_1 s,
    # p_bar = [a_hat_1 ... a_hat_{n-1} 1], g^T = p_bar^T D_bar^-1 C_bar^-1.
    p_hat = np.real(np.polymul(d_poly, z_monic))
    p_hat[-1] = 0.0
    p_bar = p_hat[:n][::-1].copy()
    d_bar = _hankel_d(A)
    w = np.linalg.solve(d_bar.T, p_bar)  # w^T = p_bar^T D_bar^-1
    g = np.linalg.solve(ctrb.T, w)  # g^T = w^T C_bar^-1
    gb = _check_gb(g, b)

    # Step 6: lambda = k_hat (g^T b) (section III.2; the printed Step 6
    # "h = k_hat (g^T b)^-1" agrees because g^T b = 1 here).  Then the
    # characteristic polynomial of A_eq (eq. 8) is p_hat(s) + k_hat z(s).
    lam = float(k_hat * gb)
    a_eq = a_eq_matrix(A, b, c, g, lam)
    _check_placement(a_eq, poles, "zeta, wn")
    eig = np.linalg.eigvals(a_eq)
    # Whether rounding lands the pair on the right or a hair to the left of the axis depends
    # on the LAPACK build; a real part below the rounding of eig at ||A|| is lost either way.
    lost = zeta * wn <= 64.0 * np.finfo(float).eps * float(np.linalg.norm(A, 2))
    if lost or np.any(eig.real >= 0.0):
        # The zeros and the far poles were checked stable above, and -zeta wn < 0: only the
        # specification, too close to the imaginary axis for the plant's scale, is left.
        raise _error(
            f"zeta, wn: the designed sliding poles eig(A_eq) = {fmt_value(eig)} are not all in "
            f"the open left half-plane: the dominant pair's real part -zeta wn = "
            f"{-zeta * wn:.3g} is lost to rounding at the plant's scale ||A|| = "
            f"{float(np.linalg.norm(A, 2)):.3g}; got zeta={zeta!r}, wn={wn!r}"
        )

    steps = RootLocusSteps(
        zeta=zeta,
        wn=wn,
        far_factor=far_factor,
        p_cancel=p_cancel,
        dominant_poles=np.array([s_d, s_d.conjugate()]),
        far_poles=p_far,
        p1=float(p1),
        theta=theta,
        branch=branch,
        k=float(k),
        lead=lead,
        k_hat=float(k_hat),
        p_bar=p_bar,
        g=g,
        lam=lam,
        gb=gb,
        poles=poles,
    )
    return _make(
        g=g,
        lam=lam,
        poles=poles,
        k_hat=float(k_hat),
        p_hat=p_hat,
        zeros=zeros,
        kind="integral",
        method="root_locus",
        steps=steps,
        a_eq=a_eq,
        A=A,
        b=b,
        c=c,
        z_poly=z_poly,
    )


def place_surface(A: Any, b: Any = None, c: Any = None, poles: Any = None) -> SurfaceDesign:
    """Integral sliding surface placing any ``n`` sliding poles.

    The general route (``docs/paper.md``, "Placing any poles"): Ackermann's gain
    ``K = e_n^T C_bar^-1 phi(A)`` for ``phi(s) = prod(s - poles)``, then
    ``[A^T c; b^T 0] [g; lambda] = [K^T; 1]``, so that ``g^T b = 1`` and
    ``g^T A + lambda c^T = K`` and hence ``A_eq = A - b K`` (eq. 8).

    Parameters
    ----------
    A : array_like, shape (n, n), or state-space object
        Nominal plant matrix (see :func:`root_locus_design`).
    b, c : array_like, shape (n,), (n, 1) or (1, n)
        Input and output vectors.
    poles : array_like of complex, shape (n,)
        Desired sliding poles; complex ones must come in conjugate pairs
        (matched to a relative 1e-9).  Any location is accepted, including
        the right half-plane (the caller's responsibility).

    Returns
    -------
    SurfaceDesign
        ``method="place"``, ``kind="integral"``, ``k_hat = lambda/(g^T b)``
        and ``p_hat = phi(s) - k_hat z(s)`` (constant term 0).

    Raises
    ------
    DesignError
        Bad shapes or values, wrong pole count, non-conjugate poles,
        uncontrollable ``(A, b)``, ``c^T (sI-A)^-1 b == 0``, or a singular
        ``[A^T c; b^T 0]`` system, which happens exactly when the plant has a
        zero at the origin (its determinant is ``+- z(0)``).
    """
    A, b, c, names = _plant(A, b, c, need_c=True)
    n = A.shape[0]
    req = _poles(poles, "poles", n)
    _check_scale(req, "poles", A)
    ctrb = _controllability(A, b, names)
    z_poly, _rel = _zero_poly(A, b, c, ctrb, names)
    phi = np.real(np.poly(req)) if n else np.array([1.0])
    K = _acker(A, ctrb, phi)

    # Solve [A^T c; b^T 0][g; lambda] = [K^T; 1] in an equilibrated form:
    # A' = A/alpha, c' = c/|c|, b' = b/|b|, unknowns g and
    # mu = lambda |c| / alpha:  A'^T g + c' mu = K^T/alpha, b'^T g = 1/|b|.
    alpha = float(np.linalg.norm(A, 2)) or 1.0
    bn = float(np.linalg.norm(b))
    cn = float(np.linalg.norm(c))
    m = np.zeros((n + 1, n + 1))
    m[:n, :n] = A.T / alpha
    m[:n, n] = c / cn
    m[n, :n] = b / bn
    cond = float(np.linalg.cond(m))
    if not np.isfinite(cond) or cond > _COND_MAX:
        z0 = float(z_poly[-1])  # z(0)
        raise _error(
            f"{names['plant']}: the system [A^T c; b^T 0][g; lambda] = [K^T; 1] "
            f"is singular (condition number {cond:.3g}); this happens when "
            f"G_p(s) has a zero at the origin (z(0) = {z0:.3g}), and then no "
            "integral surface of eq. (5) can place all poles"
        )
    rhs = np.concatenate([K / alpha, [1.0 / bn]])
    sol = np.linalg.solve(m, rhs)
    g = sol[:n]
    lam = float(sol[n] * alpha / cn)
    gb = _check_gb(g, b)
    a_eq = a_eq_matrix(A, b, c, g, lam)
    poles_sorted = _sort_poles(req)
    _check_placement(a_eq, poles_sorted, "poles")

    k_hat = lam / gb
    z_pad = np.concatenate([np.zeros(n + 1 - z_poly.size), z_poly])
    p_hat = phi - k_hat * z_pad
    p_hat[-1] = 0.0  # char. poly of A_hat_eq (eq. 4) has a root at 0
    zeros = _sort_poles(np.roots(z_poly).astype(complex)) if z_poly.size > 1 else _empty_c()
    steps = PlaceSteps(
        requested_poles=poles_sorted,
        K=K,
        g=g,
        lam=lam,
        gb=gb,
        k_hat=float(k_hat),
        p_hat=p_hat,
        poles=poles_sorted,
    )
    return _make(
        g=g,
        lam=lam,
        poles=poles_sorted,
        k_hat=float(k_hat),
        p_hat=p_hat,
        zeros=zeros,
        kind="integral",
        method="place",
        steps=steps,
        a_eq=a_eq,
        A=A,
        b=b,
        c=c,
        z_poly=z_poly,
    )


def classic_surface(A: Any, b: Any = None, poles: Any = None) -> SurfaceDesign:
    """Conventional sliding surface ``sigma = g^T x`` (eq. 4).

    Parameters
    ----------
    A : array_like, shape (n, n), or state-space object
        Nominal plant matrix (a state-space object supplies ``A`` and ``B``;
        ``b`` must then be ``None``).
    b : array_like, shape (n,), (n, 1) or (1, n)
        Input vector.
    poles : array_like of complex, shape (n - 1,)
        The ``n - 1`` sliding poles to place (conjugate pairs); the ``n``-th
        is inevitably at the origin.

    Returns
    -------
    SurfaceDesign
        ``method="classic"``, ``kind="classic"``, ``lam = 0.0``,
        ``k_hat = nan``, ``p_hat = s q(s)``, ``poles = eig(A_hat_eq)``.

    Raises
    ------
    DesignError
        Bad shapes or values, wrong pole count, non-conjugate poles,
        uncontrollable ``(A, b)``.

    Notes
    -----
    ``g^T = e_n^T C_bar^-1 q(A)`` with ``q(s) = prod(s - poles)`` of degree
    ``n - 1`` (Ackermann's formula for sliding surfaces; in controllable
    canonical coordinates it gives ``g = [q_0 ... q_(n-2) 1]``, the paper's
    ``p_bar`` of Step 5 for ``p_hat(s) = s q(s)``), so ``g^T b = 1``.  Using
    ``s q(s)`` itself in Ackermann's formula would instead give the
    state-feedback gain for the poles ``{poles, 0}``, which is not a sliding
    surface with those poles in general.
    """
    A, b, _c, names = _plant(A, b, None, need_c=False)
    n = A.shape[0]
    req = _poles(poles, "poles", n - 1)
    _check_scale(req, "poles", A)
    ctrb = _controllability(A, b, names)
    q = np.real(np.poly(req)) if n > 1 else np.array([1.0])
    g = _acker(A, ctrb, q)
    gb = _check_gb(g, b)
    g = g / gb  # normalise g^T b = 1 (already 1 up to rounding)
    gb = float(g @ b)
    a_eq = a_eq_matrix(A, b, None, g, 0.0)
    poles_all = _sort_poles(np.concatenate([req, [0.0]]))
    _check_placement(a_eq, poles_all, "poles")
    p_hat = np.polymul(q, [1.0, 0.0])
    steps = ClassicSteps(requested_poles=_sort_poles(req), g=g, p_hat=p_hat, poles=poles_all)
    return _make(
        g=g,
        lam=0.0,
        poles=poles_all,
        k_hat=float("nan"),
        p_hat=p_hat,
        zeros=_empty_c(),
        kind="classic",
        method="classic",
        steps=steps,
        a_eq=a_eq,
        A=A,
        b=b,
        c=None,
        z_poly=np.zeros(0),
    )


def explicit_surface(
    A: Any, b: Any = None, c: Any = None, *, g: Any, lam: Any = 0.0, kind: str = "integral"
) -> SurfaceDesign:
    """A sliding surface given by its coefficients.

    Parameters
    ----------
    A : array_like, shape (n, n), or state-space object
        Nominal plant matrix (see :func:`root_locus_design`).
    b, c : array_like, shape (n,)
        Input and output vectors.
    g : array_like, shape (n,)
        Coefficients of eq. (5) (or eq. (4) for ``kind = "classic"``).
    lam : float
        ``lambda`` of eq. (5); must be 0 for the classic surface.
    kind : {"integral", "classic"}
        Which sliding function.

    Returns
    -------
    SurfaceDesign
        ``method="explicit"``, its sliding poles ``eig(A_eq)`` computed on the nominal plant.

    Raises
    ------
    DesignError
        Bad shapes or values, ``lam != 0`` for the classic surface, or ``g^T b = 0``.
    """
    A, b, c, _names = _plant(A, b, c, need_c=True)
    n = A.shape[0]
    if kind not in ("integral", "classic"):
        raise _error(f"kind: expected 'integral' or 'classic', got {kind!r}")
    gv = _coerce.vector(g, "g", n, error=DesignError, finite=True)
    lam = _scalar(lam, "lambda")
    if kind == "classic" and lam != 0.0:
        raise _error(f"lambda: must be 0 for kind = 'classic' (eq. 4), got {lam!r}")
    gb = _check_gb(gv, b)
    a_eq = a_eq_matrix(A, b, c if kind == "integral" else None, gv, lam)
    poles = _sort_poles(np.linalg.eigvals(a_eq).astype(complex))
    return _make(
        g=gv,
        lam=lam,
        poles=poles,
        k_hat=lam / gb if kind == "integral" else float("nan"),
        p_hat=np.real(np.poly(a_eq)),
        zeros=_empty_c(),
        kind=kind,
        method="explicit",
        steps=ExplicitSteps(g=gv, lam=lam, gb=gb, poles=poles),
        a_eq=a_eq,
        A=A,
        b=b,
        c=c if kind == "integral" else None,
        z_poly=np.zeros(0),
    )


def ackermann_gain(A: Any, b: Any, poles: Any) -> np.ndarray:
    """State-feedback gain by Ackermann's formula.

    Parameters
    ----------
    A : array_like, shape (n, n)
        Plant matrix.
    b : array_like, shape (n,), (n, 1) or (1, n)
        Input vector.
    poles : array_like of complex, shape (n,)
        Desired eigenvalues of ``A - b K`` (conjugate pairs).

    Returns
    -------
    ndarray, shape (n,)
        ``K = e_n^T C_bar^-1 phi(A)``, ``phi(s) = prod(s - poles)``.

    Raises
    ------
    DesignError
        Bad inputs or uncontrollable ``(A, b)``.
    """
    A, b, _c, names = _plant(A, b, None, need_c=False)
    n = A.shape[0]
    req = _poles(poles, "poles", n)
    _check_scale(req, "poles", A)
    ctrb = _controllability(A, b, names)
    return _acker(A, ctrb, np.real(np.poly(req)))


# ---------------------------------------------------------------------------
# input validation
# ---------------------------------------------------------------------------


def _error(message: str) -> DesignError:
    """DesignError whose ``field`` is the message's prefix before ``": "``.

    Every message here starts with the offending argument or field, e.g.
    ``"zeta: must lie in (0, 1), got 1.2"``.
    """
    field = message.split(": ", 1)[0] if ": " in message else None
    return DesignError(message, field=field)


def _scalar(x: Any, field: str) -> float:
    return _coerce.real(x, field, error=DesignError, finite=True)


def _plant(
    A: Any, b: Any, c: Any, *, need_c: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, dict]:
    """Validate ``(A, b, c)`` (or a state-space object passed as ``A``)."""
    names = {"A": "A", "b": "b", "c": "c", "plant": "plant (A, b, c)"}
    if not need_c:
        names["plant"] = "plant (A, b)"
    if _coerce.is_state_space(A):
        for name, v in (("b", b), ("c", c)):
            if v is not None:
                raise _error(f"{name}: must be None when A is a state-space object, got {v!r}")
        names = {"A": "A.A", "b": "A.B", "c": "A.C", "plant": "plant A (state space)"}
        A, b, c = _coerce.state_space_parts(A, error=DesignError)
    A = _coerce.array(A, names["A"], error=DesignError, finite=True) if A is not None else A
    if A is None or A.ndim != 2 or A.shape[0] != A.shape[1]:
        shape = None if A is None else A.shape
        raise _error(f"{names['A']}: must be a square (n, n) matrix, got {shape}")
    n = A.shape[0]
    if b is None:
        raise _error(f"{names['b']}: required, got None")
    b = _coerce.vector(b, names["b"], n, error=DesignError, finite=True)
    if need_c:
        if c is None:
            raise _error(f"{names['c']}: required, got None")
        c = _coerce.vector(c, names["c"], n, error=DesignError, finite=True)
    else:
        c = None
    if not np.any(b):
        raise _error(f"{names['b']}: must not be zero, got {b.tolist()!r}")
    if c is not None and not np.any(c):
        raise _error(f"{names['c']}: must not be zero, got {c.tolist()!r}")
    return A.copy(), b, c, names


def _poles(poles: Any, field: str, count: int) -> np.ndarray:
    """Validate a pole set: 1-D, ``count`` finite values, conjugate-closed.

    Returns the poles with each matched pair made exactly conjugate and
    (near-)real poles made exactly real.
    """
    if poles is None:
        raise _error(f"{field}: required, got None")
    try:
        arr = np.asarray(poles)
    except Exception:  # pragma: no cover
        raise _error(f"{field}: must be an array of numbers, got {poles!r}") from None
    if arr.dtype.kind in "USV":
        raise _error(f"{field}: must be numeric, got dtype {arr.dtype}")
    try:
        arr = arr.astype(complex)
    except (TypeError, ValueError):
        raise _error(f"{field}: must be numeric, got {poles!r}") from None
    arr = arr.reshape(-1) if arr.ndim <= 1 else arr
    if arr.ndim != 1:
        raise _error(f"{field}: must be 1-D, got shape {arr.shape}")
    if arr.size != count:
        raise _error(f"{field}: need exactly {count} poles, got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise _error(f"{field}: must be finite, got {fmt_value(arr)}")
    out = arr.copy()
    free = list(range(arr.size))
    while free:
        i = free.pop(0)
        p = arr[i]
        tol = _CONJ_RTOL * max(1.0, abs(p))
        if abs(p.imag) <= tol:
            out[i] = p.real
            continue
        if not free:
            raise _error(
                f"{field}: complex poles must come in conjugate pairs; "
                f"{fmt_number(p)} has no partner in {fmt_value(arr)}"
            )
        dist = [abs(arr[j] - p.conjugate()) for j in free]
        jj = int(np.argmin(dist))
        if dist[jj] > tol:
            raise _error(
                f"{field}: complex poles must come in conjugate pairs; "
                f"{fmt_number(p)} has no partner in {fmt_value(arr)}"
            )
        j = free.pop(jj)
        mid = 0.5 * (p + arr[j].conjugate())
        out[i] = mid
        out[j] = mid.conjugate()
    return out


# ---------------------------------------------------------------------------
# numerical kernels
# ---------------------------------------------------------------------------


def _controllability(A: np.ndarray, b: np.ndarray, names: dict) -> np.ndarray:
    """``C_bar = [b, A b, ..., A^(n-1) b]`` after a scale-aware rank check.

    The columns are normalised before the SVD (a diagonal scaling, which
    leaves the rank unchanged) so that the test does not depend on the
    relative size of the columns; ``(A, b)`` counts as controllable if
    ``sigma_min / sigma_max > 1e-10`` of the normalised matrix.
    """
    n = A.shape[0]
    cols = [b]
    for _ in range(n - 1):
        cols.append(A @ cols[-1])
    ctrb = np.column_stack(cols)
    norms = np.linalg.norm(ctrb, axis=0)
    if np.any(norms == 0.0) or not np.all(np.isfinite(norms)):
        rank = int(np.sum(norms > 0.0))
        sv_ratio = 0.0
    else:
        sv = np.linalg.svd(ctrb / norms, compute_uv=False)
        sv_ratio = float(sv[-1] / sv[0])
        rank = int(np.sum(sv > _RANK_RTOL * sv[0]))
    if rank < n or sv_ratio <= _RANK_RTOL:
        pair = "(A, b)" if names["A"] == "A" else "(A.A, A.B)"
        raise _error(
            f"{pair}: not controllable: numerical rank of the controllability "
            f"matrix C_bar is {rank} < n = {n} (sigma_min/sigma_max = "
            f"{sv_ratio:.3g} of the column-normalised C_bar, limit {_RANK_RTOL:g})"
        )
    return ctrb


def _zero_poly(
    A: np.ndarray, b: np.ndarray, c: np.ndarray, ctrb: np.ndarray, names: dict
) -> tuple[np.ndarray, int]:
    """Numerator ``z(s) = c^T adj(sI - A) b`` and the relative degree.

    Uses the Markov parameters ``m_k = c^T A^k b``: the coefficient of
    ``s^(n-1-i)`` is ``sum_j alpha_j m_(i-j)`` with ``det(sI - A) =
    sum_j alpha_j s^(n-j)``.  ``m_k`` with ``|m_k| <= 1e-10 |c| |A^k b|`` is
    taken as exactly zero, which fixes the relative degree ``r`` (first
    non-zero ``m_(r-1)``, the leading coefficient of ``z``).
    """
    n = A.shape[0]
    markov = ctrb.T @ c
    scale = np.linalg.norm(ctrb, axis=0) * np.linalg.norm(c)
    markov = np.where(np.abs(markov) <= _MARKOV_RTOL * scale, 0.0, markov)
    nz = np.flatnonzero(markov)
    if nz.size == 0:
        raise _error(
            f"{names['c']}: G_p(s) = c^T (sI - A)^-1 b is identically zero "
            f"(c is orthogonal to the controllable subspace), got "
            f"c = {fmt_value(c)}"
        )
    rel_deg = int(nz[0]) + 1
    alpha = np.real(np.poly(A))
    coefs = []
    for i in range(rel_deg - 1, n):
        coefs.append(float(sum(alpha[j] * markov[i - j] for j in range(i + 1))))
    return np.array(coefs), rel_deg


def _hankel_d(A: np.ndarray) -> np.ndarray:
    """``D_bar`` of Step 5 from ``det(sI - A) = s^n + a_(n-1) s^(n-1) + ... + a_0``.

    ``D_bar[i, j] = a_(i+j+1)`` (0-based) with ``a_n = 1`` and ``a_k = 0`` for
    ``k > n``; ``a_0`` does not appear.
    """
    n = A.shape[0]
    poly = np.real(np.poly(A))  # [1, .., a_0], highest first
    a = poly[::-1]  # a[k] = coefficient of s^k, a[n] = 1
    d = np.zeros((n, n))
    for i in range(n):
        for j in range(n - i):
            d[i, j] = a[i + j + 1]
    return d


def _acker(A: np.ndarray, ctrb: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """``e_n^T C_bar^-1 phi(A)`` (Ackermann), evaluated row-wise by Horner."""
    n = A.shape[0]
    e_n = np.zeros(n)
    e_n[-1] = 1.0
    t = np.linalg.solve(ctrb.T, e_n)  # t^T = e_n^T C_bar^-1
    row = t * phi[0]
    for coef in phi[1:]:
        row = row @ A + coef * t
    return row


def _check_scale(values: Any, field: str, A: np.ndarray) -> None:
    """Refuse pole magnitudes beyond ``_SCALE_MAX`` times the plant's scale ``max(1, ||A||)``:
    there Ackermann's formula and the root-locus steps lose every digit, and their own checks
    would fail with messages about ``g`` or the plant's zeros instead of the cause."""
    limit = _SCALE_MAX * max(1.0, float(np.linalg.norm(A, 2)))
    big = float(np.max(np.abs(np.atleast_1d(np.asarray(values, dtype=complex))), initial=0.0))
    if not big <= limit:
        raise _error(
            f"{field}: pole magnitude {big:.3g} is beyond {limit:.3g} ({_SCALE_MAX:g} times the "
            "plant's scale max(1, ||A||)); no design can be computed in floating point so far "
            f"out, got {fmt_value(values)}"
        )


def _check_gb(g: np.ndarray, b: np.ndarray) -> float:
    """``g^T b``, refused by the core's own check (``frsmc._frsmc.check_surface_gb``: zero to
    within the rounding of the dot product itself), so that a design made here is one that
    :func:`frsmc.simulate` runs, and one it would refuse is refused here, with the same words.
    """
    from . import _frsmc

    try:
        _frsmc.check_surface_gb(g.tolist(), b.tolist())
    except ConfigError as exc:
        raise DesignError(str(exc), field=exc.field) from None
    return float(g @ b)


def a_eq_matrix(
    A: np.ndarray, b: np.ndarray, c: np.ndarray | None, g: np.ndarray, lam: float
) -> np.ndarray:
    """``A_eq`` of eq. (8), the sliding dynamics: ``A - b (g^T b)^-1 (g^T A + lambda c^T)``.

    The one computation of it in frsmc.

    Parameters
    ----------
    A : ndarray (n, n)
        Plant matrix.
    b : ndarray (n,)
        Input vector.
    c : ndarray (n,) or None
        Output vector; None for the classic surface of eq. (4) (``A_hat_eq``, no integral).
    g : ndarray (n,)
        Surface coefficients.
    lam : float
        ``lambda`` of eq. (5).

    Returns
    -------
    ndarray (n, n)
    """
    row = g @ A
    if c is not None:
        row = row + lam * c
    return A - np.outer(b, row) / float(g @ b)


def _check_placement(a_eq: np.ndarray, poles: np.ndarray, field: str) -> None:
    """Check ``eig(a_eq)`` equals ``poles`` via root-normalised char. polys.

    Both polynomials are formed for the roots divided by ``rho`` (the
    largest modulus involved), so every coefficient is bounded by a binomial
    coefficient and an absolute tolerance is meaningful; comparing
    coefficients rather than sorted eigenvalues is robust for repeated poles.
    """
    eig = np.linalg.eigvals(a_eq)
    rho = max(float(np.max(np.abs(eig), initial=0.0)), float(np.max(np.abs(poles), initial=0.0)))
    if rho == 0.0:
        rho = 1.0
    have = np.real(np.poly(eig / rho))
    want = np.real(np.poly(poles / rho))
    err = float(np.max(np.abs(have - want)))
    if not np.isfinite(err) or err > _PLACE_ATOL:
        raise _error(
            f"{field}: placement check failed, eig(A_eq) = {fmt_value(eig)} "
            f"differs from the designed poles {fmt_value(poles)} "
            f"(normalised char. poly error {err:.3g}); the problem is "
            "numerically ill-conditioned"
        )


def _sort_poles(p: Any) -> np.ndarray:
    """Sort by real part descending, then imaginary part descending."""
    p = np.asarray(p, dtype=complex).reshape(-1)
    idx = np.lexsort((-p.imag, -p.real))
    return p[idx]


def _empty_c() -> np.ndarray:
    return np.zeros(0, dtype=complex)


def _make(**kw: Any) -> SurfaceDesign:
    """Build a SurfaceDesign with read-only array fields."""
    for key, val in kw.items():
        if isinstance(val, np.ndarray):
            val = val.copy()
            val.setflags(write=False)
            kw[key] = val
    return SurfaceDesign(**kw)


# ---------------------------------------------------------------------------
# formatting
# ---------------------------------------------------------------------------


def _plain(v: Any) -> Any:
    """Convert numpy / complex values to JSON-ready Python objects."""
    return json_value(v)
