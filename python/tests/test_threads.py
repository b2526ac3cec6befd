"""The GIL is released while Rust runs: Python threads keep running beside a simulation."""

from __future__ import annotations

import threading
import time

import spacearm

# The whole of Case 3 (20 s, 200,000 samples per controller) on one thread: long enough to
# notice a held GIL (tenths of a second), short enough for CI.
WORK = {"sim.duration": 20}


def _run() -> None:
    spacearm.run("case3", set=WORK, jobs=1)


def test_python_threads_run_while_a_simulation_runs():
    """While another thread simulates, this one keeps looping: the longest pause between its
    iterations stays far below the simulation's length (a held GIL would pause it throughout)."""
    worker = threading.Thread(target=_run)
    start = time.perf_counter()
    worker.start()
    last = time.perf_counter()
    longest = 0.0
    while worker.is_alive():
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
        time.sleep(0.001)
    worker.join()
    elapsed = time.perf_counter() - start
    assert elapsed > 0.1, "the simulation was too short to tell"
    assert longest < 0.5 * elapsed, (longest, elapsed)

