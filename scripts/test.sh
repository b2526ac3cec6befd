#!/usr/bin/env bash
# Every test of the project, in one command (the README's test command; CI runs it too):
#   1. a Python virtual environment at .venv (or $SPACEARM_VENV) with the independent engines
#      the spatial model is checked against (MuJoCo, Pinocchio: scripts/python-env.sh);
#   2. `cargo test --workspace` (the oracle tests find .venv; without it they say SKIPPED);
#   3. the controllers' torques bit for bit: the model and controller crates built with `std`
#      against the same crates built `no_std` with `libm` (crates/torque-trace);
#   4. the Python package built into the same venv and its pytest suite
#      (scripts/python-tests.sh), comparing against the `spacearm` command step 2 built;
#   5. the development scripts' own tests (scripts/tests: the mutation ledger; standard library).
#
# SPACEARM_SKIP_PYTHON=1 runs steps 2 and 3 alone (no venv, no downloads).
set -euo pipefail
cd "$(dirname "$0")/.."
venv=${SPACEARM_VENV:-.venv}
start=$(date +%s)
step() { printf '\n==> %s (t+%ss)\n' "$1" "$(($(date +%s) - start))"; }

if [ "${SPACEARM_SKIP_PYTHON:-0}" != 1 ]; then
    step "Python environment $venv (MuJoCo, Pinocchio)"
    scripts/python-env.sh "$venv"
    export SPACEARM_PYTHON="$PWD/$venv/bin/python"
fi

step "cargo test --workspace"
cargo test --workspace

step "torque trace: std build against no_std + libm build, bit for bit"
cargo run -q -p spacearm-torque-trace >target/torque-trace-no_std.txt
cargo run -q -p spacearm-torque-trace --features std >target/torque-trace-std.txt
if ! cmp target/torque-trace-no_std.txt target/torque-trace-std.txt; then
    echo "the std and no_std builds compute different torques:" >&2
    diff target/torque-trace-no_std.txt target/torque-trace-std.txt >&2 || true
    exit 1
fi

if [ "${SPACEARM_SKIP_PYTHON:-0}" != 1 ]; then
    step "Python package tests"
    # The command and the FMU library the Python tests run are the ones step 2 built. A build of
    # the command alone resolves other features for its dependencies (the workspace's test build
    # adds its dev-dependencies' and the flight crates' features), so it would compile the model,
    # the simulator and the report once more. The FMU library is built as the command's
    # dependency and stays in deps/ (a cdylib's file name there has no hash).
    target=${CARGO_TARGET_DIR:-$PWD/target}
    SPACEARM_CLI="$target/debug/spacearm" \
        SPACEARM_FMU_LIBRARY="$target/debug/deps/libspacearm_fmu.so" \
        scripts/python-tests.sh "$venv"
    step "development scripts' tests"
    "$SPACEARM_PYTHON" -m unittest discover -s scripts/tests
fi
step "done"
