#!/usr/bin/env bash
# Every test of the project, in one command (the README's test command; CI runs it too):
#   1. a Python virtual environment at .venv (or $SPACEARM_VENV) with the independent engines
#      the spatial model is checked against (MuJoCo, Pinocchio: scripts/python-env.sh);
#   2. `cargo test --workspace` (the oracle tests find .venv; without it they say SKIPPED);
#   3. the Python package built into the same venv and its pytest suite
#      (scripts/python-tests.sh), reusing the artifacts of step 2.
#
# SPACEARM_SKIP_PYTHON=1 runs step 2 alone (no venv, no downloads).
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

if [ "${SPACEARM_SKIP_PYTHON:-0}" != 1 ]; then
    step "Python package tests"
    scripts/python-tests.sh "$venv"
fi
step "done"
