#!/usr/bin/env bash
# What the end-effector task layer costs per closed-loop step (docs/SPEC.md §7.9): callgrind's
# instruction count of the whole `spacearm run spatial-reach` process, a 3 s run minus a 2 s run
# (start-up and the fixed costs of the result files cancel), divided by the 3 x 1 000 steps of
# the three controllers; then the same for the same scenario without its `[task]` table (the
# joints held at their initial reference: same robot, controllers, disturbance, nominal model and
# torque limits). The second between 2 s and 3 s is one in which the layer slows the approach to
# keep the joint rate limits, so the count includes that branch. The task run also records the
# task columns and computes the task metrics (its monitor), which the difference includes. Both
# runs leave out the preset's task-space controller (`follow = "task-space"`, which needs the
# `[task]` table): what is measured is the resolved-rate layer under the three joint-space ones.
# Then the split, from callgrind's inclusive counts over the same second: the layer alone
# (`TaskLayer::update`, less the base attitude's integration that it does for the base-motion
# recorder, which the joint-reference run does too) and the monitor alone (`TaskMonitor::watch`).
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
# Each [[controllers]] entry with its sub-tables, dropped if it follows the task in task space.
awk '
    function flush() { if (entry !~ /follow = "task-space"/) printf "%s", entry; entry = "" }
    /^\[/ {
        if ($0 ~ /^\[\[controllers\]\]/) { if (inside) flush(); inside = 1 }
        else if (!(inside && $0 ~ /^\[\[?controllers\./)) { if (inside) flush(); inside = 0 }
    }
    { if (inside) entry = entry $0 "\n"; else print }
    END { if (inside) flush() }' "$work/task.toml" >"$work/task-joint-space.toml"
mv "$work/task-joint-space.toml" "$work/task.toml"
if grep -q 'follow = "task-space"' "$work/task.toml" || [ "$(grep -c '^\[\[controllers\]\]' "$work/task.toml")" != 3 ]; then
    echo "instructions-task.sh: could not keep the three joint-space controllers alone" >&2
    exit 1
fi
# The same scenario without the [task] table and its sub-tables.
awk '/^\[/ { skip = ($0 ~ /^\[task[].]/) } !skip' "$work/task.toml" >"$work/joints.toml"
if grep -q '^\[task' "$work/joints.toml" || ! grep -q '^\[task\]' "$work/task.toml"; then
    echo "instructions-task.sh: could not remove the [task] table" >&2
    exit 1
fi
count() { # scenario duration -> instructions of the whole process
    valgrind --tool=callgrind --callgrind-out-file="$work/cg-$1-$2.out" "$bin" run "$work/$1.toml" \
        --jobs 1 --no-plots --set "sim.duration=$2" --set 'metrics.window=[0,2]' \
        --out "$work/out-$1-$2" >/dev/null 2>"$work/err"
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/err"
}
inclusive() { # callgrind file, function, [callee] -> the function's inclusive count (or its
    # callee's, called from it)
    # A function can have several blocks (its inlined code under another file name), each
    # with its callees; the first gives its total. awk reads to the end: an early exit would
    # stop callgrind_annotate with SIGPIPE.
    callgrind_annotate --inclusive=yes --tree=calling "$1" 2>/dev/null | awk -v f="$2" -v c="${3:-}" '
        done { next }
        index($0, "*") && index($0, f) { inside = 1; if (c == "") { print $1; done = 1 } next }
        /^ *$/ { inside = 0; next }
        inside && index($0, c) { print $1; done = 1 }' | tr -d ,
}
split_per_step() { # function, [callee] -> its instructions per closed-loop step, 2 s to 3 s
    local two three
    two=$(inclusive "$work/cg-task-2.out" "$@")
    three=$(inclusive "$work/cg-task-3.out" "$@")
    if [ -z "$two" ] || [ -z "$three" ]; then
        echo "instructions-task.sh: no count for $* (a build without symbols?)" >&2
        exit 1
    fi
    echo $(((three - two) / 3000))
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
percent() { echo "$(($1 * 1000 / joints / 10)).$(($1 * 1000 / joints % 10)) %"; }
update='TaskLayer<_> as spacearm_sim::simulation::ReferenceLayer<_>>::update'
layer=$(($(split_per_step "$update") - $(split_per_step "$update" 'SharedAttitude<_>::advance')))
monitor=$(split_per_step 'TaskMonitor<_> as spacearm_sim::simulation::Monitor<_>>::watch')
echo "$bin: the task layer and its monitor add $(percent $((task - joints)))"
echo "$bin: of which the layer $layer instructions per closed-loop step ($(percent "$layer")), the monitor $monitor ($(percent "$monitor"))"
