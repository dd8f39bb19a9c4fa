"""Tests for frsmc.scenario_file: TOML scenarios (schema in docs/scenario-files.md)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import frsmc
import frsmc.paper
import numpy as np
import pytest
from frsmc.errors import ConfigError, DesignError
from frsmc.paper.scenarios import eq19_reference
from frsmc.scenario import to_config
from frsmc.scenario_file import SCHEMA, dumps_scenario, load_scenario, loads_scenario

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
STEERING = (EXAMPLES / "paper_steering.toml").read_text()
DIVING = (EXAMPLES / "paper_diving.toml").read_text()

# A small scenario that runs in milliseconds, for the many error cases.
SMALL = """
name = "small"
[plant]
A = [[-0.54, 0.8, 0.0], [-0.1, -1.08, 0.0], [0.0, 1.0, 0.0]]
b = [0.12, -0.15, 0.0]
c = [0.0, 0.0, 1.0]
state_names = ["v", "r", "psi"]
[design]
zeta = 0.95
wn = 7.0
[reference]
type = "step"
value = 0.1
[simulation]
dt = 0.001
t_final = 1.0
"""


def _short(text: str, t_final: float = 2.0) -> str:
    """A paper file with a shorter run."""
    return re.sub(r"t_final = [0-9.]+", f"t_final = {t_final}", text)


# ---------------------------------------------------------------- the paper files


def test_paper_steering_file_is_paper_steering() -> None:
    from_file = load_scenario(EXAMPLES / "paper_steering.toml")
    builtin = frsmc.paper.paper_steering()
    assert to_config(from_file) == to_config(builtin)
    a, b = frsmc.simulate(from_file), frsmc.simulate(builtin)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.u, b.u)
    np.testing.assert_array_equal(a.k, b.k)
    assert a.metrics() == b.metrics()
    assert from_file.state_names == ("v", "r", "psi")
    assert from_file.input_name == "delta_r"


def test_paper_diving_file_is_paper_diving() -> None:
    from_file = load_scenario(EXAMPLES / "paper_diving.toml")
    builtin = frsmc.paper.paper_diving()
    assert to_config(from_file) == to_config(builtin)
    a, b = frsmc.simulate(from_file), frsmc.simulate(builtin)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.u, b.u)


def test_design_of_the_paper_file_is_the_papers() -> None:
    d = load_scenario(EXAMPLES / "paper_steering.toml").design
    np.testing.assert_allclose(d.g, [0.0, -6.6667, -88.667], atol=1e-3)
    assert d.lam == pytest.approx(-326.667, abs=1e-3)


def test_own_vehicle_example_designs_and_runs() -> None:
    sc = load_scenario(EXAMPLES / "auv_yaw_with_rudder_servo.toml")
    assert sc.plant.n == 4
    d = sc.design
    assert d.method == "root_locus"
    assert d.steps.far_poles.size == 1  # relative degree 3: one far pole (Step 2)
    assert np.all(np.real(d.poles) < 0)
    assert not np.allclose(sc.plant.A, sc.plant.A_nominal)  # runs off its design speed
    r = frsmc.simulate(sc)
    m = r.metrics()
    assert abs(m["final_error"]) < 1e-3
    assert m["max_abs_error"] < 0.1  # rad, on a 0.785 rad turn
    assert m["max_abs_u"] <= 0.35 + 1e-12
    assert np.all(np.isfinite(r.x))


# ---------------------------------------------------------------- schema and docs


def test_every_schema_key_is_documented() -> None:
    doc = (ROOT / "docs" / "scenario-files.md").read_text()

    def documented(key: str) -> bool:  # a key in backticks, or a table's header
        return f"`{key}`" in doc or f"`[{key}]`" in doc or f".{key}]`" in doc or f"[[{key}]]" in doc

    missing = sorted({key for keys in SCHEMA.values() for key in keys if not documented(key)})
    assert not missing, f"keys not in docs/scenario-files.md: {missing}"
    for table in ("[plant]", "[design]", "[controller]", "[controller.gain]", "[tuner]"):
        assert table in doc
    for table in ("[reference]", "[[disturbances]]", "[actuator]", "[simulation]"):
        assert table in doc


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda t: t + "\n[tuner]\nrulez = 1\n", "tuner.rulez"),
        (lambda t: "extra = 1\n" + t, "extra"),
        (lambda t: t.replace("wn = 7.0", "wn = 7.0\nomega = 1.0"), "design.omega"),
        (lambda t: t.replace('type = "step"', 'type = "step"\nvalu = 3'), "reference.valu"),
        (lambda t: t.replace("t_final = 1.0", "t_final = 1.0\ndtt = 1"), "simulation.dtt"),
        (
            lambda t: t + "\n[controller.gain]\ntype = 'fixed'\nk = 1.0\nk0 = 0\n",
            "controller.gain.k0",
        ),
        (lambda t: t + "\n[actuator]\nmax_ab = 1\n", "actuator.max_ab"),
        (
            lambda t: (
                t + "\n[[disturbances]]\ntype = 'constant'\nvector = [0, 0, 0]\n"
                "[[disturbances]]\ntype = 'constant'\nvectr = [0, 0, 0]\n"
            ),
            "disturbances[1].vectr",
        ),
        (
            lambda t: (
                t + "\n[[disturbances]]\ntype = 'profile'\nvector = [1, 0, 0]\n"
                "profile = { type = 'pulse', start = 0.1, stop = 0.2 }\n"
            ),
            "disturbances[0].profile.stop",
        ),
        (lambda t: t.replace("[plant]", "[plant]\nB = [1, 2, 3]"), "plant.B"),
    ],
)
def test_unknown_keys_are_named_with_their_path(edit, field) -> None:
    with pytest.raises(ConfigError) as info:
        loads_scenario(edit(SMALL), source="small.toml")
    assert info.value.field == field
    assert str(info.value).startswith(field)
    assert "unknown key" in str(info.value)
    assert "small.toml" in str(info.value)


def test_keys_of_another_method_are_unknown() -> None:
    text = SMALL.replace("zeta = 0.95\nwn = 7.0", "method = 'place'\npoles = [-1, -2, -3]\nwn = 7")
    with pytest.raises(ConfigError) as info:
        loads_scenario(text)
    assert info.value.field == "design.wn"
    assert "method = 'place'" in str(info.value)


def test_max_record_bytes_reaches_the_core() -> None:
    # 1 s at 1 ms: 1001 samples of t, 3 states and 8 signals, 8 bytes each = 96096 bytes.
    assert loads_scenario(SMALL.replace("t_final = 1.0", "t_final = 1.0\nmax_record_bytes = 96096"))
    with pytest.raises(ConfigError) as info:
        loads_scenario(SMALL.replace("t_final = 1.0", "t_final = 1.0\nmax_record_bytes = 96095"))
    assert "96096 bytes" in str(info.value)
    assert "simulation.max_record_bytes = 96095" in str(info.value)


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ("dt = 0.001", 'dt = "fast"', "simulation.dt"),
        ("dt = 0.001", "dt = true", "simulation.dt"),
        ("dt = 0.001", "dt = -0.001", "simulation.dt"),
        ("t_final = 1.0", "t_final = 1.0\nx0 = [1.0, 2.0]", "simulation.x0"),
        ("t_final = 1.0", "t_final = 1.0\nrecord_every = 0", "simulation.record_every"),
        ("t_final = 1.0", "t_final = 1.0\nmax_record_bytes = 0", "simulation.max_record_bytes"),
        ("b = [0.12, -0.15, 0.0]", "b = [0.12, -0.15]", "plant.b"),
        ("b = [0.12, -0.15, 0.0]", "b = 0.12", "plant.b"),
        ("[0.0, 1.0, 0.0]]", "[0.0, 1.0]]", "plant.A[2]"),
        ("[0.0, 1.0, 0.0]]", "[0.0, 1.0, nan]]", "plant.A[2][2]"),
        ("zeta = 0.95", "zeta = 1.5", "design.zeta"),
        ("wn = 7.0", "wn = -7.0", "design.wn"),
        ('type = "step"', 'type = "ramp"', "reference.type"),
        ('state_names = ["v", "r", "psi"]', 'state_names = ["v", "r"]', "plant.state_names"),
        ('type = "step"\nvalue = 0.1', 'type = "step"', "reference.value"),
    ],
)
def test_bad_values_are_named(old, new, field) -> None:
    text = SMALL.replace(old, new)
    assert text != SMALL
    with pytest.raises(ConfigError) as info:
        loads_scenario(text)
    assert info.value.field == field, str(info.value)
    assert field in str(info.value)


@pytest.mark.parametrize(
    ("extra", "field"),
    [
        ("[controller]\nsample_time = 0.0105\n", "controller.sample_time"),
        ("[controller]\nboundary_layer = -1.0\n", "controller.boundary_layer"),
        ("[controller.gain]\nk_max = -5.0\n", "controller.gain.k_max"),
        ("[actuator]\nmax_abs = 0.0\n", "actuator.max_abs"),
        ("[tuner]\nsigma_scale = -1.0\n", "tuner.sigma_scale"),
        ("[tuner]\nrules = [[1, 2], [3]]\n", "tuner.rules"),
        ("[tuner]\ndefuzzifier = 'mean'\n", "tuner.defuzzifier"),
    ],
)
def test_range_errors_from_the_core_use_the_files_names(extra, field) -> None:
    with pytest.raises(ConfigError) as info:
        loads_scenario(SMALL + "\n" + extra)
    assert info.value.field == field, str(info.value)
    assert str(info.value).startswith(field)


def test_core_message_cross_references_are_translated() -> None:
    with pytest.raises(ConfigError) as info:
        loads_scenario(SMALL + "\n[controller]\nsample_time = 0.0105\n")
    msg = str(info.value)
    assert "simulation.dt" in msg and "solver." not in msg and "law." not in msg


def test_sign_switching_with_a_boundary_layer_is_refused() -> None:
    text = SMALL + "\n[controller]\nswitching = 'sign'\nboundary_layer = 0.1\n"
    with pytest.raises(ConfigError) as info:
        loads_scenario(text)
    assert info.value.field == "controller.boundary_layer"


def test_tuner_with_a_fixed_gain_is_refused() -> None:
    text = SMALL + "\n[controller.gain]\ntype = 'fixed'\nk = 1.0\n[tuner]\ndk_scale = 1.0\n"
    with pytest.raises(ConfigError) as info:
        loads_scenario(text)
    assert info.value.field == "tuner"


def test_missing_tables_and_files() -> None:
    with pytest.raises(ConfigError) as info:
        loads_scenario(SMALL.replace("[design]\nzeta = 0.95\nwn = 7.0\n", ""))
    assert info.value.field == "design"
    with pytest.raises(ConfigError) as info:
        loads_scenario(SMALL + "\nthis is not toml = = 1\n", source="broken.toml")
    assert info.value.field == "file" and "broken.toml" in str(info.value)
    with pytest.raises(ConfigError) as info:
        load_scenario(ROOT / "no-such-file.toml")
    assert info.value.field == "file"


def test_design_error_is_a_design_error() -> None:
    with pytest.raises(DesignError):
        loads_scenario(SMALL.replace("zeta = 0.95", "zeta = 1.5"))


# ---------------------------------------------------------------- what the fields do


def test_place_poles_in_three_spellings() -> None:
    text = SMALL.replace(
        "zeta = 0.95\nwn = 7.0",
        "method = 'place'\npoles = [-0.62, [-6.65, 2.1857], '-6.65-2.1857j']",
    )
    sc = loads_scenario(text)
    A, b, c = sc.plant.A_nominal, sc.plant.b, sc.plant.c
    ref = frsmc.place_surface(A, b, c, [-0.62, -6.65 + 2.1857j, -6.65 - 2.1857j])
    np.testing.assert_allclose(sc.design.g, ref.g)
    assert sc.design.lam == pytest.approx(ref.lam)
    assert sc.design.method == "place"


def test_classic_surface_from_a_file() -> None:
    text = SMALL.replace("zeta = 0.95\nwn = 7.0", "method = 'classic'\npoles = [-2, -3]")
    sc = loads_scenario(text)
    assert sc.design.kind == "classic"
    assert to_config(sc)["surface"]["kind"] == "classic"
    np.testing.assert_allclose(np.sort(sc.design.poles.real), [-3.0, -2.0, 0.0], atol=1e-9)


def test_explicit_surface_runs_like_the_designed_one() -> None:
    designed = loads_scenario(SMALL)
    g = ", ".join(repr(float(v)) for v in designed.design.g)
    text = SMALL.replace(
        "zeta = 0.95\nwn = 7.0", f"method = 'explicit'\ng = [{g}]\nlambda = {designed.design.lam!r}"
    )
    explicit = loads_scenario(text)
    assert explicit.design.method == "explicit"
    np.testing.assert_allclose(explicit.design.poles, designed.design.poles, atol=1e-8)
    a, b = frsmc.simulate(explicit), frsmc.simulate(designed)
    np.testing.assert_array_equal(a.x, b.x)
    assert "sliding poles" in explicit.design.table()


def test_explicit_surface_checks() -> None:
    base = "method = 'explicit'\ng = [0.0, -6.6, -88.7]\nlambda = -326.0"
    ok = loads_scenario(SMALL.replace("zeta = 0.95\nwn = 7.0", base))
    assert ok.design.lam == -326.0
    with pytest.raises(ConfigError) as info:
        loads_scenario(SMALL.replace("zeta = 0.95\nwn = 7.0", base + "\nkind = 'classic'"))
    assert info.value.field == "design.lambda"
    with pytest.raises(ConfigError) as info:
        loads_scenario(SMALL.replace("zeta = 0.95\nwn = 7.0", "g = [1.0, 0.8, 0.0]\nlambda = 1.0"))
    assert info.value.field == "design.g"  # g^T b = 0


def test_gain_types_and_switching() -> None:
    fixed = loads_scenario(
        SMALL + "\n[controller]\nswitching = 'sign'\n[controller.gain]\ntype = 'fixed'\nk = 0.3\n"
    )
    assert fixed.gain == frsmc.FixedGain(0.3) and fixed.switching == frsmc.Sign()
    assert fixed.boundary_layer is None and fixed.tuner is None
    cfg = to_config(fixed)["law"]
    assert cfg["gain"] == {"type": "fixed", "k": 0.3}
    assert cfg["switching"] == {"type": "sign"}
    bound = loads_scenario(
        SMALL + "\n[controller.gain]\ntype = 'bound'\nalpha = [0.1, 0.2, 0.0]\nalpha_0 = 0.05\n"
    )
    assert to_config(bound)["law"]["gain"] == {
        "type": "bound",
        "alpha": [0.1, 0.2, 0.0],
        "alpha_w": 0.0,
        "alpha_0": 0.05,
    }
    fuzzy = loads_scenario(
        SMALL + "\n[controller.gain]\nk0 = 1.0\nk_max = 7.0\n[tuner]\ndefuzzifier = 'centroid'\n"
    )
    g = to_config(fuzzy)["law"]["gain"]
    assert (g["type"], g["k0"], g["k_max"]) == ("fuzzy", 1.0, 7.0)
    assert g["tuner"]["defuzzifier"] == "centroid"


def test_literal_reference_and_disturbances() -> None:
    text = SMALL.replace(
        'type = "step"\nvalue = 0.1',
        'type = "raised_sine"\namplitude = 0.785\nduration = 35.0\nhold = 1.5707963267948966',
    )
    text += (
        "\n[[disturbances]]\ntype = 'ocean_current'\nvector = [0.54, 0.1, 0.0]\namplitude = 0.5\n"
        "state = 2\n"
        "[[disturbances]]\ntype = 'profile'\nvector = [0.0, 0.01, 0.0]\n"
        "[disturbances.profile]\ntype = 'sum_of_sines'\namplitudes = [1.0, 0.5]\n"
        "omegas = [0.3, 1.1]\n"
        "[[disturbances]]\ntype = 'constant'\nvector = [0.0, 0.001, 0.0]\n"
    )
    sc = loads_scenario(text)
    assert sc.reference.to_config() == eq19_reference(literal=True).to_config()
    cfg = to_config(sc)["disturbances"]
    assert [d["type"] for d in cfg] == ["state_sine", "profile", "constant"]
    assert cfg[0]["phase"] == pytest.approx(math.pi / 2)  # the default of eq. (1)
    assert cfg[0]["state"] == 2
    assert cfg[1]["profile"]["type"] == "sum_of_sines"
    by_name = loads_scenario(text.replace("state = 2", "state = 'psi'"))
    assert to_config(by_name)["disturbances"] == cfg
    r = frsmc.simulate(sc)
    assert np.all(np.isfinite(r.x))


def test_actuator_and_simulation_fields() -> None:
    sc = loads_scenario(
        SMALL
        + "\n[actuator]\nmax_abs = 0.2\nmax_rate = 0.5\n"
        + "[controller]\nsampled = true\nsample_time = 0.005\n"
    )
    assert (sc.max_abs_u, sc.max_rate_u, sc.sampled, sc.sample_time) == (0.2, 0.5, True, 0.005)
    r = frsmc.simulate(sc)
    assert np.max(np.abs(r.u)) <= 0.2 + 1e-12
    sc2 = loads_scenario(SMALL.replace("t_final = 1.0", "t_final = 1.0\nrecord_every = 10"))
    assert len(frsmc.simulate(sc2)) == 101


def test_short_paper_runs_match() -> None:
    a = frsmc.simulate(loads_scenario(_short(DIVING)))
    b = frsmc.simulate(frsmc.paper.paper_diving(t_final=2.0))
    np.testing.assert_array_equal(a.y, b.y)


# ---------------------------------------------------------------- writing


@pytest.mark.parametrize("name", ["paper_steering", "paper_diving", "auv_yaw_with_rudder_servo"])
def test_written_file_reads_back_to_the_same_configuration(name, tmp_path) -> None:
    sc = load_scenario(EXAMPLES / f"{name}.toml")
    text = dumps_scenario(sc)
    again = loads_scenario(text)
    assert to_config(again) == to_config(sc)
    assert again.state_names == sc.state_names and again.sources == sc.sources
    assert dumps_scenario(again) == text


def test_every_kind_of_part_is_written_and_read_back() -> None:
    base = frsmc.paper.paper_steering(t_final=1.0)
    variants = [
        base.replace(gain=frsmc.FixedGain(0.7), switching=frsmc.Sign(), sampled=True),
        base.replace(gain=frsmc.BoundGain([0.1, 0.2, 0.0], alpha_w=0.3), max_abs_u=0.4),
        base.replace(
            gain=frsmc.FuzzyGain(frsmc.FuzzyTuner(defuzzifier="centroid"), k0=1.0, k_max=9.0),
            x0=(0.0, 0.01, 0.0),
            record_every=7,
        ),
        base.replace(
            design=frsmc.place_surface(
                base.plant.A_nominal, base.plant.b, base.plant.c, [-1.0, -2.0 + 1.0j, -2.0 - 1.0j]
            ),
            reference=frsmc.TableReference([0.0, 1.0], [0.0, 0.2]),
            disturbances=(
                frsmc.ProfileDisturbance([0.0, 0.01, 0.0], frsmc.SumOfSines([1.0], [2.0])),
                frsmc.ConstantDisturbance([0.0, 0.0, 0.001]),
            ),
        ),
        base.replace(
            design=frsmc.explicit_surface(
                base.plant.A_nominal,
                base.plant.b,
                base.plant.c,
                g=base.design.g,
                lam=base.design.lam,
            )
        ),
    ]
    for sc in variants:
        assert to_config(loads_scenario(dumps_scenario(sc))) == to_config(sc), dumps_scenario(sc)
