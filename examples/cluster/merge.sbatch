#!/usr/bin/env bash
# Merges the shards $OUT/shards/1..$SHARDS into the sweep's tables in $OUT/tables.
# Submitted by submit.sh with --dependency=afterany on the shard array. If a shard is missing
# or from another sweep, spacearm names it, writes nothing and exits 2: rerun that shard
# (`sbatch --array=I --export=ALL,SWEEP=...,OUT=...,SHARDS=... shard.sbatch`), then this job.
#SBATCH --job-name=spacearm-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
set -euo pipefail
: "${OUT:?set OUT to the output folder}" "${SHARDS:?set SHARDS to the number of shards}"
shards=()
for i in $(seq 1 "$SHARDS"); do
    shards+=("$OUT/shards/$i")
done
exec "${SPACEARM:-spacearm}" sweep-merge "${shards[@]}" --out "$OUT/tables"
