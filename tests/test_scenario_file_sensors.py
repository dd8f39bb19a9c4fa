"""Scenario files carry each channel's instruments and estimator (issue 20; docs/scenario-files.md,
"Sensors and estimators"): ``read(write(s))`` is ``s`` field by field and runs bit for bit
(states, commands, every channel signal, ``x_hat``, the readings, the metrics), the CLI runs and
exports such a file, and each bad input is a ConfigError naming the file's key and its value."""

from __future__ import annotations

import dataclasses
import math
import warnings
from pathlib import Path
from typing import Any

import frsmc
import frsmc.vehicles as fv
import numpy as np
import pytest
import tomllib
from frsmc import _toml, cli
from frsmc.errors import ConfigError, FrsmcWarning
from frsmc.estimators import Complementary, Kalman, Raw
from frsmc.paper import paper_steering
from frsmc.paper.digital_figures import paper_sensors
from frsmc.scenario_file import dumps_scenario, load_scenario, loads_scenario, scenario_from_dict
from frsmc.sensors import (
    Compass,
    DepthSensor,
    Dvl,
    Gyro,
    RpmSensor,
    Sensor,
    SensorSuite,
    suite_from_table,
    suite_tables,
)

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
KALMAN_EXAMPLE = EXAMPLES / "remus100_kalman.toml"


def quiet(fn: Any, *args: Any, **kw: Any) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        return fn(*args, **kw)


def same_value(a: Any, b: Any, where: str = "") -> None:
    """Two values equal as values: dataclasses field by field, arrays and sequences entry by
    entry (a tuple read from a file is the list or array it was written from)."""
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        assert type(a) is type(b), where
        for f in dataclasses.fields(a):
            same_value(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}")
    elif isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys(), where
        for k in a:
            same_value(a[k], b[k], f"{where}[{k!r}]")
    elif isinstance(a, (list, tuple, np.ndarray)) and not isinstance(a, str):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b), err_msg=where)
    else:
        assert a == b and type(a) in (type(b), int, float), f"{where}: {a!r} != {b!r}"


def same_run(a: Any, b: Any) -> None:
    """Two runs equal bit for bit: states, commands, each channel's signals, estimate,
    readings and metrics."""
    np.testing.assert_array_equal(a.t, b.t)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.u, b.u)
    names = [ch.name for ch in a.channels.values()]
    assert names == [ch.name for ch in b.channels.values()]
    for key, ca in a.channels.items():
        cb = b.channels[key]
        for sig in ("y", "y_ref", "u", "u_nominal", "u_switch", "sigma", "k", "u_command"):
            np.testing.assert_array_equal(getattr(ca, sig), getattr(cb, sig), err_msg=sig)
        assert ca.x_hat is not None and cb.x_hat is not None
        np.testing.assert_array_equal(ca.x_hat, cb.x_hat)
        np.testing.assert_array_equal(ca.measurements, cb.measurements)
        assert ca.measurement_names == cb.measurement_names
        assert ca.metrics == cb.metrics


def round_trip(s: Any) -> Any:
    text = dumps_scenario(s)
    back = quiet(loads_scenario, text)
    assert dumps_scenario(back) == text  # the writer is the reader's inverse
    return back


def same_estimation(a: Any, b: Any) -> None:
    """The parts' instruments, estimator and seed equal field by field, and the scenarios'
    core configurations (everything else)."""
    parts_a = getattr(a, "channels", [a])
    parts_b = getattr(b, "channels", [b])
    for i, (pa, pb) in enumerate(zip(parts_a, parts_b, strict=True)):
        same_value(pa.sensors, pb.sensors, f"[{i}].sensors")
        same_value(pa.estimator, pb.estimator, f"[{i}].estimator")
        if isinstance(pa, fv.BaselineChannel) and pa.plant is not None:
            for key in ("A", "A_nominal", "b", "c", "states", "input", "output"):
                same_value(getattr(pa.plant, key), getattr(pb.plant, key), f"[{i}].plant.{key}")
    assert a.seed == b.seed
    assert quiet(a.to_config) == quiet(b.to_config)


# ---------------------------------------------------------------- every parameter


def _off_default(cls: type, skip: tuple[str, ...] = (), **kw: Any) -> Any:
    """``cls(**kw)``, checked to hold no field at its default (but those in ``skip``): a new
    field of an instrument or an estimator fails this test until it is given a value here,
    and is then written."""
    obj = cls(**kw)
    for f in dataclasses.fields(obj):
        if f.name in skip:
            continue
        default = f.default if f.default is not dataclasses.MISSING else dataclasses.MISSING
        if f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        value = getattr(obj, f.name)
        at_default = value is default or (
            type(value) is type(default) and bool(np.all(np.asarray(value == default)))
        )
        assert not at_default, f"{cls.__name__}.{f.name} left at its default"
    return obj


def every_parameter_suite() -> SensorSuite:
    return _off_default(
        SensorSuite,
        compass=_off_default(
            Compass,
            heading_std=0.011,
            pitch_std=0.0021,
            roll_std=0.0023,
            heading_bias=0.003,
            pitch_bias=-0.001,
            roll_bias=0.0005,
            rate=25.0,
        ),
        # a gyro does not drop out: its dropout is refused unless 0
        gyro=_off_default(
            Gyro,
            ("dropout",),
            noise_std=(0.001, 0.002, 0.0015),
            bias=(1e-4, -2e-4, 3e-4),
            rate=40.0,
        ),
        depth=_off_default(DepthSensor, noise_std=0.04, bias=0.02, rate=8.0),
        dvl=_off_default(Dvl, noise_std=(0.012, 0.011, 0.013), bias=0.001, rate=4.0, dropout=0.1),
        rpm=_off_default(RpmSensor, noise_std=3.0, rate=12.5),
        others=[_off_default(Sensor, state="w", noise_std=0.02, rate=5.0, bias=0.01, dropout=0.05)],
    )


def test_every_parameter_of_every_instrument_is_written_and_read_back() -> None:
    suite = every_parameter_suite()
    tables = suite_tables(suite, "sensors")
    text = "\n".join("\n".join([f"[{name}]", *_toml.assignments(body)]) for name, body in tables)
    data = tomllib.loads(text)
    back = suite_from_table(data["sensors"], "sensors")
    same_value(suite, back, "sensors")
    kinds = {"compass": Compass, "gyro": Gyro, "depth": DepthSensor, "dvl": Dvl, "rpm": RpmSensor}
    for name, kind in kinds.items():
        for f in dataclasses.fields(kind):
            assert f.name in data["sensors"][name], f"{name}.{f.name} not written"
    for f in dataclasses.fields(Sensor):
        assert f.name in data["sensors"]["others"][0], f"others[0].{f.name} not written"


def test_every_parameter_of_each_estimator_round_trips_through_a_vehicle_file() -> None:
    block = fv.design_autopilot().channels[0].plant
    q = np.diag([1e-6, 2e-6, 3e-7])
    estimators = [
        _off_default(
            Kalman,
            process_noise=q,
            time_varying=True,
            min_decay=0.02,
            disturbance="v",
            disturbance_noise=2e-6,
        ),
        _off_default(Complementary, crossover={"psi": 0.2, "z": 0.15}, min_decay=0.03),
        Kalman(disturbance=[0.0, 1.0, 0.0]),  # a direction of the block
        Kalman(disturbance=("v", "z")),
        Raw(),
        "kalman",
        "complementary",
    ]
    assert block.A.shape == (3, 3)
    suite = every_parameter_suite()  # its rpm sensor and its sensor on w: unread, warned of
    for est in estimators:
        s = quiet(fv.design_autopilot, sensors=suite, estimator=est, seed=7)
        back = round_trip(s)
        same_estimation(s, back)
        assert back.channels[0].sensors is back.channels[1].sensors  # shared, as written
        same_run(quiet(frsmc.simulate, back, t_final=2.0), quiet(frsmc.simulate, s, t_final=2.0))


# ---------------------------------------------------------------- the loops and channels


@pytest.mark.parametrize(
    "estimator",
    [None, "raw", "kalman", Kalman(time_varying=True), Complementary(crossover=0.3)],
    ids=str,
)
def test_a_paper_loop_with_instruments_round_trips_bit_for_bit(estimator: Any) -> None:
    base = paper_steering(eta=2.0)
    suite = paper_sensors("steering", base.state_names)
    s = base.replace(sampled=True, sensors=suite, estimator=estimator, seed=5, t_final=8.0)
    assert "others = [" in dumps_scenario(s)
    back = round_trip(s)
    same_estimation(s, back)
    same_run(frsmc.simulate(back), frsmc.simulate(s))


def test_an_lti_channel_file_with_generic_instruments_round_trips() -> None:
    s = frsmc.scenario_file.load_scenario(EXAMPLES / "two_loops_lti.toml")
    names = s.vehicle.state_names
    suite = SensorSuite(others=[Sensor(n, 0.001 * (k + 1), 50.0) for k, n in enumerate(names)])
    channels = [
        dataclasses.replace(c, sampled=True, sensors=suite, estimator=est)
        for c, est in zip(s.channels, ("kalman", Complementary()), strict=True)
    ]
    s = dataclasses.replace(s, channels=channels, seed=11, t_final=5.0)
    back = round_trip(s)
    same_estimation(s, back)
    same_run(frsmc.simulate(back), frsmc.simulate(s))


def test_the_baseline_with_instruments_and_a_kalman_filter_round_trips() -> None:
    auv = fv.Remus100(current_speed=0.5, current_direction=math.radians(170.0))
    trim = auv.trim(rpm=1525.0)
    kw = {"depth": 30.0, "heading": math.radians(50.0), "t_final": 4.0, "rpm": 1525.0}
    s = fv.baseline_scenario(
        auv, trim, sensors=fv.REMUS100_SENSORS, estimator="kalman", seed=2, **kw
    )
    text = dumps_scenario(s)
    assert "[channels.plant]" not in text  # the default blocks: not written
    back = round_trip(s)
    same_estimation(s, back)
    same_run(frsmc.simulate(back), frsmc.simulate(s))
    # a block of its own choosing is written, and read back
    lin = fv.linearize(auv, trim)
    own = {"heading": quiet(lin.steering), "depth": quiet(lin.diving)}
    s2 = fv.baseline_scenario(auv, trim, sensors=fv.REMUS100_SENSORS, blocks=own, **kw)
    assert "[channels.plant]" in dumps_scenario(s2)
    back2 = round_trip(s2)
    same_estimation(s2, back2)


def test_the_kalman_example_is_design_autopilot_with_the_remus100_suite() -> None:
    from_file = quiet(load_scenario, KALMAN_EXAMPLE)
    built = quiet(fv.design_autopilot, sensors=fv.REMUS100_SENSORS, estimator="kalman", seed=1)
    same_estimation(built, from_file)
    for c in from_file.channels:
        same_value(c.sensors, fv.REMUS100_SENSORS, "sensors")
    same_run(
        quiet(frsmc.simulate, from_file, t_final=10.0), quiet(frsmc.simulate, built, t_final=10.0)
    )


def test_old_files_read_and_write_as_before() -> None:
    for name in ("paper_steering", "remus100_reference_manoeuvre", "remus100_baseline"):
        s = load_scenario(EXAMPLES / f"{name}.toml")
        parts = getattr(s, "channels", [s])
        assert all(p.sensors is None and p.estimator is None for p in parts)
        text = dumps_scenario(s)
        assert "sensors" not in text and "estimator" not in text


# ---------------------------------------------------------------- the command line


def _short_kalman(tmp_path: Path, t_final: float) -> Path:
    text = KALMAN_EXAMPLE.read_text().replace("t_final = 200.0", f"t_final = {t_final}")
    assert f"t_final = {t_final}" in text
    path = tmp_path / "kalman.toml"
    path.write_text(text)
    return path


def test_run_and_export_from_a_file_with_a_kalman_filter(tmp_path: Path, capsys: Any) -> None:
    import json

    from frsmc.vehicles.controller_file import read_controller

    path = _short_kalman(tmp_path, 4.0)
    out = tmp_path / "out"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        assert cli.main(["run", str(path), "--out", str(out), "--quiet"]) == 0
        expected = frsmc.simulate(load_scenario(path))
    metrics = json.loads((out / "metrics.json").read_text())
    for name, ch in expected.channels.items():
        for key, value in ch.metrics.items():
            assert metrics["channels"][name]["metrics"][key] == (
                value if np.isfinite(value) else None
            ), key
    with np.load(out / "timeseries.npz") as npz:
        np.testing.assert_array_equal(npz["x"], expected.x)
    # the copy of the file the run keeps is the scenario, instruments and filter with it
    same_estimation(quiet(load_scenario, out / "scenario.toml"), expected.scenario)
    ctl = tmp_path / "autopilot.frsmc"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FrsmcWarning)
        assert cli.main(["export", str(path), "-o", str(ctl)]) == 0
    assert "wrote" in capsys.readouterr().out
    info = read_controller(ctl)
    direct = tmp_path / "direct.frsmc"
    quiet(
        fv.design_autopilot(
            sensors=fv.REMUS100_SENSORS, estimator="kalman", seed=1
        ).export_controller,
        direct,
    )
    assert ctl.read_bytes() == direct.read_bytes()
    assert len(info["channels"]) == 2


# ---------------------------------------------------------------- bad input


def _vehicle_text() -> str:
    return KALMAN_EXAMPLE.read_text()


def _first_channel(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new, 1)


BAD_VEHICLE = [
    # (old, new, field, the value in the message)
    (
        "heading_std = 0.008726646259971648",
        "heading_std = -0.01",
        "channels[0].sensors.compass.heading_std",
        "-0.01",
    ),
    ("rate = 50.0", "rate = 0.0", "channels[0].sensors.gyro.rate", "0"),
    (
        "[channels.sensors.gyro]",
        "[channels.sensors.sonar]\nrange = 1.0\n\n[channels.sensors.gyro]",
        "channels[0].sensors.sonar",
        "sonar",
    ),
    (
        "noise_std = 0.01\n",
        "noise_std = 0.01\nnoise = 0.02\n",
        "channels[0].sensors.dvl.noise",
        "noise",
    ),
    ('kind = "kalman"', 'kind = "ekf"', "channels[0].estimator.kind", "ekf"),
    (
        "time_varying = false",
        "time_varying = false\nprocess_noise = [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
        "channels[0].estimator.process_noise",
        "",
    ),
    ("time_varying = false", "time_varying = 1", "channels[0].estimator.time_varying", "1"),
    (
        "rate = 5.0\ndropout = 0.0",
        "rate = 5.0\ndropout = 1.5",
        "channels[0].sensors.dvl.dropout",
        "1.5",
    ),
    (
        "rate = 50.0\ndropout = 0.0",
        "rate = 50.0\ndropout = 0.1",
        "channels[0].sensors.gyro.dropout",
        "0.1",
    ),
]


@pytest.mark.parametrize(("old", "new", "field", "value"), BAD_VEHICLE, ids=lambda x: str(x)[:30])
def test_bad_instruments_in_a_vehicle_file_name_the_key_and_value(
    old: str, new: str, field: str, value: str
) -> None:
    text = _first_channel(_vehicle_text(), old, new)
    with pytest.raises(ConfigError) as e:
        quiet(loads_scenario, text, source="bad.toml")
    assert e.value.field == field, str(e.value)
    assert str(e.value).startswith(field), str(e.value)
    assert value in str(e.value) and "bad.toml" in str(e.value)


def test_a_channel_without_a_dvl_cannot_estimate_v_and_the_file_says_so() -> None:
    text = _vehicle_text()
    start = text.index("[channels.sensors.dvl]")
    end = text.index("[channels.estimator]", start)
    text = text[:start] + text[end:]  # the heading channel's suite loses its DVL
    with pytest.raises(ConfigError) as e:
        quiet(loads_scenario, text)
    assert e.value.field == "channels[0].estimator", str(e.value)
    assert "a DVL" in str(e.value)


def _loop_text(**kw: Any) -> str:
    base = paper_steering(eta=2.0)
    s = base.replace(sampled=True, sensors=paper_sensors("steering", base.state_names), **kw)
    return dumps_scenario(s)


def test_bad_instruments_in_a_loop_file_name_the_key_and_value() -> None:
    text = _loop_text(estimator="kalman")
    bad_state = text.replace('state = "psi"', 'state = "heave"', 1)
    with pytest.raises(ConfigError) as e:
        loads_scenario(bad_state)
    assert e.value.field == "sensors.others[2].state" and "heave" in str(e.value)
    misspelt = text.replace("noise_std = ", "noise_sd = ", 1)
    with pytest.raises(ConfigError) as e:
        loads_scenario(misspelt)
    assert e.value.field == "sensors.others[0].noise_sd", str(e.value)
    data = tomllib.loads(text)
    for key, value, field in (
        ("estimator", "kalmann", "estimator"),
        ("estimator", {"kind": "kalman", "process_noise": 1e-6}, "estimator.process_noise"),
        ("sensors", 3, "sensors"),
        ("sensors", {"others": {"state": "psi"}}, "sensors.others"),
    ):
        with pytest.raises(ConfigError) as e:
            scenario_from_dict({**data, key: value})
        assert e.value.field == field, str(e.value)


def test_an_unobservable_loop_in_a_file_names_the_estimator() -> None:
    # one instrument, on v: psi is not observable from it
    only_v = SensorSuite(others=[Sensor("v", 0.01, 5.0)])
    base = paper_steering(eta=2.0)
    text = dumps_scenario(base.replace(sampled=True, sensors=only_v, estimator="kalman"))
    with pytest.raises(ConfigError) as e:
        loads_scenario(text)
    assert e.value.field == "estimator", str(e.value)


def test_an_instrument_with_no_file_form_is_refused_by_name() -> None:
    s = paper_steering(eta=2.0).replace(
        sampled=True,
        sensors=SensorSuite(others=[Sensor("psi", 0.01, None)]),  # type: ignore[arg-type]
    )
    with pytest.raises(ConfigError) as e:
        dumps_scenario(s)
    assert e.value.field == "sensors.others[0].rate"


# ---------------------------------------------------------------- a speed-scheduled autopilot


def test_a_scheduled_kalman_autopilot_round_trips_bit_for_bit() -> None:
    s = quiet(
        fv.design_autopilot,
        schedule="speed",
        sensors=fv.REMUS100_SENSORS,
        estimator="kalman",
        seed=3,
    )
    assert "[channels.design.schedule]" in dumps_scenario(s)
    back = round_trip(s)
    same_estimation(s, back)
    for a, b in zip(s.channels, back.channels, strict=True):
        assert type(b.design).__name__ == "ScheduledSurface"
        assert b.design.speed == a.design.speed
        same_value(a.design.schedule.to_dict(), b.design.schedule.to_dict(), "schedule")
        np.testing.assert_array_equal(a.design.g, b.design.g)
        assert a.design.lam == b.design.lam
    same_run(quiet(frsmc.simulate, back, t_final=3.0), quiet(frsmc.simulate, s, t_final=3.0))


def test_a_bad_schedule_in_a_file_names_the_key() -> None:
    s = quiet(fv.design_autopilot, schedule="speed")
    data = tomllib.loads(dumps_scenario(s))
    sched = data["channels"][0]["design"]["schedule"]
    speeds = list(sched["speeds"])
    speeds[1] = speeds[0]
    for change, field in (
        ({"speeds": speeds}, "channels[0].design.schedule.speeds[1]"),
        ({"lam": sched["lam"][:-1]}, "channels[0].design.schedule.lam"),
        ({"g": "fast"}, "channels[0].design.schedule.g"),
        ({"speed": 99.0}, "channels[0].design.schedule"),
        ({"gains": 1.0}, "channels[0].design.schedule.gains"),
    ):
        bad = {**data, "channels": [dict(c) for c in data["channels"]]}
        design = dict(bad["channels"][0]["design"])
        design["schedule"] = {**sched, **change}
        bad["channels"][0]["design"] = design
        with pytest.raises(ConfigError) as e:
            quiet(scenario_from_dict, bad)
        assert e.value.field == field, str(e.value)


def test_a_scenario_read_from_a_file_with_instruments_pickles() -> None:
    import pickle

    s = quiet(load_scenario, KALMAN_EXAMPLE)
    back = pickle.loads(pickle.dumps(s))
    same_estimation(s, back)
    assert dumps_scenario(back) == dumps_scenario(s)
