#!/usr/bin/env bash
# Runs shard.sbatch and merge.sbatch on this machine as Slurm would (one array task after
# another), to try the scripts without a cluster:
#
#   SPACEARM=target/release/spacearm examples/cluster/run-local.sh SWEEP_FILE OUT_DIR [N]
set -euo pipefail
if [[ $# -lt 2 || $# -gt 3 ]]; then
    echo "usage: $0 SWEEP_FILE OUT_DIR [N]" >&2
    exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
SWEEP=$(realpath "$1")
OUT=$(realpath -m "$2")
SHARDS=${3:-3}
export SWEEP OUT SHARDS
export SLURM_CPUS_PER_TASK=${SLURM_CPUS_PER_TASK:-1}
mkdir -p "$OUT/shards"
for i in $(seq 1 "$SHARDS"); do
    SLURM_ARRAY_TASK_ID=$i bash "$here/shard.sbatch"
done
bash "$here/merge.sbatch"
