#!/usr/bin/env bash
# Our spatial forward dynamics against MuJoCo's on examples/robots/satellite-7dof.urdf, measured
# alternately in the same run (the host's speed drifts, so each round times both back to back):
#
#   scripts/spatial-speed.sh [ROUNDS]      (default 3)
#
# Ours: criterion (crates/model/benches/spatial.rs), `free_floating_forward_dynamics` (one
# evaluation of the reduced joint-space acceleration) and `rk4_step` (one full RK4 step).
# MuJoCo: scripts/oracle/time_mujoco.py, a rollout with the Euler integrator (one mj_step, i.e.
# one mj_forward plus the state update, per step) and with its RK4 integrator, one thread.
# Needs the oracle venv: SPACEARM_PYTHON, else <repo>/.venv/bin/python (scripts/python-env.sh).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
cd "$repo"
rounds=${1:-3}
python=${SPACEARM_PYTHON:-$repo/.venv/bin/python}
target=${CARGO_TARGET_DIR:-$repo/target}
criterion=$target/criterion/spatial_7dof

echo "building the bench..."
cargo bench -p spacearm-model --bench spatial --no-run >/dev/null 2>&1 || cargo bench -p spacearm-model --bench spatial --no-run

# "median best" ns per iteration of a criterion benchmark: its median estimate, and the fastest of
# its samples (the statistic MuJoCo's "best" is, for a like-for-like comparison under load).
stats_ns() {
    "$python" - "$criterion/$1/new" <<'PY'
import json, sys
d = sys.argv[1]
median = json.load(open(d + "/estimates.json"))["median"]["point_estimate"]
s = json.load(open(d + "/sample.json"))
best = min(t / i for t, i in zip(s["times"], s["iters"]))
print(median, best)
PY
}

ratios=()
for round in $(seq 1 "$rounds"); do
    cargo bench -p spacearm-model --bench spatial -- 'free_floating_forward_dynamics|rk4_step' \
        --warm-up-time 0.5 --measurement-time 2 >/dev/null 2>&1
    fd=$(stats_ns free_floating_forward_dynamics)
    rk=$(stats_ns rk4_step)
    line=$(cd scripts/oracle && "$python" time_mujoco.py | tail -1)
    out=$("$python" - "$fd" "$rk" "$line" <<'PY'
import sys
fd_med, fd_best = (float(x) / 1e3 for x in sys.argv[1].split())
rk_med, rk_best = (float(x) / 1e3 for x in sys.argv[2].split())
f = {k: float(v) for k, v in (kv.split("=") for kv in sys.argv[3].split()[1:])}
print(f"{f['euler_step_median'] / fd_med:.2f} {f['rk4_step_median'] / rk_med:.2f}")
print(f"round: median ours {fd_med:.3f} us/eval, {rk_med:.3f} us/RK4 step; MuJoCo {f['euler_step_median']:.3f}, "
      f"{f['rk4_step_median']:.3f}; ratio {f['euler_step_median'] / fd_med:.2f}, {f['rk4_step_median'] / rk_med:.2f} | "
      f"best ours {fd_best:.3f}, {rk_best:.3f}; MuJoCo {f['euler_step']:.3f}, {f['rk4_step']:.3f}; "
      f"ratio {f['euler_step'] / fd_best:.2f}, {f['rk4_step'] / rk_best:.2f}")
PY
)
    echo "round $round: $(sed -n 2p <<<"$out" | sed 's/^round: //')"
    read -r ratio_fd ratio_rk <<<"$(sed -n 1p <<<"$out")"
    ratios+=("$ratio_fd/$ratio_rk")
done
echo "MuJoCo time / our time, medians, per round (evaluation/RK4 step): ${ratios[*]}"
