"""A scenario: everything one closed-loop run needs, and the single function that turns it
into the core's validated configuration (:func:`to_config`)."""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._arrays import as_array, as_float
from .errors import ConfigError
from .plant import Plant
from .signals import Disturbance, Reference
from .tuner import FuzzyTuner

__all__ = [
    "Scenario",
    "BoundGain",
    "to_config",
    "apply_overrides",
    "scenario_field",
    "in_scenario_terms",
]


@dataclass(frozen=True)
class BoundGain:
    """The bound-based switching gain of eq. (13): ``k = sum_i alpha_i |x_i| + alpha_w + alpha_0``.

    Parameters
    ----------
    alpha : sequence of float (n,)
        ``alpha_i >= sup |(g^T delta A)_i|``.
    alpha_w : float
        ``alpha_w >= sup |g^T w|``.
    alpha_0 : float
        Reaching margin, ``>= 0``.
    """

    alpha: Sequence[float]
    alpha_w: float = 0.0
    alpha_0: float = 0.0


@dataclass(frozen=True)
class Scenario:
    """One closed-loop experiment.

    Parameters
    ----------
    plant : Plant
        True plant and nominal model.
    design : SurfaceDesign
        The sliding surface (anything with ``g``, ``lam`` and optionally ``kind``).
    reference : Reference
        Desired output y_d(t).
    disturbances : tuple of Disturbance
        Additive terms of w(t, x).
    tuner : FuzzyTuner or None
        Fuzzy tuner of the switching gain (eq. 17), used when ``gain`` is None.
    gain : float, BoundGain or None
        A fixed switching gain (``0.0`` leaves the nominal law alone), the bound-based gain
        of eq. (13), or None for the fuzzy-tuned gain.
    k0, k_min, k_max : float
        Initial fuzzy gain and its clamp (the paper sets no bounds).
    boundary_layer : float or None
        ``Phi`` of ``sat(sigma / Phi)``; None for the ideal ``sgn(sigma)``.
    sample_time : float
        ``T`` of the fuzzy update (and of the sampled-data law), a multiple of ``dt``.
    sampled : bool
        Zero-order-hold the law every ``T`` instead of evaluating it at every RK4 stage.
    dt, t_final : float
        RK4 step and run length (s); ``t_final`` a multiple of ``dt``.
    x0 : sequence of float, optional
        Initial state (zeros).
    max_abs_u, max_rate_u : float, optional
        Actuator magnitude and rate limits.
    record_every : int
        Decimation of the recorded series (metrics use every step).
    max_record_bytes : int
        A run whose recorded series would need more memory than this is refused before it
        starts (4 GiB).
    divergence_bound : float
        A state beyond this magnitude stops the run with :class:`DivergenceError`.
    settling_band : float
        Settling band as a fraction of the output's travel.
    name : str
        Label for plots and reports.
    state_names, state_units, input_name, input_unit, output_name : str
        Labels for plots and tables.
    sources : mapping of str to str
        Where each default came from (the paper, or our choice and why).
    """

    plant: Plant
    design: Any
    reference: Reference
    disturbances: tuple[Disturbance, ...] = ()
    tuner: FuzzyTuner | None = field(default_factory=FuzzyTuner)
    gain: float | BoundGain | None = None
    k0: float = 0.0
    k_min: float = 0.0
    k_max: float = 50.0
    boundary_layer: float | None = 0.05
    sample_time: float = 0.01
    sampled: bool = False
    dt: float = 1e-3
    t_final: float = 60.0
    x0: Sequence[float] | None = None
    max_abs_u: float | None = None
    max_rate_u: float | None = None
    record_every: int = 1
    max_record_bytes: int = 4 * 2**30
    divergence_bound: float = 1e6
    settling_band: float = 0.02
    name: str = "scenario"
    state_names: tuple[str, ...] | None = None
    state_units: tuple[str, ...] | None = None
    input_name: str = "u"
    input_unit: str = ""
    output_name: str = "y"
    sources: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.plant, Plant):
            raise ConfigError(
                f"plant: expected a frsmc.Plant, got {type(self.plant).__name__}", field="plant"
            )
        dist: Any = self.disturbances
        if hasattr(dist, "to_config"):  # a single term
            dist = (dist,)
        try:
            dist = tuple(dist)
        except TypeError:
            raise ConfigError(
                f"disturbances: expected a tuple of disturbance terms, got {dist!r}",
                field="disturbances",
            ) from None
        object.__setattr__(self, "disturbances", dist)
        if self.state_names is None:
            object.__setattr__(self, "state_names", tuple(f"x{i + 1}" for i in range(self.plant.n)))

    def replace(self, **changes: Any) -> Scenario:
        """A copy with some fields changed (as :func:`dataclasses.replace`)."""
        return dataclasses.replace(self, **changes)


_FIELDS = frozenset(f.name for f in dataclasses.fields(Scenario))


def apply_overrides(scenario: Scenario, overrides: Mapping[str, Any]) -> Scenario:
    """``scenario`` with keyword overrides; an unknown keyword is a :class:`ConfigError`.

    ``gain=`` (a number or :class:`BoundGain`) replaces the fuzzy tuner.
    """
    if not isinstance(scenario, Scenario):
        raise ConfigError(
            f"scenario: expected a frsmc.Scenario, got {type(scenario).__name__}", field="scenario"
        )
    unknown = sorted(set(overrides) - _FIELDS)
    if unknown:
        raise ConfigError(
            f"{unknown[0]}: unknown override {unknown!r}; allowed: {sorted(_FIELDS)}",
            field=unknown[0],
        )
    return dataclasses.replace(scenario, **overrides) if overrides else scenario


def _gain_config(s: Scenario) -> dict[str, Any]:
    if s.gain is None:
        if s.tuner is None:
            raise ConfigError(
                "tuner: a fuzzy-tuned gain needs a tuner (or give gain=)", field="tuner"
            )
        if not isinstance(s.tuner, FuzzyTuner):
            raise ConfigError(
                f"tuner: expected a frsmc.FuzzyTuner, got {type(s.tuner).__name__}", field="tuner"
            )
        return {
            "type": "fuzzy",
            "tuner": s.tuner.to_config(),
            "k0": as_float(s.k0, "k0"),
            "k_min": as_float(s.k_min, "k_min"),
            "k_max": as_float(s.k_max, "k_max"),
        }
    if isinstance(s.gain, BoundGain):
        return {
            "type": "bound",
            "alpha": as_array(s.gain.alpha, "gain.alpha", ndim=1).tolist(),
            "alpha_w": as_float(s.gain.alpha_w, "gain.alpha_w"),
            "alpha_0": as_float(s.gain.alpha_0, "gain.alpha_0"),
        }
    return {"type": "fixed", "k": as_float(s.gain, "gain")}


def _whole(v: Any, name: str) -> int:
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
        raise ConfigError(f"{name}: expected a whole number >= 1, got {v!r}", field=name)
    return int(v)


def _optional(v: Any, name: str) -> float | None:
    return None if v is None else as_float(v, name)


def _signal(v: Any, field: str) -> dict[str, Any]:
    """The core schema of a reference or disturbance term (anything with ``to_config()``)."""
    if not callable(getattr(v, "to_config", None)):
        raise ConfigError(
            f"{field}: expected a frsmc reference or disturbance object (with to_config()), "
            f"got {v!r}",
            field=field,
        )
    return v.to_config()


def to_config(scenario: Scenario, *, trajectory: bool = True) -> dict[str, Any]:
    """The core's configuration of ``scenario`` (validated by the core when it runs).

    This is the one place where a scenario becomes the core's schema.
    """
    s = scenario
    design = s.design
    try:
        g = as_array(design.g, "design.g", ndim=1).tolist()
        lam = as_float(design.lam, "design.lam")
    except AttributeError:
        raise ConfigError(
            f"design: expected a SurfaceDesign with g and lam, got {type(design).__name__}",
            field="design",
        ) from None
    kind = getattr(design, "kind", "integral")
    switching: dict[str, Any]
    if s.boundary_layer is None:
        switching = {"type": "sign"}
    else:
        switching = {
            "type": "saturation",
            "boundary_layer": as_float(s.boundary_layer, "boundary_layer"),
        }
    every = s.record_every
    if isinstance(every, bool) or not isinstance(every, (int, np.integer)):
        raise ConfigError(
            f"record_every: expected a whole number >= 1, got {every!r}", field="record_every"
        )
    if every < 1:
        raise ConfigError(f"record_every: must be >= 1, got {every}", field="record_every")
    return {
        "plant": s.plant.to_config(),
        "surface": {"g": g, "lambda": lam, "kind": kind},
        "law": {
            "gain": _gain_config(s),
            "switching": switching,
            "sample_time": as_float(s.sample_time, "sample_time"),
            "sampled": bool(s.sampled),
            "actuator": {
                "max_abs": _optional(s.max_abs_u, "max_abs_u"),
                "max_rate": _optional(s.max_rate_u, "max_rate_u"),
            },
        },
        "reference": _signal(s.reference, "reference"),
        "disturbances": [_signal(d, f"disturbances[{i}]") for i, d in enumerate(s.disturbances)],
        "solver": {
            "dt": as_float(s.dt, "dt"),
            "t_final": as_float(s.t_final, "t_final"),
            "divergence_bound": as_float(s.divergence_bound, "divergence_bound"),
        },
        "x0": None if s.x0 is None else as_array(s.x0, "x0", ndim=1).tolist(),
        "record": {
            "every": int(every),
            "trajectory": bool(trajectory),
            "max_bytes": _whole(s.max_record_bytes, "max_record_bytes"),
        },
        "metrics": {"settling_band": as_float(s.settling_band, "settling_band")},
    }


# Core configuration paths (as in the core's error messages) and the Scenario fields they come
# from, most specific first; the inverse of to_config() for error reporting.
_CORE_TO_SCENARIO = (
    ("solver.dt", "dt"),
    ("solver.t_final", "t_final"),
    ("solver.divergence_bound", "divergence_bound"),
    ("law.sample_time", "sample_time"),
    ("law.switching.boundary_layer", "boundary_layer"),
    ("law.gain.tuner", "tuner"),
    ("law.gain.k0", "k0"),
    ("law.gain.k_min", "k_min"),
    ("law.gain.k_max", "k_max"),
    ("law.gain.k", "gain"),
    ("law.gain", "gain"),
    ("law.actuator.max_abs", "max_abs_u"),
    ("law.actuator.max_rate", "max_rate_u"),
    ("metrics.settling_band", "settling_band"),
    ("record.max_bytes", "max_record_bytes"),
    ("record.every", "record_every"),
    ("record", "record_every"),
    ("surface.lambda", "design.lam"),
    ("surface", "design"),
)


_CORE_PATH = re.compile(
    r"\b(?:solver|law|metrics|record|surface)(?:\.[A-Za-z_]\w*)+(?:\[\d+\])*(?:\.[A-Za-z_]\w*)*"
)


def scenario_field(core_field: str) -> str:
    """The :class:`Scenario` field behind a path of the core's schema (``"solver.dt"`` ->
    ``"dt"``, ``"law.gain.tuner.rules[0][1]"`` -> ``"tuner.rules[0][1]"``); paths that are
    already the scenario's (``plant.a[1][2]``, ``x0[2]``, ``reference.amplitude``) unchanged."""
    for core, name in _CORE_TO_SCENARIO:
        if core_field == core or core_field.startswith((core + ".", core + "[")):
            return name + core_field[len(core) :]
    return core_field


def in_scenario_terms(exc: ConfigError) -> ConfigError:
    """``exc`` (raised by the core on a configuration from :func:`to_config`) re-worded to name
    the :class:`Scenario` field the user set; the core's path is kept in the message."""
    core = exc.field
    if not core:
        return exc
    name = scenario_field(core)
    if name == core:
        return exc
    msg = str(exc)
    body = msg[len(core) + 1 :].lstrip() if msg.startswith(core + ":") else msg
    # Core paths mentioned in the text ("must be a whole multiple of solver.dt") as well.
    body = _CORE_PATH.sub(lambda m: scenario_field(m.group(0)), body)
    new = type(exc)(f"{name}: {body} (core field {core})", field=name)
    new.__cause__ = exc
    return new
