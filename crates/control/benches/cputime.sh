#!/usr/bin/env bash
# Thread CPU time per iteration of every operation of counts.rs (or of those given), natively.
# On a busy machine wall-clock benchmarks (criterion) inflate with the other load; CPU time of
# the measuring thread does not (cache and core sharing still show, preemption does not).
#
#   crates/control/benches/cputime.sh                       # every operation, ~1 s each
#   crates/control/benches/cputime.sh update/nftsmc_wnn
#   REPEAT=3 crates/control/benches/cputime.sh              # best of 3 runs per operation
set -euo pipefail
cd "$(dirname "$0")/../../.."
repeat=${REPEAT:-1}
bin=$(cargo bench -p spacearm-control --bench counts --no-run --message-format=json 2>/dev/null \
    | sed -n 's/.*"executable":"\([^"]*counts-[^"]*\)".*/\1/p' | tail -n 1)
[ -x "$bin" ] || { echo "cputime.sh: could not build the counts binary" >&2; exit 1; }
if [ $# -gt 0 ]; then ops=("$@"); else mapfile -t ops < <("$bin" --list); fi

printf '%-36s %14s\n' operation "ns/iteration"
for op in "${ops[@]}"; do
    case $op in
        update/*) n=1000000 ;;
        closed_loop_step/*) n=500000 ;;
        *) n=5000000 ;;
    esac
    best=
    for _ in $(seq "$repeat"); do
        ns=$("$bin" "$op" "$n" | sed -n 's/.*iterations, \([0-9.]*\) ns thread CPU.*/\1/p')
        if [ -z "$best" ] || awk -v a="$ns" -v b="$best" 'BEGIN { exit !(a < b) }'; then best=$ns; fi
    done
    printf '%-36s %14s\n' "$op" "$best"
done
