#!/usr/bin/env bash
# Exact, load-independent cost of the whole `spacearm run spatial-case3` process per closed-loop
# step: callgrind's instruction count of a 2 s run minus that of a 1 s run (so start-up and the
# fixed costs of writing files cancel), divided by the 3 x 1 000 steps of the three controllers
# (satellite-7dof, free floating, 1 ms control period). The metric window is set to [0, 1] s
# because the preset's [5, 10] does not fit runs this short. Counts everything a step costs in
# the process: the controllers and their nominal model, the plant's RK4 stages, the base-motion
# observer, recording, metrics and the result files' share.
#
#   bench/baseline/instructions-spatial.sh                     # the release binary of this tree
#   bench/baseline/instructions-spatial.sh path/to/spacearm    # another build (an older commit's)
#
# Needs valgrind.
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v valgrind >/dev/null || { echo "instructions-spatial.sh: valgrind is not installed" >&2; exit 1; }
bin=${1:-}
if [ -z "$bin" ]; then
    cargo build --release -q -p spacearm-cli
    bin=target/release/spacearm
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
count() { # duration -> instructions of the whole process
    valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$bin" run spatial-case3 \
        --jobs 1 --no-plots --set "sim.duration=$1" --set 'metrics.window=[0,1]' \
        --out "$work/out$1" >/dev/null 2>"$work/err"
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/err"
}
one=$(count 1)
two=$(count 2)
echo "$bin: $one instructions (1 s), $two (2 s)"
echo "$bin: $(((two - one) / 3000)) instructions per closed-loop step (whole process, three controllers)"
