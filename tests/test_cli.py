"""Tests for the ``frsmc`` command line: reproduce, run, design (and the sweep registration).

Every command writes into ``tmp_path`` only."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import frsmc
import frsmc.paper
import matplotlib
import numpy as np
import pytest
from frsmc import cli
from frsmc.paper.reproduce import FIGURES
from frsmc.scenario_file import load_scenario

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _check_png(path: Path) -> None:
    import matplotlib.image as mpimg

    data = path.read_bytes()
    assert data[:8] == PNG_MAGIC, path
    assert len(data) > 10_000, f"{path} is only {len(data)} bytes"
    img = mpimg.imread(path)
    assert img.ndim == 3 and img.shape[2] in (3, 4)
    assert img.shape[0] > 200 and img.shape[1] > 300
    assert float(np.std(img[..., :3])) > 0.01  # not a blank canvas


def _short_scenario(tmp_path: Path, name: str = "paper_steering", t_final: float = 5.0) -> Path:
    text = (EXAMPLES / f"{name}.toml").read_text()
    import re

    text = re.sub(r"t_final = [0-9.]+", f"t_final = {t_final}", text)
    out = tmp_path / f"{name}_short.toml"
    out.write_text(text)
    return out


# ---------------------------------------------------------------- reproduce


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory) -> tuple[Path, int, str]:
    out = tmp_path_factory.mktemp("reproduce")
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        rc = cli.main(["reproduce", "--out", str(out), "--quiet", "--dpi", "80"])
    return out, rc, buf.getvalue()


def test_reproduce_exits_zero_and_summarises(reproduced) -> None:
    out, rc, stdout = reproduced
    assert rc == 0
    assert "15 claims passed, 0 failed" in stdout


def test_reproduce_writes_every_figure_as_a_real_png(reproduced) -> None:
    out, _, _ = reproduced
    for stem in FIGURES:
        _check_png(out / f"{stem}.png")
    assert {p.stem for p in out.glob("*.png")} == set(FIGURES)


def test_reproduce_report_json(reproduced) -> None:
    out, _, _ = reproduced
    report = json.loads((out / "report.json").read_text())
    claims = report["claims"]
    assert len(claims) == 15
    for c in claims:
        assert {"name", "paper", "measured", "passed"} <= set(c)
        assert c["passed"] is True, c
    for key in ("steering", "diving"):
        rows = report["design"][key]["rows"]
        assert rows and all(r["agrees"] for r in rows)
        assert {"quantity", "paper", "computed"} <= set(rows[0])
    comp = {(r["controller"], r["case"]): r for r in report["comparison"]["rows"]}
    frsmc_row = comp[("FRSMC", "with current")]
    sgn_row = comp[("fixed-gain sgn SMC", "with current")]
    classic_row = comp[("classic surface (eq. 4)", "with current")]
    assert frsmc_row["total_variation"] < sgn_row["total_variation"] / 100  # chattering
    assert frsmc_row["max_abs_error"] < classic_row["max_abs_error"] / 10  # tracking
    assert report["figures"] == list(FIGURES)


def test_reproduce_report_md(reproduced) -> None:
    out, _, _ = reproduced
    md = (out / "report.md").read_text()
    assert "15 claims passed, 0 failed" in md
    assert "| `diving.pitch_high_speed` |" in md
    assert "![fig06_steering_heading](fig06_steering_heading.png)" in md
    assert "-6.65+2.186j" in md  # poles written as complex numbers


def test_reproduce_pdf_subset_and_bad_figure(tmp_path, capsys) -> None:
    rc = cli.main(
        ["reproduce", "--out", str(tmp_path), "--format", "pdf", "--quiet"]
        + ["--figures", "root_locus_diving", "fig14_diving_disturbance"]
    )
    assert rc == 0
    pdfs = sorted(p.name for p in tmp_path.glob("*.pdf"))
    assert pdfs == ["fig14_diving_disturbance.pdf", "root_locus_diving.pdf"]
    assert all((tmp_path / p).read_bytes()[:5] == b"%PDF-" for p in pdfs)
    assert json.loads((tmp_path / "report.json").read_text())["figures"] == [
        "fig14_diving_disturbance",
        "root_locus_diving",
    ]
    capsys.readouterr()
    rc = cli.main(["reproduce", "--out", str(tmp_path), "--quiet", "--figures", "fig99"])
    assert rc == 2
    assert "fig99" in capsys.readouterr().err


# ---------------------------------------------------------------- run


def test_run_writes_series_metrics_and_plots(tmp_path, capsys) -> None:
    scenario_path = _short_scenario(tmp_path)
    out = tmp_path / "out"
    rc = cli.main(["run", str(scenario_path), "--out", str(out), "--quiet"])
    assert rc == 0
    assert "wrote 8 files" in capsys.readouterr().out
    names = {p.name for p in out.iterdir()}
    assert names == {
        "timeseries.csv",
        "timeseries.npz",
        "metrics.json",
        "design.txt",
        "response.png",
        "states.png",
        "control.png",
        "scenario.toml",
    }
    for plot_name in ("response.png", "states.png", "control.png"):
        _check_png(out / plot_name)

    expected = frsmc.simulate(load_scenario(scenario_path))
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    # the units from the scenario file, in brackets; sigma in [u]*s and k in [u] (g^T b = 1)
    assert header == [
        "t [s]",
        "v [m/s]",
        "r [rad/s]",
        "psi [rad]",
        "y [rad]",
        "y_ref [rad]",
        "u [rad]",
        "u_nominal [rad]",
        "u_switch [rad]",
        "sigma [rad*s]",
        "k [rad]",
        "u_command [rad]",
    ]
    data = np.loadtxt(out / "timeseries.csv", delimiter=",", skiprows=1)
    # decimated by default: every CSV_EVERY-th sample, and the last one
    rows = list(range(0, len(expected), cli.CSV_EVERY))
    if rows[-1] != len(expected) - 1:
        rows.append(len(expected) - 1)
    assert data.shape == (len(rows), 12)
    np.testing.assert_array_equal(data[:, 0], expected.t[rows])  # exact: 17 significant digits
    np.testing.assert_array_equal(data[:, 1:4].T, expected.x[:, rows])
    for j, name in enumerate(header[4:], start=4):
        np.testing.assert_array_equal(data[:, j], getattr(expected, name.split(" [")[0])[rows])

    with np.load(out / "timeseries.npz") as npz:
        np.testing.assert_array_equal(npz["x"], expected.x)
        np.testing.assert_array_equal(npz["u"], expected.u)
        assert list(npz["state_names"]) == ["v", "r", "psi"]

    metrics = json.loads((out / "metrics.json").read_text())
    for key, value in expected.metrics().items():  # inf (not settled) is written as null
        assert metrics["metrics"][key] == (value if np.isfinite(value) else None), key
    assert metrics["steps"] == expected.steps
    assert metrics["units"] == {
        **{k: "rad*s" for k in ("iae", "iae_final", "max_abs_sigma")},
        "ise": "rad^2*s",
        "control_energy": "rad^2*s",
        **{k: "rad" for k in ("max_abs_error", "overshoot", "final_error", "final_value")},
        **{k: "rad" for k in ("total_variation", "max_abs_u")},
        **{k: "rad" for k in ("max_abs_fin", "fin_total_variation")},
        **{k: "s" for k in ("settling_time", "saturation_time")},
        **{k: "rad/s" for k in ("chattering_index", "settled_fin_rate")},
        "max_abs_sigma_saturated": "rad*s",
        "warning_flags": "1",
    }
    assert set(metrics["definitions"]) == set(expected.metrics())
    assert "sigma =" in (out / "design.txt").read_text()
    # the copy of the scenario file loads to the same scenario
    assert load_scenario(out / "scenario.toml").t_final == expected.scenario.t_final


def test_run_default_out_dir_and_own_vehicle(tmp_path, monkeypatch, capsys) -> None:
    scenario_path = _short_scenario(tmp_path, "auv_yaw_with_rudder_servo", t_final=3.0)
    monkeypatch.chdir(tmp_path)
    assert cli.main(["run", str(scenario_path), "--quiet", "--format", "pdf"]) == 0
    out = tmp_path / "auv_yaw_with_rudder_servo_short-run"
    assert (out / "states.pdf").read_bytes()[:5] == b"%PDF-"
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert header[:5] == ["t [s]", "v [m/s]", "r [rad/s]", "psi [rad]", "delta [rad]"]


def test_run_progress_plain_lines_without_tqdm(tmp_path, monkeypatch, capsys) -> None:
    real = cli.importlib.util.find_spec
    monkeypatch.setattr(
        cli.importlib.util, "find_spec", lambda name, *a: None if name == "tqdm" else real(name, *a)
    )
    scenario_path = _short_scenario(tmp_path, t_final=1.0)
    assert cli.main(["run", str(scenario_path), "--out", str(tmp_path / "o")]) == 0
    err = capsys.readouterr().err
    assert "frsmc run: [1/2] simulating" in err and "frsmc run: [2/2] writing" in err
    assert (
        cli.main(["run", str(scenario_path), "--out", str(tmp_path / "o"), "--quiet", "--force"])
        == 0
    )
    assert capsys.readouterr().err == ""


def test_make_progress_yields_every_item(monkeypatch) -> None:
    items = [("a", None), ("b", None), ("c", None)]
    assert list(cli.make_progress(quiet=True)(items, total=3, desc="x")) == items
    assert list(cli.make_progress(quiet=False)(iter(items), desc="x")) == items


def test_run_bad_scenario_is_exit_2_naming_the_key(tmp_path, capsys) -> None:
    text = (EXAMPLES / "paper_steering.toml").read_text().replace("dk_scale", "dk_scael")
    bad = tmp_path / "bad.toml"
    bad.write_text(text)
    assert cli.main(["run", str(bad), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "tuner.dk_scael" in err and "bad.toml" in err
    assert not (tmp_path / "o").exists()
    assert cli.main(["design", str(tmp_path / "missing.toml")]) == 2


# ---------------------------------------------------------------- design


def test_design_prints_the_table_and_surface(capsys) -> None:
    assert cli.main(["design", str(EXAMPLES / "paper_steering.toml")]) == 0
    out = capsys.readouterr().out
    assert "p1 (angle condition)" in out and "13.3" in out
    assert "k_hat" in out and "-326.667" in out
    assert "sigma = [" in out and "-88.6667" in out
    assert "u_o = [-0.666667, 81.4667, 0]" in out
    assert "-6.65+2.18575j" in out


def test_design_of_an_explicit_surface(tmp_path, capsys) -> None:
    text = (EXAMPLES / "paper_steering.toml").read_text()
    text = text.replace(
        'method = "root_locus"\nzeta = 0.95\nwn = 7.0',
        'method = "explicit"\ng = [0.0, -6.66, -88.7]\nlambda = -326.0',
    )
    path = tmp_path / "explicit.toml"
    path.write_text(text)
    assert cli.main(["design", str(path)]) == 0
    out = capsys.readouterr().out
    assert "g (given)" in out and "sliding poles" in out


# ---------------------------------------------------------------- parser, sweep, subprocess


def test_parser_lists_the_commands(capsys) -> None:
    with pytest.raises(SystemExit) as info:
        cli.main(["--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    for command in ("reproduce", "run", "design"):
        assert command in out


def test_sweep_is_registered_through_its_module() -> None:
    import frsmc.sweep

    args = cli.build_parser("sweep").parse_args(["sweep", "-n", "3", "--out", "x"])
    assert args.func is frsmc.sweep.run
    listed = cli.build_parser("run").format_help()
    assert "sweep" in listed


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["MPLBACKEND"] = "Agg"
    return env


def test_python_dash_m_frsmc(tmp_path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "frsmc", "design", str(EXAMPLES / "paper_diving.toml")],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=_env(),
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert "0.969444" in proc.stdout and "far poles" in proc.stdout
    scenario_path = _short_scenario(tmp_path, "paper_diving", t_final=2.0)
    proc = subprocess.run(
        [sys.executable, "-m", "frsmc", "run", str(scenario_path), "--out", "o", "--quiet"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env=_env(),
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "o" / "timeseries.csv").is_file()
    proc = subprocess.run(
        [sys.executable, "-m", "frsmc", "--version"],
        capture_output=True,
        text=True,
        env=_env(),
        check=False,
    )
    assert proc.returncode == 0 and proc.stdout.strip() == f"frsmc {frsmc.__version__}"


def test_run_csv_every_sample_on_request_and_help_names_the_real_default(
    tmp_path, monkeypatch, capsys
) -> None:
    scenario_path = _short_scenario(tmp_path, t_final=1.0)
    out = tmp_path / "every"
    assert (
        cli.main(["run", str(scenario_path), "--out", str(out), "--quiet", "--csv-every", "1"]) == 0
    )
    expected = frsmc.simulate(load_scenario(scenario_path))
    data = np.loadtxt(out / "timeseries.csv", delimiter=",", skiprows=1)
    np.testing.assert_array_equal(data[:, 0], expected.t)
    assert (
        cli.main(["run", str(scenario_path), "--out", str(tmp_path / "z"), "--csv-every", "0"]) == 2
    )
    assert "csv_every" in capsys.readouterr().err
    # the default folder that --help names is the one run writes
    with pytest.raises(SystemExit):
        cli.main(["run", "--help"])
    helptext = " ".join(capsys.readouterr().out.split())
    assert "heading.toml -> ./heading-run" in helptext
    assert f"default: {cli.CSV_EVERY}" in helptext
    monkeypatch.chdir(tmp_path)
    heading = tmp_path / "heading.toml"
    heading.write_text(scenario_path.read_text())
    assert cli.main(["run", "heading.toml", "--quiet"]) == 0
    assert (tmp_path / "heading-run" / "timeseries.csv").is_file()


# ---------------------------------------------------------------- vehicle scenario files


def test_run_on_a_vehicle_file_writes_series_metrics_and_plots(tmp_path, capsys) -> None:
    from frsmc.vehicles import COMMAND_NAMES, STATE_NAMES, STATE_UNITS

    path = _short_scenario(tmp_path, "remus100_reference_manoeuvre", t_final=6.0)
    out = tmp_path / "out"
    assert cli.main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    printed = capsys.readouterr().out
    assert "heading (frsmc)" in printed and "depth (frsmc)" in printed
    assert {p.name for p in out.iterdir()} == {
        "timeseries.csv",
        "timeseries.npz",
        "metrics.json",
        "design.txt",
        "states.png",
        "channels.png",
        "path.png",
        "scenario.toml",
    }
    for name in ("states.png", "channels.png", "path.png"):
        _check_png(out / name)
    expected = frsmc.simulate(load_scenario(path))
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert header[:16] == ["t [s]"] + [f"{n} [{STATE_UNITS[n]}]" for n in STATE_NAMES]
    assert header[16:19] == ["delta_r_c [rad]", "delta_s_c [rad]", "n_c [rpm]"]
    assert header[19:27] == [
        "heading.y [rad]",
        "heading.y_ref [rad]",
        "heading.u [rad]",
        "heading.u_nominal [rad]",
        "heading.u_switch [rad]",
        "heading.sigma [rad*s]",
        "heading.k [rad]",
        "heading.u_command [rad]",
    ]
    assert header[27] == "depth.y [m]" and len(header) == 35
    data = np.loadtxt(out / "timeseries.csv", delimiter=",", skiprows=1)
    rows = list(range(0, len(expected), cli.CSV_EVERY))
    if rows[-1] != len(expected) - 1:
        rows.append(len(expected) - 1)
    np.testing.assert_array_equal(data[:, 0], expected.t[rows])
    np.testing.assert_array_equal(data[:, 1:16].T, expected.x[:, rows])  # absolute states
    np.testing.assert_array_equal(data[:, 16:19].T, expected.u[:, rows])
    np.testing.assert_array_equal(data[:, 27], expected.channel("depth").y[rows])
    np.testing.assert_array_equal(data[:, 34], expected.channel("depth").u_command[rows])
    with np.load(out / "timeseries.npz") as npz:
        np.testing.assert_array_equal(npz["x"], expected.x)
        np.testing.assert_array_equal(npz["u"], expected.u)
        np.testing.assert_array_equal(npz["heading.sigma"], expected.channel("heading").sigma)
        assert tuple(npz["state_names"]) == STATE_NAMES
        assert tuple(npz["command_names"]) == COMMAND_NAMES
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["steps"] == expected.steps
    for name, ch in expected.channels.items():
        got = metrics["channels"][name]
        assert got["kind"] == "frsmc" and got["output"] == ch.output
        for key, value in ch.metrics.items():
            assert got["metrics"][key] == (value if np.isfinite(value) else None), key
    depth_units = metrics["channels"]["depth"]["units"]
    assert depth_units["settling_time"] == "s"
    assert depth_units["overshoot"] == depth_units["final_value"] == "m"
    assert depth_units["iae"] == "m*s" and depth_units["max_abs_fin"] == "rad"
    assert metrics["channels"]["heading"]["units"]["overshoot"] == "rad"
    design = (out / "design.txt").read_text()
    assert "heading: FRSMC on (v, r, psi; delta_r) -> psi" in design
    assert "depth: FRSMC on (q, theta, z; delta_s) -> z" in design
    assert cli.main(["design", str(path)]) == 0
    assert "sliding poles" in capsys.readouterr().out


def test_run_on_the_baseline_file(tmp_path, capsys) -> None:
    path = _short_scenario(tmp_path, "remus100_baseline", t_final=4.0)
    out = tmp_path / "b"
    assert cli.main(["run", str(path), "--out", str(out), "--quiet", "--csv-every", "1"]) == 0
    assert "depth (baseline)" in capsys.readouterr().out
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["channels"]["depth"]["kind"] == "baseline"
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert "heading.sigma [rad/s]" in header and "depth.k" in header


def test_run_on_a_bad_vehicle_file_is_exit_2_naming_the_key(tmp_path, capsys) -> None:
    path = tmp_path / "bad.toml"
    text = (EXAMPLES / "remus100_reference_manoeuvre.toml").read_text()
    path.write_text(text.replace('block = "diving"', 'block = "steering"'))
    assert cli.main(["run", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "channels[1].block" in err and str(path) in err


def test_sweep_on_a_vehicle_file(tmp_path, capsys) -> None:
    import csv

    path = EXAMPLES / "remus100_reference_manoeuvre.toml"
    out = tmp_path / "sweep"
    argv = ["sweep", "--scenario", str(path), "-n", "4", "--t-final", "4", "--seed", "3"]
    argv += ["--range", "vehicle.current_speed=0:1"]
    argv += ["--range", "vehicle.current_direction=0:6.283", "--out", str(out)]
    assert cli.main(argv) == 0
    printed = capsys.readouterr().out
    assert "4 remus100_reference_manoeuvre runs" in printed
    assert "  heading: settled in" in printed and "  depth: settled in" in printed
    with open(out / "sweep.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 4 and all(r["ok"] == "True" for r in rows)
    # the draws are monte_carlo's with the same seed, and each row is that draw's run
    rng = np.random.default_rng(3)
    speeds, directions = rng.uniform(0, 1, 4), rng.uniform(0, 6.283, 4)
    assert [float(r["vehicle.current_speed"]) for r in rows] == speeds.tolist()
    from frsmc.sweep import ScenarioFileFactory

    f = ScenarioFileFactory.from_file(path)
    one = frsmc.simulate(
        f(**{"vehicle.current_speed": speeds[2], "vehicle.current_direction": directions[2]}),
        t_final=4.0,
    )
    for ch in ("heading", "depth"):
        for m in ("iae", "max_abs_fin", "final_value"):
            assert float(rows[2][f"{ch}.{m}"]) == one.channel(ch).metrics[m], (ch, m)
    summary = json.loads((out / "sweep.json").read_text())
    assert summary["runs"] == 4 and set(summary["channels"]) == {"heading", "depth"}
    _check_png(out / "sweep.png")


def test_sweep_on_a_vehicle_file_with_the_vehicle_uncertainty(tmp_path, capsys) -> None:
    path = EXAMPLES / "remus100_reference_manoeuvre.toml"
    out = tmp_path / "u"
    argv = ["sweep", "--scenario", str(path), "-n", "2", "--t-final", "3", "--uncertainty"]
    assert cli.main([*argv, "default", "--out", str(out), "--quiet"]) == 0
    header = (out / "sweep.csv").read_text().splitlines()[0].split(",")
    assert header[1:9] == list(frsmc.vehicles.VehicleUncertainty().ranges())
    assert list(json.loads((out / "sweep.json").read_text())["autopilots"]) == ["frsmc"]
    # the uncertainty is the vehicle's: not for a linear file, not with --range
    bad = [*argv, "default", "--out", str(out), "--quiet"]
    bad[2] = str(EXAMPLES / "paper_steering.toml")
    assert cli.main(bad) == 2
    assert "--uncertainty" in capsys.readouterr().err
    assert cli.main([*argv, "default", "--range", "vehicle.mass=30:31", "--out", str(out)]) == 2
