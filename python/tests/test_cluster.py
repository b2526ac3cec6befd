"""Sweeps beyond one machine: a seeded Monte Carlo run locally, as shards merged by the command,
and on a Dask LocalCluster gives the same bytes; a worker killed mid-sweep changes nothing; a
merge of the wrong shards is refused and writes nothing."""

from __future__ import annotations

import filecmp
import os
import signal
import threading
import time

import pytest

import spacearm
from conftest import run_cli

distributed = pytest.importorskip("dask.distributed")

TABLES = ("runs.csv", "runs.parquet", "summary.csv", "summary.json")


def sweep_toml(runs: int, duration: float) -> str:
    return f"""\
scenario = "case3"
mode = "monte_carlo"
runs = {runs}
seed = 11
[set]
"sim.duration" = {duration}
"metrics.window" = [{duration / 4}, {duration}]
[[parameters]]
key = "nominal.kappa"
distribution = {{ kind = "uniform", low = 0.6, high = 1.0 }}
[[parameters]]
key = "controllers.*.reaching.eps"
values = [0.2, 0.5, 1.0]
"""


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
    ) as c, distributed.Client(c) as client:
        yield client


def same_tables(a, b):
    for name in TABLES:
        assert filecmp.cmp(a / name, b / name, shallow=False), f"{name}: {a} vs {b}"


def test_local_shards_and_dask_give_the_same_bytes(cli, cluster, tmp):
    file = tmp / "mc.toml"
    file.write_text(sweep_toml(40, 0.2))
    done = run_cli(cli, "sweep", str(file), "--out", str(tmp / "local"), "-j", "2", "-q")
    assert done.returncode == 0, done.stderr
    for i in (1, 2, 3):
        done = run_cli(cli, "sweep", str(file), "--shard", f"{i}/3", "--out", str(tmp / f"s{i}"), "-q")
        assert done.returncode == 0, done.stderr
    shards = [str(tmp / f"s{i}") for i in (3, 1, 2)]
    done = run_cli(cli, "sweep-merge", *shards, "--out", str(tmp / "merged"), "-q")
    assert done.returncode == 0, done.stderr
    result = spacearm.sweep(file, client=cluster, out=tmp / "dask", jobs=1, arrow=False)
    assert len(result) == 40
    same_tables(tmp / "local", tmp / "merged")
    same_tables(tmp / "local", tmp / "dask")

    # Without a client, the package's own sweep gives the same tables too.
    spacearm.sweep(file, out=tmp / "package", arrow=False)
    same_tables(tmp / "local", tmp / "package")


def test_a_killed_worker_does_not_change_the_result(cli, cluster, tmp):
    file = tmp / "mc.toml"
    file.write_text(sweep_toml(24, 2.0))
    done = run_cli(cli, "sweep", str(file), "--out", str(tmp / "local"), "-j", "2", "-q")
    assert done.returncode == 0, done.stderr

    outcome = {}

    def sweep():
        try:
            spacearm.sweep(file, client=cluster, out=tmp / "dask", jobs=1, shards=12)
            outcome["ok"] = True
        except Exception as e:  # reported below
            outcome["error"] = e

    runner = threading.Thread(target=sweep)
    runner.start()
    # Kill one worker process (SIGKILL) once the shards are running; the nanny starts a new
    # one and the scheduler reruns the lost tasks.
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        processing = cluster.processing()
        if any(processing.values()):
            break
        time.sleep(0.05)
    time.sleep(0.3)
    pids = cluster.run(os.getpid)
    victim = sorted(pids.values())[0]
    os.kill(victim, signal.SIGKILL)
    runner.join(timeout=300)
    assert not runner.is_alive(), "the sweep did not finish"
    assert outcome.get("ok"), outcome.get("error")
    same_tables(tmp / "local", tmp / "dask")


def test_merging_the_wrong_shards_is_refused_and_writes_nothing(tmp):
    spec = str(tmp / "mc.toml")
    (tmp / "mc.toml").write_text(sweep_toml(9, 0.1))
    (tmp / "other.toml").write_text(sweep_toml(9, 0.1).replace("seed = 11", "seed = 12"))
    shard = [spacearm._spacearm.sweep_shard(spec, i, 3, 1) for i in (1, 2, 3)]
    other = spacearm._spacearm.sweep_shard(str(tmp / "other.toml"), 3, 3, 1)
    cases = {
        "missing": [shard[0], shard[1]],
        "twice": [shard[0], shard[1], shard[2], shard[1]],
        "another sweep": [shard[0], shard[1], other],
    }
    for name, texts in cases.items():
        out = tmp / f"out-{name.replace(' ', '-')}"
        with pytest.raises(spacearm.ScenarioError) as e:
            spacearm._spacearm.sweep_merge(spec, texts, str(out))
        assert not out.exists(), name
        message = str(e.value)
        expected = {
            "missing": "run(s) missing: ",
            "twice": "given 2 times",
            "another sweep": "rows of another sweep",
        }[name]
        assert expected in message, message
    merged = spacearm._spacearm.sweep_merge(spec, shard, str(tmp / "ok"))
    assert (tmp / "ok" / "runs.csv").is_file()
    assert merged
