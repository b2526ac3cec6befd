#!/usr/bin/env bash
# Submits a sweep to Slurm as a job array of N shards and a merge job that waits for them.
#
#   examples/cluster/submit.sh SWEEP_FILE OUT_DIR [N]      # N shards, default 8
#
# Shard I (I = 1..N, $SLURM_ARRAY_TASK_ID) writes OUT_DIR/shards/I/shard.jsonl; the merge job
# writes the sweep's tables to OUT_DIR/tables (runs.csv, runs.parquet, summary.csv,
# summary.json), byte for byte what `spacearm sweep SWEEP_FILE --out OUT_DIR/tables` writes on
# one machine. Logs go to OUT_DIR/logs. Extra sbatch options (partition, account) can be given
# in SBATCH_SHARD_OPTS and SBATCH_MERGE_OPTS, e.g. SBATCH_SHARD_OPTS="--partition=short".
set -euo pipefail
if [[ $# -lt 2 || $# -gt 3 ]]; then
    echo "usage: $0 SWEEP_FILE OUT_DIR [N]" >&2
    exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
sweep=$(realpath "$1")
out=$(realpath -m "$2")
shards=${3:-8}
mkdir -p "$out/logs" "$out/shards"
# The jobs run "${SPACEARM:-spacearm}": the binary on PATH, or the one SPACEARM names.
command -v "${SPACEARM:-spacearm}" >/dev/null || {
    echo "$0: ${SPACEARM:-spacearm} not found: put it on PATH or set SPACEARM" >&2
    exit 2
}

export SWEEP=$sweep OUT=$out SHARDS=$shards
# shellcheck disable=SC2086
array=$(sbatch --parsable --array="1-$shards" --export=ALL \
    --output="$out/logs/shard-%a.log" ${SBATCH_SHARD_OPTS:-} "$here/shard.sbatch")
array=${array%%;*}  # --parsable prints "jobid[;cluster]"
# afterany: the merge runs even if a shard failed, and then says which runs are missing.
# shellcheck disable=SC2086
merge=$(sbatch --parsable --dependency="afterany:$array" --export=ALL \
    --output="$out/logs/merge.log" ${SBATCH_MERGE_OPTS:-} "$here/merge.sbatch")
echo "shards: job array $array (1-$shards) -> $out/shards/"
echo "merge:  job ${merge%%;*} after the array -> $out/tables/"
