#!/usr/bin/env bash
# One shard of a sweep study: the sbatch template of a SLURM job array over N shards.
#
# submit.sh submits it as `sbatch --array=0-(N-1) --cpus-per-task=C shard.sbatch`, with the
# study in SWEEP_STUDY, N in SWEEP_SHARDS, the binary in SWEEP_BIN and the results directory
# in SWEEP_OUT (exported). Array task K runs `sweep run STUDY --shard K/N --jobs C`: the grid
# indices i with i % N == K, records into OUT/points.K-of-N.jsonl (README, "On a cluster").
# N is passed explicitly, not taken from SLURM_ARRAY_TASK_COUNT, so a resubmission of some
# tasks only (`sbatch --array=3,7 ... shard.sbatch`, same variables) still runs shards 3 and
# 7 of N. A shard exits 0 once each of its points has a record (failed launches are rows of
# the merged table), 2 if it could not run.
#
#SBATCH --job-name=sweep-shard
#SBATCH --cpus-per-task=2
set -euo pipefail
: "${SWEEP_STUDY:?the study file (submit.sh sets it)}"
: "${SWEEP_SHARDS:?the shard count N (submit.sh sets it)}"
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with --array=0-$((SWEEP_SHARDS - 1))}"
args=(run "$SWEEP_STUDY" --shard "$SLURM_ARRAY_TASK_ID/$SWEEP_SHARDS" --jobs "${SLURM_CPUS_PER_TASK:-1}")
if [ -n "${SWEEP_OUT:-}" ]; then args+=(--out "$SWEEP_OUT"); fi
echo "sweep shard $SLURM_ARRAY_TASK_ID/$SWEEP_SHARDS on $(hostname -s), ${SLURM_CPUS_PER_TASK:-1} CPU(s)" >&2
exec "${SWEEP_BIN:-sweep}" "${args[@]}"
