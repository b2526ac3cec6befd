#!/usr/bin/env bash
# Mutation testing with cargo-mutants (configured in .cargo/mutants.toml): mutants of one crate,
# or only of the lines a change touched, each tested by its own crate's tests.
#
#   scripts/mutants.sh spacearm-model              every mutant of one crate
#   scripts/mutants.sh --two-pass spacearm-sim     the same in two passes, with a ledger (below)
#   scripts/mutants.sh --two-pass --ledger FILE spacearm-sim   the ledger FILE
#   scripts/mutants.sh --two-pass --unit-first spacearm-sim    unit tests first (below)
#   scripts/mutants.sh --in-diff main              mutants in lines changed since `main`
#   scripts/mutants.sh spacearm-report -f crates/report/src/compare.rs   one file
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
# (as a library and as its own unit-test harness). `--unit-first` swaps the passes: it saves
# time where the unit tests catch most, since a unit build is the cheaper one (docs/mutants/
# README.md has the measured costs), and loses it where they catch few. Doc tests are in
# neither pass (`cargo test --no-run` cannot build them). Outcomes are kept by name in a
# committed ledger, docs/mutants/CRATE.tsv (or the file `--ledger FILE` names), made from
# `--list` on the first run and refused once the crate's code has changed (docs/mutants/
# README.md). It can be stopped (Ctrl-C) and started again with the same command: each pass
# first records what a stopped run found, then skips what the ledger has settled. The
# integration pass runs in mutants.integration/, the unit pass in mutants.unit/;
# `scripts/mutants-ledger.py summary LEDGER` prints what survives both. After an `--in-place`
# run was stopped here, the next build of that tree failed to link ("undefined hidden symbol",
# a stale incremental cache): `cargo clean -p <crate> --profile mutants` mended it.
set -euo pipefail
invoked_from=$PWD
cd "$(dirname "$0")/.."

if ! cargo mutants --version >/dev/null 2>&1; then
    echo "cargo-mutants is not installed: cargo install cargo-mutants --locked" >&2
    exit 2
fi

usage() {
    sed -n '2,35p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit 2
}

[[ $# -ge 1 ]] || usage
two_pass=0
unit_first=0
ledger=
if [[ "$1" == --two-pass ]]; then
    two_pass=1
    shift
    while [[ "${1:-}" == --ledger || "${1:-}" == --unit-first ]]; do
        if [[ "$1" == --unit-first ]]; then
            unit_first=1
            shift
            continue
        fi
        [[ $# -ge 2 ]] || usage
        # Relative to where the script was started, not to the tree it moved to.
        ledger=$(cd "$invoked_from" && realpath -m -- "$2")
        shift 2
    done
    [[ $# -ge 1 && "$1" != -* ]] || usage
    ledger=${ledger:-$PWD/docs/mutants/$1.tsv}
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

tool=scripts/mutants-ledger.py
list=$(mktemp "${TMPDIR:-/tmp}/spacearm-mutants-list.XXXXXX")
trap 'rm -f "$list"' EXIT
cargo mutants "${args[@]}" --list >"$list"
if [[ -e $ledger ]]; then
    python3 "$tool" check "$ledger" "$list"
else
    mkdir -p "$(dirname "$ledger")"
    python3 "$tool" init "$ledger" "$list"
fi

# Records in the ledger the outcomes found so far by the runs in folder $2 against kind $1 of
# tests (`--iterate` keeps the previous run's in mutants.out.old/).
record() {
    local found=()
    for f in "$2"/mutants.out/outcomes.json "$2"/mutants.out.old/outcomes.json; do
        if [[ -f $f ]]; then found+=("$f"); fi
    done
    if [[ ${#found[@]} -gt 0 ]]; then python3 "$tool" merge "$ledger" "$1" "${found[@]}"; fi
}

# Runs one pass: kind $1 of tests, cargo's test selection $2, then the user's arguments.
run_pass() {
    local kind=$1 selection=$2 folder=mutants.$1
    shift 2
    record "$kind" "$folder"
    python3 "$tool" seed "$ledger" "$kind" "$folder"
    run_mutants --output "$folder" --iterate "--cargo-arg=$selection" "$@"
    record "$kind" "$folder"
}

# Both passes iterate: a second `--iterate` would be refused.
given=()
for a in "$@"; do
    [[ "$a" == --iterate ]] || given+=("$a")
done
set -- "${given[@]}"

passes=(integration unit)
if [[ $unit_first == 1 ]]; then passes=(unit integration); fi
pass=0
for kind in "${passes[@]}"; do
    pass=$((pass + 1))
    if [[ $pass == 2 ]]; then
        # 0: all caught; 2 or 3: some missed or timed out; anything else: stopped or failed.
        [[ $status == 0 || $status == 2 || $status == 3 ]] || exit "$status"
        echo "pass 2: $kind tests, on what pass 1 missed"
    else
        echo "pass 1: $kind tests"
    fi
    if [[ $kind == unit ]]; then
        run_pass unit --lib "$@"
    else
        run_pass integration "--test=*" "$@"
    fi
done
python3 "$tool" summary "$ledger"
exit "$status"
