"""The GIL is released while Rust runs: Python threads keep running beside a simulation."""

from __future__ import annotations

import sys
import threading
import time

import spacearm

# The whole of Case 3 (20 s, 200,000 samples per controller) on one thread.
WORK = {"sim.duration": 20}


def _beside(work) -> tuple:
    """Runs `work()` on a thread while this one counts loop iterations; returns what `work`
    returned and how many iterations this thread made while `work` ran (between two reads of
    the count on the worker, just before and just after the call).

    Python's forced thread switches are put off (a 10 s switch interval): the main thread then
    runs beside the worker only while the worker has released the GIL, so a held GIL gives 0
    iterations during the call however long it lasts, with no clock involved. The main thread
    yields the GIL itself every 1000 iterations, so the worker is never kept waiting for it.
    An exception in the worker is raised here, not lost on its thread."""
    count = [0]
    seen = {}
    done = threading.Event()

    def worker():
        try:
            seen["before"] = count[0]
            seen["result"] = work()
            seen["after"] = count[0]
        except BaseException as e:  # raised on the main thread below
            seen["error"] = e
        finally:
            done.set()

    interval = sys.getswitchinterval()
    sys.setswitchinterval(10.0)
    try:
        thread = threading.Thread(target=worker)
        thread.start()
        while not done.is_set():
            count[0] += 1
            if count[0] % 1000 == 0:
                time.sleep(0)  # releases the GIL for a moment
        thread.join()
    finally:
        sys.setswitchinterval(interval)
    if "error" in seen:
        raise seen["error"]
    return seen["result"], seen["after"] - seen["before"]


def test_python_threads_run_while_a_simulation_runs():
    """While another thread simulates, this one keeps looping: many thousand iterations happen
    during the simulation call (a held GIL would allow none)."""
    results, during = _beside(lambda: spacearm.run("case3", set=WORK, jobs=1))
    assert [run.status for run in results.values()] == ["ok", "ok"]
    assert all(run.t[-1] == 20.0 for run in results.values())
    assert during >= 10_000, during


def test_the_count_is_zero_under_a_held_gil():
    """The measure above can fail: a call that holds the GIL (a C loop that never releases
    it) lets the main thread make no iteration at all while it runs."""
    total, during = _beside(lambda: sum(range(30_000_000)))
    assert total == 30_000_000 * (30_000_000 - 1) // 2
    assert during == 0, during


def test_an_exception_on_the_worker_is_raised_here():
    def fails():
        spacearm.run("no-such-preset")

    try:
        _beside(fails)
    except spacearm.ScenarioError as e:
        assert "no-such-preset" in str(e)
    else:
        raise AssertionError("the worker's exception was lost")
