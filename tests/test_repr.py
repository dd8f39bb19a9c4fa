"""Notebook views and the metrics' definitions: reprs of designs, scenarios and results."""

from __future__ import annotations

import html
import math

import frsmc
import frsmc.paper
from frsmc.metrics import METRICS, metric_units


def test_design_repr_and_html_show_the_steps_table() -> None:
    d = frsmc.paper.paper_steering().design
    text = repr(d)
    assert text.startswith("<SurfaceDesign method='root_locus'")
    assert d.table() in text
    page = d._repr_html_()
    assert page.count("<tr>") == 1 + len(d.steps) + 3  # header, Steps 1-6 rows, g, lambda, poles
    for st in d.steps:
        assert html.escape(st.note) in page


def test_scenario_repr_is_short_and_escaped_in_html() -> None:
    sc = frsmc.paper.paper_steering().replace(name="a <b> & c")
    text = repr(sc)
    assert text.splitlines()[0] == "<Scenario 'a <b> & c'>"
    assert "dt" in text and "divergence_bound" in text and "root_locus" in text
    assert len(text.splitlines()) < 40 and max(map(len, text.splitlines())) < 140
    page = sc._repr_html_()
    assert "a &lt;b&gt; &amp; c" in page and "<b>" not in page


def test_result_repr_is_the_metrics_table_with_units() -> None:
    run = frsmc.simulate(frsmc.paper.paper_steering(), t_final=2.0)
    text = repr(run)
    lines = text.splitlines()
    # the metrics, then the decoded warning_flags (a 2 s run has not settled: flag 4)
    checks = [line for line in lines[1:] if line.strip().startswith("run check:")]
    assert len(lines) == 1 + len(METRICS) + len(checks)
    assert run.metrics()["warning_flags"] == 4 and len(checks) == 1
    assert any(line.split()[0] == "iae" and line.endswith("rad*s") for line in lines[1:])
    page = run._repr_html_()
    for name in METRICS:
        assert f"<td style='text-align:left'>{name}</td>" in page
    table = run.metrics_table()
    assert [r[0] for r in table] == list(run.metrics())
    for name, value, _, _ in table:
        m = run.metrics()[name]
        assert value == m or (math.isnan(value) and math.isnan(m))


def test_every_metric_is_defined_with_a_unit() -> None:
    run = frsmc.simulate(frsmc.paper.paper_diving(), t_final=1.0)
    assert set(METRICS) == set(run.metrics())
    units = metric_units(run.scenario)
    assert units["iae"] == "m*s" and units["ise"] == "m^2*s"  # the depth loop's output is z
    assert units["max_abs_u"] == "rad" and units["control_energy"] == "rad^2*s"
    assert "not %" in METRICS["overshoot"].definition
    assert "travel" in METRICS["settling_time"].definition
