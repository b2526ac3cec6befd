"""Sweeps beyond one machine: a seeded Monte Carlo run locally, as shards merged by the command,
and on a Dask LocalCluster gives the same bytes; a worker killed mid-sweep changes nothing; a
merge of the wrong shards is refused and writes nothing."""

from __future__ import annotations

import filecmp
import os
import signal
import threading
import time

import numpy as np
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


def _lost_and_rerun(client) -> set:
    """The tasks the scheduler took back from a worker that went away (processing -> released)
    and then finished elsewhere (processing -> memory), from its transition log."""
    log = client.run_on_scheduler(lambda dask_scheduler: [(t.key, t.start, t.finish) for t in dask_scheduler.transition_log])
    lost = {key for key, start, finish in log if (start, finish) == ("processing", "released")}
    finished = {key for key, start, finish in log if (start, finish) == ("processing", "memory")}
    return lost & finished


def test_a_killed_worker_does_not_change_the_result(cli, cluster, tmp):
    file = tmp / "mc.toml"
    file.write_text(sweep_toml(24, 2.0))
    done = run_cli(cli, "sweep", str(file), "--out", str(tmp / "local"), "-j", "2", "-q")
    assert done.returncode == 0, done.stderr
    assert not _lost_and_rerun(cluster), "no task was lost before the kill"

    outcome = {}

    def sweep():
        try:
            spacearm.sweep(file, client=cluster, out=tmp / "dask", jobs=1, shards=12)
            outcome["ok"] = True
        except Exception as e:  # reported below
            outcome["error"] = e

    runner = threading.Thread(target=sweep)
    runner.start()
    # The marker: a worker holding shard tasks. Kill that worker's process (SIGKILL) then; the
    # nanny starts a new one and the scheduler reruns what it held. The sweep's own end bounds
    # the wait.
    while True:
        assert runner.is_alive(), f"the sweep ended before a worker could be killed: {outcome}"
        busy = sorted(worker for worker, keys in cluster.processing().items() if keys)
        if busy:
            break
        time.sleep(0.01)
    pids = cluster.run(os.getpid)
    os.kill(pids[busy[0]], signal.SIGKILL)
    runner.join(timeout=600)  # a hang guard: the sweep takes seconds
    assert not runner.is_alive(), "the sweep did not finish"
    assert outcome.get("ok"), outcome.get("error")
    # The kill cost the scheduler at least one task, which ran again to the end elsewhere.
    assert _lost_and_rerun(cluster), "no task was lost and rerun"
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
    # The right shards merge to what the whole sweep gives, in memory and on disk.
    whole = spacearm._spacearm.sweep(spec, 1, str(tmp / "whole"))
    def plain(values):
        # A column with every row valid has no validity mask (None): compared as such.
        if values is None:
            return None
        return [None if isinstance(v, float) and v != v else v for v in np.asarray(values).tolist()]

    assert [c[0] for c in merged["runs"]] == [c[0] for c in whole["runs"]]
    for (name, ours, ours_valid), (_, theirs, theirs_valid) in zip(merged["runs"], whole["runs"]):
        assert plain(ours) == plain(theirs), name
        assert plain(ours_valid) == plain(theirs_valid), name
    numbers = plain(merged["runs"][0][1])
    assert merged["runs"][0][0] == "run" and len(numbers) == 9 == len(set(numbers)), numbers
    for name in ("runs.csv", "summary.csv", "summary.json"):
        assert filecmp.cmp(tmp / "ok" / name, tmp / "whole" / name, shallow=False), name
