#!/usr/bin/env bash
# spacearm against the straightforward numpy baseline (case3_numpy.py) on the paper's Case 3, in
# one invocation: prints the time per closed-loop step of each and their ratio.
#
#   bench/baseline/compare.sh                      # numpy 1 s, spacearm the full 20 s
#   NUMPY_DURATION=2 SPACEARM_DURATION=20 bench/baseline/compare.sh
#   CONTROLLERS=nftsmc_wnn,nftsmc bench/baseline/compare.sh
#
# What is compared, per controller: the wall time of one closed-loop step (controller update at
# Tc = 1e-4 s, zero-order hold, one RK4 step of the plant, disturbance at the stage times), on one
# thread each. spacearm: `spacearm run case3 --jobs 1 --no-plots`, whose summary gives each
# controller's wall time (the two controllers run one after the other); it includes spacearm's
# recording (every 10th sample) and metrics. numpy: case3_numpy.py, recording e every sample.
# The runs are of different lengths (pure numpy is about 100x slower); per-step times are
# comparable because the cost of a step does not depend on the time. As a check that both compute
# the same thing, the script also prints both final errors at t = NUMPY_DURATION.
#
# Installs numpy from PyPI into a virtual environment under target/ (or the user site when the
# venv module is missing). Not part of the test suite.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
numpy_duration=${NUMPY_DURATION:-1}
spacearm_duration=${SPACEARM_DURATION:-20}
controllers=${CONTROLLERS:-nftsmc_wnn,nftsmc}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# --- Python with numpy ------------------------------------------------------------------------
venv=$root/target/baseline-venv
if [ -x "$venv/bin/python" ] && "$venv/bin/python" -c 'import numpy' 2>/dev/null; then
    python=$venv/bin/python
elif python3 -m venv "$venv" >/dev/null 2>&1; then
    "$venv/bin/pip" install --quiet --disable-pip-version-check numpy
    python=$venv/bin/python
else
    echo "compare.sh: no venv module; installing numpy into the user site" >&2
    python3 -m pip install --quiet --user --disable-pip-version-check numpy
    python=python3
fi

# --- spacearm ---------------------------------------------------------------------------------
echo "==> spacearm: cargo build --release -p spacearm-cli"
spacearm_ok=1
if ! cargo build --release -q -p spacearm-cli 2>"$work/build.log"; then
    echo "compare.sh: spacearm-cli does not build (see below); only the numpy baseline runs" >&2
    tail -n 20 "$work/build.log" >&2
    spacearm_ok=0
fi
if [ "$spacearm_ok" = 1 ]; then
    echo "==> spacearm run case3 --set sim.duration=$spacearm_duration --no-plots --jobs 1"
    if ! "$root/target/release/spacearm" run case3 --out "$work/spacearm" \
        --set "sim.duration=$spacearm_duration" --no-plots --jobs 1 >"$work/spacearm.txt" 2>&1; then
        echo "compare.sh: \`spacearm run case3\` failed (is the CLI complete?):" >&2
        cat "$work/spacearm.txt" >&2
        spacearm_ok=0
    else
        cat "$work/spacearm.txt"
    fi
fi

# --- numpy ------------------------------------------------------------------------------------
echo "==> numpy: case3_numpy.py --duration $numpy_duration --controllers $controllers"
"$python" bench/baseline/case3_numpy.py --duration "$numpy_duration" --controllers "$controllers" \
    | tee "$work/numpy.txt"

# --- comparison -------------------------------------------------------------------------------
SPACEARM_OK=$spacearm_ok WORK=$work NUMPY_DURATION=$numpy_duration \
SPACEARM_DURATION=$spacearm_duration "$python" - <<'EOF'
import csv, os, re

work = os.environ["WORK"]
t_numpy = float(os.environ["NUMPY_DURATION"])
steps_spacearm = round(float(os.environ["SPACEARM_DURATION"]) / 1e-4)
numpy = {}
for line in open(os.path.join(work, "numpy.txt")):
    m = re.match(r"(\S+)\s+wall\s+\S+ s\s+(\S+) us/step\s+final \|e\| = \[(.*)\] rad", line)
    if m:
        numpy[m.group(1)] = (float(m.group(2)), [float(x) for x in m.group(3).split(",")])

print()
print("Per closed-loop step, one thread (controller update + RK4 step at Tc = dt = 1e-4 s):")
if os.environ["SPACEARM_OK"] != "1":
    for name, (us, _) in numpy.items():
        print(f"  {name:12} numpy {us:9.2f} us/step   spacearm: not available (see above)")
    raise SystemExit(0)

text = open(os.path.join(work, "spacearm.txt")).read()
walls = dict(re.findall(r"^(\S+)\s+([0-9.]+)s\s", text, re.M))
total = re.search(r"simulated in ([0-9.]+) s", text)
print(f"  {'controller':12} {'spacearm':>14} {'numpy':>14} {'numpy / spacearm':>18}")
for name, (us_numpy, e_numpy) in numpy.items():
    if name in walls:
        us_spacearm = float(walls[name]) / steps_spacearm * 1e6
        source = "its own wall time"
    elif total:  # older output without per-controller times: share the total evenly
        us_spacearm = float(total.group(1)) / (steps_spacearm * max(1, len(walls) or 2)) * 1e6
        source = "total / controllers"
    else:
        print(f"  {name:12} spacearm output not understood; see above")
        continue
    print(f"  {name:12} {us_spacearm:11.2f} us {us_numpy:11.2f} us {us_numpy / us_spacearm:17.0f}x"
          f"   (spacearm: {source})")
    # Same computation? Final errors at t = NUMPY_DURATION from spacearm's recorded time series.
    path = os.path.join(work, "spacearm", name, "timeseries.csv")
    if os.path.exists(path):
        for row in csv.DictReader(open(path)):
            if abs(float(row["t"]) - t_numpy) < 1e-9:
                e = [abs(float(row[f"e{i}"])) for i in range(3)]
                worst = max(abs(a - b) / max(abs(b), 1e-300) for a, b in zip(e_numpy, e))
                print(f"  {'':12} |e(t = {t_numpy:g} s)| spacearm [{e[0]:.6e}, {e[1]:.6e}, {e[2]:.6e}]"
                      f", numpy agrees to {worst:.1e} relative")
                break
EOF
