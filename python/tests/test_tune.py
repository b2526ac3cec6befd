"""Gain tuning from Python: `spacearm.tune` writes the command's bytes (from a file and from a
dict), through a Dask LocalCluster too whatever the chunks per generation; a bad tune file is a
ScenarioError naming the key; an interrupted journal is refused, then resumed to the same bytes
(by the package and by the command)."""

from __future__ import annotations

import filecmp

import numpy as np
import pytest

import spacearm
from spacearm import _spacearm
from conftest import run_cli

#: A tiny robust tune: 3 generations (the starting gains, then 2 of 4 CMA-ES candidates) on
#: 2 draws of kappa, 0.2 s runs, validated on 2 fresh draws.
TUNE = {
    "scenario": "case3",
    "controller": "NFTSMC-WNN",
    "budget": 9,
    "population": 4,
    "seed": 5,
    "draws": 2,
    "validation_draws": 2,
    "objective": [
        {"metric": "rmse", "reduce": "sum"},
        {"metric": "energy", "weight": 1e-3},
    ],
    "set": {"sim.duration": 0.2, "metrics.window": [0.05, 0.2]},
    "parameters": [
        {"key": "nominal.kappa", "distribution": {"kind": "uniform", "low": 0.6, "high": 1.0}}
    ],
    "keys": [
        {"key": "controllers.NFTSMC-WNN.surface.b1", "low": 0.2, "high": 5.0, "scale": "log"},
        {"key": "controllers.NFTSMC-WNN.wnn.n_hat_initial", "low": 5.0, "high": 60.0},
    ],
}

TUNE_TOML = """\
scenario = "case3"
controller = "NFTSMC-WNN"
budget = 9
population = 4
seed = 5
draws = 2
validation_draws = 2
objective = [{ metric = "rmse", reduce = "sum" }, { metric = "energy", weight = 1e-3 }]
[set]
"sim.duration" = 0.2
"metrics.window" = [0.05, 0.2]
[[parameters]]
key = "nominal.kappa"
distribution = { kind = "uniform", low = 0.6, high = 1.0 }
[[keys]]
key = "controllers.NFTSMC-WNN.surface.b1"
low = 0.2
high = 5.0
scale = "log"
[[keys]]
key = "controllers.NFTSMC-WNN.wnn.n_hat_initial"
low = 5.0
high = 60.0
"""


def same_folders(a, b):
    """Every file of two result folders (figures included) has the same bytes."""
    names = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    assert names == sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    assert "evaluations.csv" in {str(n) for n in names}
    for name in names:
        assert filecmp.cmp(a / name, b / name, shallow=False), f"{name}: {a} vs {b}"


@pytest.fixture(scope="module")
def command_tune(cli, tmp_path_factory):
    """The tiny tune's file and the folder `spacearm tune` writes for it."""
    tmp = tmp_path_factory.mktemp("tune")
    file = tmp / "tune.toml"
    file.write_text(TUNE_TOML)
    done = run_cli(cli, "tune", str(file), "--out", str(tmp / "cli"), "-j", "2", "-q")
    assert done.returncode == 0, done.stderr
    return file, tmp / "cli"


def test_the_package_writes_the_command_bytes(command_tune, tmp):
    file, expected = command_tune
    result = spacearm.tune(file, out=tmp / "py", jobs=1, arrow=False)
    same_folders(expected, tmp / "py")
    assert not (tmp / "py.journal").exists()
    # A dict with the file's content is the same tune.
    spacearm.tune(TUNE, out=tmp / "dict", arrow=False)
    same_folders(expected, tmp / "dict")

    # The result object says what the files say.
    ev = result.evaluations
    assert len(result) == 9
    assert list(ev["evaluation"]) == list(range(9))
    assert list(ev["generation"]) == [0, 1, 1, 1, 1, 2, 2, 2, 2]
    ok = ev["status"] == "ok"
    best = int(np.argmin(np.where(ok, ev["objective"], np.inf)))
    assert result.best_evaluation == best
    assert result.best_objective == ev["objective"][best]
    assert result.best == {k: ev[k][best] for k in result.keys}
    assert np.all(np.diff(ev["best"][~np.isnan(ev["best"])]) <= 0)
    # Each ok evaluation's objective is the mean of its two draws' (the default statistic).
    for i in np.flatnonzero(ok):
        assert ev["objective"][i] == pytest.approx((ev["draw0"][i] + ev["draw1"][i]) / 2, rel=1e-12)
    csv = (expected / "evaluations.csv").read_text().splitlines()
    header = csv[0].split(",")
    row = dict(zip(header, csv[1 + best].split(",")))
    assert float(row["objective"]) == result.best_objective
    v = result.validation
    assert v is not None and v.note == "2 fresh draws"
    lines = (expected / "validation.csv").read_text().splitlines()
    assert lines[-1] == f"mean,{lines[-1].split(',')[1]},{lines[-1].split(',')[2]}"
    assert float(lines[-1].split(",")[1]) == v.start
    assert float(lines[-1].split(",")[2]) == v.tuned
    assert v.improvement == pytest.approx(100 * (v.start - v.tuned) / v.start, rel=1e-12)
    assert result.best_toml == (expected / "best.toml").read_text()
    assert result.summary_md == (expected / "summary.md").read_text()
    assert result.paths["evaluations.csv"] == tmp / "py" / "evaluations.csv"
    assert set(result.paths) >= {"evaluations.parquet", "best.toml", "validation.csv", "figures"}

    # Without `out`, nothing is written and the result is the same.
    again = spacearm.tune(file, arrow=False)
    assert again.out is None and again.paths == {}
    assert again.best == result.best and again.summary_md == result.summary_md


@pytest.mark.parametrize("chunks", [1, 3])
def test_dask_gives_the_command_bytes(command_tune, cluster, tmp, chunks):
    file, expected = command_tune
    # Absolute paths, as a cluster needs (here the file's own).
    result = spacearm.tune(
        file.resolve(), out=tmp / "dask", client=cluster, chunks=chunks, jobs=1, arrow=False
    )
    same_folders(expected, tmp / "dask")
    assert len(result) == 9


def test_chunks_needs_a_client(command_tune):
    with pytest.raises(ValueError, match="client"):
        spacearm.tune(command_tune[0], chunks=2)


@pytest.mark.parametrize(
    "change, key",
    [
        (("budget = 9", "budget = 0"), "budget"),
        (("low = 0.2", "low = 7.0"), "keys[0]"),
        (("metric = \"rmse\"", "metric = \"rsme\""), "rsme"),
        (("controllers.NFTSMC-WNN.surface.b1", "controllers.NFTSMC-WNN.surface.bogus"), "bogus"),
    ],
)
def test_a_bad_tune_file_is_the_command_error(cli, tmp, change, key):
    file = tmp / "bad.toml"
    file.write_text(TUNE_TOML.replace(*change, 1))
    done = run_cli(cli, "tune", str(file), "--out", str(tmp / "cli"), "-q")
    assert done.returncode == 2, done.stderr
    with pytest.raises(spacearm.ScenarioError) as raised:
        spacearm.tune(file, out=tmp / "py")
    message = str(raised.value)
    assert key in message and str(file) in message
    assert message in done.stderr
    assert not (tmp / "py").exists() and not (tmp / "py.journal").exists()


class Interrupt(Exception):
    pass


def test_an_interrupted_journal_is_refused_then_resumed(command_tune, cli, tmp):
    file, expected = command_tune

    def runs_two_generations(identity, validation, generation, tasks):
        # The tune's runs, as a cluster worker makes them, until generation 2 starts.
        if generation >= 2:
            raise Interrupt(f"stopped before generation {generation}")
        return [_spacearm.tune_tasks(str(file), validation, tasks, 1)]

    for out in ("py", "cli"):
        with pytest.raises(Interrupt, match="generation 2"):
            _spacearm.tune(str(file), 1, str(tmp / out), False, False, True, runs_two_generations)
        journal = tmp / f"{out}.journal"
        # The header and the 5 evaluations' 2 runs each of generations 0 and 1.
        assert len(journal.read_text().splitlines()) == 1 + 5 * 2
        assert not (tmp / out).exists()

    with pytest.raises(spacearm.ScenarioError, match="holds 10 finished run.*resume=True"):
        spacearm.tune(file, out=tmp / "py")
    spacearm.tune(file, out=tmp / "py", resume=True)
    same_folders(expected, tmp / "py")
    assert not (tmp / "py.journal").exists()

    # The command resumes the package's journal to the same bytes.
    done = run_cli(cli, "tune", str(file), "--out", str(tmp / "cli"), "--resume", "-q")
    assert done.returncode == 0, done.stderr
    same_folders(expected, tmp / "cli")

    # fresh=True discards a journal.
    with pytest.raises(Interrupt):
        _spacearm.tune(str(file), 1, str(tmp / "f"), False, False, True, runs_two_generations)
    spacearm.tune(file, out=tmp / "f", fresh=True)
    same_folders(expected, tmp / "f")


def test_rows_of_another_tune_are_refused(command_tune):
    file, _ = command_tune
    other = dict(TUNE, seed=6)
    # Generation 0 is the same candidate in both tunes, but the identities differ.
    foreign = _spacearm.tune_tasks(other, False, [(0, [1.0, 10.0], 0)], 1)

    def wrong(identity, validation, generation, tasks):
        return [foreign]

    with pytest.raises(spacearm.ScenarioError, match="another tune"):
        _spacearm.tune(str(file), 1, None, False, False, True, wrong)
