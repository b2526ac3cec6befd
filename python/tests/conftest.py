"""Shared fixtures: the `spacearm` command built by cargo, to compare the package against; and
with SPACEARM_REQUIRE_NO_SKIPS=1 (as CI sets) every skip is a failure, at collection too (a
module-level `pytest.importorskip` of a missing package), so nothing is left out silently."""

from __future__ import annotations

import importlib
import os
import pathlib
import shutil
import subprocess
from typing import List

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]

#: Set to 1 to make every skip a failure.
REQUIRE_NO_SKIPS = "SPACEARM_REQUIRE_NO_SKIPS"


def _skips_fail() -> bool:
    return os.environ.get(REQUIRE_NO_SKIPS) == "1"


def _as_failure(report) -> None:
    """Turns a skipped report into a failed one that says why it was skipped."""
    reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
    report.outcome = "failed"
    report.longrepr = f"skipped, and {REQUIRE_NO_SKIPS}=1 makes a skip a failure: {reason}"


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if report.skipped and _skips_fail() and not hasattr(report, "wasxfail"):
        _as_failure(report)


@pytest.hookimpl(hookwrapper=True)
def pytest_make_collect_report(collector):
    outcome = yield
    report = outcome.get_result()
    if report.skipped and _skips_fail():
        _as_failure(report)


def optional(name: str):
    """The module `name` if it is installed, else None; with SPACEARM_REQUIRE_NO_SKIPS=1 a
    missing one fails the test (its code path must run)."""
    try:
        return importlib.import_module(name)
    except ImportError as e:
        if _skips_fail():
            pytest.fail(f"{name} is not installed and {REQUIRE_NO_SKIPS}=1: {e}")
        return None

#: A short Case 3 (2 s of the paper's 20 s, every sample): quick, and it still crosses the
#: controllers' reaching phase.
SHORT = {"sim.duration": 2}


def _cli_candidates() -> List[pathlib.Path]:
    if os.environ.get("SPACEARM_CLI"):
        return [pathlib.Path(os.environ["SPACEARM_CLI"])]
    targets = []
    if os.environ.get("CARGO_TARGET_DIR"):
        targets.append(pathlib.Path(os.environ["CARGO_TARGET_DIR"]))
    targets.append(REPO / "target")
    return [t / p / "spacearm" for t in targets for p in ("release", "debug")]


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `spacearm` binary: $SPACEARM_CLI, else the newest in the cargo target dir.

    Missing, the tests that need it are skipped, unless SPACEARM_REQUIRE_CLI=1 (as
    scripts/python-tests.sh sets) makes that a failure.
    """
    found = [p for p in _cli_candidates() if p.is_file()]
    if not found:
        message = "no `spacearm` binary: build it with `cargo build -p spacearm-cli` or set SPACEARM_CLI"
        if os.environ.get("SPACEARM_REQUIRE_CLI") == "1":
            pytest.fail(message)
        pytest.skip(message)
    return max(found, key=lambda p: p.stat().st_mtime)


def run_cli(cli: pathlib.Path, *args: str) -> subprocess.CompletedProcess:
    """Runs the command, capturing its output."""
    return subprocess.run(
        [str(cli), *args], capture_output=True, text=True, timeout=600, check=False
    )


@pytest.fixture
def tmp(tmp_path: pathlib.Path) -> pathlib.Path:
    """A scratch folder (removed afterwards by pytest)."""
    yield tmp_path
    shutil.rmtree(tmp_path, ignore_errors=True)


@pytest.fixture(scope="module")
def cluster():
    """A Dask client of a 2-worker LocalCluster (one thread each, in processes), for a module."""
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as c, distributed.Client(c) as client:
        yield client
