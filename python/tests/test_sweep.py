"""spacearm.sweep: the command's tables, from a file or a dict."""

from __future__ import annotations

import csv
import filecmp

import numpy as np
import pytest

import spacearm
from conftest import run_cli

SWEEP_TOML = """\
scenario = "case3"
[set]
"sim.duration" = 0.3
"metrics.window" = [0.1, 0.3]
[[parameters]]
key = "nominal.kappa"
values = [0.7, 0.9]
[[parameters]]
key = "controllers.NFTSMC-WNN.wnn.learning_rate"
values = [0.01, 0.05]
"""

SWEEP_DICT = {
    "scenario": "case3",
    "set": {"sim.duration": 0.3, "metrics.window": [0.1, 0.3]},
    "parameters": [
        {"key": "nominal.kappa", "values": [0.7, 0.9]},
        {"key": "controllers.NFTSMC-WNN.wnn.learning_rate", "values": [0.01, 0.05]},
    ],
}


@pytest.fixture(scope="module")
def by_cli(cli, tmp_path_factory):
    root = tmp_path_factory.mktemp("sweep")
    (root / "sweep.toml").write_text(SWEEP_TOML)
    done = run_cli(cli, "sweep", str(root / "sweep.toml"), "--out", str(root / "cli"), "-q", "-j", "2")
    assert done.returncode == 0, done.stderr
    return root


def test_file_and_dict_give_the_commands_tables(by_cli, tmp):
    from_file = spacearm.sweep(by_cli / "sweep.toml", out=tmp / "file", arrow=False)
    from_dict = spacearm.sweep(SWEEP_DICT, out=tmp / "dict", arrow=False, jobs=1)
    for name in ("runs.csv", "summary.csv", "summary.json", "runs.parquet"):
        assert filecmp.cmp(by_cli / "cli" / name, tmp / "file" / name, shallow=False), name
        assert filecmp.cmp(by_cli / "cli" / name, tmp / "dict" / name, shallow=False), name
    with open(by_cli / "cli" / "runs.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    for result in (from_file, from_dict):
        assert len(result) == 4
        assert result.keys == ["nominal.kappa", "controllers.NFTSMC-WNN.wnn.learning_rate"]
        assert list(result.runs)[:5] == ["run", "status", "error", *result.keys]
        assert list(result.runs["status"]) == [r["status"] for r in rows]
        for column in result.metric_columns:
            ours = result.runs[column]
            theirs = np.array([float(r[column]) if r[column] else np.nan for r in rows])
            assert np.array_equal(ours, theirs, equal_nan=True), column
        assert list(result.summary["column"]) == result.metric_columns


def test_a_dict_scenario_inside_a_sweep_dict():
    base = spacearm.scenario("case3", set={"sim.duration": 0.2})
    result = spacearm.sweep(
        {"scenario": base, "parameters": [{"key": "nominal.kappa", "values": [0.8, 1.0]}]},
        arrow=False,
    )
    assert list(result.runs["status"]) == ["ok", "ok"]
    assert list(result.runs["nominal.kappa"]) == [0.8, 1.0]


def test_arrow_tables_when_pyarrow_is_there():
    pa = pytest.importorskip("pyarrow")
    result = spacearm.sweep(
        {
            "scenario": "case3",
            "set": {"sim.duration": 0.2},
            "parameters": [{"key": "sim.bounds.q", "values": [1e-6, 10.0]}],
        },
        arrow=True,
    )
    assert isinstance(result.runs, pa.Table)
    assert result.runs.column("status").to_pylist() == ["stopped", "ok"]
    # A run that stopped before the window has nulls, not NaN, in its window metrics.
    assert result.runs.column("NFTSMC.rmse0").null_count == 1


def test_out_writes_the_commands_folder_with_its_figures(by_cli, tmp):
    spacearm.sweep(by_cli / "sweep.toml", out=tmp / "file", arrow=False)
    spacearm.sweep(by_cli / "sweep.toml", out=tmp / "bare", arrow=False, plots=False)
    cli_dir, py_dir = by_cli / "cli", tmp / "file"
    cli_files = sorted(p.relative_to(cli_dir) for p in cli_dir.rglob("*") if p.is_file())
    py_files = sorted(p.relative_to(py_dir) for p in py_dir.rglob("*") if p.is_file())
    assert cli_files == py_files
    figures = [p for p in cli_files if p.parts[0] == "figures"]
    assert len(figures) >= 4, cli_files
    for rel in cli_files:
        assert filecmp.cmp(cli_dir / rel, py_dir / rel, shallow=False), rel
    assert not (tmp / "bare" / "figures").exists()
