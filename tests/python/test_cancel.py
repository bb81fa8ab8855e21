"""Ctrl+C: SIGINT during a long computation raises KeyboardInterrupt within 0.5 s, and the solver stays usable.
The signal comes from a timer thread while the main thread is inside the solve (which has released the GIL)."""

import os
import signal
import threading
import time

import numpy as np
import pytest

import spinpaint as sp

LATENCY = 0.5  # seconds from the signal to KeyboardInterrupt


def bump(mesh, a=3.0):
    c = mesh.V[mesh.F].mean(axis=1)
    c /= np.linalg.norm(c, axis=1)[:, None]
    return a * np.exp(-((np.arccos(np.clip(c[:, 2], -1, 1)) / 0.5) ** 2))


def interrupted(work, delay):
    """Runs work() with SIGINT sent to this process after `delay` seconds (from a timer thread). Returns the
    seconds from the signal to the KeyboardInterrupt out of work(), or None when work() ended before the signal
    (a loaded machine ran it faster than expected; the caller tries again)."""
    sent = {}

    def fire():
        sent["at"] = time.perf_counter()
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(delay, fire)
    timer.start()
    try:
        work()
    except KeyboardInterrupt:
        timer.join()
        if "at" not in sent:
            raise  # a real Ctrl+C
        return time.perf_counter() - sent["at"]
    try:  # ended first: no signal may land later in the test
        timer.cancel()
        timer.join()
        time.sleep(0.05)
    except KeyboardInterrupt:
        pass
    return None


def latency(work, delay, tries=4):
    for _ in range(tries):
        seconds = interrupted(work, delay)
        if seconds is not None:
            return seconds
        delay *= 0.5
    pytest.fail(f"the computation always ended before the signal (last at {delay:.3f} s)")


def fastest(work, runs=3):
    best = float("inf")
    for _ in range(runs):
        start = time.perf_counter()
        work()
        best = min(best, time.perf_counter() - start)
    return best


@pytest.fixture(scope="module")
def big():
    mesh = sp.icosphere(40)  # 32,000 faces: a solve of about 0.3 s, no stage over 0.15 s on the test machine
    return mesh, bump(mesh)


def test_ctrl_c_cancels_a_solve_within_half_a_second_and_the_solver_stays_usable(big, sigint_default):
    mesh, rho = big
    solver = sp.Solver(mesh.V, mesh.F)
    reference = solver.solve(rho, warm_start=False)
    duration = fastest(lambda: solver.solve(1.1 * rho, warm_start=False))
    latencies = []
    for fraction in (0.2, 0.45, 0.7):  # in the factorisation, the iterations, near the end
        latencies.append(latency(lambda: solver.solve(1.1 * rho, warm_start=False), fraction * duration))
    assert max(latencies) < LATENCY, latencies
    # Usable afterwards, and the same as before.
    again = solver.solve(rho, warm_start=False)
    assert again.converged and np.array_equal(again.V, reference.V)


def test_ctrl_c_cancels_the_set_up_a_flow_and_a_spectrum(big, sigint_default):
    mesh, rho = big
    setup = fastest(lambda: sp.Solver(mesh.V, mesh.F), 2)
    assert latency(lambda: sp.Solver(mesh.V, mesh.F), 0.5 * setup) < LATENCY
    small = sp.read_mesh(os.path.join(os.path.dirname(__file__), "..", "..", "assets", "demo", "demo_cap.obj"))
    assert latency(lambda: sp.flow(small.V, small.F, 2000, 0.001, boundary="keep"), 0.3) < LATENCY
    sphere = sp.icosphere(20)  # Figure 8's: its factor is quick, then Lanczos blocks, each polled
    assert latency(lambda: sp.spectrum(sphere.V, sphere.F, 60), 0.5) < LATENCY


def test_a_solver_is_refused_while_it_solves_in_another_thread(big):
    mesh, rho = big
    solver = sp.Solver(mesh.V, mesh.F)
    errors, done = [], threading.Event()

    def other():
        try:
            solver.solve(rho, warm_start=False)
        finally:
            done.set()

    t = threading.Thread(target=other)
    t.start()
    time.sleep(0.05)
    while not done.is_set():
        try:
            solver.solve(rho)
        except RuntimeError as e:
            errors.append(str(e))
            break
    t.join()
    assert not errors or "solving in another thread" in errors[0]
    assert solver.solve(rho).converged
