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
# `--copy-target=true` to start each copy from this tree's target/, `--iterate` to skip the
# mutants an earlier run caught). Results go to mutants.out/ (outcomes.json, caught.txt,
# missed.txt, ...). One job by default: the machine has 2 cores, and each job builds and tests
# a whole crate. To test a crate's mutants against its unit tests alone, add `--cargo-arg=--lib`.
#
# --two-pass tests every mutant against the crate's integration tests (`--test '*'`), then
# re-tests the ones they missed against its unit tests (`--iterate --cargo-arg=--lib`). A mutant
# is caught if either catches it, as in one run of all the tests, but each pass builds the crate
# once instead of twice (as a library and as its own unit-test harness). Doc tests are in
# neither pass (`cargo test --no-run` cannot build them). The first pass's results are kept in
# mutants.out.integration/.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! cargo mutants --version >/dev/null 2>&1; then
    echo "cargo-mutants is not installed: cargo install cargo-mutants --locked" >&2
    exit 2
fi

usage() {
    sed -n '2,22p' "$0" | sed 's/^# \{0,1\}//' >&2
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

run_mutants "--cargo-arg=--test=*" "$@"
# 0: nothing left for the unit tests; 2 or 3: some missed or timed out; anything else failed.
[[ $status == 2 || $status == 3 ]] || exit "$status"
rm -rf mutants.out.integration
cp -r mutants.out mutants.out.integration
rest=()
for a in "$@"; do
    [[ "$a" == --iterate ]] || rest+=("$a")
done
run_mutants --iterate "--cargo-arg=--lib" "${rest[@]}"
exit "$status"
