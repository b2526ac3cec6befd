#!/usr/bin/env bash
# Mutation testing with cargo-mutants (configured in .cargo/mutants.toml): mutants of one crate,
# or only of the lines a change touched, each tested by its own crate's tests.
#
#   scripts/mutants.sh spacearm-model              every mutant of one crate
#   scripts/mutants.sh --two-pass spacearm-sim     the same in two passes (below)
#   scripts/mutants.sh --in-diff main              mutants in lines changed since `main`
#   scripts/mutants.sh spacearm-cli -f crates/cli/src/report/compare.rs   one file
#
# Any further arguments go to `cargo mutants` (`--list` to count without running, `--shard 1/8`
# for a sample, `-j 2`, `--in-place` to build in this tree's target/ instead of a cold copy,
# `--copy-target=true` to start each copy from this tree's target/ (cargo-mutants 27.1 copies
# it without the file times, so each copy first rebuilds everything: 926-1174 s, measured;
# two clones copied with `cp -a`, each run `--in-place`, start fresh), `--iterate` to skip the
# mutants an earlier run caught). Results go to mutants.out/ (outcomes.json, caught.txt,
# missed.txt, ...). One job by default: the machine has 2 cores, and each job builds and tests
# a whole crate. To test a crate's mutants against its unit tests alone, add `--cargo-arg=--lib`.
#
# --two-pass tests every mutant against the crate's integration tests (`--test '*'`), then the
# ones they missed against its unit tests (`--lib`). A mutant is caught if either catches it, as
# in one run of all the tests, but each pass builds the crate once per mutant instead of twice
# (as a library and as its own unit-test harness). Doc tests are in neither pass (`cargo test
# --no-run` cannot build them). It can be stopped (Ctrl-C) and started again with the same
# command: pass 1 (in mutants.integration/) skips what it caught or found unviable before
# (`--iterate`) and what it missed before (mutants.integration/missed-so-far.txt); pass 2 (in
# mutants.unit/) tests exactly that list. Its missed.txt is what neither catches. The lists name
# mutants by line: start both folders afresh after changing the crate's code. After an `--in-place`
# run was stopped here, the next build of that tree failed to link ("undefined hidden
# symbol", a stale incremental cache): `cargo clean -p <crate> --profile mutants` mended it.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! cargo mutants --version >/dev/null 2>&1; then
    echo "cargo-mutants is not installed: cargo install cargo-mutants --locked" >&2
    exit 2
fi

usage() {
    sed -n '2,29p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit 2
}

[[ $# -ge 1 ]] || usage
two_pass=0
if [[ "$1" == --two-pass ]]; then
    two_pass=1
    shift
    [[ $# -ge 1 && "$1" != -* ]] || usage
fi
args=()
case "$1" in
    -h | --help) usage ;;
    --in-diff)
        [[ $# -ge 2 ]] || usage
        diff=$(mktemp "${TMPDIR:-/tmp}/spacearm-mutants-diff.XXXXXX")
        trap 'rm -f "$diff"' EXIT
        git diff "$2" -- '*.rs' >"$diff"
        if [[ ! -s "$diff" ]]; then
            echo "no Rust changes since $2: nothing to mutate"
            exit 0
        fi
        args+=(--in-diff "$diff")
        shift 2
        ;;
    -*) usage ;;
    *)
        args+=(--package "$1")
        # Their serde round-trip tests (config_serde.rs, params_serde.rs) only build with the
        # feature: without it those mutants would look untested.
        case "$1" in spacearm-model | spacearm-control) args+=(--features serde) ;; esac
        shift
        ;;
esac

# One job by default; `--in-place` is always one job, and refuses `-j`.
jobs=(-j 1)
for a in "$@"; do
    case "$a" in --in-place | -j* | --jobs*) jobs=() ;; esac
done

# Mutants fail proptest properties on purpose: their "regressions" must not be saved into the
# tree (which `--in-place` would do).
export PROPTEST_DISABLE_FAILURE_PERSISTENCE=1

# Runs cargo mutants with the given arguments and reports its wall time; sets `status`.
run_mutants() {
    local start
    start=$(date +%s)
    status=0
    cargo mutants "${jobs[@]}" "${args[@]}" "$@" || status=$?
    echo "cargo mutants: $(($(date +%s) - start)) s wall time, exit status $status" \
        "(0: all caught, 2: some missed, 3: some timed out)"
}

if [[ $two_pass == 0 ]]; then
    run_mutants "$@"
    exit "$status"
fi

# Sets `patterns` to `$1=REGEX` for each mutant named by a line of file $2, with REGEX matching
# exactly that name.
name_patterns() {
    patterns=()
    local re
    while IFS= read -r re; do
        patterns+=("$1=$re")
    done < <(sed -e 's/[][\\.^$*+?(){}|]/\\&/g' -e 's/.*/^&$/' "$2")
}

# Both passes iterate: a second `--iterate` would be refused.
given=()
for a in "$@"; do
    [[ "$a" == --iterate ]] || given+=("$a")
done
set -- "${given[@]}"

pass1=mutants.integration
pass2=mutants.unit
missed_so_far=$pass1/missed-so-far.txt
mkdir -p "$pass1"
touch "$missed_so_far"
name_patterns --exclude-re "$missed_so_far"
echo "pass 1: integration tests; skipping $(wc -l <"$missed_so_far") mutants they missed before"
run_mutants --output "$pass1" --iterate "--cargo-arg=--test=*" "${patterns[@]}" "$@"
pass1_status=$status
# What this pass missed or timed out on joins the list, even when it was stopped part way.
for f in missed.txt timeout.txt; do
    if [[ -f $pass1/mutants.out/$f ]]; then
        cat "$pass1/mutants.out/$f" >>"$missed_so_far"
    fi
done
sort -u -o "$missed_so_far" "$missed_so_far"
# 0: all caught; 2 or 3: some missed or timed out; anything else: stopped or failed.
[[ $pass1_status == 0 || $pass1_status == 2 || $pass1_status == 3 ]] || exit "$pass1_status"
if [[ ! -s $missed_so_far ]]; then
    echo "pass 1 caught every mutant: nothing left for the unit tests"
    exit 0
fi
name_patterns --re "$missed_so_far"
echo "pass 2: unit tests, on the $(wc -l <"$missed_so_far") mutants pass 1 missed"
run_mutants --output "$pass2" --iterate "--cargo-arg=--lib" "${patterns[@]}" "$@"
exit "$status"
