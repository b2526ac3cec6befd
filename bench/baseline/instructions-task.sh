#!/usr/bin/env bash
# What the end-effector task layer costs per closed-loop step (docs/SPEC.md §7.9): callgrind's
# instruction count of the whole `spacearm run spatial-reach` process, a 3 s run minus a 2 s run
# (start-up and the fixed costs of the result files cancel), divided by the 3 x 1 000 steps of
# the three controllers; then the same for the same scenario without its `[task]` table (the
# joints held at their initial reference: same robot, controllers, disturbance, nominal model and
# torque limits). The second between 2 s and 3 s is one in which the layer slows the approach to
# keep the joint rate limits, so the count includes that branch. The task run also records the
# task columns and computes the task metrics, which the difference includes.
#
#   bench/baseline/instructions-task.sh                     # the release binary of this tree
#   bench/baseline/instructions-task.sh path/to/spacearm    # another build
#
# Needs valgrind.
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v valgrind >/dev/null || { echo "instructions-task.sh: valgrind is not installed" >&2; exit 1; }
bin=${1:-}
if [ -z "$bin" ]; then
    cargo build --release -q -p spacearm-cli
    bin=target/release/spacearm
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" show spatial-reach >"$work/task.toml"
# The same scenario without the [task] table and its sub-tables.
awk '/^\[/ { skip = ($0 ~ /^\[task[].]/) } !skip' "$work/task.toml" >"$work/joints.toml"
if grep -q '^\[task' "$work/joints.toml" || ! grep -q '^\[task\]' "$work/task.toml"; then
    echo "instructions-task.sh: could not remove the [task] table" >&2
    exit 1
fi
count() { # scenario duration -> instructions of the whole process
    valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$bin" run "$work/$1.toml" \
        --jobs 1 --no-plots --set "sim.duration=$2" --set 'metrics.window=[0,2]' \
        --out "$work/out-$1-$2" >/dev/null 2>"$work/err"
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/err"
}
per_step() { # scenario -> instructions per closed-loop step
    local two three
    two=$(count "$1" 2)
    three=$(count "$1" 3)
    echo $(((three - two) / 3000))
}
task=$(per_step task)
joints=$(per_step joints)
echo "$bin: spatial-reach: $task instructions per closed-loop step with its task layer"
echo "$bin: spatial-reach: $joints without it (joint reference)"
echo "$bin: the task layer adds $(((task - joints) * 1000 / joints / 10)).$(((task - joints) * 1000 / joints % 10)) %"
