#!/usr/bin/env bash
# The merge job of a sharded sweep study: `sweep merge STUDY --shards N`, submitted by
# submit.sh with --dependency=afterok:<array job id>, so it starts once every shard exited 0.
# It folds the shards' points.K-of-N.jsonl into points.jsonl and writes table.csv, table.json
# and the matrices (those of a single-machine run, byte for byte). Exit 1 when points are
# missing (listed by shard in this job's output) or some launches failed; 2 on bad input.
#
#SBATCH --job-name=sweep-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
: "${SWEEP_STUDY:?the study file (submit.sh sets it)}"
: "${SWEEP_SHARDS:?the shard count N (submit.sh sets it)}"
args=(merge "$SWEEP_STUDY" --shards "$SWEEP_SHARDS")
if [ -n "${SWEEP_OUT:-}" ]; then args+=(--out "$SWEEP_OUT"); fi
exec "${SWEEP_BIN:-sweep}" "${args[@]}"
