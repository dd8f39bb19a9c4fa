"""A scenario: everything one closed-loop run needs, and the single function that turns it
into the core's configuration (:func:`to_config`).

The scenario's plain settings (``dt``, ``sample_time``, ``max_abs_u``, ...) are declared once,
as its fields made with :func:`frsmc.schema.setting`: the core path, the TOML key, the default
and one line of documentation. :func:`to_config`, the TOML files, this class's documentation
and the naming of errors (:func:`in_scenario_terms`) all read those declarations.
"""

from __future__ import annotations

import dataclasses
import functools
import inspect
from collections.abc import Mapping, Sequence
from dataclasses import KW_ONLY, dataclass, field
from typing import Any

from . import _coerce
from ._format import show
from ._parts import Part, config_of
from .errors import ConfigError
from .law import (
    FUZZY_KEYWORDS,
    BoundaryLayer,
    BoundGain,
    FixedGain,
    FuzzyGain,
    Gain,
    Sign,
    Switching,
    as_gain,
    as_switching,
    with_fuzzy_keywords,
)
from .plant import LtiPlant, Plant
from .schema import LAW, Row, Vocabulary, law_setting, setting, settings_of, user_error
from .signals import Disturbance, Reference
from .system import RUN_DOCS, System
from .tuner import FuzzyTuner

__all__ = [
    "Scenario",
    "BoundGain",
    "FixedGain",
    "FuzzyGain",
    "Sign",
    "BoundaryLayer",
    "to_config",
    "apply_overrides",
    "in_scenario_terms",
    "check_choices",
    "put_setting",
]

#: The old keywords of the gain and the switching function, still accepted everywhere a
#: scenario is built or changed (``Scenario(k_max=10)``, ``simulate(s, boundary_layer=None)``).
OLD_KEYWORDS = (*FUZZY_KEYWORDS, "boundary_layer")

_SETTINGS_MARK = "    <settings>\n"

#: The settings that name a method, with the names the core knows.
_CHOICES = {
    "discretization": ("digital", "held"),
    "anti_windup": ("none", "conditional", "back_calculation"),
}


@dataclass(frozen=True, init=True)
class Scenario(System):
    """One closed-loop experiment: the single loop on an LTI plant, the one-channel
    :class:`frsmc.System`, made from the paper's flat keywords (``as_system()`` is the same
    loop as a plain :class:`frsmc.System`: an :class:`frsmc.LtiPlant` and one channel).

    Parameters
    ----------
    plant : Plant, StateSpace or TransferFunction
        True plant and nominal model; a python-control system is made a :class:`Plant`
        (its own nominal model).
    design : SurfaceDesign
        The sliding surface (anything with ``g``, ``lam`` and optionally ``kind``).
    reference : Reference
        Desired output y_d(t).
    disturbances : tuple of Disturbance
        Additive terms of w(t, x).
    gain : FixedGain, BoundGain, FuzzyGain or float
        How the switching gain k is set: fixed (a number is a :class:`FixedGain`; ``0.0``
        leaves the nominal law alone), by the bounds of eq. (13), or tuned by fuzzy rules
        (eq. 17, the default).
    switching : Sign or BoundaryLayer
        The switching function: the ideal ``sgn(sigma)`` or ``sat(sigma / phi)``.
    <settings>
    name : str
        Label for plots and reports.
    state_names, state_units : tuple of str, optional
        One label per state (``x1``, ``x2``, ... when omitted).
    input_name, input_unit, output_name : str
        Labels for plots and tables.
    sources : mapping of str to str
        Where each default came from (the paper, or our choice and why).
    sensors : frsmc.SensorSuite, optional
        Instruments on the plant's named states (``frsmc.Sensor(state, ...)``, by
        ``state_names``), each at its own rate (``sampled=True`` only; instead of
        ``noise_std``; docs/estimation.md).
    estimator : str or frsmc.Raw, frsmc.Kalman, frsmc.Complementary, optional
        What the law reads of ``sensors`` (default ``"raw"``), on the nominal model.
    tuner, k0, k_min, k_max : optional
        The old spellings of ``gain=FuzzyGain(tuner=..., k0=..., k_min=..., k_max=...)``;
        refused when the gain is not fuzzy (they would be ignored).
    boundary_layer : float or None, optional
        The old spelling of ``switching=BoundaryLayer(phi)`` (None for :class:`Sign`).
    """

    plant: Plant
    design: Any
    reference: Reference
    disturbances: tuple[Disturbance, ...] = ()
    gain: Gain = field(default_factory=FuzzyGain)
    switching: Switching = BoundaryLayer(0.05)
    sample_time: float = law_setting("sample_time")
    sampled: bool = law_setting("sampled")
    discretization: str = law_setting("discretization")
    anti_windup: str | None = law_setting("anti_windup")
    tracking_time: float = law_setting("tracking_time")
    max_abs_u: float | None = law_setting("max_abs_u")
    max_rate_u: float | None = law_setting("max_rate_u")
    actuator_lag: float | None = law_setting("actuator_lag")
    noise_std: Sequence[float] | None = law_setting("noise_std")
    quantization: Sequence[float] | None = law_setting("quantization")
    delay: int = law_setting("delay")
    state_names: tuple[str, ...] | None = None
    state_units: tuple[str, ...] | None = None
    input_name: str = "u"
    input_unit: str = ""
    output_name: str = "y"
    sensors: Any = None
    estimator: Any = None
    _: KW_ONLY  # the run settings Scenario shares with System: by keyword, as there
    seed: int = setting("seed", "simulation.seed", 0, RUN_DOCS["seed"], kind="natural")
    dt: float = setting("solver.dt", "simulation.dt", 1e-3, RUN_DOCS["dt"])
    t_final: float = setting("solver.t_final", "simulation.t_final", 60.0, RUN_DOCS["t_final"])
    divergence_bound: float = setting(
        "solver.divergence_bound", "simulation.divergence_bound", 1e6, RUN_DOCS["divergence_bound"]
    )
    x0: Sequence[float] | None = setting(
        "x0", "simulation.x0", None, "Initial state (zeros when omitted)."
    )
    record_every: int = setting(
        "record.every", "simulation.record_every", 1, RUN_DOCS["record_every"]
    )
    max_record_bytes: int = setting(
        "record.max_bytes", "simulation.max_record_bytes", 4 * 2**30, RUN_DOCS["max_record_bytes"]
    )
    settling_band: float = setting(
        "metrics.settling_band", "simulation.settling_band", 0.02, RUN_DOCS["settling_band"]
    )
    name: str = "scenario"
    sources: Mapping[str, str] = field(default_factory=dict)
    # The System's own fields, which the flat keywords make: read-only properties (below),
    # built by as_system() when read; not arguments.
    vehicle: Any = field(init=False, repr=False, compare=False)
    trim: Any = field(init=False, repr=False, compare=False)
    channels: Any = field(init=False, repr=False, compare=False)
    rpm: Any = field(init=False, repr=False, compare=False)
    delta_s: Any = field(init=False, repr=False, compare=False)
    delta_r: Any = field(init=False, repr=False, compare=False)
    guidance: Any = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.plant, Plant) and _coerce.is_state_space(self.plant):
            # A python-control StateSpace or TransferFunction, as the design functions take.
            A, b, c = _coerce.state_space_parts(self.plant, field="plant")
            object.__setattr__(self, "plant", Plant(A, b, c))
        if not isinstance(self.plant, Plant):
            raise ConfigError(
                f"plant: expected a frsmc.Plant, got {type(self.plant).__name__}", field="plant"
            )
        dist: Any = self.disturbances
        if isinstance(dist, Part) or hasattr(dist, "to_config"):  # a single term
            dist = (dist,)
        if isinstance(dist, (str, bytes, Mapping)) or not hasattr(dist, "__iter__"):
            raise ConfigError(
                f"disturbances: expected a tuple of disturbance terms, got {show(dist)}",
                field="disturbances",
            )
        object.__setattr__(self, "disturbances", tuple(dist))
        object.__setattr__(self, "gain", as_gain(self.gain))
        check_choices(self)
        object.__setattr__(self, "switching", as_switching(self.switching))
        n = self.plant.n
        for name in ("state_names", "state_units"):
            labels = getattr(self, name)
            if labels is None:
                continue
            if isinstance(labels, str) or not all(isinstance(x, str) for x in labels):
                raise ConfigError(
                    f"{name}: expected {n} strings (one per state), got {show(labels)}",
                    field=name,
                )
            labels = tuple(labels)
            if len(labels) != n:
                raise ConfigError(
                    f"{name}: expected {n} names (one per state), got {len(labels)}: "
                    f"{show(labels)}",
                    field=name,
                )
            object.__setattr__(self, name, labels)
        if self.state_names is None:
            object.__setattr__(self, "state_names", tuple(f"x{i + 1}" for i in range(n)))
        for name in ("name", "input_name", "input_unit", "output_name"):
            if not isinstance(getattr(self, name), str):
                raise ConfigError(
                    f"{name}: expected a string, got {show(getattr(self, name))}", field=name
                )
        from .metrics import output_unit

        warn_angle_reference(self.output_name, output_unit(self), self.reference, stacklevel=4)

    def _summary(self) -> list[tuple[str, str]]:
        from ._format import fmt_value

        d = self.design
        names = self.state_names or ()
        units = self.state_units or ("",) * len(names)
        rows = [
            ("plant", f"n = {self.plant.n}, states {', '.join(names)}"),
            ("state units", ", ".join(u or "-" for u in units)),
            ("output, input", f"{self.output_name}, {self.input_name} ({self.input_unit or '-'})"),
            (
                "design",
                f"{getattr(d, 'method', type(d).__name__)}, sliding poles "
                f"{fmt_value(getattr(d, 'poles', []))}",
            ),
            ("reference", show(self.reference)),
            ("disturbances", "; ".join(show(x) for x in self.disturbances) or "none"),
            ("gain", show(self.gain)),
            ("switching", show(self.switching)),
        ]
        rows += [(row.python, show(getattr(self, row.python))) for row in SETTINGS]
        return rows

    def __repr__(self) -> str:
        rows = self._summary()
        w = max(len(k) for k, _ in rows)
        return "\n".join([f"<Scenario {self.name!r}>"] + [f"  {k:<{w}}  {v}" for k, v in rows])

    def _repr_html_(self) -> str:
        from ._html import table

        return table(f"Scenario {self.name}", ("field", "value"), self._summary())

    # The old flat spellings, read-only.
    @property
    def tuner(self) -> FuzzyTuner | None:
        """The fuzzy gain's tuner (None for another gain)."""
        return self.gain.tuner if isinstance(self.gain, FuzzyGain) else None

    @property
    def k0(self) -> float | None:
        """The fuzzy gain's initial value (None for another gain)."""
        return self.gain.k0 if isinstance(self.gain, FuzzyGain) else None

    @property
    def k_min(self) -> float | None:
        """The fuzzy gain's lower clamp (None for another gain)."""
        return self.gain.k_min if isinstance(self.gain, FuzzyGain) else None

    @property
    def k_max(self) -> float | None:
        """The fuzzy gain's upper clamp (None for another gain)."""
        return self.gain.k_max if isinstance(self.gain, FuzzyGain) else None

    @property
    def boundary_layer(self) -> float | None:
        """The boundary layer's width phi (None for the ideal sgn)."""
        return self.switching.phi if isinstance(self.switching, BoundaryLayer) else None

    def replace(self, **changes: Any) -> Scenario:
        """A copy with some fields changed (as :func:`dataclasses.replace`, old keywords too).

        Parameters
        ----------
        **changes
            Scenario fields, or the old ``tuner``, ``k0``, ``k_min``, ``k_max``,
            ``boundary_layer``.

        Returns
        -------
        Scenario
        """
        changes = _fold_old_keywords(dict(changes), self.gain)
        return dataclasses.replace(self, **changes)

    # -- the System interface: what simulate, the batches, the CLI and the files call

    @property
    def channel_names(self) -> tuple[str, ...]:
        """The one channel's name: the output's (``psi``, ``y``)."""
        return (self.output_name,)

    @property
    def metric_channels(self) -> tuple[str, ...]:
        """``("",)``: a batch keeps the single loop's metrics flat."""
        return ("",)

    @property
    def run_files(self) -> tuple[str, ...]:
        """The files ``frsmc run`` writes for this scenario."""
        from .run_files import RUN_FILES

        return RUN_FILES

    def with_overrides(self, overrides: Mapping[str, Any]) -> Scenario:
        """A copy with keyword overrides (``frsmc.scenario.apply_overrides``).

        Parameters
        ----------
        overrides : mapping
            Scenario fields or the old keywords.

        Returns
        -------
        Scenario
        """
        return apply_overrides(self, overrides)

    def to_config(self, *, trajectory: bool = True) -> dict[str, Any]:
        """The core's configuration (``frsmc.scenario.to_config``).

        Parameters
        ----------
        trajectory : bool
            Record the time series (False keeps only the metrics).

        Returns
        -------
        dict
        """
        return to_config(self, trajectory=trajectory)

    def result_of(self, out: dict[str, Any]) -> Any:
        """The :class:`frsmc.SimulationResult` of the core's output of this scenario's run.

        Parameters
        ----------
        out : dict
            The core's output.

        Returns
        -------
        SimulationResult
        """
        from .result import SimulationResult

        return SimulationResult.of_single_loop(out, self)

    def design_text(self) -> str:
        """The design as ``frsmc design`` prints it and ``frsmc run`` writes it."""
        from .run_files import design_text

        return design_text(self)

    def write_run(self, result: Any, out: Any, **options: Any) -> list[Any]:
        """Writes a run of this scenario (:func:`frsmc.run_files.write_run`)."""
        from .run_files import write_single_loop_run

        return write_single_loop_run(result, out, **options)

    def to_toml(self) -> str:
        """The scenario as the text of a scenario file."""
        from .scenario_file import dumps_single_loop

        return dumps_single_loop(self)

    def as_system(self) -> System:
        """The same loop as a plain :class:`frsmc.System`: an :class:`frsmc.LtiPlant` (this
        plant with its names, its disturbances) flown by one channel on every state, driving
        its one input; run, it gives this scenario's run bit for bit
        (``tests/test_system.py``).

        Returns
        -------
        System

        Raises
        ------
        ConfigError
            Labels an :class:`frsmc.LtiPlant` refuses (a state's name given twice, an input
            named as a state).
        """
        from .vehicles.linearize import VehiclePlant
        from .vehicles.scenario import VehicleChannel

        p, states = self.plant, tuple(self.state_names or ())
        plant = LtiPlant(
            p.A,
            p.b,
            p.c,
            state_names=states,
            input_names=(self.input_name,),
            output_names=(self.output_name,),
            A_nominal=p.A_nominal,
            disturbances=self.disturbances,
        )
        block = VehiclePlant(
            p.A,
            p.b,
            p.c,
            A_nominal=p.A_nominal,
            states=states,
            input=self.input_name,
            output=self.output_name,
        )
        law = {row.python: getattr(self, row.python) for row in SETTINGS if row.python in LAW}
        law["lag"] = law.pop("actuator_lag")
        channel = VehicleChannel(
            block,
            self.design,
            self.reference,
            gain=self.gain,
            switching=self.switching,
            name=self.output_name,
            sensors=self.sensors,
            estimator=self.estimator,
            **law,
        )
        run = {
            row.python: getattr(self, row.python)
            for row in SETTINGS
            if row.python not in LAW and row.python != "x0"
        }
        return System(
            plant,
            channels=(channel,),
            x0=self.x0,
            name=self.name,
            sources=self.sources,
            **run,
        )

    def export_controller(self, path: Any, *, force: bool = False) -> Any:
        """Refused: the controller file (docs/deploy.md) is written for a vehicle's channels.

        Raises
        ------
        ConfigError
            ``scenario``: a single loop has no controller file.
        """
        raise ConfigError(
            "scenario: the controller file is written for a vehicle scenario ([vehicle]); "
            "this file is a single-loop scenario",
            field="scenario",
        )


def _derived(name: str, doc: str) -> property:
    """A :class:`System` field that a :class:`Scenario` makes from its flat keywords."""

    def get(self: Scenario) -> Any:
        return getattr(self.as_system(), name)

    return property(get, doc=doc)


Scenario.vehicle = _derived("vehicle", "The loop's plant as an :class:`frsmc.LtiPlant`.")  # type: ignore[assignment]
Scenario.trim = _derived("trim", "The origin, the operating point of an LtiPlant.")  # type: ignore[assignment]
Scenario.channels = _derived("channels", "The one channel (a VehicleChannel).")  # type: ignore[assignment]
for _name in ("rpm", "delta_s", "delta_r", "guidance"):  # no vehicle, no mission
    setattr(Scenario, _name, None)


def check_choices(loop: Any, where: str = "") -> None:
    """Refuses a law option that names a method the core does not know (``discretization``,
    ``anti_windup``) on a :class:`Scenario` or a vehicle channel.

    Parameters
    ----------
    loop : Scenario or frsmc.vehicles.VehicleChannel
        What holds the options.
    where : str
        Put before the field's name in the error (``"channels[0]."``).
    """
    for name, allowed in _CHOICES.items():
        value = getattr(loop, name)
        if value is not None and value not in allowed:
            field = f"{where}{name}"
            raise ConfigError(
                f"{field}: expected one of {', '.join(map(repr, allowed))}, got {show(value)}",
                field=field,
            )


def _reference_peak(reference: Any) -> float:
    """The largest |y_d| a frsmc reference reaches (0 for another kind)."""
    import math

    import numpy as np

    def num(name: str) -> float:
        v = getattr(reference, name, 0.0)
        try:
            x = float(np.max(np.abs(np.asarray(v, dtype=float))))
        except (TypeError, ValueError):
            return 0.0
        return x if math.isfinite(x) else 0.0

    if hasattr(reference, "amplitude") and hasattr(reference, "offset"):  # RaisedSine
        # offset + A sin(...) + A runs from offset to offset + 2 A, then holds
        try:
            a, off = (float(getattr(reference, k)) for k in ("amplitude", "offset"))
        except (TypeError, ValueError, OverflowError):  # refused later, by the core's checks
            return 0.0
        end = abs(off + 2.0 * a) if math.isfinite(a + off) else 0.0
        return max(num("offset"), end, num("hold"))
    return max(num("value"), num("initial"), num("y"))


def warn_angle_reference(output: str, unit: str, reference: Any, *, stacklevel: int) -> None:
    """Warn when a reference on an output in radians goes beyond 2 pi: ``StepReference(30.0)``
    for a heading is almost always 30 degrees written where radians are read. Every
    :class:`System` checks each channel's reference (the single loop's in the constructor).

    Parameters
    ----------
    output : str
        The output's name, as the warning says it.
    unit : str
        Its unit (``rad`` warns).
    reference : Reference
        Its reference.
    stacklevel : int
        For :func:`warnings.warn`: the caller's frame.
    """
    import math
    import warnings

    from .errors import FrsmcWarning

    if unit.strip().lower() not in ("rad", "radian", "radians"):
        return
    peak = _reference_peak(reference)
    if peak > 2.0 * math.pi:
        warnings.warn(
            f"reference: {output} is in rad but the reference reaches {peak:g} "
            f"(more than 2 pi = 6.283 rad, {math.degrees(peak):.4g} degrees); if degrees were "
            f"meant, give {math.radians(peak):.6g} rad (math.radians)",
            FrsmcWarning,
            stacklevel=stacklevel + 1,
        )


#: The rows of the vocabulary that are plain settings of a scenario.
SETTINGS = settings_of(Scenario)
_FIELDS = frozenset(f.name for f in dataclasses.fields(Scenario) if f.init)


def _fold_old_keywords(kwargs: dict[str, Any], gain: Gain | None = None) -> dict[str, Any]:
    """``kwargs`` with the old gain and switching keywords folded into ``gain`` and
    ``switching`` (``gain`` is the one they change when ``kwargs`` gives none)."""
    fuzzy = {k: kwargs.pop(k) for k in FUZZY_KEYWORDS if k in kwargs}
    if "boundary_layer" in kwargs:
        if "switching" in kwargs:
            raise ConfigError(
                "boundary_layer: give either switching= or the old boundary_layer=, not both",
                field="boundary_layer",
            )
        kwargs["switching"] = as_switching(kwargs.pop("boundary_layer"))
    if fuzzy:
        base = kwargs["gain"] if "gain" in kwargs else gain
        kwargs["gain"] = with_fuzzy_keywords(as_gain(base), fuzzy)
    return kwargs


def _document_settings(cls: type) -> None:
    types = {
        "real": "float",
        "optional_real": "float, optional",
        "count": "int",
        "natural": "int",
        "flag": "bool",
        "optional_vector": "sequence of float, optional",
        "text": "str",
        "optional_text": "str, optional",
        "optional_names": "sequence of str, optional",
    }
    lines = "".join(
        f"    {row.python} : {types[row.kind]}\n        {row.doc}\n" for row in settings_of(cls)
    )
    cls.__doc__ = (cls.__doc__ or "").replace(_SETTINGS_MARK, lines)


def _accept_old_keywords(cls: type) -> None:
    generated = cls.__init__  # type: ignore[misc]

    @functools.wraps(generated)
    def __init__(self: Any, *args: Any, **kwargs: Any) -> None:  # noqa: N807
        generated(self, *args, **_fold_old_keywords(kwargs))

    sig = inspect.signature(generated)
    old = [inspect.Parameter(k, inspect.Parameter.KEYWORD_ONLY, default=None) for k in OLD_KEYWORDS]
    __init__.__signature__ = sig.replace(parameters=[*sig.parameters.values(), *old])  # type: ignore[attr-defined]
    cls.__init__ = __init__  # type: ignore[misc]


_document_settings(Scenario)
_accept_old_keywords(Scenario)


def apply_overrides(scenario: Scenario, overrides: Mapping[str, Any]) -> Scenario:
    """``scenario`` with keyword overrides; an unknown keyword is a :class:`ConfigError`.

    Parameters
    ----------
    scenario : Scenario
        The scenario.
    overrides : mapping
        Scenario fields (``dt=``, ``gain=`` ...) or the old keywords (``boundary_layer=``,
        ``k_max=``, ``tuner=``).

    Returns
    -------
    Scenario
    """
    if not isinstance(scenario, Scenario):
        raise ConfigError(
            f"scenario: expected a frsmc.Scenario, got {type(scenario).__name__}", field="scenario"
        )
    allowed = _FIELDS | set(OLD_KEYWORDS)
    unknown = sorted(set(overrides) - allowed)
    if unknown:
        raise ConfigError(
            f"{unknown[0]}: unknown override {unknown!r}; allowed: {sorted(allowed)}",
            field=unknown[0],
        )
    return scenario.replace(**overrides) if overrides else scenario


def _value(kind: str, value: Any, name: str, finite: bool = False) -> Any:
    if kind == "real":
        return _coerce.real(value, name, finite=finite)
    if kind == "optional_real":
        return None if value is None else _coerce.real(value, name, finite=finite)
    if kind in ("count", "natural"):
        n = _coerce.count(value, name, minimum=1 if kind == "count" else 0)
        if n >= 2**63:  # the core's counters are machine integers
            raise ConfigError(f"{name}: too large, must be below 2**63, got {show(n)}", field=name)
        return n
    if kind == "flag":
        return _coerce.flag(value, name)
    if kind == "optional_vector":
        return None if value is None else _coerce.array(value, name, ndim=1).tolist()
    if kind in ("text", "optional_text"):
        return value  # checked against its choices when the scenario was made
    if kind == "optional_names":  # the names are checked by the core, which knows them
        if value is None:
            return None
        if not isinstance(value, (list, tuple)) or not all(isinstance(v, str) for v in value):
            raise ConfigError(
                f"{name}: expected a sequence of names, got {show(value)}", field=name
            )
        return list(value)
    raise AssertionError(kind)  # pragma: no cover - settings_of lists every kind


def put_setting(
    config: dict[str, Any], row: Row, value: Any, name: str, *, finite: bool = False
) -> None:
    """Puts one setting's coerced value at its core path (the one writer of a schema row).

    Parameters
    ----------
    config : dict
        The loop's core configuration, filled in place.
    row : Row
        The setting's row of the vocabulary.
    value : object
        Its value.
    name : str
        How errors name it (``dt``, ``channels[0].sample_time``).
    finite : bool
        Refuse a non-finite number here, before the core sees it.
    """
    _put(config, row.core, _value(row.kind, value, name, finite))


def _put(config: dict[str, Any], path: str, value: Any) -> None:
    *tables, key = path.split(".")
    for t in tables:
        config = config.setdefault(t, {})
    config[key] = value


#: Deepest nesting of a user-defined signal's configuration (frsmc's own reach 3).
_MAX_DEPTH = 8


def _depth(v: Any, limit: int) -> int:
    if limit < 0:
        return 0
    if isinstance(v, Mapping):
        return 1 + max((_depth(x, limit - 1) for x in v.values()), default=0)
    if isinstance(v, (list, tuple)):
        # only the nested containers recurse (a table's 10^4 numbers are one level)
        nested = [x for x in v if not isinstance(x, (float, int))]
        return 1 + max((_depth(x, limit - 1) for x in nested), default=0)
    return 0


def signal_config(v: Any, path: str) -> dict[str, Any]:
    """The core configuration of a reference or disturbance term."""
    if isinstance(v, Part):
        return config_of(v, path)
    to_config = getattr(v, "to_config", None)
    if not callable(to_config):
        raise ConfigError(
            f"{path}: expected a frsmc reference or disturbance object (with to_config()), "
            f"got {show(v)}",
            field=path,
        )
    cfg = to_config()
    # A configuration nested without bound would exhaust the native reader's stack.
    if _depth(cfg, _MAX_DEPTH) > _MAX_DEPTH:
        raise ConfigError(
            f"{path}: its to_config() nests deeper than {_MAX_DEPTH} levels", field=path
        )
    if not isinstance(cfg, dict):
        raise ConfigError(f"{path}: to_config() must return a dict, got {show(cfg)}", field=path)
    return cfg


def _surface(design: Any) -> dict[str, Any]:
    try:
        g, lam = design.g, design.lam
    except AttributeError:
        raise ConfigError(
            f"design: expected a SurfaceDesign with g and lam, got {type(design).__name__}",
            field="design",
        ) from None
    kind = getattr(design, "kind", "integral")
    if not isinstance(kind, str):
        raise ConfigError(f"design.kind: expected a string, got {show(kind)}", field="design.kind")
    return {
        "g": _coerce.array(g, "design.g", ndim=1).tolist(),
        "lambda": _coerce.real(lam, "design.lam"),
        "kind": kind,
    }


def to_config(scenario: Scenario, *, trajectory: bool = True) -> dict[str, Any]:
    """The core's configuration of ``scenario`` (validated by the core when it runs).

    This is the one place where a scenario becomes the core's schema.

    Parameters
    ----------
    scenario : Scenario
        The scenario.
    trajectory : bool
        Record the time series (False keeps only the metrics).

    Returns
    -------
    dict
        Plain dicts, lists, floats and strings.
    """
    s = scenario
    config: dict[str, Any] = {
        "plant": s.plant.to_config(),
        "surface": _surface(s.design),
        "law": {
            "gain": config_of(s.gain, "gain"),
            "switching": config_of(s.switching, "switching"),
        },
        "reference": signal_config(s.reference, "reference"),
        "disturbances": [
            signal_config(d, f"disturbances[{i}]") for i, d in enumerate(s.disturbances)
        ],
        "record": {"trajectory": bool(trajectory)},
    }
    for row in SETTINGS:
        _put(config, row.core, _value(row.kind, getattr(s, row.python), row.python))
    from .estimators import loop_estimator_config  # instruments and estimator, if any

    config["law"].update(loop_estimator_config(s))
    return config


def in_scenario_terms(exc: ConfigError, vocabulary: Vocabulary = "python") -> ConfigError:
    """``exc`` (raised by the core) re-worded to name the field as the user wrote it:
    :func:`frsmc.schema.user_error`, the one mapping, under its older name.

    Parameters
    ----------
    exc : ConfigError
        The core's error, naming core paths (``law.gain.k_max``).
    vocabulary : {"python", "toml"}
        Whose words: a :class:`Scenario`'s (``gain.k_max``) or a scenario file's
        (``controller.gain.k_max``).

    Returns
    -------
    ConfigError
        Of the same class, with ``field`` and the message in the user's words.
    """
    return user_error(exc, vocabulary)  # type: ignore[no-any-return]
