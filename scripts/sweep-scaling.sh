#!/usr/bin/env bash
# Sweep scaling from 1 to 2 worker threads, measured so that a noisy machine does not decide it.
#
#   scripts/sweep-scaling.sh              # 5 alternating pairs of runs
#   REPEAT=10 RUNS=32 scripts/sweep-scaling.sh
#
# Runs the criterion bench's sweep (crates/sim/benches/sweep-case3.toml: the paper's Case 3, 5 s
# per run, both controllers; RUNS runs, default 16) with `--jobs 1` and `--jobs 2`, alternating,
# REPEAT times each, and prints the best wall time of each, their ratio, and the CPU efficiency
# user / (jobs * wall) of the best 2-thread run. The criterion bench (`cargo bench -p spacearm-cli
# --bench sweep`) measures the same throughputs, but one after the other, so on a shared host whose
# speed drifts within a minute its ratio drifts too.
set -euo pipefail
cd "$(dirname "$0")/.."
repeat=${REPEAT:-5}
runs=${RUNS:-16}
cargo build --release -q -p spacearm-cli
bin=$PWD/target/release/spacearm
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sweep=crates/sim/benches/sweep-case3.toml
sed "s/^runs = .*/runs = $runs/" "$sweep" >"$work/sweep.toml"

TIMEFORMAT='%R %U'
for _ in $(seq "$repeat"); do
    for jobs in 1 2; do
        rm -rf "$work/out"
        { time "$bin" sweep "$work/sweep.toml" --out "$work/out" --jobs "$jobs" >/dev/null; } 2>"$work/time"
        echo "$jobs $(tail -n 1 "$work/time")" >>"$work/times"
    done
done
awk -v runs="$runs" '
    { if (!($1 in best) || $2 < best[$1]) { best[$1] = $2; user[$1] = $3 } }
    END {
        printf "sweep of %d Case 3 runs (5 s, 2 controllers each), best of each:\n", runs
        printf "  1 thread : %6.2f s wall  (%5.1f runs/s)\n", best[1], runs / best[1]
        printf "  2 threads: %6.2f s wall  (%5.1f runs/s), CPU efficiency %.0f %%\n", best[2], runs / best[2], 100 * user[2] / (2 * best[2])
        printf "  scaling 1 -> 2 threads: %.2fx\n", best[1] / best[2]
    }' "$work/times"
