"""The smaller defects of issue 14, each held by a test that fails where it is present."""

from __future__ import annotations

import sys
from pathlib import Path

import frsmc
import frsmc.paper
import pytest
from frsmc.errors import ConfigError, DivergenceError, FrsmcWarning
from frsmc.scenario_file import load_scenario

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_divergence_error_names_the_scenario_field() -> None:
    with pytest.raises(DivergenceError) as exc:
        frsmc.simulate(frsmc.paper.paper_steering(), divergence_bound=1e-3)
    msg = str(exc.value)
    assert "divergence_bound = 1e-3" in msg and "solver." not in msg
    assert exc.value.t > 0 and len(exc.value.state) == 3


def test_divergence_error_in_a_batch_names_the_scenario_field() -> None:
    runs = [frsmc.paper.paper_steering(t_final=2.0, divergence_bound=b) for b in (1e6, 1e-3)]
    out = frsmc.simulate_batch(runs)
    assert out.ok.tolist() == [True, False]
    err = out.errors[1]
    assert isinstance(err, DivergenceError)
    assert "divergence_bound = 1e-3" in str(err) and "solver." not in str(err)
    assert err.t > 0 and len(err.state) == 3


def test_to_pandas_without_pandas_names_the_extra(monkeypatch) -> None:
    run = frsmc.simulate(frsmc.paper.paper_steering(), t_final=1.0)
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ModuleNotFoundError, match=r"pip install 'frsmc\[pandas\]'"):
        run.to_pandas()


@pytest.mark.parametrize("key", ["A", "A_nominal"])
def test_ragged_matrix_in_a_file_is_named_not_a_missing_design(tmp_path, key) -> None:
    text = (EXAMPLES / "paper_steering.toml").read_text()
    row = "[[-0.54, 0.8, 0.0], [-0.1, -1.08, 0.0], [0.0, 1.0, 0.0]]"
    line = f"{key} = {row}"
    assert line in text
    path = tmp_path / "ragged.toml"
    path.write_text(
        text.replace(line, f"{key} = [[-0.54, 0.8], [-0.1, -1.08, 0.0], [0.0, 1.0, 0.0]]")
    )
    with pytest.raises(ConfigError, match=rf"^plant\.{key}\[1\]: ") as exc:
        load_scenario(path)
    assert "design" not in str(exc.value)


def test_a_heading_reference_in_degrees_warns() -> None:
    sc = frsmc.paper.paper_steering()
    with pytest.warns(FrsmcWarning, match=r"reference: psi is in rad .* 0\.523599 rad"):
        sc.replace(reference=frsmc.StepReference(30.0))
    with pytest.warns(FrsmcWarning, match="in rad"):
        sc.replace(reference=frsmc.TableReference([0.0, 10.0], [0.0, 90.0]))
    # within a turn: no warning (pytest turns warnings into errors here)
    sc.replace(reference=frsmc.StepReference(3.0))
    # a depth in metres may well exceed 2 pi
    frsmc.paper.paper_diving().replace(reference=frsmc.StepReference(30.0))


def test_wrong_length_state_names_are_refused() -> None:
    sc = frsmc.paper.paper_steering()
    with pytest.raises(ConfigError, match=r"^state_names: expected 3 names"):
        sc.replace(state_names=("v", "r"))


def test_a_raised_sine_reference_warns_on_its_travel() -> None:
    sc = frsmc.paper.paper_steering()
    with pytest.warns(FrsmcWarning, match="reaches 10"):
        sc.replace(reference=frsmc.RaisedSine(5.0, 10.0))  # 0 -> 2 A = 10 rad
    sc.replace(reference=frsmc.RaisedSine(3.0, 10.0))  # 0 -> 6 rad: within a turn
