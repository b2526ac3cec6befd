"""The skip guard of conftest.py can fail: with SPACEARM_REQUIRE_NO_SKIPS=1 a skip inside a test,
a module-level `pytest.importorskip` of a missing package and `optional` of one each fail the
run; without it the same files skip (listed by `-rs`) and pass. Each runs in a pytest of its own,
on a scratch folder holding a copy of conftest.py and the test file."""

from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
MISSING = "spacearm_a_module_that_is_not_installed"
GUARD = "makes a skip a failure"

TESTS = f"""
import pytest
from conftest import optional

def test_skips_itself():
    pytest.skip("skipped on purpose")

def test_needs_a_missing_package():
    if optional("{MISSING}") is None:
        pytest.skip("{MISSING} is missing")

def test_runs():
    pass
"""

COLLECTED = f"""
import pytest
pytest.importorskip("{MISSING}")

def test_never_collected():
    pass
"""


def _pytest(folder: pathlib.Path, text: str, require: bool) -> subprocess.CompletedProcess:
    """Runs pytest on a folder holding conftest.py and one test file, `text`."""
    shutil.copy(HERE / "conftest.py", folder / "conftest.py")
    (folder / "test_skips.py").write_text(text)
    env = {k: v for k, v in os.environ.items() if k != "SPACEARM_REQUIRE_NO_SKIPS"}
    if require:
        env["SPACEARM_REQUIRE_NO_SKIPS"] = "1"
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-rs", "-p", "no:cacheprovider", "."],
        cwd=folder,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )


def test_without_the_flag_the_skips_are_listed_and_pass(tmp):
    out = _pytest(tmp, TESTS, require=False)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "1 passed, 2 skipped" in out.stdout, out.stdout
    # -rs names each skip with its reason.
    assert "skipped on purpose" in out.stdout and f"{MISSING} is missing" in out.stdout, out.stdout
    assert GUARD not in out.stdout, out.stdout
    out = _pytest(tmp, COLLECTED, require=False)
    # 5: pytest's "no tests collected", the whole module skipped; nothing failed.
    assert out.returncode == 5, out.stdout + out.stderr
    assert "1 skipped" in out.stdout and f"could not import '{MISSING}'" in out.stdout, out.stdout


def test_with_the_flag_every_skip_fails(tmp):
    out = _pytest(tmp, TESTS, require=True)
    assert out.returncode != 0, out.stdout + out.stderr
    # The test that skips itself is failed by the guard, the one asking for a missing package
    # by `optional`; the test that runs still passes.
    assert f"{GUARD}: Skipped: skipped on purpose" in out.stdout, out.stdout
    assert f"{MISSING} is not installed" in out.stdout, out.stdout
    assert out.stdout.splitlines()[-1].startswith("2 failed, 1 passed in"), out.stdout
    # A module-level importorskip fails at collection.
    out = _pytest(tmp, COLLECTED, require=True)
    assert out.returncode != 0, out.stdout + out.stderr
    assert f"{GUARD}: Skipped: could not import '{MISSING}'" in out.stdout, out.stdout
    assert out.stdout.splitlines()[-1].startswith("1 error in"), out.stdout
