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

median_ns() {
    "$python" -c 'import json,sys; print(json.load(open(sys.argv[1]))["median"]["point_estimate"])' \
        "$criterion/$1/new/estimates.json"
}

ratios=()
for round in $(seq 1 "$rounds"); do
    cargo bench -p spacearm-model --bench spatial -- 'free_floating_forward_dynamics|rk4_step' \
        --warm-up-time 0.5 --measurement-time 2 >/dev/null 2>&1
    fd=$(median_ns free_floating_forward_dynamics)
    rk=$(median_ns rk4_step)
    line=$(cd scripts/oracle && "$python" time_mujoco.py --repeat 3 | tail -1)
    out=$("$python" - "$fd" "$rk" "$line" <<'PY'
import sys
fd, rk = float(sys.argv[1]) / 1e3, float(sys.argv[2]) / 1e3
fields = dict(kv.split("=") for kv in sys.argv[3].split()[1:])
mj_eval, mj_rk4 = float(fields["euler_step"]), float(fields["rk4_step"])
print(f"{mj_eval / fd:.2f} {mj_rk4 / rk:.2f}")
print(f"round: ours {fd:.3f} us/eval, {rk:.3f} us/RK4 step; MuJoCo {mj_eval:.3f} us/eval (Euler step), "
      f"{mj_rk4:.3f} us/RK4 step; MuJoCo/ours {mj_eval / fd:.2f} (eval), {mj_rk4 / rk:.2f} (RK4 step)")
PY
)
    echo "round $round: $(sed -n 2p <<<"$out" | sed 's/^round: //')"
    read -r ratio_fd ratio_rk <<<"$(sed -n 1p <<<"$out")"
    ratios+=("$ratio_fd/$ratio_rk")
done
echo "MuJoCo time / our time per round (evaluation/RK4 step): ${ratios[*]}"
