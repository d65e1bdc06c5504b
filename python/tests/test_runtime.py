"""Behaving like a good extension: the GIL is released, Ctrl-C interrupts, fork works."""

from __future__ import annotations

import multiprocessing
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np

import roughcontact as rc


def test_gil_released_during_a_1024_squared_solve() -> None:
    s = rc.Topography(np.random.default_rng(0).normal(size=(1024, 1024)) * 1e-9, 1e-4, periodic=True)
    count = 0
    done = threading.Event()

    def counter() -> None:
        nonlocal count
        while not done.is_set():
            count += 1

    th = threading.Thread(target=counter)
    th.start()
    before = count
    r = rc.bem(s, approaches=[2e-10], fields=[])
    during = count - before
    done.set()
    th.join()
    assert r.force[0] > 0
    # Held, the GIL would let the counter run only at the switch interval's few checks.
    assert during > 100_000, during


SCRIPT = textwrap.dedent(
    """
    import sys, time
    import numpy as np
    import roughcontact as rc
    s = rc.Topography(np.random.default_rng(0).normal(size=(1024, 1024)) * 1e-9, 1e-4, periodic=True)
    print("solving", flush=True)
    try:
        rc.bem(s, approaches=[1e-10 * k for k in range(1, 200)], fields=[])
        print("finished", flush=True)
    except KeyboardInterrupt:
        print("interrupted", time.monotonic(), flush=True)
    """
)


def test_sigint_raises_keyboard_interrupt_within_a_second() -> None:
    p = subprocess.Popen([sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE, text=True)
    assert p.stdout is not None
    assert p.stdout.readline().strip() == "solving"
    time.sleep(1.5)  # well inside the solve
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    line = p.stdout.readline().split()
    assert p.wait(timeout=60) == 0
    assert line[0] == "interrupted", line
    assert float(line[1]) - sent < 1.0, float(line[1]) - sent
    # No child process of the interrupted run is left.
    kids = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True).stdout.split()
    assert kids == []


FE_SCRIPT = textwrap.dedent(
    """
    import sys, time
    import roughcontact as rc
    t = rc.wm(grid=17, ridges=10, seed=3)

    def progress(done, total):
        if done == 3:
            print("solving", flush=True)

    try:
        # Bilinear: Newton iterations, about 0.5 s per load step on a loaded 2-core machine.
        rc.static(t, solver="builtin", material="bilinear", delta_max=2e-8, steps=400, layers=4, progress=progress)
        print("finished", flush=True)
    except KeyboardInterrupt:
        at, cpu = time.monotonic(), time.process_time()
        time.sleep(1.0)
        # CPU time burnt in the second after: ~0 when the solve stopped, ~1 s (a core) if
        # it ran on in the background.
        print("interrupted", at, time.process_time() - cpu, flush=True)
        r = rc.static(rc.wm(grid=9, ridges=10, seed=3), solver="builtin", delta_max=2e-9, steps=2, layers=3)
        print("again", len(r.force), flush=True)
    """
)


def test_sigint_stops_a_builtin_fe_solve_within_a_second() -> None:
    p = subprocess.Popen([sys.executable, "-c", FE_SCRIPT], stdout=subprocess.PIPE, text=True)
    assert p.stdout is not None
    assert p.stdout.readline().strip() == "solving"
    time.sleep(0.5)  # inside the 400 load steps
    sent = time.monotonic()
    p.send_signal(signal.SIGINT)
    line = p.stdout.readline().split()
    again = p.stdout.readline().split()
    assert p.wait(timeout=120) == 0
    assert line[0] == "interrupted", line
    assert float(line[1]) - sent < 1.0, float(line[1]) - sent
    # The FE polls the interruption: its thread stopped, no core stays busy after.
    assert float(line[2]) < 0.3, float(line[2])
    # The interruption is lifted for the next solve.
    assert again == ["again", "2"], again


def _solve_in_child(seed: int) -> float:
    s = rc.spectral(grid=33, seed=seed)
    return float(rc.bem(s, delta_max=5e-10, steps=2, fields=[]).force[-1])


def test_fork_pool_after_a_solve_in_the_parent() -> None:
    parent = _solve_in_child(1)
    assert os.name == "posix"
    ctx = multiprocessing.get_context("fork")
    with ctx.Pool(2) as pool:
        forces = pool.map_async(_solve_in_child, [1, 2]).get(timeout=300)
    assert forces[0] == parent
    assert forces[1] > 0


def test_set_num_threads_gives_the_same_numbers() -> None:
    s = rc.spectral(grid=65, seed=9)
    rc.set_num_threads(1)
    try:
        one = rc.bem(s, delta_max=5e-10, steps=2, fields=[]).force
        assert rc.get_num_threads() == 1
    finally:
        rc.set_num_threads(0)
    many = rc.bem(s, delta_max=5e-10, steps=2, fields=[]).force
    np.testing.assert_allclose(one, many, rtol=1e-12)


def test_progress_callback_sees_every_step() -> None:
    seen: list[tuple[int, int]] = []
    rc.bem(rc.spectral(grid=17), delta_max=5e-10, steps=3, progress=lambda d, t: seen.append((d, t)))
    assert seen == [(1, 3), (2, 3), (3, 3)]
