"""The one vocabulary (frsmc.schema): every setting of a scenario is declared once and reaches
the core configuration, the TOML schema, the documentation and the error names from there; its
default agrees with the core's own; core paths are put in the user's words by table lookup."""

from __future__ import annotations

import copy
from pathlib import Path

import frsmc
import frsmc.paper
import numpy as np
import pytest
from frsmc import schema
from frsmc.scenario import SETTINGS, to_config
from frsmc.scenario_file import SCHEMA

ROOT = Path(__file__).resolve().parents[1]
DOC = (ROOT / "docs" / "scenario-files.md").read_text(encoding="utf-8")


def _get(config, path):
    for key in path.split("."):
        config = config[key]
    return config


def _drop(config, path):
    *tables, key = path.split(".")
    for t in tables:
        config = config[t]
    del config[key]


@pytest.mark.parametrize("row", SETTINGS, ids=[r.python for r in SETTINGS])
def test_each_setting_reaches_every_vocabulary(row):
    s = frsmc.paper.paper_steering()
    assert _get(to_config(s), row.core) == row.default or row.python == "t_final"
    table, key = row.toml.split(".", 1)
    assert key in SCHEMA[table], row
    assert f"{row.python} :" in frsmc.Scenario.__doc__
    assert f"`{key}`" in DOC, f"{row.toml} is not documented in docs/scenario-files.md"
    assert schema.user_field(row.core, "python") == row.python
    assert schema.user_field(row.core, "toml") == row.toml


# Settings whose default the core also has (its serde defaults): without the key the core must
# do exactly what the Python default does. Each comes with another value that visibly changes
# this run, so that "the same" is not vacuous (k reaches its clamp of 50 here, and the turn
# settles at t = 32 s).
CORE_DEFAULTS = {
    "law.sample_time": 0.011,
    "law.sampled": True,
    "law.actuator.max_abs": 10.0,
    "law.actuator.max_rate": 1.0,
    "x0": [0.0, 0.05, 0.1],
    "record.every": 2,
    "metrics.settling_band": 0.03,
    "law.gain.k0": 1.0,
    "law.gain.k_min": 0.5,
    "law.gain.k_max": 49.0,
}


def _outputs(config):
    out = frsmc._frsmc.simulate(config)
    return out["metrics"], [out[name].tolist() for name in ("t", "x", "u", "k", "sigma")]


@pytest.mark.parametrize("path", list(CORE_DEFAULTS))
def test_python_defaults_equal_the_cores(path):
    s = frsmc.paper.paper_steering(
        t_final=40.0, tuner=frsmc.FuzzyTuner(dk_scale=300.0), x0=(0.0, 0.05, 0.1)
    )
    config = to_config(s)
    if path == "x0":
        config["x0"] = None  # the scenario's start is the core default's zeros, written out
    without = copy.deepcopy(config)
    _drop(without, path)
    other = copy.deepcopy(config)
    *tables, key = path.split(".")
    target = other
    for t in tables:
        target = target[t]
    target[key] = CORE_DEFAULTS[path]
    if path == "law.gain.k_min":
        other["law"]["gain"]["k0"] = 0.5
    assert _outputs(config) == _outputs(without)
    assert _outputs(config) != _outputs(other)


def test_the_default_divergence_bound_is_the_cores():
    A = frsmc.paper.steering_matrix(2.0)
    s = frsmc.paper.paper_steering(
        t_final=20.0,
        gain=0.0,
        plant=frsmc.Plant(A + 5 * np.eye(3), [0.12, -0.15, 0], [0, 0, 1.0], A_nominal=A),
    )
    config = to_config(s)
    without = copy.deepcopy(config)
    _drop(without, "solver.divergence_bound")
    errors = []
    for c in (config, without):
        with pytest.raises(frsmc.DivergenceError) as info:
            frsmc._frsmc.simulate(c)
        errors.append((info.value.t, str(info.value)))
    assert errors[0] == errors[1]


def test_the_default_record_limit_is_the_cores():
    config = to_config(frsmc.paper.paper_steering(t_final=1e5))  # 1e8 samples: 8.8 GB
    without = copy.deepcopy(config)
    _drop(without, "record.max_bytes")
    messages = []
    for c in (config, without):
        with pytest.raises(frsmc.ConfigError) as info:
            frsmc._frsmc.validate(c)
        messages.append(str(info.value))
    assert messages[0] == messages[1] and str(frsmc.Scenario.max_record_bytes) in messages[0]


@pytest.mark.parametrize(
    ("core", "python", "toml"),
    [
        ("plant.a[1][2]", "Plant.A[1][2]", "plant.A[1][2]"),
        ("plant.a_nominal[0][1]", "Plant.A_nominal[0][1]", "plant.A_nominal[0][1]"),
        ("law.gain.tuner.rules[1][1]", "gain.tuner.rules[1][1]", "tuner.rules[1][1]"),
        ("law.gain.k_max", "gain.k_max", "controller.gain.k_max"),
        ("law.switching.boundary_layer", "switching.phi", "controller.boundary_layer"),
        ("surface.lambda", "design.lam", "design.lambda"),
        ("solver.dt", "dt", "simulation.dt"),
        ("config.solver.dt", "dt", "simulation.dt"),
        ("record.every", "record_every", "simulation.record_every"),
        ("record", "record_every", "simulation.record_every"),
        ("disturbances[0].amplitude", "disturbances[0].amplitude", "disturbances[0].amplitude"),
        ("something.else", "something.else", "something.else"),
    ],
)
def test_user_field(core, python, toml):
    assert schema.user_field(core, "python") == python
    assert schema.user_field(core, "toml") == toml


def test_user_message_translates_paths_not_words():
    text = (
        "the run would record 10 samples, more than record.max_bytes = 5; raise record.every "
        "(the surface and the control law's plant stay), see law.gain.k_min = 1 and "
        "config.solver.dt = 0.001"
    )
    assert schema.user_message(text, "python") == (
        "the run would record 10 samples, more than max_record_bytes = 5; raise record_every "
        "(the surface and the control law's plant stay), see gain.k_min = 1 and dt = 0.001"
    )
    assert schema.user_message(text, "toml").endswith(
        "see controller.gain.k_min = 1 and simulation.dt = 0.001"
    )


def test_no_regex_maps_are_left():
    import frsmc.scenario as scenario_mod
    import frsmc.scenario_file as file_mod

    for mod in (scenario_mod, file_mod, schema):
        assert not hasattr(mod, "_CORE_TO_SCENARIO") and not hasattr(mod, "_CORE_TO_FILE")
        assert "import re\n" not in Path(mod.__file__).read_text(encoding="utf-8")


def test_the_one_signal_list_is_the_cores_output():
    from frsmc.result import SIGNALS

    out = frsmc._frsmc.simulate(to_config(frsmc.paper.paper_steering(t_final=0.1)))
    assert set(out) - {"t", "x", "steps", "metrics"} == set(SIGNALS)
    names = getattr(frsmc._frsmc, "signal_names", None)
    if names is not None:  # once the binding exports the list, it is the same one
        assert {n for n in names() if n not in ("t", "x")} == set(SIGNALS)


@pytest.mark.parametrize(
    ("python", "toml"),
    [
        ("record_every", "simulation.record_every"),
        ("Plant.A[0][1]", "plant.A[0][1]"),
        ("gain.k_max", "controller.gain.k_max"),
        ("gain.tuner.rules[2]", "tuner.rules[2]"),
        ("design.lam", "design.lambda"),
        ("unknown", "unknown"),
    ],
)
def test_rename_from_python_to_toml(python, toml):
    assert schema.rename(python, "python", "toml") == toml
