"""Software-in-the-loop (issue 23, item 5): ``frsmc.sil.run`` and ``frsmc sil`` with the
default controller process (``python -m frsmc.sil``) on the reference manoeuvre of
``design_autopilot()``, and of the autopilot on the REMUS 100's sensors with the Kalman
filter (seed 7), plain and scheduled on the speed. Lossless and in lock-step the run equals
the in-process one bit for bit (checked here on the arrays, independently of the run's own
``identical``); a 10 % loss
reports the losses it drew and holds the fins at each; a controller that dies mid-run is an
error naming the sample. The Rust side (packets, the in-process link, timeouts, latency, the
whole 200 s over UDP) is ``crates/frsmc-sil/tests/sil.rs``."""

from __future__ import annotations

import sys
from pathlib import Path

import frsmc.vehicles as v
import numpy as np
import pytest
from frsmc import cli, sil
from frsmc.errors import ConfigError

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.fixture(scope="module")
def autopilot() -> v.VehicleScenario:
    return v.design_autopilot().with_overrides({"t_final": 20.0})


def _bits(a: np.ndarray) -> bytes:
    return np.ascontiguousarray(a, dtype=np.float64).tobytes()


def test_lossless_sil_equals_the_in_process_run_bit_for_bit(autopilot: v.VehicleScenario) -> None:
    out = sil.run(autopilot)
    assert out.identical
    assert out.samples == {"heading": 1001, "depth": 1001}
    assert out.missed == {"heading": 0, "depth": 0}
    a, b = out.result, out.in_process
    for field in ("t", "x", "u"):
        assert _bits(getattr(a, field)) == _bits(getattr(b, field)), field


@pytest.mark.parametrize("schedule", [None, "speed"])
def test_lossless_sil_of_the_kalman_autopilot_equals_the_in_process_run(
    schedule: str | None,
) -> None:
    kalman = v.design_autopilot(
        sensors=v.REMUS100_SENSORS, estimator="kalman", seed=7, schedule=schedule
    ).with_overrides({"t_final": 10.0})
    out = sil.run(kalman)
    assert out.identical
    assert out.missed == {"heading": 0, "depth": 0}
    a, b = out.result, out.in_process
    for field in ("t", "x", "u"):
        assert _bits(getattr(a, field)) == _bits(getattr(b, field)), field
    for name in ("heading", "depth"):
        # the channels filter their instruments: the readings went over the link
        assert a.channels[name].measurements is not None
        assert _bits(a.channels[name].x_hat) == _bits(b.channels[name].x_hat)
    # a loss degrades it, and the report counts the losses it drew, no more
    lossy = sil.run(kalman, loss=0.1, seed=2)
    assert not lossy.identical
    assert lossy.missed == lossy.lost
    assert all(len(lossy.held[n]) == lossy.lost[n] > 0 for n in lossy.held)


def test_lossless_sil_of_the_envelope_autopilot_equals_the_in_process_run() -> None:
    # 4 states per channel: the depth channel on the heave block (w, q, theta, z), the heading
    # channel padded, both scheduled, the depth channel's heave block filtered (Kalman)
    plain = v.design_autopilot(depth=v.ENVELOPE_DEPTH_DESIGN, schedule="speed")
    kalman = v.design_autopilot(
        depth=v.ENVELOPE_DEPTH_DESIGN,
        sensors=v.REMUS100_SENSORS,
        estimator="kalman",
        seed=7,
        schedule="speed",
    )
    mixed = kalman.replace(channels=(plain.channels[0], kalman.channels[1])).with_overrides(
        {"t_final": 10.0}
    )
    out = sil.run(mixed)
    assert out.identical
    assert out.missed == {"heading": 0, "depth": 0}
    depth, depth_in_process = out.result.channels["depth"], out.in_process.channels["depth"]
    assert depth.measurements is not None
    assert _bits(depth.x_hat) == _bits(depth_in_process.x_hat)


def test_a_ten_percent_loss_reports_the_losses_it_drew(autopilot: v.VehicleScenario) -> None:
    out = sil.run(autopilot, loss=0.1, seed=3)
    assert not out.identical
    u = out.result.u
    for j, name in enumerate(("heading", "depth")):
        held = out.held[name]
        assert out.lost[name] == out.missed[name] == len(held)
        # 1001 draws at 10 %: 100 +- 5 sigma (9.5)
        assert 52 <= len(held) <= 148, len(held)
        # every held sample repeats the previous command (0, the trim's, at the first)
        for k in held:
            assert u[j, k] == (u[j, k - 1] if k > 0 else 0.0)
    # the same seed draws the same losses; another seed others
    again = sil.run(autopilot, loss=0.1, seed=3)
    assert all(np.array_equal(again.held[n], out.held[n]) for n in out.held)
    other = sil.run(autopilot, loss=0.1, seed=4)
    assert not np.array_equal(other.held["heading"], out.held["heading"])


def test_a_controller_that_dies_mid_run_is_a_clear_error(autopilot: v.VehicleScenario) -> None:
    dying = [*sil.default_controller(), "--exit-after", "100"]
    with pytest.raises(ConfigError, match=r"sample 50 \(t = 1 s\): the controller") as info:
        sil.run(autopilot, controller=dying, timeout=5.0)
    assert "exited" in str(info.value) or "not listening" in str(info.value)


def test_bad_settings_are_named(autopilot: v.VehicleScenario) -> None:
    with pytest.raises(ConfigError, match="loss"):
        sil.run(autopilot, loss=1.5)
    with pytest.raises(ConfigError, match="latency"):
        sil.run(autopilot, latency=-1)
    with pytest.raises(ConfigError, match="timeout"):
        sil.run(autopilot, timeout=0.0)
    with pytest.raises(ConfigError, match="sil.controller"):
        sil.run(autopilot, controller=[sys.executable, "-c", "pass"])


def test_frsmc_sil_prints_the_missed_samples_and_the_comparison(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = (EXAMPLES / "remus100_reference_manoeuvre.toml").read_text()
    short = tmp_path / "short.toml"
    short.write_text(text.replace("t_final = 200.0", "t_final = 4.0", 1))
    assert cli.main(["sil", str(short)]) == 0
    out = capsys.readouterr().out
    assert "heading: 201 samples, 0 lost, 0 missed" in out
    assert "equals the in-process run: yes, bit for bit" in out
    assert cli.main(["sil", str(short), "--loss", "0.2", "--seed", "1"]) == 0
    out = capsys.readouterr().out
    assert "equals the in-process run: no" in out
