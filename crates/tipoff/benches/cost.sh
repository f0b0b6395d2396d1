#!/usr/bin/env bash
# Instructions of one launch and of a run's fixed cost, by callgrind, for the cases in
# benches/cases/*.toml (README "Per-launch instructions").
#
#   crates/tipoff/benches/cost.sh [SWEEP_BINARY] [CASE...]     (default: target/release/sweep, all)
#
# Each case is a one-launch study run with `--jobs 1` under
# `valgrind --tool=callgrind --dump-after=tipoff::solve::takeoff`: every call of `takeoff`
# closes a profile part, so the last part is the study's launch (from the end of the launch
# before it) and everything else -- process start, the study file, the solver identity's own
# launches, writing the tables -- is the run's fixed cost. Prints one line per case: total,
# launch, fixed, then the table row (theta_deg, theta_dot_deg, steps, rhs_evals,
# newton_iterations).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="${1:-target/release/sweep}"
shift || true
cases=("$@")
if [ ${#cases[@]} -eq 0 ]; then
  cases=(ee10 ee20 ee50 case1 resting captive)
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for c in "${cases[@]}"; do
  d="$work/$c"
  mkdir -p "$d"
  valgrind --tool=callgrind --callgrind-out-file="$d/cg" --dump-after='tipoff::solve::takeoff' \
    "$bin" run "$here/cases/$c.toml" --out "$d/out" --quiet --jobs 1 > "$d/vg.txt" 2>&1
  total=$(grep "I   refs" "$d/vg.txt" | awk '{gsub(",", "", $NF); print $NF}')
  last=$(ls "$d"/cg.* | sort -t. -k2 -n | tail -1)
  launch=$(awk '/^totals:/ {print $2}' "$last")
  echo "$c total=$total launch=$launch fixed=$((total - launch)) $(tail -1 "$d/out/table.csv")"
done
