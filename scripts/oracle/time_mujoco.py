#!/usr/bin/env python3
"""Times MuJoCo's forward dynamics on a URDF robot, free floating, in the same state as
spacearm's criterion bench (crates/model/benches/spatial.rs):

    python scripts/oracle/time_mujoco.py [FILE.urdf] [--repeat R]

Prints microseconds per evaluation for
- mj_forward called from a Python loop (includes the binding's per-call overhead);
- mujoco.rollout with the Euler integrator: one mj_step per step, i.e. one mj_forward plus the
  state update, all in C (the fairest per-evaluation figure);
- mujoco.rollout with MuJoCo's RK4 integrator: four evaluations per step (compare with
  spacearm's `rk4_step`).
Each figure is the best and the median of R repeats (default 25) of S steps (default 4000, about
20 ms: the length of one of criterion's samples in the Rust bench, so that "best" means the same
on both sides when the host is loaded). The model is loaded as in compare.py (free
joint on the root, gravity, contacts, limits, springs and dampers off). One thread.
The last line is machine-readable for scripts/spatial-speed.sh.
"""

import argparse
import os
import time

import mujoco
import numpy as np
from mujoco import rollout

from compare import mujoco_model

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT = os.path.join(HERE, "..", "..", "examples", "robots", "satellite-7dof.urdf")


def bench_state(m, d):
    """The state of the Rust bench: base pose and twist, joint angles and rates, joint torques."""
    # Rotation vector (0.4, -0.3, 1.2) as a quaternion (w, x, y, z).
    theta = np.array([0.4, -0.3, 1.2])
    angle = np.linalg.norm(theta)
    quat = np.concatenate([[np.cos(angle / 2)], np.sin(angle / 2) * theta / angle])
    d.qpos[:3] = [0.3, -0.2, 0.1]
    d.qpos[3:7] = quat
    d.qvel[:3] = [0.02, -0.01, 0.015]
    d.qvel[3:6] = [0.03, -0.05, 0.04]
    n = m.nv - 6
    for k in range(n):
        d.qpos[7 + k] = 0.5 * np.sin(1.3 * k) + 0.3
        d.qvel[6 + k] = 0.3 * np.cos(0.7 * k + 1.0)
        d.qfrc_applied[6 + k] = 0.5 - 0.1 * k


def timed(f, repeat):
    """(best, median) wall-clock seconds of `repeat` calls of f."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("urdf", nargs="?", default=DEFAULT)
    ap.add_argument("--repeat", type=int, default=25)
    ap.add_argument("--steps", type=int, default=4000, help="steps (calls) per repeat")
    args = ap.parse_args()
    m = mujoco_model(args.urdf)
    m.opt.timestep = 1e-3
    d = mujoco.MjData(m)
    bench_state(m, d)
    mujoco.mj_forward(m, d)

    calls = args.steps
    def loop():
        for _ in range(calls):
            mujoco.mj_forward(m, d)
    loop_us = timed(loop, args.repeat)[0] / calls * 1e6

    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.zeros(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, state, spec)
    control = np.tile(d.qfrc_applied, (1, 1))
    steps = args.steps
    results = {}
    for name, integrator in (("euler", mujoco.mjtIntegrator.mjINT_EULER), ("rk4", mujoco.mjtIntegrator.mjINT_RK4)):
        m.opt.integrator = integrator
        ctrl = np.tile(d.qfrc_applied.copy(), (1, steps, 1))
        def run():
            rollout.rollout(m, d, state[None, :], ctrl, control_spec=mujoco.mjtState.mjSTATE_QFRC_APPLIED,
                            nstep=steps, initial_warmstart=None)
        run()  # warm up (allocations)
        best, median = timed(run, args.repeat)
        results[name] = (best / steps * 1e6, median / steps * 1e6)
    e, r = results["euler"], results["rk4"]
    print(f"MuJoCo {mujoco.__version__}, {os.path.basename(args.urdf)}, nv = {m.nv}, one thread, {args.repeat} repeats (best, median):")
    print(f"  mj_forward from a Python loop:       {loop_us:8.3f} us/eval (best; binding overhead included)")
    print(f"  rollout, Euler (one mj_step a step): {e[0]:8.3f} {e[1]:8.3f} us/eval")
    print(f"  rollout, RK4 (four evaluations):     {r[0]:8.3f} {r[1]:8.3f} us/step")
    print(f"MUJOCO_US forward_loop={loop_us:.4f} euler_step={e[0]:.4f} rk4_step={r[0]:.4f} "
          f"euler_step_median={e[1]:.4f} rk4_step_median={r[1]:.4f}")


if __name__ == "__main__":
    main()
