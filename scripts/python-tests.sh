#!/usr/bin/env bash
# Builds the Python package into a virtual environment and runs its pytest suite.
#
#   scripts/python-tests.sh VENV_DIR
#
# Creates VENV_DIR if it is not a venv yet (idempotent), installs ./python with pip (maturin
# builds the extension module through cargo) plus pytest and numpy, builds the `spacearm`
# command the tests compare against (unless SPACEARM_CLI and SPACEARM_FMU_LIBRARY name a built
# command and FMU library), and runs pytest on python/tests.
#
# Both builds use cargo's target dir (CARGO_TARGET_DIR, default: the workspace's target/) with
# the settings of the `test` profile that `cargo test --workspace` uses (the dev profile at
# opt-level 2: `cargo rustc --profile test`, which maturin would run, builds test harnesses),
# so after that command they reuse the artifacts of every dependency whose features agree with
# its build (the package's own build resolves fewer features than the workspace's test build,
# so the model, the simulator and the report are compiled again; nothing is compiled in
# release). SPACEARM_PY_PROFILE=release builds an optimised package instead, as a plain
# `pip install ./python` does.
#
# pyarrow is installed too (about 8 s from an empty pip cache; the tests of arrow tables and of
# the Parquet files need it), and Dask's distributed scheduler for the cluster sweep tests.
# FMPy (an independent FMI 2.0 importer) checks and co-simulates the FMUs of `spacearm export fmu`
# (python/tests/test_fmu.py).
# SPACEARM_PY_EXTRAS="pandas polars" installs more optional packages (pandas took 34 s from an
# empty cache: left out by default; CI sets it, so the DataFrame conversions are tested there).
set -euo pipefail

venv=${1:?usage: scripts/python-tests.sh VENV_DIR}
cd "$(dirname "$0")/.."
repo=$(pwd)
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$repo/target}
profile=${SPACEARM_PY_PROFILE:-dev}
if [ "$profile" = dev ]; then
    # profile.test is profile.dev with opt-level 2 (Cargo.toml): the same units, the same hashes.
    export CARGO_PROFILE_DEV_OPT_LEVEL=2
fi
python=${PYTHON:-python3}
start=$(date +%s)
step() { printf '\n==> %s (t+%ss)\n' "$1" "$(($(date +%s) - start))"; }

step "virtual environment $venv"
if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
# From here on an absolute path: pip runs maturin's build hook, and pytest runs, elsewhere.
venv="$(cd "$venv" && pwd)"
"$venv/bin/python" --version
# maturin's build hook runs the `maturin` command of the venv.
export PATH="$venv/bin:$PATH"

step "pip install maturin pytest numpy pyarrow dask[distributed] fmpy ${SPACEARM_PY_EXTRAS:-}"
# maturin in the venv and --no-build-isolation below: a second run does not download and
# install a build environment again.
# shellcheck disable=SC2086 # the extras are a word list
"$venv/bin/python" -m pip install -q --disable-pip-version-check \
    "maturin>=1.16,<2" pytest numpy pyarrow "dask[distributed]" fmpy ${SPACEARM_PY_EXTRAS:-}

step "pip install ./python (profile $profile, target dir $CARGO_TARGET_DIR)"
MATURIN_PEP517_ARGS="--profile $profile" \
    "$venv/bin/python" -m pip install -q --disable-pip-version-check --no-build-isolation \
    --force-reinstall --no-deps ./python

step "the spacearm command the tests compare against"
if [ -n "${SPACEARM_CLI:-}" ] && [ -n "${SPACEARM_FMU_LIBRARY:-}" ]; then
    # Given by the caller (scripts/test.sh passes the ones `cargo test --workspace` built).
    for file in "$SPACEARM_CLI" "$SPACEARM_FMU_LIBRARY"; do
        if [ ! -f "$file" ]; then
            echo "python-tests.sh: $file (SPACEARM_CLI or SPACEARM_FMU_LIBRARY) does not exist" >&2
            exit 1
        fi
    done
    echo "$SPACEARM_CLI, with the FMU library $SPACEARM_FMU_LIBRARY"
else
    # With spacearm-python in the build its dependencies get the same features as in the
    # package build (numpy's enable num-complex's defaults).
    cargo build -q -p spacearm-cli -p spacearm-python --bin spacearm --profile "$profile"
    # The FMU library `spacearm export fmu` puts in the FMUs, beside the command.
    cargo build -q -p spacearm-fmu --lib --profile "$profile"
    case "$profile" in
        dev) dir=debug ;;
        *) dir=$profile ;;
    esac
    export SPACEARM_CLI="$CARGO_TARGET_DIR/$dir/spacearm"
    unset SPACEARM_FMU_LIBRARY
fi
export SPACEARM_REQUIRE_CLI=1

step "pytest python/tests"
cd python
# Headless figures for anything that plots.
export MPLBACKEND=Agg
# -P: not the source folder python/spacearm (no compiled module) but the installed package.
# -rs: every skip with its reason in the summary (SPACEARM_REQUIRE_NO_SKIPS=1 makes each one a
# failure: python/tests/conftest.py).
"$venv/bin/python" -P -m pytest -q -rs -p no:cacheprovider tests

step "done"
