#!/usr/bin/env bash
# One shard of a sweep: task I of `sbatch --array=1-N` runs the sweep's runs k with
# k % N == I-1 into $OUT/shards/I. Submitted by submit.sh (which sets SWEEP, OUT and SHARDS).
#
# --resume: a task that is requeued (node failure, preemption) or resubmitted by hand
# (`sbatch --array=3 ... shard.sbatch`) goes on from its journal ($OUT/shards/I.journal)
# instead of starting over; with no journal it runs the whole shard. A journal left by another
# sweep (the sweep file changed) is refused with exit 2.
#SBATCH --job-name=spacearm-shard
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --requeue
set -euo pipefail
: "${SWEEP:?set SWEEP to the sweep file}" "${OUT:?set OUT to the output folder}"
: "${SHARDS:?set SHARDS to the number of shards}" "${SLURM_ARRAY_TASK_ID:?run as a job array}"
exec "${SPACEARM:-spacearm}" sweep "$SWEEP" \
    --shard "$SLURM_ARRAY_TASK_ID/$SHARDS" \
    --out "$OUT/shards/$SLURM_ARRAY_TASK_ID" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}" \
    --resume --quiet
