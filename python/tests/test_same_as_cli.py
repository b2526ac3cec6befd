"""Results through Python equal the command's for the same scenario: metrics exactly, time
series to the last bit, and the result folder byte for byte."""

from __future__ import annotations

import csv
import filecmp
import math
import pathlib

import numpy as np
import pytest

import spacearm
from conftest import SHORT, run_cli


def _read_csv(path: pathlib.Path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def _number(text: str):
    # The files hold each number in its shortest round-trip form, so float() gives its bits back.
    return None if text == "" else float(text)


def _same(a, b) -> bool:
    if a is None or b is None:
        return a is b
    if math.isnan(a) and math.isnan(b):
        return True
    return a == b


@pytest.fixture(scope="module")
def both(cli, tmp_path_factory):
    """Case 3 for 2 s by the command (files) and by the package (objects and files)."""
    root = tmp_path_factory.mktemp("case3")
    by_cli = root / "cli"
    done = run_cli(cli, "run", "case3", "--set", "sim.duration=2", "--no-plots", "-q", "--out", str(by_cli))
    assert done.returncode == 0, done.stderr
    by_python = root / "python"
    results = spacearm.run("case3", set=SHORT, out=by_python)
    return by_cli, by_python, results


def test_metrics_equal_summary_csv_exactly(both):
    by_cli, _, results = both
    header, rows = _read_csv(by_cli / "summary.csv")
    assert header[4:-1] == spacearm.METRICS
    assert len(rows) == sum(r.n for r in results.values())
    for row in rows:
        record = dict(zip(header, row))
        run = results[record["label"]]
        assert run.kind == record["controller"]
        assert (run.status == "ok") == (record["status"] == "completed")
        i = int(record["coordinate"])
        for metric in spacearm.METRICS:
            assert _same(run.metrics[metric][i], _number(record[metric])), (run.label, metric, i)
        assert run.end_time == float(record["end_time"])


def test_time_series_equal_timeseries_csv_to_the_bit(both):
    by_cli, _, results = both
    for label, run in results.items():
        header, rows = _read_csv(by_cli / run.folder / "timeseries.csv")
        assert header == list(run.columns), label
        table = np.array([[float(x) for x in row] for row in rows])
        for j, name in enumerate(header):
            ours = run.columns[name]
            theirs = table[:, j]
            finite = np.isfinite(theirs)
            assert np.array_equal(np.isnan(ours), np.isnan(theirs)), (label, name)
            assert np.array_equal(
                ours[finite].view(np.uint64), theirs[finite].view(np.uint64)
            ), (label, name)


def test_time_series_equal_parquet_to_the_bit(both):
    pq = pytest.importorskip("pyarrow.parquet")
    by_cli, _, results = both
    for run in results.values():
        table = pq.read_table(by_cli / run.folder / "timeseries.parquet")
        assert table.column_names == list(run.columns)
        for name in table.column_names:
            theirs = table.column(name).to_numpy()
            assert np.array_equal(run.columns[name].view(np.uint64), theirs.view(np.uint64)), name


def test_out_writes_the_same_files_as_the_command(both):
    by_cli, by_python, _ = both
    cli_files = sorted(p.relative_to(by_cli) for p in by_cli.rglob("*") if p.is_file())
    py_files = sorted(p.relative_to(by_python) for p in by_python.rglob("*") if p.is_file())
    assert cli_files == py_files
    for rel in cli_files:
        assert filecmp.cmp(by_cli / rel, by_python / rel, shallow=False), rel


def test_arrays_are_the_recorded_columns(both):
    _, _, results = both
    run = results["NFTSMC-WNN"]
    n = results.n
    assert n == 3
    assert run.t.ndim == 1 and run.t.dtype == np.float64
    for name, prefix in [("q", "q"), ("qdot", "qdot"), ("e", "e"), ("tau", "tau")]:
        a = getattr(run, name)
        assert a.shape == (len(run.t), n)
        for i in range(n):
            assert np.array_equal(a[:, i], run.columns[f"{prefix}{i}"])


def test_show_is_scenario(cli):
    tomllib = pytest.importorskip("tomllib")
    done = run_cli(cli, "show", "case3", "--set", "sim.duration=2")
    assert done.returncode == 0, done.stderr
    assert spacearm.scenario("case3", set=SHORT) == tomllib.loads(done.stdout)


def test_task_metrics_equal_summary_csv_exactly(cli, tmp_path):
    by_cli = tmp_path / "cli"
    done = run_cli(
        cli, "run", "spatial-reach", "--set", "sim.duration=1", "--set", "metrics.window=[0.5, 1.0]",
        "--no-plots", "-q", "--out", str(by_cli),
    )
    assert done.returncode == 0, done.stderr
    results = spacearm.run("spatial-reach", set={"sim.duration": 1.0, "metrics.window": [0.5, 1.0]})
    header, rows = _read_csv(by_cli / "summary.csv")
    start = header.index("end_time") + 1
    assert header[start : start + len(spacearm.TASK_METRICS)] == spacearm.TASK_METRICS
    assert len(rows) == 28
    for row in rows:
        record = dict(zip(header, row))
        run = results[record["label"]]
        for metric in spacearm.TASK_METRICS:
            assert _same(run.task_metrics[metric], _number(record[metric])), (run.label, metric)
    # The package's summary rows carry the same task columns.
    for row, record in zip(results.summary(), rows):
        assert row["label"] == record[0]
        for metric in spacearm.TASK_METRICS:
            assert _same(row[metric], _number(record[header.index(metric)])), metric
