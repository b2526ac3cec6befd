"""The Python package's overhead figures, measured alternately (best of REPEATS each):

1. a Python controller's run of Case 3 (the computed-torque PD of python/examples, alone, 200,000
   control samples at the preset's settings), and
2. `spacearm.run("case3")` against the command `spacearm run case3 --out DIR --no-plots`, both
   on one thread (`jobs=1` / `--jobs 1`), both writing the result files.

Usage: python bench/python/overhead.py PATH/TO/spacearm [REPEATS]
Build both optimised first (pip install ./python; cargo build --release -p spacearm-cli).
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time

import spacearm


class PythonPD:
    """docs/SPEC.md §3's computed-torque PD, tau = D0 (qddot_d - Kd edot - Kp e) + H0 qdot."""

    label = "Python PD"

    def __init__(self, scenario, kp=25.0, kd=10.0):
        self.nominal = spacearm.model(scenario, nominal=True)
        self.kp, self.kd = kp, kd

    def reset(self):
        pass

    def update(self, t, q, qdot, q_d, qdot_d, qddot_d):
        d0, h0 = self.nominal.mass_and_coriolis(q, qdot)
        return d0 @ (qddot_d - self.kd * (qdot - qdot_d) - self.kp * (q - q_d)) + h0 @ qdot


def best(f, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    cli = sys.argv[1]
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    case3 = spacearm.scenario("case3")
    samples = round(case3["sim"]["duration"] / case3["sim"]["control_period"])

    def python_controller():
        # builtins=False: the Python controller's run alone.
        r = spacearm.run("case3", jobs=1, controller=PythonPD("case3"), builtins=False)
        assert r["Python PD"].status == "ok", r["Python PD"].status

    with tempfile.TemporaryDirectory() as tmp:
        def library():
            spacearm.run("case3", jobs=1, out=f"{tmp}/py")

        def command():
            subprocess.run(
                [cli, "run", "case3", "--out", f"{tmp}/cli", "--jobs", "1", "--no-plots", "-q"],
                check=True,
            )

        py_ctrl, lib, cmd = [], [], []
        for _ in range(repeats):  # alternately
            py_ctrl.append(best(python_controller, 1))
            lib.append(best(library, 1))
            cmd.append(best(command, 1))
    print(f"Python controller, Case 3 alone ({samples} samples): {min(py_ctrl):.3f} s "
          f"({min(py_ctrl) / samples * 1e6:.2f} us per sample)")
    print(f"spacearm.run('case3', jobs=1, out=...): {min(lib):.3f} s")
    print(f"spacearm run case3 --jobs 1 --no-plots: {min(cmd):.3f} s")
    print(f"library / command: {min(lib) / min(cmd):.3f}")


if __name__ == "__main__":
    main()
