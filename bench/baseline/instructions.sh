#!/usr/bin/env bash
# Exact, load-independent cost of the whole `spacearm run case3` process per closed-loop step:
# callgrind's instruction count of a 2 s run minus that of a 1 s run (so start-up and the fixed
# costs of writing files cancel), divided by the 2 x 10 000 steps of the two controllers. Counts
# everything a step costs in the process: both controllers, the plant, the runner, recording,
# metrics and the result files' share.
#
#   bench/baseline/instructions.sh                     # the release binary of this tree
#   bench/baseline/instructions.sh path/to/spacearm    # another build (say, an older commit's)
#
# Needs valgrind.
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v valgrind >/dev/null || { echo "instructions.sh: valgrind is not installed" >&2; exit 1; }
bin=${1:-}
if [ -z "$bin" ]; then
    cargo build --release -q -p spacearm-cli
    bin=target/release/spacearm
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
count() { # duration -> instructions of the whole process
    valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$bin" run case3 --jobs 1 \
        --no-plots --set "sim.duration=$1" --out "$work/out$1" >/dev/null 2>"$work/err"
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' "$work/err"
}
one=$(count 1)
two=$(count 2)
echo "$bin: $(((two - one) / 20000)) instructions per closed-loop step (whole process, both controllers)"
