#!/usr/bin/env bash
# Repeatable per-operation costs: instructions (callgrind "Ir") and libm calls per iteration of
# every operation of counts.rs, or of the operations given as arguments.
#
#   crates/control/benches/callgrind.sh                      # every operation
#   crates/control/benches/callgrind.sh update/nftsmc_wnn    # just these
#   ITERATIONS=20000 crates/control/benches/callgrind.sh     # more iterations (default 10000)
#
# Needs valgrind. Builds the `counts` bench binary in the bench profile (release).
set -euo pipefail
cd "$(dirname "$0")/../../.."
iterations=${ITERATIONS:-10000}
iterations=$(( (iterations + 999) / 1000 * 1000 )) # whole passes of 1000 samples

command -v valgrind >/dev/null || { echo "callgrind.sh: valgrind is not installed" >&2; exit 1; }
bin=$(cargo bench -p spacearm-control --bench counts --no-run --message-format=json 2>/dev/null \
    | sed -n 's/.*"executable":"\([^"]*counts-[^"]*\)".*/\1/p' | tail -n 1)
[ -x "$bin" ] || { echo "callgrind.sh: could not build the counts binary" >&2; exit 1; }

if [ $# -gt 0 ]; then ops=("$@"); else mapfile -t ops < <("$bin" --list); fi
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# Callgrind collects instructions only inside `measured`, but it records call edges everywhere,
# including the set-up (the 1 s of simulation before the mid-transient snapshot). So each
# operation runs twice, with n and 2n iterations, and the difference is divided by n.
count() { # file -> "Ir name=calls name=calls ..." (libm entry points only)
    awk '
        /^totals:/ || /^summary:/ { ir = $2 }
        /^c?fn=/ {
            # "fn=(id) name" or "cfn=(id) name" defines an id; "cfn=(id)" reuses it.
            match($0, /\(([0-9]+)\)/); id = substr($0, RSTART + 1, RLENGTH - 2)
            rest = substr($0, RSTART + RLENGTH + 1)
            if (rest != "") names[id] = rest
            if ($0 ~ /^cfn=/) callee = names[id]
        }
        /^calls=/ { split($0, a, /[= ]/); calls[callee] += a[2] }
        END {
            for (f in calls) {
                g = f
                sub(/@.*/, "", g); sub(/^__/, "", g); sub(/_(fma|fma4|avx2|sse2|avx)$/, "", g)
                if (g ~ /^(exp|exp2|expm1|log|log1p|pow|cbrt|sin|cos|sincos|tan|tanh|atan2|hypot)$/)
                    libm[g] += calls[f]
            }
            line = ir
            for (g in libm) line = line " " g "=" libm[g]
            print line
        }' "$1"
}

printf '%-36s %10s  %s\n' operation "Ir/iter" "libm calls per iteration"
for op in "${ops[@]}"; do
    for n in "$iterations" $((2 * iterations)); do
        valgrind --tool=callgrind --toggle-collect='*counts*measured*' \
            --callgrind-out-file="$out/$n.out" "$bin" "$op" "$n" >/dev/null 2>&1
    done
    a=$(count "$out/$iterations.out")
    b=$(count "$out/$((2 * iterations)).out")
    awk -v op="$op" -v n="$iterations" -v a="$a" -v b="$b" 'BEGIN {
        na = split(a, x, " "); nb = split(b, y, " ")
        for (i = 2; i <= na; i++) { split(x[i], kv, "="); ca[kv[1]] = kv[2] }
        for (i = 2; i <= nb; i++) { split(y[i], kv, "="); cb[kv[1]] = kv[2] }
        line = ""
        for (g in cb) { c = (cb[g] - ca[g]) / n; if (c > 0) line = line sprintf("%s %.2f  ", g, c) }
        printf "%-36s %10.1f  %s\n", op, (y[1] - x[1]) / n, line
    }'
done
