"""Callbacks, split runs, and interrupted runs: inspectable, and resumed to the same end state."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import sph
from conftest import CUBE, TINY_TAYLOR, physics_summary, state


def assert_same_state(a: dict, b: dict) -> None:
    for k in a:
        if a[k] is None:
            assert b[k] is None, k
        else:
            np.testing.assert_array_equal(a[k], b[k], err_msg=k)


@pytest.fixture(scope="module")
def reference() -> tuple[dict, dict, dict]:
    """The uninterrupted run of the tiny Taylor bar: final state, energy history, summary."""
    sim = sph.Simulation.from_file(TINY_TAYLOR)
    assert sim.run() == 150
    return state(sim), sim.energy_history(), physics_summary(sim.summary())


def assert_matches_reference(sim: sph.Simulation, reference: tuple[dict, dict, dict]) -> None:
    """Bit-identical to the uninterrupted run: fields, energy history and summary."""
    final, history, summary = reference
    assert_same_state(state(sim), final)
    assert_same_state(sim.energy_history(), history)
    assert physics_summary(sim.summary()) == summary


def test_callback_cadence() -> None:
    sim = sph.Simulation.from_file(TINY_TAYLOR)
    seen = []
    sim.run(callback=lambda s: seen.append(s.step_count), every=40)
    assert seen == [40, 80, 120]
    sim = sph.Simulation.from_file(TINY_TAYLOR)
    times = []
    sim.run(callback=lambda s: times.append(s.time), every_time=1e-6)
    # The first step at or past each microsecond (dt = 3e-8 s).
    assert len(times) == 4
    for k, t in enumerate(times, start=1):
        assert k * 1e-6 <= t + 1e-18 < k * 1e-6 + 3e-8
    # Every step by default, and False stops the run.
    sim = sph.Simulation.from_toml(CUBE)
    calls = []

    def until_three(s: sph.Simulation) -> bool:
        calls.append(s.step_count)
        return s.step_count < 3

    taken = sim.run(callback=until_three)
    assert calls == [1, 2, 3] and taken == 3 and not sim.finished


def test_split_run_is_bit_identical(reference) -> None:
    sim = sph.Simulation.from_file(TINY_TAYLOR)
    sim.run(until=1.0e-6)
    assert 1.0e-6 <= sim.time < 1.0e-6 + 3e-8  # whole steps, never shortened
    t_mid = sim.time
    sim.step(7)
    assert sim.time > t_mid
    sim.run(until=2.5e-6)
    sim.run()
    assert sim.finished
    assert_matches_reference(sim, reference)


def test_exception_in_callback_then_resume(reference) -> None:
    class Stop(Exception):
        pass

    def cb(s: sph.Simulation) -> None:
        if s.step_count == 37:
            raise Stop

    sim = sph.Simulation.from_file(TINY_TAYLOR)
    with pytest.raises(Stop):
        sim.run(callback=cb)
    # Inspectable: the state after step 37, consistent.
    assert sim.step_count == 37 and sim.time == pytest.approx(37 * 3e-8)
    assert not sim.finished and sim.summary()["status"] == "incomplete"
    assert np.all(np.isfinite(sim.position)) and sim.position.shape == (384, 3)
    sim.run()
    assert_matches_reference(sim, reference)


def test_sigint_from_callback_then_resume(reference) -> None:
    """Ctrl-C (SIGINT) raises KeyboardInterrupt; the run then resumes to the same end state."""
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signals are delivered to the main thread only")

    def cb(s: sph.Simulation) -> None:
        if s.step_count == 37:
            os.kill(os.getpid(), signal.SIGINT)

    sim = sph.Simulation.from_file(TINY_TAYLOR)
    with pytest.raises(KeyboardInterrupt):
        sim.run(callback=cb)
    assert sim.step_count == 37
    sim.run()
    assert_matches_reference(sim, reference)


def test_sigint_while_stepping_without_the_lock() -> None:
    """Another thread runs while `run` steps (the lock is released) and its SIGINT stops the run."""
    if threading.current_thread() is not threading.main_thread():
        pytest.skip("signals are delivered to the main thread only")
    # A scene that would take far longer than the test to finish (bounded by max_steps).
    text = CUBE.replace("end_time = 2e-6", "end_time = 1.0\n[sph]\nmax_steps = 5000000")
    sim = sph.Simulation.from_toml(text)
    seen_running = threading.Event()

    def interrupter() -> None:
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:
            try:
                sim.step_count  # noqa: B018 -- raises while `run` holds the simulation
            except RuntimeError:
                seen_running.set()
                os.kill(os.getpid(), signal.SIGINT)
                return
            time.sleep(0.001)

    thread = threading.Thread(target=interrupter)
    thread.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.run()
    finally:
        thread.join()
    assert seen_running.is_set()
    n = sim.step_count
    assert 0 < n < 5000000 and not sim.finished
    assert np.all(np.isfinite(sim.position))
    assert sim.step(3) == 3 and sim.step_count == n + 3  # still usable


def test_thread_count_does_not_change_results(reference) -> None:
    """A fresh process on one worker thread (set_num_threads) gives the same bits."""
    code = (
        "import json, sys, sph\n"
        "sph.set_num_threads(1)\n"
        "assert sph.num_threads() == 1\n"
        "sim = sph.Simulation.from_file(sys.argv[1])\n"
        "sim.run()\n"
        "print(json.dumps(sim.summary()))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code, str(TINY_TAYLOR)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    one_thread = json.loads(proc.stdout)
    assert one_thread["threads"] == 1
    assert physics_summary(one_thread) == reference[2]
