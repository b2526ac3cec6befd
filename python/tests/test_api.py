"""The package's surface: presets, scenarios as dicts, overrides, Results and Run."""

from __future__ import annotations

import numpy as np
import pytest

import spacearm
from conftest import SHORT, optional


def test_presets():
    names = spacearm.presets()
    assert "case3" in names and "open-loop" in names


def test_scenario_is_a_complete_editable_dict():
    s = spacearm.scenario("case3")
    assert s["name"] == "case3"
    assert s["sim"]["duration"] == 20.0
    assert [c["label"] for c in s["controllers"]] == ["NFTSMC", "NFTSMC-WNN"]
    s["sim"]["duration"] = 2.0
    from_dict = spacearm.run(s)
    from_name = spacearm.run("case3", set=SHORT)
    for label in from_name:
        assert np.array_equal(from_dict[label].q, from_name[label].q)
        assert from_dict[label].metrics == from_name[label].metrics


def test_overrides_as_dict_list_and_typed_values():
    a = spacearm.run("case3", set={"sim.duration": 0.5, "sim.integrator": "dopri5"}, jobs=1)
    b = spacearm.run("case3", set=["sim.duration=0.5", "sim.integrator=dopri5"])
    c = spacearm.run("case3", set={"sim.duration": "0.5", "sim.integrator": "dopri5"})
    for label in a:
        assert np.array_equal(a[label].columns["q1"], b[label].columns["q1"])
        assert np.array_equal(a[label].columns["q1"], c[label].columns["q1"])
    # DoPri5 ran, not RK4: RK4 evaluates the plant 4 times a step and never rejects one; DoPri5
    # evaluates it 6 times per attempted step plus once per control interval (the first stage,
    # after the torque changes; the last stage of a step is the next one's first within an
    # interval). The final sample starts no interval.
    rk4 = spacearm.run("case3", set={"sim.duration": 0.5}, jobs=1)
    for label in a:
        c, r = a[label].counters, rk4[label].counters
        assert (r["rejected_steps"], r["rhs_evaluations"]) == (0, 4 * r["plant_steps"]), r
        attempts = c["plant_steps"] + c["rejected_steps"]
        assert c["rhs_evaluations"] == 6 * attempts + (c["samples"] - 1), c
        assert c["rhs_evaluations"] != 4 * c["plant_steps"], c
    np_values = spacearm.run("case3", set={"sim.duration": np.float64(0.5), "initial.q": np.array([1.0, 2.0, 2.0])})
    assert np_values["NFTSMC"].q[0].tolist() == [1.0, 2.0, 2.0]


def test_results_is_a_mapping_in_scenario_order():
    r = spacearm.run("case3", set={"sim.duration": 0.2})
    assert len(r) == 2
    assert list(r) == list(r.keys()) == ["NFTSMC", "NFTSMC-WNN"]
    assert [run.label for run in r.values()] == list(r)
    assert "NFTSMC" in r and "PD" not in r
    with pytest.raises(KeyError, match="NFTSMC-WNN"):
        r["nope"]
    assert r.n == 3 and r.name == "case3"
    assert "[sim]" in r.scenario_toml
    assert len(r.summary()) == 6


def test_run_fields():
    run = spacearm.run("case3", set=SHORT)["NFTSMC-WNN"]
    assert run.kind == "nftsmc_wnn" and run.status == "ok" and run.stop is None
    assert list(run.metrics) == spacearm.METRICS
    assert all(len(v) == 3 for v in run.metrics.values())
    assert run.t[0] == 0.0 and run.t[-1] == 2.0
    assert list(run.columns)[:3] == ["t", "q0", "q1"]
    assert run.signal("w_norm").shape == (len(run.t), 3)
    with pytest.raises(KeyError, match="no column"):
        run.signal("nope")
    assert "NFTSMC-WNN" in repr(run)


def test_a_stopped_run_says_when_and_why():
    r = spacearm.run("case3", set={"sim.duration": 2, "sim.bounds.qdot": 0.5})
    stopped = [run for run in r.values() if run.status == "stopped"]
    assert stopped, "from rest, the controllers pass 0.5 rad/s early on"
    stop = stopped[0].stop
    assert stop.kind == "out_of_bounds" and stop.quantity == "qdot"
    assert stop.bound == 0.5 and abs(stop.value) > 0.5
    assert 0 < stop.time < 2 and isinstance(stop.coordinate, int)
    assert str(stop) == stop.message and stop.message.startswith(f"stopped at t = {stop.time} s")
    assert None in stopped[0].metrics["rmse"]
    assert stopped[0].t[-1] <= stop.time


def test_dataframes_when_installed():
    results = spacearm.run("case3", set={"sim.duration": 0.2})
    run = results["NFTSMC"]
    if optional("pandas") is None:
        with pytest.raises(ImportError, match="pip install pandas"):
            run.to_pandas()
        with pytest.raises(ImportError, match="pip install pandas"):
            results.to_pandas()
    else:
        summary, rows = results.to_pandas(), results.summary()
        assert list(summary.columns) == list(rows[0]) and len(summary) == len(rows)
        for name in summary.columns:
            # pandas holds a missing metric as NaN; the summary as None.
            got = [None if isinstance(v, float) and v != v else v for v in summary[name].tolist()]
            assert got == [r[name] for r in rows], name
        df = run.to_pandas()
        assert list(df.columns) == list(run.columns)
        assert len(df) == len(run.t)
        for name in run.columns:
            assert np.array_equal(df[name].to_numpy(), run.columns[name]), name
    if optional("polars") is None:
        with pytest.raises(ImportError, match="pip install polars"):
            run.to_polars()
    else:
        pl = run.to_polars()
        assert pl.columns == list(run.columns)
        for name in run.columns:
            assert np.array_equal(pl[name].to_numpy(), run.columns[name]), name


def test_reproduce_writes_the_report(tmp):
    index = spacearm.reproduce(
        tmp / "report",
        duration=0.2,
        sensitivity=False,
        robustness=False,
        tuning_budget=2,
        quiet=True,
    )
    assert index == tmp / "report" / "index.html"
    assert index.is_file()
    assert (tmp / "report" / "cases" / "case3" / "summary.csv").is_file()
    assert not (tmp / "report" / "robustness").exists()
    # The tuning study with the budget asked for: the paper's gains and one candidate.
    rows = (tmp / "report" / "tuning" / "evaluations.csv").read_text().splitlines()
    assert len(rows) == 3, rows
    assert 'id="tuning"' in index.read_text()
    spacearm.reproduce(
        tmp / "report", duration=0.2, sensitivity=False, robustness=False, tuning=False, quiet=True
    )
    assert not (tmp / "report" / "tuning").exists()
    assert "Skipped (<code>--no-tuning</code>)" in index.read_text()
    with pytest.raises(spacearm.ScenarioError, match="--duration"):
        spacearm.reproduce(tmp / "bad", duration=-1)
