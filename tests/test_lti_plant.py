"""Issue 19, item 1: ``frsmc.LtiPlant``, the general (MIMO) LTI plant, flown by channels that
name its states and inputs as vehicle channels name a vehicle's.

The oracle is a NumPy RK4 of the same closed loop written here from the law's equations
(eqs. 5, 12, 13 with a fixed gain and a boundary layer): the plant state and each channel's
surface integral ``z`` advanced together, the reference read at RK4's stage times.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import frsmc
import numpy as np
import pytest
from frsmc.vehicles import VehicleChannel, VehicleScenario

A = np.array(
    [
        [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.1, 0.0],
        [-1.0, -2.0, -3.0, 0.2, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        [0.1, 0.0, 0.0, -2.0, -3.0, -4.0],
    ]
)
# the second input leaks into the first block's last state: the channels are coupled
B = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.1], [0.0, 0.0], [0.0, 0.0], [0.0, 2.0]])
STATES = ("a", "a_dot", "a_ddot", "b", "b_dot", "b_ddot")


def _plant(**kw):
    kw = {"state_names": STATES, "input_names": ("f", "g"), **kw}
    return frsmc.LtiPlant(A, B, **kw)


def _scenario(plant=None, t_final=6.0, **kw):
    p = plant or _plant(A_nominal=A * 0.9)
    b1 = p.subsystem(("a", "a_dot", "a_ddot"), "f", "a")
    b2 = p.subsystem(("b", "b_dot", "b_ddot"), "g", "b")
    ch = [
        VehicleChannel(
            b1,
            frsmc.root_locus_design(b1, zeta=0.8, wn=1.0),
            frsmc.RaisedSine(1.0, 4.0),
            gain=0.5,
            switching=frsmc.BoundaryLayer(0.05),
        ),
        VehicleChannel(
            b2,
            frsmc.root_locus_design(b2, zeta=0.8, wn=2.0),
            frsmc.RaisedSine(-0.5, 2.0),
            gain=0.3,
            switching=frsmc.BoundaryLayer(0.1),
            name="second",
        ),
    ]
    return VehicleScenario(p, channels=ch, t_final=t_final, dt=0.01, **kw)


def _raised_sine(amplitude, duration, t):
    t = min(t, duration)
    return amplitude * np.sin(np.pi * t / duration + 1.5 * np.pi) + amplitude


def _oracle(s):
    """NumPy RK4 of the closed loop of ``s``: returns the grid's y and u of each channel."""
    p = s.vehicle
    laws = []
    for c in s.channels:
        idx = [p.state_names.index(x) for x in c.plant.states]
        col = p.input_names.index(c.plant.input)
        g, lam = np.asarray(c.design.g), float(c.design.lam)
        ref = (c.reference.amplitude, c.reference.duration)
        nominal = (c.plant.A_nominal, c.plant.b, c.plant.c)
        laws.append((idx, col, g, lam, *nominal, c.gain.k, c.switching.phi, ref))
    x0 = np.zeros(p.n)

    def control(t, x, z):
        u = np.zeros(2)
        for j, (idx, col, g, lam, Ao, b, c, k, phi, ref) in enumerate(laws):
            xs = x[idx]
            yd = _raised_sine(*ref, t)
            y = c @ xs
            sigma = g @ (xs - x0[idx]) + lam * z[j]  # eq. (5)
            inv_gb = 1.0 / (g @ b)
            u_nom = -inv_gb * (g @ Ao @ xs + lam * (y - yd))  # eq. (12)
            u_sw = -inv_gb * k * np.clip(sigma / phi, -1.0, 1.0)  # eq. (13), sat
            u[col] = u_nom + u_sw
        return u

    def rhs(t, x, z):
        u = control(t, x, z)
        dz = np.array([laws[j][6] @ x[laws[j][0]] - _raised_sine(*laws[j][9], t) for j in range(2)])
        return A @ x + B @ u, dz, u

    h, steps = s.dt, int(round(s.t_final / s.dt))
    x, z = x0.copy(), np.zeros(2)
    ys, us = [], []
    for i in range(steps + 1):
        t = i * h
        dx1, dz1, u = rhs(t, x, z)
        ys.append([laws[j][6] @ x[laws[j][0]] for j in range(2)])
        us.append(u)
        if i == steps:
            break
        dx2, dz2, _ = rhs(t + h / 2, x + h / 2 * dx1, z + h / 2 * dz1)
        dx3, dz3, _ = rhs(t + h / 2, x + h / 2 * dx2, z + h / 2 * dz2)
        dx4, dz4, _ = rhs(t + h, x + h * dx3, z + h * dz3)
        x = x + h / 6 * (dx1 + 2 * dx2 + 2 * dx3 + dx4)
        z = z + h / 6 * (dz1 + 2 * dz2 + 2 * dz3 + dz4)
    return np.array(ys).T, np.array(us).T


def test_two_channels_on_a_two_input_plant_agree_with_a_numpy_rk4():
    s = _scenario(t_final=12.0)
    r = frsmc.simulate(s)
    y, u = _oracle(s)
    for j, name in enumerate(("a", "second")):
        ch = r.channel(name)
        assert ch is r.channel(j)
        assert np.max(np.abs(ch.y - y[j])) <= 1e-12 * max(1.0, np.max(np.abs(y[j])))
        assert np.max(np.abs(ch.u - u[j])) <= 1e-12 * max(1.0, np.max(np.abs(u[j])))
    # the loop works: each output reaches its reference's hold (2 A)
    assert abs(r.channel(0).y[-1] - 2.0) < 0.05
    assert abs(r.channel(1).y[-1] + 1.0) < 0.05
    # the plant's states by name, the inputs as the rows of u
    assert np.array_equal(r["a"], r.x[0]) and np.array_equal(r["g"], r.u[1])
    assert np.array_equal(r.u[0], r.channel(0).u)


def test_the_oracle_can_fail():
    # a test that cannot fail is a defect: another gain is another run
    s = _scenario()
    y, _ = _oracle(s)
    other = frsmc.simulate(s.replace(channels=(s.channels[0], dataclass_replace(s.channels[1]))))
    assert np.max(np.abs(other.channel(1).y - y[1])) > 1e-6


def dataclass_replace(ch):
    import dataclasses

    return dataclasses.replace(ch, gain=frsmc.FixedGain(0.9))


def test_an_output_of_C_is_a_channels_output():
    C = np.zeros((1, 6))
    C[0, 0] = 2.0  # y1 = 2 a
    p = _plant(C=C, output_names=("twice_a",))
    b1 = p.subsystem(("a", "a_dot", "a_ddot"), "f", "twice_a")
    assert np.array_equal(b1.c, [2.0, 0.0, 0.0])
    with pytest.raises(frsmc.ConfigError, match="reads states the channel does not measure"):
        p.subsystem(("a_dot", "a_ddot"), "f", "twice_a")


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"B": np.ones((5, 2))}, "B"),
        ({"C": np.ones((1, 5))}, "C"),
        ({"A_nominal": np.eye(5)}, "A_nominal"),
        ({"state_names": ("a",) * 6}, "state_names"),
        ({"input_names": ("f",)}, "input_names"),
        ({"input_names": ("a", "g")}, "input_names"),
    ],
)
def test_bad_plants_name_the_field(kwargs, field):
    args = {"A": A, "B": B, "state_names": STATES, "input_names": ("f", "g"), **kwargs}
    with pytest.raises(frsmc.ConfigError) as e:
        frsmc.LtiPlant(**args)
    assert e.value.field == field and str(e.value).startswith(field)


def test_a_channel_on_a_state_the_plant_does_not_have():
    s = _scenario()
    bad = dataclass_states(s.channels[0], ("a", "a_dot", "zz"))
    with pytest.raises(frsmc.ConfigError, match="unknown state 'zz'") as e:
        frsmc.simulate(s.replace(channels=(bad, s.channels[1])))
    assert e.value.field == "channels[0].states"
    with pytest.raises(frsmc.ConfigError) as e:
        _plant().subsystem(("a", "zz"), "f", "a")
    assert e.value.field == "states[1]"


def dataclass_states(ch, states):
    import dataclasses

    return dataclasses.replace(ch, states=states)


def test_two_channels_on_one_input():
    import dataclasses

    s = _scenario()
    same = dataclasses.replace(s.channels[0], name="again")
    with pytest.raises(frsmc.ConfigError) as e:
        frsmc.simulate(s.replace(channels=(s.channels[0], same)))
    assert e.value.field == "channels[1].input", e.value
    assert "'f' is already driven by channels[0]" in str(e.value)


def test_a_design_of_another_order():
    import dataclasses

    s = _scenario()
    from types import SimpleNamespace

    short = SimpleNamespace(g=[1.0, 2.0], lam=1.0)
    bad = dataclasses.replace(s.channels[0], design=short)
    with pytest.raises(frsmc.ConfigError) as e:
        frsmc.simulate(s.replace(channels=(bad, s.channels[1])))
    assert e.value.field == "channels[0].design"


def test_a_trim_and_vehicle_commands_are_refused():
    s = _scenario()
    with pytest.raises(frsmc.ConfigError) as e:
        VehicleScenario(s.vehicle, _plant().operating_point(), s.channels)
    assert e.value.field == "trim"
    with pytest.raises(frsmc.ConfigError) as e:
        frsmc.simulate(s, rpm=1000.0)
    assert e.value.field == "rpm"


def test_batch_and_pickle():
    import pickle

    s = _scenario(t_final=2.0)
    back = pickle.loads(pickle.dumps(s))
    r1, r2 = frsmc.simulate(s), frsmc.simulate(back)
    assert np.array_equal(r1.channel(1).y, r2.channel(1).y)
    batch = frsmc.simulate_batch([s, s.replace(t_final=1.0)])
    assert len(batch) == 2


# ---------------------------------------------------------------- the TOML file of it

ROOT = Path(__file__).resolve().parents[1]
FILE = (ROOT / "examples" / "two_loops_lti.toml").read_text()


def test_a_file_of_an_lti_plant_runs_and_round_trips():
    from frsmc.scenario_file import dumps_scenario, loads_scenario

    s = loads_scenario(FILE)
    assert isinstance(s.vehicle, frsmc.LtiPlant) and s.channel_names == ("p", "q")
    text = dumps_scenario(s)
    again = loads_scenario(text)
    assert again.to_config() == s.to_config()
    assert dumps_scenario(again) == text
    r = frsmc.simulate(s)
    assert abs(r.channel("p").y[-1] - 1.0) < 0.05 and abs(r.channel("q").y[-1] + 0.5) < 0.05


@pytest.mark.parametrize(
    "old, new, field",
    [
        ('states = ["q", "q_dot"]', 'states = ["q", "r"]', "channels[1].states[1]"),
        ('input = "g"', 'input = "f"', "channels[1].input"),
        ('input = "g"', 'input = "h"', "channels[1].input"),
        ("B = [[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.2, 1.0]]", "B = [[0.0, 1.0]]", "plant.B"),
        ('input_names = ["f", "g"]', 'input_names = ["f"]', "plant.input_names"),
    ],
)
def test_bad_files_name_the_key(old, new, field):
    from frsmc.scenario_file import loads_scenario

    assert old in FILE
    with pytest.raises(frsmc.ConfigError) as e:
        loads_scenario(FILE.replace(old, new, 1) if "states" not in old else _second(old, new))
    assert e.value.field == field, str(e.value)
    assert str(e.value).startswith(field)


def _second(old, new):
    first, rest = FILE.split("[[channels]]", 1)[0], FILE.split("[[channels]]", 1)[1]
    return first + "[[channels]]" + rest.replace(old, new)


def test_frsmc_run_writes_the_lti_runs_files(tmp_path):
    import json

    from frsmc import cli

    path = tmp_path / "two.toml"
    path.write_text(FILE)
    out = tmp_path / "out"
    assert cli.main(["run", str(path), "--out", str(out), "--quiet", "--dpi", "60"]) == 0
    written = sorted(p.name for p in out.iterdir())
    assert written == sorted(
        ["timeseries.csv", "timeseries.npz", "metrics.json", "design.txt"]
        + ["states.png", "channels.png", "scenario.toml"]
    )
    report = json.loads((out / "metrics.json").read_text())
    assert list(report["channels"]) == ["p", "q"]
    header = (out / "timeseries.csv").read_text().splitlines()[0]
    assert header.startswith("t [s],p,p_dot,q,q_dot,f,g,p.y,")


@pytest.mark.parametrize("path", sorted((ROOT / "examples").glob("*.toml")), ids=lambda p: p.stem)
def test_every_example_file_round_trips_bit_for_bit(path):
    from frsmc.guidance import is_mission_file
    from frsmc.scenario_file import dumps_scenario, loads_scenario, parse_toml

    text = path.read_text()
    if is_mission_file(parse_toml(text)):
        pytest.skip("a mission file is written by frsmc.guidance.dumps_mission")
    s = loads_scenario(text)
    written = dumps_scenario(s)
    again = loads_scenario(written)
    assert again.to_config() == s.to_config()
    assert dumps_scenario(again) == written


@pytest.mark.parametrize("name", ["paper_steering", "paper_diving"])
def test_the_single_loop_is_the_one_channel_case_bit_for_bit(name):
    # The paper's loop (a frsmc.Scenario, the core's single-loop form) and the same loop as
    # one channel on an LtiPlant (the general form): the same run, bit for bit.
    import frsmc.paper

    s = getattr(frsmc.paper, name)()
    plant = frsmc.LtiPlant(
        s.plant.A,
        s.plant.b,
        state_names=s.state_names,
        input_names=("u",),
        A_nominal=s.plant.A_nominal,
        disturbances=s.disturbances,
    )
    block = frsmc.Plant(s.plant.A, s.plant.b, s.plant.c, A_nominal=s.plant.A_nominal)
    output = s.state_names[int(np.flatnonzero(s.plant.c)[0])]
    channel = VehicleChannel(
        block,
        s.design,
        s.reference,
        gain=s.gain,
        switching=s.switching,
        sample_time=s.sample_time,
        states=s.state_names,
        input="u",
        output=output,
    )
    general = VehicleScenario(plant, channels=[channel], t_final=s.t_final, dt=s.dt)
    a, b = frsmc.simulate(s), frsmc.simulate(general)
    assert np.array_equal(a.y, b.channel(0).y) and np.array_equal(a.u, b.u[0])
    assert np.array_equal(a.x, b.x)
    # the disturbance acts: without it the run differs
    bare = general.replace(vehicle=dataclasses.replace(plant, disturbances=()))
    assert not np.array_equal(frsmc.simulate(bare).x, a.x)


def test_an_lti_files_disturbances_round_trip():
    from frsmc.scenario_file import dumps_scenario, loads_scenario

    text = (
        FILE
        + """
[[disturbances]]
type = "constant"
vector = [0.0, 0.3, 0.0, 0.0]
"""
    )
    s = loads_scenario(text)
    assert len(s.vehicle.disturbances) == 1
    written = dumps_scenario(s)
    assert "[[disturbances]]" in written
    assert loads_scenario(written).to_config() == s.to_config()
    with pytest.raises(frsmc.ConfigError) as e:
        loads_scenario(
            (ROOT / "examples" / "remus100_baseline.toml").read_text()
            + text[text.index("[[dist") :]
        )
    assert e.value.field == "disturbances"


def test_frsmc_sweep_takes_the_lti_file(tmp_path):
    from frsmc import cli

    out = tmp_path / "sweep"
    argv = ["sweep", str(ROOT / "examples" / "two_loops_lti.toml"), "-n", "2"]
    argv += ["--range", "plant.A[1][0]=-2.5:-1.5", "--out", str(out), "--quiet"]
    assert cli.main(argv) == 0
    lines = (out / "sweep.csv").read_text().splitlines()
    assert len(lines) == 3 and lines[0].startswith("run,plant.A[1][0],p.iae,")
