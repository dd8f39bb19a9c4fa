"""Scenarios as TOML files: a documented schema (``docs/scenario-files.md``) read into a
:class:`frsmc.Scenario`.

Every table's keys are checked against the schema; an unknown key is a
:class:`frsmc.ConfigError` naming it with its table path (``"tuner.rulez"``,
``"disturbances[1].vectr"``). Values are checked for their type here and for their range by
the core (its field names are translated back to the file's, e.g. ``solver.dt`` becomes
``simulation.dt``), so a file that loads also runs.

Example
-------
>>> from frsmc.scenario_file import load_scenario
>>> scenario = load_scenario("examples/paper_steering.toml")  # doctest: +SKIP
>>> frsmc.simulate(scenario)  # doctest: +SKIP
"""

from __future__ import annotations

import math
import re
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import _frsmc
from ._pickle import reduce_frozen
from .design import classic_surface, place_surface, root_locus_design
from .errors import ConfigError, DesignError
from .plant import Plant
from .scenario import BoundGain, Scenario, to_config
from .signals import (
    ConstantDisturbance,
    ConstantProfile,
    ConstantReference,
    OceanCurrent,
    ProfileDisturbance,
    Pulse,
    RaisedSine,
    Sine,
    StepProfile,
    StepReference,
    SumOfSines,
    TableProfile,
    TableReference,
)
from .tuner import FuzzyTuner

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = [
    "load_scenario",
    "loads_scenario",
    "scenario_from_dict",
    "ExplicitSurface",
    "SCHEMA",
]

#: Allowed keys of every table, by table path (``[]`` marks an element of an array of tables,
#: ``<type>`` the keys that depend on the ``type`` key). docs/scenario-files.md documents them.
SCHEMA: dict[str, frozenset[str]] = {
    "": frozenset(
        {
            "name",
            "description",
            "plant",
            "design",
            "controller",
            "tuner",
            "reference",
            "disturbances",
            "actuator",
            "simulation",
            "sources",
        }
    ),
    "plant": frozenset(
        {
            "A",
            "b",
            "c",
            "A_nominal",
            "state_names",
            "state_units",
            "input_name",
            "input_unit",
            "output_name",
        }
    ),
    "design.root_locus": frozenset({"method", "zeta", "wn", "far_factor"}),
    "design.place": frozenset({"method", "poles"}),
    "design.classic": frozenset({"method", "poles"}),
    "design.explicit": frozenset({"method", "g", "lambda", "kind"}),
    "controller": frozenset({"gain", "boundary_layer", "switching", "sample_time", "sampled"}),
    "controller.gain.fuzzy": frozenset({"type", "k0", "k_min", "k_max"}),
    "controller.gain.fixed": frozenset({"type", "k"}),
    "controller.gain.bound": frozenset({"type", "alpha", "alpha_w", "alpha_0"}),
    "tuner": frozenset(
        {
            "defuzzifier",
            "g_sets",
            "dg_sets",
            "dk_sets",
            "g_universe",
            "dg_universe",
            "dk_universe",
            "rules",
            "sigma_scale",
            "dsigma_scale",
            "dk_scale",
        }
    ),
    "reference.raised_sine": frozenset(
        {"type", "amplitude", "duration", "switch_time", "hold", "offset"}
    ),
    "reference.step": frozenset({"type", "value", "time", "initial"}),
    "reference.constant": frozenset({"type", "value"}),
    "reference.table": frozenset({"type", "t", "y"}),
    "disturbances[].ocean_current": frozenset({"type", "vector", "amplitude", "phase", "state"}),
    "disturbances[].profile": frozenset({"type", "vector", "profile"}),
    "disturbances[].constant": frozenset({"type", "vector"}),
    "profile.constant": frozenset({"type", "value"}),
    "profile.step": frozenset({"type", "time", "value"}),
    "profile.pulse": frozenset({"type", "start", "end", "value"}),
    "profile.sine": frozenset({"type", "amplitude", "omega", "phase"}),
    "profile.sum_of_sines": frozenset({"type", "amplitudes", "omegas", "phases"}),
    "profile.table": frozenset({"type", "t", "y"}),
    "actuator": frozenset({"max_abs", "max_rate"}),
    "simulation": frozenset(
        {
            "dt",
            "t_final",
            "x0",
            "record_every",
            "max_record_bytes",
            "divergence_bound",
            "settling_band",
        }
    ),
}

_MISSING: Any = object()


# ---------------------------------------------------------------- the explicit surface


@dataclass(frozen=True, eq=False)
class ExplicitSurface:
    """A sliding surface given by its coefficients (``[design] method = "explicit"``).

    Parameters
    ----------
    g : ndarray (n,)
        Coefficients of eq. (5) (or eq. (4) for ``kind = "classic"``).
    lam : float
        ``lambda`` of eq. (5); 0 for the classic surface.
    kind : {"integral", "classic"}
        Which sliding function.
    A, b, c : ndarray
        The nominal plant, for :attr:`poles` and :meth:`table`.
    """

    g: np.ndarray
    lam: float
    kind: str
    A: np.ndarray
    b: np.ndarray
    c: np.ndarray

    method = "explicit"

    def __reduce__(self) -> tuple[Any, ...]:
        # rebuilt through the constructor: arrays read-only again (frsmc._pickle)
        return reduce_frozen(self)

    @property
    def a_eq(self) -> np.ndarray:
        """``A_eq`` of eq. (8) on the nominal plant (eq. 4's ``A_hat_eq`` for the classic)."""
        row = self.g @ self.A
        if self.kind == "integral":
            row = row + self.lam * self.c
        return self.A - np.outer(self.b, row) / float(self.g @ self.b)

    @property
    def poles(self) -> np.ndarray:
        """Sliding poles ``eig(A_eq)``, sorted by real part descending."""
        eig = np.linalg.eigvals(self.a_eq).astype(complex)
        return eig[np.lexsort((-eig.imag, -eig.real))]

    def table(self) -> str:
        """The surface and its sliding poles, as :meth:`SurfaceDesign.table` prints a design."""
        poles = ", ".join(_fmt_complex(p) for p in self.poles)
        g = ", ".join(f"{v:.6g}" for v in self.g)
        return "\n".join(
            [
                "step  quantity                 value",
                "-" * 60,
                f"   -  g (given)                [{g}]",
                f"   -  lambda (given)           {self.lam:.6g}",
                f"   -  g^T b                    {float(self.g @ self.b):.6g}",
                f"   -  sliding poles eig(A_eq)  [{poles}]",
            ]
        )


def _fmt_complex(p: complex) -> str:
    if p.imag == 0.0:
        return f"{p.real:.6g}"
    return f"{p.real:.6g}{'+' if p.imag > 0 else '-'}{abs(p.imag):.6g}j"


# ---------------------------------------------------------------- public loaders


def load_scenario(path: str | Path) -> Scenario:
    """Read a TOML scenario file.

    Parameters
    ----------
    path : str or Path
        The file (schema: ``docs/scenario-files.md``).

    Returns
    -------
    Scenario

    Raises
    ------
    ConfigError
        The file is missing, is not TOML, has an unknown key or a bad value (the message
        names the key with its table path, and the file).
    DesignError
        The ``[design]`` cannot be made (a ``ConfigError`` too).
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"scenario file: cannot read {str(p)!r} ({exc})", field="file") from None
    return loads_scenario(text, source=str(p))


def loads_scenario(text: str, *, source: str = "<string>") -> Scenario:
    """Parse a TOML scenario from a string; see :func:`load_scenario`.

    Parameters
    ----------
    text : str
        TOML text.
    source : str
        Where it came from, for error messages.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{source}: not valid TOML ({exc})", field="file") from None
    return scenario_from_dict(data, source=source)


def scenario_from_dict(data: Mapping[str, Any], *, source: str = "<dict>") -> Scenario:
    """Build a scenario from the parsed TOML tables (plain dicts and lists).

    Parameters
    ----------
    data : mapping
        As :func:`tomllib.loads` returns it.
    source : str
        Where it came from, for error messages.

    Returns
    -------
    Scenario
        Already validated by the core (``frsmc._frsmc.validate``).
    """
    try:
        scenario = _build(data)
        try:
            _frsmc.validate(to_config(scenario))
        except ConfigError as exc:
            field = _translate(exc.field or "")
            message = _translate_message(str(exc))
            raise type(exc)(message, field=field or None) from None
    except ConfigError as exc:
        raise type(exc)(f"{exc} (in {source})", field=exc.field) from None
    return scenario


# ---------------------------------------------------------------- building


def _build(data: Mapping[str, Any]) -> Scenario:
    root = _table(data, "", "")
    _check_keys(root, "", SCHEMA[""])
    for required in ("plant", "design", "reference"):
        if required not in root:
            raise ConfigError(f"{required}: the [{required}] table is required", field=required)

    plant_t = _table(root["plant"], "plant", "plant")
    _check_keys(plant_t, "plant", SCHEMA["plant"])
    plant = _plant(plant_t)
    labels = _labels(plant_t, plant.n)

    design = _design(_table(root["design"], "design", "design"), plant)

    fields: dict[str, Any] = {"plant": plant, "design": design, **labels}
    fields["reference"] = _reference(_table(root["reference"], "reference", "reference"))
    fields["disturbances"] = _disturbances(root.get("disturbances", []), labels)
    fields.update(_controller(root))
    if "actuator" in root:
        act = _table(root["actuator"], "actuator", "actuator")
        _check_keys(act, "actuator", SCHEMA["actuator"])
        for key, name in (("max_abs", "max_abs_u"), ("max_rate", "max_rate_u")):
            if key in act:
                fields[name] = _number(act[key], f"actuator.{key}")
    if "simulation" in root:
        fields.update(_simulation(_table(root["simulation"], "simulation", "simulation")))
    if "name" in root:
        fields["name"] = _string(root["name"], "name")
    if "description" in root:
        _string(root["description"], "description")
    if "sources" in root:
        src = _table(root["sources"], "sources", "sources")
        fields["sources"] = {str(k): _string(v, f"sources.{k}") for k, v in src.items()}
    return Scenario(**fields)


def _plant(t: Mapping[str, Any]) -> Plant:
    for key in ("A", "b", "c"):
        if key not in t:
            raise ConfigError(f"plant.{key}: required", field=f"plant.{key}")
    A = _matrix(t["A"], "plant.A")
    b = _vector(t["b"], "plant.b")
    c = _vector(t["c"], "plant.c")
    nominal = {"A_nominal": _matrix(t["A_nominal"], "plant.A_nominal")} if "A_nominal" in t else {}
    with _prefix("plant"):
        return Plant(A, b, c, **nominal)


def _labels(t: Mapping[str, Any], n: int) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key in ("state_names", "state_units"):
        if key in t:
            names = _string_list(t[key], f"plant.{key}")
            if len(names) != n:
                raise ConfigError(
                    f"plant.{key}: expected {n} names (one per state), got {len(names)}: {names!r}",
                    field=f"plant.{key}",
                )
            out[key] = tuple(names)
    for key in ("input_name", "input_unit", "output_name"):
        if key in t:
            out[key] = _string(t[key], f"plant.{key}")
    return out


_METHOD_BY_KEY = (
    ("zeta", "root_locus"),
    ("wn", "root_locus"),
    ("poles", "place"),
    ("g", "explicit"),
)


def _design(t: Mapping[str, Any], plant: Plant) -> Any:
    method: str | None
    if "method" in t:
        method = _choice(
            t["method"], "design.method", ("root_locus", "place", "classic", "explicit")
        )
    else:
        method = next((m for key, m in _METHOD_BY_KEY if key in t), None)
        if method is None:
            raise ConfigError(
                "design: give method = 'root_locus' (zeta, wn), 'place' (poles), 'classic' "
                "(poles) or 'explicit' (g, lambda); got none of zeta, wn, poles, g",
                field="design",
            )
    _check_keys(t, "design", SCHEMA[f"design.{method}"], note=f"method = {method!r}")
    A, b, c = plant.A_nominal, plant.b, plant.c
    with _prefix("design"):
        if method == "root_locus":
            kw = {key: _number(_need(t, key, "design"), f"design.{key}") for key in ("zeta", "wn")}
            if "far_factor" in t:
                kw["far_factor"] = _number(t["far_factor"], "design.far_factor")
            return root_locus_design(A, b, c, **kw)
        if method == "place":
            return place_surface(A, b, c, _poles(_need(t, "poles", "design"), "design.poles"))
        if method == "classic":
            return classic_surface(A, b, _poles(_need(t, "poles", "design"), "design.poles"))
        g = _vector(_need(t, "g", "design"), "design.g")
        lam = _number(_need(t, "lambda", "design"), "design.lambda")
        kind = _choice(t.get("kind", "integral"), "design.kind", ("integral", "classic"))
        if g.shape != (plant.n,):
            raise ConfigError(
                f"design.g: expected {plant.n} values (one per state), got {g.size}",
                field="design.g",
            )
        if kind == "classic" and lam != 0.0:
            raise ConfigError(
                f"design.lambda: must be 0 for kind = 'classic' (eq. 4), got {lam!r}",
                field="design.lambda",
            )
        if abs(float(g @ b)) <= 1e-12 * np.linalg.norm(g) * np.linalg.norm(b):
            raise DesignError(
                f"design.g: g^T b = {float(g @ b):.3g} is zero; eq. (6) needs (g^T b)^-1",
                field="design.g",
            )
        for arr in (g,):
            arr.setflags(write=False)
        return ExplicitSurface(g=g, lam=lam, kind=kind, A=A, b=b, c=c)


def _controller(root: Mapping[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    ctl = _table(root.get("controller", {}), "controller", "controller")
    _check_keys(ctl, "controller", SCHEMA["controller"])
    gain_t = _table(ctl.get("gain", {"type": "fuzzy"}), "controller.gain", "controller.gain")
    gtype = _choice(
        gain_t.get("type", "fuzzy"), "controller.gain.type", ("fuzzy", "fixed", "bound")
    )
    _check_keys(
        gain_t, "controller.gain", SCHEMA[f"controller.gain.{gtype}"], note=f"type = {gtype!r}"
    )
    if gtype == "fuzzy":
        out["gain"] = None
        for key in ("k0", "k_min", "k_max"):
            if key in gain_t:
                out[key] = _number(gain_t[key], f"controller.gain.{key}")
        tuner_t = _table(root.get("tuner", {}), "tuner", "tuner")
        _check_keys(tuner_t, "tuner", SCHEMA["tuner"])
        out["tuner"] = _tuner(tuner_t)
    else:
        if "tuner" in root:
            raise ConfigError(
                f"tuner: only used with controller.gain.type = 'fuzzy', got type = {gtype!r}",
                field="tuner",
            )
        out["tuner"] = None
        if gtype == "fixed":
            out["gain"] = _number(_need(gain_t, "k", "controller.gain"), "controller.gain.k")
        else:
            out["gain"] = BoundGain(
                alpha=tuple(
                    _vector(_need(gain_t, "alpha", "controller.gain"), "controller.gain.alpha")
                ),
                alpha_w=_number(gain_t.get("alpha_w", 0.0), "controller.gain.alpha_w"),
                alpha_0=_number(gain_t.get("alpha_0", 0.0), "controller.gain.alpha_0"),
            )
    switching = _choice(
        ctl.get("switching", "saturation"), "controller.switching", ("saturation", "sign")
    )
    if switching == "sign":
        if "boundary_layer" in ctl:
            raise ConfigError(
                "controller.boundary_layer: not used with switching = 'sign' (the ideal sgn of "
                f"eq. 18), got {ctl['boundary_layer']!r}",
                field="controller.boundary_layer",
            )
        out["boundary_layer"] = None
    elif "boundary_layer" in ctl:
        out["boundary_layer"] = _number(ctl["boundary_layer"], "controller.boundary_layer")
    if "sample_time" in ctl:
        out["sample_time"] = _number(ctl["sample_time"], "controller.sample_time")
    if "sampled" in ctl:
        out["sampled"] = _bool(ctl["sampled"], "controller.sampled")
    return out


def _tuner(t: Mapping[str, Any]) -> FuzzyTuner:
    kw: dict[str, Any] = {}
    for key, value in t.items():
        path = f"tuner.{key}"
        if key == "defuzzifier":
            kw[key] = _choice(value, path, ("center_average", "centroid"))
        elif key in ("g_sets", "dg_sets", "dk_sets"):
            kw[key] = _matrix(value, path)
        elif key in ("g_universe", "dg_universe", "dk_universe"):
            kw[key] = tuple(_vector(value, path))
        elif key == "rules":
            kw[key] = _int_matrix(value, path)
        else:
            kw[key] = _number(value, path)
    return FuzzyTuner(**kw)


def _reference(t: Mapping[str, Any]) -> Any:
    rtype = _choice(
        _need(t, "type", "reference"),
        "reference.type",
        ("raised_sine", "step", "constant", "table"),
    )
    _check_keys(t, "reference", SCHEMA[f"reference.{rtype}"], note=f"type = {rtype!r}")
    num = _number_getter(t, "reference")
    if rtype == "raised_sine":
        return RaisedSine(
            amplitude=num("amplitude"),
            duration=num("duration"),
            switch_time=num("switch_time", None),
            hold=num("hold", None),
            offset=num("offset", 0.0),
        )
    if rtype == "step":
        return StepReference(value=num("value"), time=num("time", 0.0), initial=num("initial", 0.0))
    if rtype == "constant":
        return ConstantReference(value=num("value"))
    return TableReference(
        t=_vector(_need(t, "t", "reference"), "reference.t").tolist(),
        y=_vector(_need(t, "y", "reference"), "reference.y").tolist(),
    )


def _disturbances(value: Any, labels: Mapping[str, Any]) -> tuple[Any, ...]:
    if not isinstance(value, list):
        raise ConfigError(
            f"disturbances: expected an array of tables ([[disturbances]]), got {value!r}",
            field="disturbances",
        )
    out: list[Any] = []
    for i, item in enumerate(value):
        path = f"disturbances[{i}]"
        t = _table(item, path, "disturbances")
        dtype = _choice(
            _need(t, "type", path), f"{path}.type", ("ocean_current", "profile", "constant")
        )
        _check_keys(t, path, SCHEMA[f"disturbances[].{dtype}"], note=f"type = {dtype!r}")
        vector = _vector(_need(t, "vector", path), f"{path}.vector").tolist()
        if dtype == "constant":
            out.append(ConstantDisturbance(vector))
        elif dtype == "profile":
            out.append(
                ProfileDisturbance(vector, _profile(_need(t, "profile", path), f"{path}.profile"))
            )
        else:
            num = _number_getter(t, path)
            out.append(
                OceanCurrent(
                    vector,
                    num("amplitude"),
                    num("phase", math.pi / 2),
                    _state_index(t.get("state", 2), f"{path}.state", labels),
                )
            )
    return tuple(out)


def _profile(value: Any, path: str) -> Any:
    t = _table(value, path, "profile")
    ptype = _choice(
        _need(t, "type", path),
        f"{path}.type",
        ("constant", "step", "pulse", "sine", "sum_of_sines", "table"),
    )
    _check_keys(t, path, SCHEMA[f"profile.{ptype}"], note=f"type = {ptype!r}")
    num = _number_getter(t, path)
    if ptype == "constant":
        return ConstantProfile(num("value"))
    if ptype == "step":
        return StepProfile(num("time"), num("value"))
    if ptype == "pulse":
        return Pulse(num("start"), num("end"), num("value", 1.0))
    if ptype == "sine":
        return Sine(num("amplitude"), num("omega"), num("phase", 0.0))
    if ptype == "sum_of_sines":
        phases = t.get("phases")
        return SumOfSines(
            _vector(_need(t, "amplitudes", path), f"{path}.amplitudes").tolist(),
            _vector(_need(t, "omegas", path), f"{path}.omegas").tolist(),
            None if phases is None else _vector(phases, f"{path}.phases").tolist(),
        )
    return TableProfile(
        _vector(_need(t, "t", path), f"{path}.t").tolist(),
        _vector(_need(t, "y", path), f"{path}.y").tolist(),
    )


def _simulation(t: Mapping[str, Any]) -> dict[str, Any]:
    _check_keys(t, "simulation", SCHEMA["simulation"])
    out: dict[str, Any] = {}
    for key in ("dt", "t_final", "divergence_bound", "settling_band"):
        if key in t:
            out[key] = _number(t[key], f"simulation.{key}")
    if "x0" in t:
        out["x0"] = tuple(_vector(t["x0"], "simulation.x0"))
    for key in ("record_every", "max_record_bytes"):
        if key in t:
            v = t[key]
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ConfigError(
                    f"simulation.{key}: expected a whole number >= 1, got {v!r}",
                    field=f"simulation.{key}",
                )
            out[key] = v
    return out


# ---------------------------------------------------------------- typed getters


def _table(value: Any, path: str, what: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        where = path or "the file"
        raise ConfigError(f"{where}: expected a table, got {value!r}", field=path or what)
    return value


def _check_keys(t: Mapping[str, Any], path: str, allowed: frozenset[str], note: str = "") -> None:
    unknown = sorted(set(t) - allowed)
    if unknown:
        names = [f"{path}.{k}" if path else k for k in unknown]
        extra = f" with {note}" if note else ""
        raise ConfigError(
            f"{names[0]}: unknown key{'s' if len(names) > 1 else ''} {', '.join(names)}"
            f"{extra}; allowed in [{path or 'top level'}]: {', '.join(sorted(allowed))}",
            field=names[0],
        )


def _need(t: Mapping[str, Any], key: str, path: str) -> Any:
    if key not in t:
        full = f"{path}.{key}" if path else key
        raise ConfigError(f"{full}: required", field=full)
    return t[key]


def _number(v: Any, path: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(f"{path}: expected a number, got {v!r}", field=path)
    return float(v)


def _number_getter(t: Mapping[str, Any], path: str) -> Any:
    def num(key: str, default: Any = _MISSING) -> Any:
        if key not in t:
            if default is _MISSING:
                raise ConfigError(f"{path}.{key}: required", field=f"{path}.{key}")
            return default
        return _number(t[key], f"{path}.{key}")

    return num


def _bool(v: Any, path: str) -> bool:
    if not isinstance(v, bool):
        raise ConfigError(f"{path}: expected true or false, got {v!r}", field=path)
    return v


def _string(v: Any, path: str) -> str:
    if not isinstance(v, str):
        raise ConfigError(f"{path}: expected a string, got {v!r}", field=path)
    return v


def _string_list(v: Any, path: str) -> list[str]:
    if not isinstance(v, list) or not all(isinstance(s, str) for s in v):
        raise ConfigError(f"{path}: expected an array of strings, got {v!r}", field=path)
    return list(v)


def _choice(v: Any, path: str, options: tuple[str, ...]) -> str:
    if v not in options or not isinstance(v, str):
        raise ConfigError(
            f"{path}: expected one of {', '.join(map(repr, options))}, got {v!r}", field=path
        )
    return v


def _vector(v: Any, path: str) -> np.ndarray:
    if not isinstance(v, list) or not v:
        raise ConfigError(f"{path}: expected a non-empty array of numbers, got {v!r}", field=path)
    for i, x in enumerate(v):
        if not math.isfinite(_number(x, f"{path}[{i}]")):
            raise ConfigError(
                f"{path}[{i}]: must be a finite number, got {x!r}", field=f"{path}[{i}]"
            )
    return np.array(v, dtype=float)


def _matrix(v: Any, path: str) -> np.ndarray:
    if not isinstance(v, list) or not v or not all(isinstance(row, list) for row in v):
        raise ConfigError(
            f"{path}: expected an array of rows (arrays of numbers), got {v!r}", field=path
        )
    rows = [_vector(row, f"{path}[{i}]") for i, row in enumerate(v)]
    width = rows[0].size
    for i, row in enumerate(rows):
        if row.size != width:
            raise ConfigError(
                f"{path}[{i}]: expected {width} values like row 0, got {row.size}",
                field=f"{path}[{i}]",
            )
    return np.array(rows)


def _int_matrix(v: Any, path: str) -> tuple[tuple[int, ...], ...]:
    if not isinstance(v, list) or not all(isinstance(row, list) for row in v):
        raise ConfigError(f"{path}: expected an array of rows of integers, got {v!r}", field=path)
    out = []
    for i, row in enumerate(v):
        for j, x in enumerate(row):
            if isinstance(x, bool) or not isinstance(x, int):
                raise ConfigError(
                    f"{path}[{i}][{j}]: expected an integer (a set index), got {x!r}",
                    field=f"{path}[{i}][{j}]",
                )
        out.append(tuple(row))
    return tuple(out)


def _poles(v: Any, path: str) -> np.ndarray:
    """Poles as numbers, ``[re, im]`` pairs or strings such as ``"-0.45+0.2179j"``."""
    if not isinstance(v, list) or not v:
        raise ConfigError(f"{path}: expected a non-empty array of poles, got {v!r}", field=path)
    out = []
    for i, p in enumerate(v):
        item = f"{path}[{i}]"
        if isinstance(p, str):
            try:
                out.append(complex(p.replace(" ", "")))
            except ValueError:
                raise ConfigError(
                    f"{item}: expected a complex number such as '-1+2j', got {p!r}", field=item
                ) from None
        elif isinstance(p, list):
            if len(p) != 2:
                raise ConfigError(f"{item}: expected [re, im], got {p!r}", field=item)
            out.append(complex(_number(p[0], f"{item}[0]"), _number(p[1], f"{item}[1]")))
        else:
            out.append(complex(_number(p, item)))
    return np.array(out, dtype=complex)


def _state_index(v: Any, path: str, labels: Mapping[str, Any]) -> int:
    names = labels.get("state_names") or ()
    if isinstance(v, str):
        if v not in names:
            raise ConfigError(
                f"{path}: {v!r} is not one of plant.state_names {list(names)!r}", field=path
            )
        return names.index(v)
    if isinstance(v, bool) or not isinstance(v, int):
        raise ConfigError(
            f"{path}: expected a state index (0-based) or a state name, got {v!r}", field=path
        )
    return v


class _prefix:
    """Prefix a section to the field of the ConfigErrors raised inside (``zeta`` ->
    ``design.zeta``)."""

    def __init__(self, section: str) -> None:
        self.section = section

    def __enter__(self) -> None:
        return None

    def __exit__(self, tp: Any, exc: Any, tb: Any) -> None:
        if isinstance(exc, ConfigError):
            field = exc.field or ""
            if field.startswith(self.section + ".") or field == self.section:
                return
            new = f"{self.section}.{field}" if field else self.section
            message = str(exc)
            if field and message.startswith(field):
                message = self.section + "." + message
            else:
                message = f"{self.section}: {message}"
            raise type(exc)(message, field=new) from None


# ---------------------------------------------------------------- core field names -> file


_CORE_TO_FILE = (
    (r"plant\.a_nominal\b", "plant.A_nominal"),
    (r"plant\.a\b", "plant.A"),
    (r"surface\.lambda\b", "design.lambda"),
    (r"surface\.", "design."),
    (r"law\.gain\.tuner\.", "tuner."),
    (r"law\.gain\.", "controller.gain."),
    (r"law\.switching\.boundary_layer\b", "controller.boundary_layer"),
    (r"law\.switching\b", "controller.switching"),
    (r"law\.actuator\.", "actuator."),
    (r"law\.", "controller."),
    (r"solver\.", "simulation."),
    (r"record\.every\b", "simulation.record_every"),
    (r"record\.max_bytes\b", "simulation.max_record_bytes"),
    (r"metrics\.settling_band\b", "simulation.settling_band"),
    (r"x0\b", "simulation.x0"),
)


def _translate(field: str) -> str:
    """A core field path (``solver.dt``) as the file's (``simulation.dt``)."""
    for pattern, repl in _CORE_TO_FILE:
        new, count = re.subn("^" + pattern, repl, field)
        if count:
            return new
    return field


def _translate_message(message: str) -> str:
    """Every core field path in ``message`` as the file's."""
    out = []
    # Translate each word that starts a path once (so "law.x" does not become
    # "controller.x" and then be translated again).
    for token in re.split(r"(\s+)", message):
        for pattern, repl in _CORE_TO_FILE:
            new, count = re.subn(r"^([(\[']?)" + pattern, r"\g<1>" + repl, token)
            if count:
                token = new
                break
        out.append(token)
    return "".join(out)
