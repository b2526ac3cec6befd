"""Controllers written in Python run in the Rust simulator beside the built-in ones."""

from __future__ import annotations

import csv

import numpy as np
import pytest

import spacearm
from conftest import SHORT


def _pd_scenario():
    """Case 3 for 2 s with the built-in computed-torque PD as its only controller."""
    s = spacearm.scenario("case3", set=SHORT)
    s["controllers"] = [{"label": "PD", "kind": "computed_torque_pd"}]
    return s


class PythonPD:
    """docs/SPEC.md §3's baseline, tau = D0 (qddot_d - Kd edot - Kp e) + H0 qdot, in Python."""

    label = "Python PD"

    def __init__(self, scenario, kp=25.0, kd=10.0):
        self.nominal = spacearm.model(scenario, nominal=True)
        self.kp, self.kd = kp, kd
        self.resets = 0

    def reset(self):
        self.resets += 1

    def update(self, t, q, qdot, q_d, qdot_d, qddot_d):
        d0, h0 = self.nominal.mass_and_coriolis(q, qdot)
        v = qddot_d - self.kd * (qdot - qdot_d) - self.kp * (q - q_d)
        return d0 @ v + h0 @ qdot


def test_python_pd_reproduces_the_builtin_pd():
    scenario = _pd_scenario()
    pd = PythonPD(scenario)
    results = spacearm.run(scenario, controller=pd)
    assert list(results) == ["PD", "Python PD"]
    assert pd.resets == 1
    builtin, ours = results["PD"], results["Python PD"]
    assert ours.kind == "python" and ours.status == "ok"
    assert np.array_equal(ours.t, builtin.t)
    for name in ("q", "qdot", "e", "tau"):
        a, b = getattr(ours, name), getattr(builtin, name)
        assert a.shape == b.shape
        assert np.max(np.abs(a - b)) <= 1e-12, name
    for metric in spacearm.METRICS:
        for a, b in zip(ours.metrics[metric], builtin.metrics[metric]):
            assert (a is None) == (b is None), metric
            if a is not None:
                assert a == pytest.approx(b, rel=1e-9, abs=1e-12), metric


def test_python_controller_is_compared_beside_the_scenarios_and_written(tmp):
    pd = PythonPD("case3")
    results = spacearm.run("case3", set=SHORT, controller=pd, out=tmp / "out", jobs=2)
    assert list(results) == ["NFTSMC", "NFTSMC-WNN", "Python PD"]
    with open(tmp / "out" / "summary.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["label"] for r in rows if r["controller"] == "python"] == ["Python PD"] * 3
    assert (tmp / "out" / "Python_PD" / "timeseries.parquet").is_file()
    only = spacearm.run("case3", set=SHORT, controller=pd, builtins=False, label="mine")
    assert list(only) == ["mine"]
    assert np.array_equal(only["mine"].q, results["Python PD"].q)


class Boom:
    """Fails on its tenth call."""

    def __init__(self):
        self.calls = 0

    def update(self, t, q, qdot, q_d, qdot_d, qddot_d):
        self.calls += 1
        if self.calls == 10:
            raise ZeroDivisionError("boom at call 10")
        return np.zeros(3)


def test_an_exception_is_raised_with_its_traceback():
    with pytest.raises(ZeroDivisionError, match="boom at call 10") as info:
        spacearm.run("case3", set=SHORT, controller=Boom())
    assert any(entry.name == "update" for entry in info.traceback)


def test_an_exception_can_stop_the_run_instead():
    every = {**SHORT, "record.every": 1}
    results = spacearm.run("case3", set=every, controller=Boom(), on_error="stop")
    run = results["Boom"]
    assert run.status == "stopped"
    assert run.stop.kind == "python"
    assert run.stop.time == pytest.approx(9e-4)
    assert "ZeroDivisionError: boom at call 10" in run.stop.traceback
    assert "ZeroDivisionError" in run.stop.message
    assert run.t[-1] == pytest.approx(8e-4)  # the last sample whose torque came
    assert results["NFTSMC-WNN"].status == "ok"


def test_a_wrong_torque_is_an_error():
    class Short:
        def update(self, *args):
            return [1.0, 2.0]

    with pytest.raises(ValueError, match="2 torques, expected 3"):
        spacearm.run("case3", set=SHORT, controller=Short(), builtins=False)

    class NotNumbers:
        def update(self, *args):
            return "abc"

    with pytest.raises(TypeError):
        spacearm.run("case3", set=SHORT, controller=NotNumbers(), builtins=False)


def test_a_non_finite_torque_stops_the_run_like_any_controller():
    class Nan:
        def update(self, t, *args):
            return np.array([0.0, np.nan if t > 0.01 else 0.0, 0.0])

    run = spacearm.run("case3", set=SHORT, controller=Nan(), builtins=False)["Nan"]
    assert run.status == "stopped"
    assert run.stop.kind == "non_finite"
    assert (run.stop.quantity, run.stop.coordinate) == ("tau", 1)


def test_bad_controllers_and_labels():
    with pytest.raises(TypeError, match="update"):
        spacearm.run("case3", set=SHORT, controller=object())
    with pytest.raises(spacearm.ScenarioError, match="NFTSMC"):
        spacearm.run("case3", set=SHORT, controller=Boom(), label="NFTSMC")
    with pytest.raises(ValueError, match="on_error"):
        spacearm.run("case3", set=SHORT, controller=Boom(), on_error="ignore")


def test_inputs_are_fresh_arrays_of_the_state():
    seen = []

    class Spy:
        def update(self, t, q, qdot, q_d, qdot_d, qddot_d):
            seen.append((t, q, qdot, q_d, qdot_d, qddot_d))
            return np.zeros(3)

    run = spacearm.run("case3", set={"sim.duration": 0.01, "record.every": 1}, controller=Spy(), builtins=False)["Spy"]
    assert len(seen) == len(run.t) - 1  # no update at the final sample
    for k, (t, q, qdot, q_d, *_rest) in enumerate(seen):
        assert isinstance(t, float) and t == run.t[k]
        assert isinstance(q, np.ndarray) and q.shape == (3,) and q.dtype == np.float64
        assert np.array_equal(q, run.q[k]) and np.array_equal(qdot, run.qdot[k])
        assert np.array_equal(q - q_d, run.e[k])
