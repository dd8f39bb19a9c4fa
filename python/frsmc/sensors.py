"""Sensors as instruments: what a vehicle measures, each instrument at its own rate, with white
noise, a constant bias and (a DVL) dropouts (docs/estimation.md).

An instrument reads states of the plant by name: a :class:`Compass` (an AHRS: heading ``psi``,
pitch ``theta``, roll ``phi``), a :class:`Gyro` (``p``, ``q``, ``r``), a :class:`DepthSensor`
(``z``), a :class:`Dvl` (``u``, ``v``, ``w``), an :class:`RpmSensor` (``n``), or a generic
:class:`Sensor` on any named state (the paper's LTI plants). A :class:`SensorSuite` groups them;
a channel reads the instruments on its measured states, and its estimator
(:mod:`frsmc.estimators`) turns their samples into the states its law reads.

A sample due at ``j / rate`` is read at the first controller sample at or after it, with one
normal variate (and a uniform one for a dropout) drawn from the channel's own stream of the
run's seed: a run's noise is the same bits at any worker count. Values (negative noise, a rate
of zero, a dropout outside [0, 1)) are checked by the core when the channel is built, and the
error names the field as written here (``sensors.gyro.noise_std``).

>>> import frsmc
>>> suite = frsmc.SensorSuite(gyro=frsmc.Gyro(noise_std=0.002, rate=50.0))
>>> [r.state for r in suite.readings()]
['p', 'q', 'r']
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

from . import _coerce, _toml
from ._format import show
from .errors import ConfigError, FrsmcWarning

__all__ = [
    "Reading",
    "Compass",
    "Gyro",
    "DepthSensor",
    "Dvl",
    "RpmSensor",
    "Sensor",
    "SensorSuite",
    "check_channel_sensors",
    "suite_tables",
    "suite_from_table",
]


@dataclass(frozen=True)
class Reading:
    """One instrument's reading of one state: what the core's instrument config holds.

    Parameters
    ----------
    state : str
        The state read.
    where : str
        The instrument's field (``sensors.compass``).
    noise_key, bias_key : str
        The keys of this reading's noise and bias in it (``heading_std``, ``heading_bias``).
    noise_std, bias : float
        Its white noise's standard deviation and its constant bias (the state's units).
    rate : float
        Its sample rate (Hz).
    dropout : float, default 0.0
        Probability that a sample is lost.
    """

    state: str
    where: str
    noise_key: str
    noise_std: float
    bias_key: str
    bias: float
    rate: float
    dropout: float = 0.0

    def to_config(self, index: int) -> dict[str, Any]:
        """The core's instrument entry, reading measured state ``index`` of the channel."""
        return {
            "name": self.where,
            "noise_key": self.noise_key,
            "bias_key": self.bias_key,
            "state": index,
            "noise_std": self.noise_std,
            "bias": self.bias,
            "rate": self.rate,
            "dropout": self.dropout,
        }


def _num(value: Any, name: str) -> float:
    return _coerce.real(value, name)


@dataclass(frozen=True)
class Compass:
    """A compass and attitude reference (AHRS): heading ``psi``, pitch ``theta``, roll ``phi``.

    Parameters
    ----------
    heading_std, pitch_std, roll_std : float, default 0.0
        Standard deviation of each reading's white noise (rad); a reading of 0 noise is still
        sampled at ``rate``.
    heading_bias, pitch_bias, roll_bias : float, default 0.0
        Constant bias of each reading (rad).
    rate : float, default 20.0
        Sample rate (Hz).
    """

    heading_std: float = 0.0
    pitch_std: float = 0.0
    roll_std: float = 0.0
    heading_bias: float = 0.0
    pitch_bias: float = 0.0
    roll_bias: float = 0.0
    rate: float = 20.0

    def readings(self, where: str = "sensors.compass") -> list[Reading]:
        """The readings, one per state."""
        rate = _num(self.rate, f"{where}.rate")
        return [
            Reading(
                state,
                where,
                f"{axis}_std",
                _num(getattr(self, f"{axis}_std"), f"{where}.{axis}_std"),
                f"{axis}_bias",
                _num(getattr(self, f"{axis}_bias"), f"{where}.{axis}_bias"),
                rate,
            )
            for state, axis in (("psi", "heading"), ("theta", "pitch"), ("phi", "roll"))
        ]


def _three(value: Any, name: str) -> tuple[float, float, float]:
    if isinstance(value, Sequence) and not isinstance(value, str):
        if len(value) != 3:
            raise ConfigError(f"{name}: expected 3 values, got {len(value)}", field=name)
        return (
            _num(value[0], f"{name}[0]"),
            _num(value[1], f"{name}[1]"),
            _num(value[2], f"{name}[2]"),
        )
    v = _num(value, name)
    return (v, v, v)


def _triad_readings(obj: Any, states: tuple[str, str, str], where: str) -> list[Reading]:
    """The readings of three axes of one kind (a gyro's p, q, r; a DVL's u, v, w)."""
    std = _three(obj.noise_std, f"{where}.noise_std")
    bias = _three(obj.bias, f"{where}.bias")
    rate = _num(obj.rate, f"{where}.rate")
    dropout = _num(obj.dropout, f"{where}.dropout")
    scalar_std = not isinstance(obj.noise_std, Sequence)
    scalar_bias = not isinstance(obj.bias, Sequence)
    return [
        Reading(
            s,
            where,
            "noise_std" if scalar_std else f"noise_std[{i}]",
            std[i],
            "bias" if scalar_bias else f"bias[{i}]",
            bias[i],
            rate,
            dropout,
        )
        for i, s in enumerate(states)
    ]


@dataclass(frozen=True)
class Gyro:
    """A rate gyro: body rates ``p``, ``q``, ``r``.

    Parameters
    ----------
    noise_std : float or 3 floats, default 0.0
        White noise (rad/s), one for all axes or one per axis.
    bias : float or 3 floats, default 0.0
        Constant bias (rad/s).
    rate : float, default 50.0
        Sample rate (Hz).
    dropout : float, default 0.0
        Refused unless 0 (a gyro does not drop out; the field exists so that the error says so).
    """

    noise_std: float | Sequence[float] = 0.0
    bias: float | Sequence[float] = 0.0
    rate: float = 50.0
    dropout: float = 0.0

    def readings(self, where: str = "sensors.gyro") -> list[Reading]:
        """The readings, one per axis."""
        if self.dropout != 0.0:
            raise ConfigError(
                f"{where}.dropout: a gyro does not drop out, got {self.dropout!r}",
                field=f"{where}.dropout",
            )
        return _triad_readings(self, ("p", "q", "r"), where)


@dataclass(frozen=True)
class Dvl:
    """A Doppler velocity log: body velocities over the ground ``u``, ``v``, ``w``.

    Parameters
    ----------
    noise_std : float or 3 floats, default 0.0
        White noise (m/s).
    bias : float or 3 floats, default 0.0
        Constant bias (m/s).
    rate : float, default 5.0
        Sample rate (Hz).
    dropout : float, default 0.0
        Probability that a sample is lost (no bottom lock), in [0, 1).
    """

    noise_std: float | Sequence[float] = 0.0
    bias: float | Sequence[float] = 0.0
    rate: float = 5.0
    dropout: float = 0.0

    def readings(self, where: str = "sensors.dvl") -> list[Reading]:
        """The readings, one per axis."""
        return _triad_readings(self, ("u", "v", "w"), where)


@dataclass(frozen=True)
class DepthSensor:
    """A pressure depth sensor: ``z`` (m, positive down).

    Parameters
    ----------
    noise_std : float, default 0.0
        White noise (m).
    bias : float, default 0.0
        Constant bias (m).
    rate : float, default 10.0
        Sample rate (Hz).
    """

    noise_std: float = 0.0
    bias: float = 0.0
    rate: float = 10.0

    def readings(self, where: str = "sensors.depth") -> list[Reading]:
        """The one reading."""
        return [
            Reading(
                "z",
                where,
                "noise_std",
                _num(self.noise_std, f"{where}.noise_std"),
                "bias",
                _num(self.bias, f"{where}.bias"),
                _num(self.rate, f"{where}.rate"),
            )
        ]


@dataclass(frozen=True)
class RpmSensor:
    """The propeller's shaft speed ``n`` (rpm).

    Parameters
    ----------
    noise_std : float, default 0.0
        White noise (rpm).
    rate : float, default 10.0
        Sample rate (Hz).
    """

    noise_std: float = 0.0
    rate: float = 10.0

    def readings(self, where: str = "sensors.rpm") -> list[Reading]:
        """The one reading."""
        return [
            Reading(
                "n",
                where,
                "noise_std",
                _num(self.noise_std, f"{where}.noise_std"),
                "bias",
                0.0,
                _num(self.rate, f"{where}.rate"),
            )
        ]


@dataclass(frozen=True)
class Sensor:
    """A generic instrument on one named state (the paper's LTI plants, or any other state).

    Parameters
    ----------
    state : str
        The state it reads, by the plant's name of it (``x1``, ``psi``...).
    noise_std : float
        White noise (the state's units).
    rate : float
        Sample rate (Hz).
    bias : float, default 0.0
        Constant bias.
    dropout : float, default 0.0
        Probability that a sample is lost, in [0, 1).
    """

    state: str
    noise_std: float
    rate: float
    bias: float = 0.0
    dropout: float = 0.0

    def readings(self, where: str = "sensors.sensor") -> list[Reading]:
        """The one reading."""
        if not isinstance(self.state, str):
            raise ConfigError(
                f"{where}.state: expected a state's name, got {self.state!r}",
                field=f"{where}.state",
            )
        return [
            Reading(
                self.state,
                where,
                "noise_std",
                _num(self.noise_std, f"{where}.noise_std"),
                "bias",
                _num(self.bias, f"{where}.bias"),
                _num(self.rate, f"{where}.rate"),
                _num(self.dropout, f"{where}.dropout"),
            )
        ]


_KINDS: dict[str, type] = {
    "compass": Compass,
    "gyro": Gyro,
    "depth": DepthSensor,
    "dvl": Dvl,
    "rpm": RpmSensor,
}


@dataclass(frozen=True)
class SensorSuite:
    """The instruments of a vehicle (or a plant). Two instruments on one state are both read
    (the filter fuses them).

    Parameters
    ----------
    compass : Compass, optional
    gyro : Gyro, optional
    depth : DepthSensor, optional
    dvl : Dvl, optional
    rpm : RpmSensor, optional
    others : sequence of Sensor, default ()
        Generic instruments (``sensors.others[i]`` in errors).
    """

    compass: Compass | None = None
    gyro: Gyro | None = None
    depth: DepthSensor | None = None
    dvl: Dvl | None = None
    rpm: RpmSensor | None = None
    others: Sequence[Sensor] = field(default_factory=tuple)

    def __post_init__(self) -> None:
        for name, kind in _KINDS.items():
            v = getattr(self, name)
            if v is not None and not isinstance(v, kind):
                raise ConfigError(
                    f"sensors.{name}: expected a frsmc.{kind.__name__}, got {type(v).__name__}",
                    field=f"sensors.{name}",
                )
        object.__setattr__(self, "others", tuple(self.others))
        for i, s in enumerate(self.others):
            if not isinstance(s, Sensor):
                raise ConfigError(
                    f"sensors.others[{i}]: expected a frsmc.Sensor, got {type(s).__name__}",
                    field=f"sensors.others[{i}]",
                )

    def instruments(self, where: str = "sensors") -> list[tuple[str, list[Reading]]]:
        """Each instrument's field and its readings."""
        out = [
            (f"{where}.{f.name}", getattr(self, f.name).readings(f"{where}.{f.name}"))
            for f in fields(self)
            if f.name in _KINDS and getattr(self, f.name) is not None
        ]
        out += [
            (f"{where}.others[{i}]", s.readings(f"{where}.others[{i}]"))
            for i, s in enumerate(self.others)
        ]
        return out

    def readings(self, where: str = "sensors") -> list[Reading]:
        """Every reading of every instrument."""
        return [r for _, rs in self.instruments(where) for r in rs]

    def for_states(self, states: Sequence[str], where: str = "sensors") -> list[dict[str, Any]]:
        """The core's instrument entries of a channel whose measured states are ``states``."""
        index = {s: i for i, s in enumerate(states)}
        return [r.to_config(index[r.state]) for r in self.readings(where) if r.state in index]

    def reading_names(self, states: Sequence[str]) -> tuple[str, ...]:
        """The names of a channel's readings, in the order of :meth:`for_states` (the rows of
        :attr:`frsmc.vehicles.ChannelResult.measurements`): the instrument and the state,
        ``compass.psi``, ``gyro.r``, ``others[0].x1``."""
        index = set(states)
        return tuple(
            f"{name.split('.', 1)[-1]}.{r.state}"
            for name, rs in self.instruments()
            for r in rs
            if r.state in index
        )

    def check_states(
        self, plant_states: Iterable[str], read: Iterable[str], where: str = "sensors"
    ) -> None:
        """Refuses a reading of a state the plant does not have (``ConfigError`` naming the
        instrument), and warns of an instrument none of whose readings a channel reads."""
        plant_states = set(plant_states)
        read = set(read)
        instruments = self.instruments(where)
        # Every refusal before any warning: a warning that is an error must not hide one.
        for name, rs in instruments:
            # The generic sensor names its state; the vehicle instruments read the states a
            # vehicle has (a plant without them just leaves them unread).
            for r in rs:
                if name.startswith(f"{where}.others") and r.state not in plant_states:
                    raise ConfigError(
                        f"{name}.state: the plant has no state {r.state!r} (its states: "
                        f"{', '.join(sorted(plant_states))})",
                        field=f"{name}.state",
                    )
            if not any(r.state in plant_states for r in rs):
                raise ConfigError(
                    f"{name}: the plant has none of the states it reads "
                    f"({', '.join(r.state for r in rs)})",
                    field=name,
                )
        for name, rs in instruments:
            if not any(r.state in read for r in rs):
                warnings.warn(
                    f"{name}: no channel reads any of its states "
                    f"({', '.join(r.state for r in rs)}); it is ignored",
                    FrsmcWarning,
                    stacklevel=3,
                )


def check_channel_sensors(
    entries: Sequence[tuple[str, Any, Sequence[str]]], plant_states: Iterable[str]
) -> None:
    """Checks the suites of a scenario's channels against its plant
    (:meth:`SensorSuite.check_states`): each suite once, with the states of every channel
    that reads it.

    Parameters
    ----------
    entries : sequence of (str, SensorSuite or None, sequence of str)
        Each channel's field (``channels[0]``), its suite and its measured states.
    plant_states : iterable of str
        The plant's state names.
    """
    plant_states = tuple(plant_states)
    seen: dict[int, tuple[str, SensorSuite, set[str]]] = {}
    for where, suite, states in entries:
        if suite is None:
            continue
        key = id(suite)
        if key not in seen:
            seen[key] = (f"{where}.sensors", suite, set())
        seen[key][2].update(states)
    for where, suite, read in seen.values():
        if isinstance(suite, SensorSuite):
            suite.check_states(plant_states, read, where)


def suite_tables(suite: SensorSuite, where: str = "sensors") -> list[tuple[str, dict[str, Any]]]:
    """A suite as the tables of a scenario file (docs/scenario-files.md, "Sensors and
    estimators"): ``[sensors]`` (its generic instruments, ``others``, an array of inline
    tables) and one ``[sensors.<kind>]`` per instrument, each with every parameter (those left
    None excepted), keyed as the constructor spells them.

    Parameters
    ----------
    suite : SensorSuite
        The instruments.
    where : str, default "sensors"
        The suite's field, for errors (``channels[0].sensors``).

    Returns
    -------
    list of (str, dict)
        Each table's name under the scenario's (``sensors``, ``sensors.compass``) and body.
    """
    if not isinstance(suite, SensorSuite):
        raise ConfigError(
            f"{where}: expected a frsmc.SensorSuite, got {type(suite).__name__}", field=where
        )
    top: dict[str, Any] = {}
    if suite.others:
        top["others"] = [
            _toml.fields_table(s, f"{where}.others[{i}]") for i, s in enumerate(suite.others)
        ]
    # [sensors] itself only when it holds something or the suite is empty (a sub-table
    # makes its parent table)
    out: list[tuple[str, dict[str, Any]]] = []
    for name in _KINDS:
        instrument = getattr(suite, name)
        if instrument is not None:
            out.append((f"sensors.{name}", _toml.fields_table(instrument, f"{where}.{name}")))
    return [("sensors", top), *out] if top or not out else out


def suite_from_table(value: Any, where: str = "sensors") -> SensorSuite:
    """The suite of a scenario file's ``[sensors]`` table (:func:`suite_tables`' inverse).
    Types and keys are checked here; the values' ranges where every suite's are (when the
    channel is built), with the errors naming the file's keys
    (``channels[0].sensors.gyro.noise_std``).

    Parameters
    ----------
    value : mapping
        The parsed table.
    where : str, default "sensors"
        Its path in the file.

    Returns
    -------
    SensorSuite
    """
    t = _toml.table(value, where)
    _toml.check_keys(t, where, frozenset(f.name for f in fields(SensorSuite)))
    kw: dict[str, Any] = {}
    for name, kind in _KINDS.items():
        if name in t:
            path = f"{where}.{name}"
            kw[name] = _toml.fields_from_table(kind, _toml.table(t[name], path), path)
    if "others" in t:
        others = t["others"]
        if not isinstance(others, list):
            raise ConfigError(
                f"{where}.others: expected an array of tables (one per instrument), got "
                f"{show(others)}",
                field=f"{where}.others",
            )
        kw["others"] = tuple(
            _toml.fields_from_table(
                Sensor, _toml.table(s, f"{where}.others[{i}]"), f"{where}.others[{i}]"
            )
            for i, s in enumerate(others)
        )
    return SensorSuite(**kw)
