#!/usr/bin/env bash
# Submit a sweep study to SLURM as a job array of N shards plus the merge job.
#
#   scripts/slurm/submit.sh STUDY N [SBATCH_OPTION...]
#
# Submits shard.sbatch as `--array=0-(N-1)` (task K runs `sweep run STUDY --shard K/N`), then
# merge.sbatch with `--dependency=afterok:<array job id>` (`sweep merge STUDY --shards N`).
# Extra arguments go to both sbatch calls (`--partition=short --time=02:00:00 --account=x`).
# Environment:
#   SWEEP_BIN   the sweep binary (default: target/release/sweep of this repository if built,
#               else `sweep` on PATH); on a cluster, on a filesystem every node sees
#   SWEEP_OUT   the results directory (default: results/<study name> under the submit
#               directory); shared by every node
#   SWEEP_CPUS  CPUs per shard, passed to --cpus-per-task and to sweep's --jobs (default 2)
#   SWEEP_LOGS  where the jobs' output goes (default: slurm-logs/ under the submit directory)
#   SWEEP_MERGE_SBATCH  options for the merge job only (e.g. "--mem=6G": a 10^6-point merge
#               needs ~4 GB, studies/README.md "On a cluster"), split on spaces
# Prints the two job ids, the last line `array=<id> merge=<id>`. Exit 2 on bad arguments
# or a study that `sweep check` refuses (nothing submitted).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
usage() { echo "usage: $0 STUDY N [SBATCH_OPTION...]  (N: shards, at least 1)" >&2; exit 2; }
[ $# -ge 2 ] || usage
study="$1"; n="$2"; shift 2
[[ "$n" =~ ^[0-9]+$ ]] && [ "$n" -ge 1 ] || { echo "submit.sh: N must be a whole number >= 1, not '$n'" >&2; exit 2; }
[ -f "$study" ] || { echo "submit.sh: no study file $study" >&2; exit 2; }
study="$(cd "$(dirname "$study")" && pwd)/$(basename "$study")"
bin="${SWEEP_BIN:-}"
if [ -z "$bin" ]; then
  if [ -x "$repo/target/release/sweep" ]; then bin="$repo/target/release/sweep"; else bin="$(command -v sweep || true)"; fi
fi
[ -n "$bin" ] && [ -x "$bin" ] || { echo "submit.sh: no sweep binary (build it, or set SWEEP_BIN)" >&2; exit 2; }
cpus="${SWEEP_CPUS:-2}"
[[ "$cpus" =~ ^[0-9]+$ ]] && [ "$cpus" -ge 1 ] || { echo "submit.sh: SWEEP_CPUS must be >= 1, not '$cpus'" >&2; exit 2; }
logs="${SWEEP_LOGS:-slurm-logs}"
mkdir -p "$logs"
logs="$(cd "$logs" && pwd)"
# Refuse a bad study here, before anything waits in a queue.
"$bin" check "$study" > /dev/null || exit 2
export SWEEP_STUDY="$study" SWEEP_SHARDS="$n" SWEEP_BIN="$bin"
if [ -n "${SWEEP_OUT:-}" ]; then
  mkdir -p "$SWEEP_OUT"; SWEEP_OUT="$(cd "$SWEEP_OUT" && pwd)"; export SWEEP_OUT
fi
array_id="$(sbatch --parsable --export=ALL --array="0-$((n - 1))" --cpus-per-task="$cpus" \
  --output="$logs/%x-%A_%a.out" "$@" "$here/shard.sbatch" | cut -d';' -f1)"
read -r -a merge_opts <<< "${SWEEP_MERGE_SBATCH:-}"
merge_id="$(sbatch --parsable --export=ALL --dependency="afterok:$array_id" \
  --output="$logs/%x-%j.out" "$@" "${merge_opts[@]}" "$here/merge.sbatch" | cut -d';' -f1)"
echo "submit.sh: $(basename "$study"): array job $array_id ($n shards, $cpus CPU(s) each), merge job $merge_id (afterok:$array_id); logs in $logs" >&2
echo "array=$array_id merge=$merge_id"
