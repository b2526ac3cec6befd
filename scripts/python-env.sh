#!/usr/bin/env bash
# Creates (or reuses) a Python virtual environment with the oracle engines of the spatial model
# (MuJoCo and Pinocchio, scripts/oracle/requirements.txt).
#
#   scripts/python-env.sh VENV_DIR
#
# Idempotent: an existing venv that already satisfies the requirements is left alone (pip only
# checks). Afterwards run the oracle tests with
#   SPACEARM_PYTHON=VENV_DIR/bin/python cargo test -p spacearm-urdf --test oracles
# (`<repo>/.venv` is found without the variable).
set -euo pipefail
if [ $# -ne 1 ]; then
    echo "usage: $0 VENV_DIR" >&2
    exit 2
fi
venv=$1
repo=$(cd "$(dirname "$0")/.." && pwd)
req=$repo/scripts/oracle/requirements.txt
python=${PYTHON:-python3}

if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
    # Keep the venv out of git when it lives inside the repository (e.g. <repo>/.venv).
    printf '*\n' > "$venv/.gitignore"
fi
# Fast path: nothing to do when every pinned requirement is already installed.
if "$venv/bin/python" - "$req" <<'PY' 2>/dev/null; then
import sys
from importlib.metadata import version
for line in open(sys.argv[1]):
    line = line.split("#")[0].strip()
    if not line:
        continue
    if "==" in line:
        name, want = line.split("==")
        if version(name) != want:
            sys.exit(1)
    else:
        version(line.split("<")[0].split(">")[0])
import mujoco, pinocchio  # noqa: F401  (importable, not only installed)
PY
    echo "python-env: $venv already has $(tr '\n' ' ' < <(grep -v '^#' "$req" | grep .))"
    exit 0
fi
# pip's cache lives in a temporary folder for this call only (nothing left behind in ~/.cache).
cache=$(mktemp -d)
trap 'rm -rf "$cache"' EXIT
"$venv/bin/python" -m pip install --quiet --cache-dir "$cache" --upgrade pip
"$venv/bin/python" -m pip install --quiet --cache-dir "$cache" -r "$req"
"$venv/bin/python" -c 'import mujoco, pinocchio; print("python-env: mujoco", mujoco.__version__, "pinocchio", pinocchio.__version__)'
