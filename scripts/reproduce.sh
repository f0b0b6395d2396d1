#!/usr/bin/env bash
# Reproduce the paper: the validation cases of Sec. 3, the three Section 4 studies, Figs. 5-18,
# and results/REPRODUCTION.md (published numbers beside ours, every textual claim with
# PASS/FAIL and its numbers).
#
#   scripts/reproduce.sh            # full run into results/ (under 20 s on 2 cores after the build)
#   scripts/reproduce.sh --quick    # coarse Section 4 grids into results/quick/ (seconds)
#
# Extra arguments go to `sweep reproduce` (see `sweep reproduce --help`: --out, --jobs,
# --force, --quiet). Exit codes: 0 every published number within its tolerance and every
# textual claim's verdict the documented one (the 11 claims that FAIL are documented findings:
# the paper's text this model does not reproduce, with the numbers in the report), 1 a
# published number outside its tolerance or a claim whose verdict changed (a check that broke,
# or a model that changed: the message names the claim; crates/sweep/src/reproduce/outcome.rs,
# EXPECTED), 2 the reproduction could not run.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked --bin sweep
exec target/release/sweep reproduce "$@"
