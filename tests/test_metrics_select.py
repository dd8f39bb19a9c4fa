"""``metrics=``: a run accumulates only the metrics it is asked for (issue 22, item 5).

A selected metric has the bits of the full run's; an unselected one is absent from the
result (a ``KeyError`` naming the setting, not a NaN); an unknown name is a ``ConfigError``
naming ``metrics`` and the value, listing the valid names; scenario files carry it.
"""

from __future__ import annotations

import math

import frsmc
import frsmc.vehicles as fv
import pytest
from frsmc import ConfigError, _frsmc
from frsmc._frsmc import metric_names
from frsmc.paper import paper_steering
from frsmc.scenario_file import dumps_scenario, loads_scenario

ALL = tuple(metric_names())


def _bits(x: float) -> bytes:
    return math.copysign(1.0, x).hex().encode() + float(x).hex().encode()


def test_the_default_is_every_metric():
    s = paper_steering(t_final=5.0)
    assert s.metrics is None
    assert set(frsmc.simulate(s).metrics()) == set(ALL)


@pytest.mark.parametrize(
    "select",
    [
        ("iae",),
        ("settling_time", "overshoot"),
        ("chattering_index",),  # computed from the total variation, which is left out
        ("warning_flags", "max_abs_sigma_saturated"),
        ("settled_fin_rate", "final_value"),
        (),
    ],
)
def test_a_selection_gives_the_full_runs_bits_and_nothing_else(select):
    base = paper_steering(t_final=10.0, max_abs_u=0.3)
    full = frsmc.simulate(base).metrics()
    assert full["saturation_time"] > 0.0  # the saturated branch is exercised
    got = frsmc.simulate(base.replace(metrics=select)).metrics()
    assert tuple(got) == tuple(n for n in ALL if n in select)
    for name in select:
        assert _bits(got[name]) == _bits(full[name]), name
    missing = next(n for n in ALL if n not in select)
    with pytest.raises(KeyError, match=f"'{missing}': not accumulated.*metrics="):
        got[missing]
    assert got.get(missing) is None


def test_a_vehicle_scenarios_channels_accumulate_the_selection():
    s = fv.design_autopilot().replace(t_final=20.0)
    full = frsmc.simulate(s).metrics()
    got = frsmc.simulate(s.replace(metrics=["iae", "settling_time"])).metrics()
    assert set(got) == set(full)  # the channels, by name
    for ch, m in got.items():
        assert tuple(m) == ("iae", "settling_time")
        assert _bits(m["iae"]) == _bits(full[ch]["iae"])
        assert _bits(m["settling_time"]) == _bits(full[ch]["settling_time"])


def test_fly_accumulates_what_it_reports_with_the_full_runs_bits():
    v = fv.Remus100(current_speed=0.5, current_direction=math.radians(170.0))
    run = fv.fly(
        v, z_ref=30.0, psi_ref=math.radians(50.0), rpm=1525.0, t_final=20.0, stepping="reference"
    )
    assert set(run.config["metrics"]["select"]) == set(run.metrics["depth"])
    full = _frsmc.fly_baseline({k: v for k, v in run.config.items() if k != "metrics"})
    for ch, m in run.metrics.items():
        for name, value in m.items():
            assert _bits(value) == _bits(full["metrics"][ch][name]), (ch, name)


@pytest.mark.parametrize("bad", [["iae", "overshot"], ["ISE"]])
def test_an_unknown_metric_names_the_setting_the_value_and_the_metrics(bad):
    with pytest.raises(ConfigError) as err:
        frsmc.simulate(paper_steering(t_final=1.0, metrics=bad))
    msg = str(err.value)
    assert err.value.field.startswith("metrics"), err.value.field
    assert msg.startswith("metrics")
    assert repr(bad[-1]).strip("'") in msg and "settled_fin_rate" in msg and "iae_final" in msg


@pytest.mark.parametrize("bad", ["iae", [1.0], 3])
def test_a_selection_that_is_not_names_is_refused(bad):
    with pytest.raises(ConfigError, match="^metrics: expected a sequence of names"):
        frsmc.simulate(paper_steering(t_final=1.0, metrics=bad))


def test_scenario_files_carry_the_selection():
    s = paper_steering(t_final=2.0, metrics=("iae", "final_error"))
    text = dumps_scenario(s)
    assert 'metrics = ["iae", "final_error"]' in text
    back = loads_scenario(text)
    assert tuple(back.metrics) == ("iae", "final_error")
    assert tuple(frsmc.simulate(back).metrics()) == ("iae", "final_error")
    with pytest.raises(ConfigError, match=r"simulation\.metrics"):
        loads_scenario(text.replace('metrics = ["iae", "final_error"]', 'metrics = ["iea"]')).run()
