#!/usr/bin/env bash
# spacearm against the straightforward numpy baseline (case3_numpy.py) on the paper's Case 3, in
# one invocation: prints the time per closed-loop step of each and their ratio.
#
#   bench/baseline/compare.sh                      # numpy 1 s, spacearm the full 20 s, best of 3
#   REPEAT=5 NUMPY_DURATION=2 bench/baseline/compare.sh
#   CONTROLLERS=nftsmc_wnn,nftsmc bench/baseline/compare.sh
#   SPACEARM_BIN=/path/to/older/spacearm bench/baseline/compare.sh   # another build
#
# What is compared, on one thread each, alternating REPEAT times (best
# of each):
# - spacearm as a new user runs it: the whole process `spacearm run case3 --jobs 1 --no-plots`
#   (start-up, both controllers' 200 000 steps, recording every 10th sample, metrics, and every
#   result file written: CSV, Parquet, JSON), its wall time divided by the steps of both
#   controllers;
# - numpy: case3_numpy.py's plain per-step loop (controller update at Tc = 1e-4 s, zero-order
#   hold, one RK4 step of the plant, disturbance at the stage times), its own time per step
#   averaged over the same two controllers.
# Also printed: spacearm's simulation alone, per controller (its summary's wall times), and both
# final errors at t = NUMPY_DURATION as a check that both compute the same thing.
#
# Installs numpy from PyPI into a virtual environment under target/ (or the user site when the
# venv module is missing). Not part of the test suite.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
numpy_duration=${NUMPY_DURATION:-1}
spacearm_duration=${SPACEARM_DURATION:-20}
repeat=${REPEAT:-3}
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
spacearm_ok=1
if [ -n "${SPACEARM_BIN:-}" ]; then
    bin=$SPACEARM_BIN # another build, say an older commit's
else
    echo "==> spacearm: cargo build --release -p spacearm-cli"
    bin=$root/target/release/spacearm
    if ! cargo build --release -q -p spacearm-cli 2>"$work/build.log"; then
        echo "compare.sh: spacearm-cli does not build (see below); only the numpy baseline runs" >&2
        tail -n 20 "$work/build.log" >&2
        spacearm_ok=0
    fi
fi

# --- alternating runs ------------------------------------------------------------------------
TIMEFORMAT=%R
for i in $(seq "$repeat"); do
    if [ "$spacearm_ok" = 1 ]; then
        echo "==> [$i/$repeat] spacearm run case3 --set sim.duration=$spacearm_duration --no-plots --jobs 1"
        rm -rf "$work/spacearm"
        if ! { time "$bin" run case3 --out "$work/spacearm" \
            --set "sim.duration=$spacearm_duration" --no-plots --jobs 1 >"$work/spacearm.txt" 2>&1; } \
            2>>"$work/spacearm.wall"; then
            echo "compare.sh: \`spacearm run case3\` failed (is the CLI complete?):" >&2
            cat "$work/spacearm.txt" >&2
            spacearm_ok=0
        else
            echo "    $(tail -n 1 "$work/spacearm.wall") s"
            cat "$work/spacearm.txt" >>"$work/spacearm.all"
        fi
    fi
    echo "==> [$i/$repeat] numpy: case3_numpy.py --duration $numpy_duration --controllers $controllers"
    "$python" bench/baseline/case3_numpy.py --duration "$numpy_duration" --controllers "$controllers" \
        | tee -a "$work/numpy.txt"
done

# --- comparison -------------------------------------------------------------------------------
SPACEARM_OK=$spacearm_ok WORK=$work NUMPY_DURATION=$numpy_duration \
SPACEARM_DURATION=$spacearm_duration "$python" - <<'EOF'
import csv, os, re

work = os.environ["WORK"]
t_numpy = float(os.environ["NUMPY_DURATION"])
steps_spacearm = round(float(os.environ["SPACEARM_DURATION"]) / 1e-4)
# Best of the repeats, per controller.
numpy = {}
for line in open(os.path.join(work, "numpy.txt")):
    m = re.match(r"(\S+)\s+wall\s+\S+ s\s+(\S+) us/step\s+final \|e\| = \[(.*)\] rad", line)
    if m:
        us, e = float(m.group(2)), [float(x) for x in m.group(3).split(",")]
        if m.group(1) not in numpy or us < numpy[m.group(1)][0]:
            numpy[m.group(1)] = (us, e)
numpy_mean = sum(us for us, _ in numpy.values()) / len(numpy)

print()
if os.environ["SPACEARM_OK"] != "1":
    for name, (us, _) in numpy.items():
        print(f"  {name:12} numpy {us:9.2f} us/step   spacearm: not available (see above)")
    raise SystemExit(0)

walls = [float(w) for w in open(os.path.join(work, "spacearm.wall")).read().split()]
per_step = min(walls) / (steps_spacearm * len(numpy)) * 1e6
print(f"Whole process, both controllers, one thread (best of {len(walls)} each):")
print(f"  spacearm run case3 --jobs 1 --no-plots: {min(walls):.3f} s for {len(numpy)} x {steps_spacearm} steps"
      f" = {per_step:.3f} us/step, files written")
print(f"  numpy plain loop:                       {numpy_mean:.2f} us/step (mean of {', '.join(numpy)})")
print(f"  numpy / spacearm:                       {numpy_mean / per_step:.0f}x")

print()
print("Simulation alone, per controller (spacearm's summary wall times, best of the repeats):")
text = open(os.path.join(work, "spacearm.all")).read()
sim = {}
for name, wall in re.findall(r"^(\S+)\s+([0-9.]+)s\s", text, re.M):
    sim[name] = min(float(wall), sim.get(name, float("inf")))
print(f"  {'controller':12} {'spacearm':>14} {'numpy':>14} {'numpy / spacearm':>18}")
for name, (us_numpy, e_numpy) in numpy.items():
    if name not in sim:
        print(f"  {name:12} spacearm output not understood; see above")
        continue
    us_spacearm = sim[name] / steps_spacearm * 1e6
    print(f"  {name:12} {us_spacearm:11.2f} us {us_numpy:11.2f} us {us_numpy / us_spacearm:17.0f}x")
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
