"""Ctrl-C during a run: ``simulate`` and ``simulate_batch`` release the GIL for the whole run,
so the binding polls for signals on Python's behalf (issue 15); so do the vehicle's own runs
(issue 25, item 7). Each test starts a child
interpreter on a run that would take many minutes, sends it SIGINT once the run is under way,
and checks that the child sees ``KeyboardInterrupt`` (not a panic, not a finished run, not a
``ValueError``). The generous timeout only guards against a hang; it is not a speed claim.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import pytest

pytestmark = pytest.mark.skipif(os.name != "posix", reason="sends SIGINT")

CHILD = r"""
import signal
import sys

# As in an interactive session, even when the test runs in a background job (whose children
# start with SIGINT ignored).
signal.signal(signal.SIGINT, signal.default_int_handler)

from frsmc import _frsmc
from frsmc.scenario import to_config
from frsmc.paper import paper_steering

mode = sys.argv[1]
cfg = to_config(paper_steering(), trajectory=False)
cfg["solver"]["t_final"] = 1e7  # 1e10 steps: far longer than the test waits
diverging = to_config(paper_steering(), trajectory=False)
diverging["solver"]["divergence_bound"] = 1e-9  # diverges at the first step
import frsmc.vehicles as fv

auv = fv.Remus100()
# 1e8 steps (minutes) with few records. The manoeuvres record every step, so theirs are
# 2e6 steps (about 5 s, 300 MB): the test times the child's end from the interrupt, since a
# run that ignores it would still end in KeyboardInterrupt, seconds later.
long_run = fv.run_config(auv, 1e6, n=1000.0, record_every=10**6)
VEHICLE_RUNS = {
    "run_open_loop": lambda: fv.run_open_loop(auv, 1e6, n=1000.0, record_every=10**6),
    "run_open_loop_batch": lambda: fv.run_open_loop_batch([long_run, long_run], workers=2),
    "fly": lambda: fv.fly(auv, z_ref=1.0, psi_ref=0.0, rpm=1000.0, t_final=1e6, record_every=10**6),
    "turning_circle": lambda: fv.turning_circle(auv, t_final=2e4),
    "zigzag": lambda: fv.zigzag(auv, t_final=2e4),
}
if mode == "lanes_batch":
    # four REMUS 100 runs of one structure: the batch steps them in lanes (2e6 steps each)
    sys.path.insert(0, sys.argv[2])
    from lanes_scenarios import remus

    LANES = [remus(0.2 * i, t_final=2e4).to_config(trajectory=False) for i in range(4)]
    VEHICLE_RUNS["lanes_batch"] = lambda: _frsmc.simulate_batch(LANES, workers=1)
print("ready", flush=True)
try:
    if mode == "simulate":
        _frsmc.simulate(cfg)
    elif mode == "batch":
        _frsmc.simulate_batch([cfg, diverging, cfg], workers=2)
    elif mode in VEHICLE_RUNS:
        VEHICLE_RUNS[mode]()
    else:
        raise SystemExit(f"unknown mode {mode}")
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    sys.exit(0)
except BaseException as e:  # a PanicException or a ValueError would be the bug
    print(f"{type(e).__name__}: {e}", flush=True)
    sys.exit(3)
print("finished", flush=True)
sys.exit(4)
"""


def _interrupt(mode: str) -> str:
    return _timed_interrupt(mode)[0]


def _timed_interrupt(mode: str) -> tuple[str, float]:
    """The child's output and the seconds from the interrupt to its end."""
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, mode, os.path.dirname(__file__)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert child.stdout is not None
        assert child.stdout.readline().strip() == "ready"
        time.sleep(0.5)  # the run is under way (its first call in this process, too)
        assert child.poll() is None, "the child ended before the interrupt"
        child.send_signal(signal.SIGINT)
        sent = time.monotonic()
        out, err = child.communicate(timeout=120)
        elapsed = time.monotonic() - sent
    finally:
        if child.poll() is None:
            child.kill()
            child.communicate()
    assert child.returncode == 0, f"exit {child.returncode}: {out!r} {err!r}"
    return out, elapsed


def test_ctrl_c_stops_the_first_simulate_of_a_process_with_keyboard_interrupt() -> None:
    assert _interrupt("simulate").strip() == "KeyboardInterrupt"


def test_ctrl_c_stops_a_batch_with_a_diverged_run_in_it() -> None:
    assert _interrupt("batch").strip() == "KeyboardInterrupt"


@pytest.mark.parametrize(
    "mode",
    ["run_open_loop", "run_open_loop_batch", "fly", "turning_circle", "zigzag", "lanes_batch"],
)
def test_ctrl_c_stops_the_vehicles_own_runs(mode: str) -> None:
    out, elapsed = _timed_interrupt(mode)
    assert out.strip() == "KeyboardInterrupt"
    # The run polls every 4096 steps (a few ms). A run that ignored Ctrl-C would still end in
    # KeyboardInterrupt once it returned: the open-loop runs and fly after hours (the hang
    # guard of _timed_interrupt fails them), the manoeuvres after the rest of their seconds,
    # so those two are held against their own uninterrupted run on this machine, now (a ratio,
    # not a threshold of wall-clock time).
    if mode in ("turning_circle", "zigzag"):
        import frsmc.vehicles as fv

        start = time.monotonic()
        getattr(fv, mode)(fv.Remus100(), t_final=2e4)
        whole = time.monotonic() - start
        assert elapsed < 0.25 * whole, f"went on for {elapsed:.2f} s of a {whole:.2f} s run"
    if mode == "lanes_batch":
        from frsmc import _frsmc
        from lanes_scenarios import remus

        before = _frsmc.lane_steps()
        runs = [remus(0.2 * i, t_final=2e4).to_config(trajectory=False) for i in range(4)]
        start = time.monotonic()
        _frsmc.simulate_batch(runs, workers=1)
        whole = time.monotonic() - start
        assert _frsmc.lane_steps() - before == 2_000_000  # the batch ran in lanes
        assert elapsed < 0.25 * whole, f"went on for {elapsed:.2f} s of a {whole:.2f} s batch"
