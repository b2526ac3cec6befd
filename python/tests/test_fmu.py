"""The FMUs of `spacearm export fmu` in FMPy, an independent FMI 2.0 importer: `validate_fmu`
finds nothing, and a co-simulation master stepping the plant and controller FMUs at the control
period reproduces `spacearm run` (joint angles to 1e-9 rad, torques to 1e-6 N·m), in the order
docs/fmi.md gives: read the plant, set the controller's inputs, read tau, set the plant's input,
step both."""

from __future__ import annotations

import csv
import ctypes
import pathlib

import pytest

from conftest import optional, run_cli


def _fmpy():
    fmpy = optional("fmpy")
    if fmpy is None:
        pytest.skip("fmpy is not installed (pip install fmpy)")
    return fmpy


def _export(cli, tmp: pathlib.Path, scenario: str, *unit: str) -> pathlib.Path:
    out = tmp / f"{scenario}-{'-'.join(u.strip('-') for u in unit)}.fmu"
    done = run_cli(cli, "export", "fmu", scenario, *unit, "--out", str(out))
    assert done.returncode == 0, done.stderr
    return out


class Slave:
    """One FMU instance in FMPy, with its value references by name and a log."""

    def __init__(self, path: pathlib.Path, name: str):
        fmpy = _fmpy()
        from fmpy.fmi2 import (
            FMU2Slave,
            fmi2CallbackFunctions,
            fmi2CallbackLoggerTYPE,
            fmi2CallbackAllocateMemoryTYPE,
            fmi2CallbackFreeMemoryTYPE,
        )
        from fmpy.logging import addLoggerProxy
        from fmpy import calloc, free

        self.description = fmpy.read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.description.modelVariables}
        self.step_size = float(self.description.defaultExperiment.stepSize)
        self.log = []

        def logger(_env, _name, status, _category, message):
            self.log.append((status, message.decode()))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(ctypes.byref(self.callbacks))
        unzipped = fmpy.extract(str(path))
        self.fmu = FMU2Slave(
            guid=self.description.guid,
            unzipDirectory=unzipped,
            modelIdentifier=self.description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(callbacks=self.callbacks)

    def init(self):
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def refs(self, names):
        """A C array of the value references of `names` and a buffer for their values."""
        n = len(names)
        return (ctypes.c_uint * n)(*[self.vr[x] for x in names]), (ctypes.c_double * n)(), n

    def get(self, refs):
        vr, buf, n = refs
        assert self.fmu.fmi2GetReal(self.fmu.component, vr, n, buf) == 0, self.log
        return buf

    def set(self, refs, values):
        vr, _, n = refs
        assert self.fmu.fmi2SetReal(self.fmu.component, vr, n, values) == 0, self.log

    def step(self, t, h):
        assert self.fmu.fmi2DoStep(self.fmu.component, t, h, 1) == 0, self.log


def _series(run_dir: pathlib.Path, label: str):
    with open(run_dir / label / "timeseries.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def _cosimulate(cli, tmp, scenario: str, label: str):
    """Runs `scenario` with the CLI and its plant and `label` FMUs in the master; returns the
    largest differences of q and tau over the recorded samples, and their count."""
    run_dir = tmp / "run"
    done = run_cli(cli, "run", scenario, "--out", str(run_dir), "--no-plots", "--quiet")
    assert done.returncode == 0, done.stderr
    rows = _series(run_dir, label)
    plant = Slave(_export(cli, tmp, scenario, "--plant"), "plant")
    controller = Slave(_export(cli, tmp, scenario, "--controller", label), "controller")
    n = sum(1 for v in controller.vr if v.startswith("tau"))
    q = [f"q{i}" for i in range(n)]
    state = q + [f"qdot{i}" for i in range(n)]
    tau = [f"tau{i}" for i in range(n)]
    plant_state, plant_tau = plant.refs(state), plant.refs(tau)
    ctrl_state, ctrl_tau = controller.refs(state), controller.refs(tau)
    tc = controller.step_size
    assert plant.step_size == tc
    stop = float(controller.description.defaultExperiment.stopTime)
    periods = round(stop / tc)
    every = round((float(rows[1]["t"]) - float(rows[0]["t"])) / tc)
    plant.init()
    controller.init()
    worst_q = worst_tau = 0.0
    compared = 0
    for k in range(periods + 1):
        x = plant.get(plant_state)
        recorded = k % every == 0
        if recorded:
            row = rows[k // every]
            assert float(row["t"]) == pytest.approx(k * tc, rel=1e-12, abs=1e-12)
            worst_q = max(worst_q, max(abs(x[i] - float(row[q[i]])) for i in range(n)))
        if k == periods:
            break
        controller.set(ctrl_state, x)
        u = controller.get(ctrl_tau)
        if recorded:
            worst_tau = max(worst_tau, max(abs(u[i] - float(row[tau[i]])) for i in range(n)))
            compared += 1
        plant.set(plant_tau, u)
        t = k * tc
        plant.step(t, tc)
        controller.step(t, tc)
    assert compared == len(rows) - 1
    print(f"{scenario} {label}: {compared} samples, max |q - q_run| = {worst_q:.3g} rad, "
          f"max |tau - tau_run| = {worst_tau:.3g} N·m")
    return worst_q, worst_tau, compared


@pytest.fixture(scope="module")
def fmus(cli, tmp_path_factory):
    _fmpy()
    tmp = tmp_path_factory.mktemp("fmus")
    return {
        "case3 NFTSMC-WNN": _export(cli, tmp, "case3", "--controller", "NFTSMC-WNN"),
        "case3 plant": _export(cli, tmp, "case3", "--plant"),
        "spatial-case3 NFTSMC": _export(cli, tmp, "spatial-case3", "--controller", "NFTSMC"),
        "spatial-case3 plant": _export(cli, tmp, "spatial-case3", "--plant"),
    }


@pytest.mark.parametrize(
    "which",
    ["case3 NFTSMC-WNN", "case3 plant", "spatial-case3 NFTSMC", "spatial-case3 plant"],
)
def test_fmpy_validate_fmu_reports_nothing(fmus, which):
    fmpy = _fmpy()
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(fmus[which])) == []


def test_the_case3_cosimulation_reproduces_spacearm_run(cli, tmp):
    worst_q, worst_tau, compared = _cosimulate(cli, tmp, "case3", "NFTSMC-WNN")
    assert compared == 20000  # 20 s, every 10th of 200 000 samples
    assert worst_q <= 1e-9, worst_q
    assert worst_tau <= 1e-6, worst_tau


def test_the_spatial_case3_cosimulation_reproduces_spacearm_run(cli, tmp):
    worst_q, worst_tau, compared = _cosimulate(cli, tmp, "spatial-case3", "NFTSMC")
    assert compared == 1000  # 10 s, every 10th of 10 000 samples
    assert worst_q <= 1e-9, worst_q
    assert worst_tau <= 1e-6, worst_tau


def test_bad_calls_are_errors_with_a_logged_message(fmus):
    _fmpy()
    from fmpy.fmi1 import FMICallException

    controller = Slave(fmus["case3 NFTSMC-WNN"], "controller")
    fmu, tc = controller.fmu, controller.step_size

    def refused(call, *args, message):
        with pytest.raises(FMICallException, match="error"):
            call(fmu.component, *args)
        assert message in controller.log[-1][1], controller.log
        fmu.fmi2Reset(fmu.component)

    # Stepping before initialisation: the state machine refuses it.
    refused(fmu.fmi2DoStep, 0.0, tc, 1, message="fmi2DoStep is not allowed in state Instantiated")
    controller.init()
    vr, _, _ = controller.refs(["q0"])
    refused(fmu.fmi2SetReal, vr, 1, (ctypes.c_double * 1)(float("nan")),
            message="q0 = NaN is not a finite number")
    controller.init()
    refused(fmu.fmi2DoStep, 0.0, 2 * tc, 1, message="is not the control period")
    # A wrong GUID: fmi2Instantiate returns null and says why.
    from fmpy.fmi2 import FMU2Slave

    other = FMU2Slave(
        guid="{00000000-0000-0000-0000-000000000000}",
        unzipDirectory=fmu.unzipDirectory,
        modelIdentifier="spacearm_fmu",
        instanceName="wrong",
    )
    with pytest.raises(Exception, match="Failed to instantiate"):
        other.instantiate(callbacks=controller.callbacks)
    assert "is not this FMU's GUID" in controller.log[-1][1], controller.log
