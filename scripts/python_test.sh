#!/usr/bin/env bash
# The Python package end to end: a fresh virtual environment, the package installed exactly as
# the README says (`pip install ./python`: maturin from the package index builds the extension
# from crates/tipoff-py into an abi3 wheel), then its pytest suite (python/tests), which runs
# `sweep` itself for the values it compares with (built here if missing).
#
#   scripts/python_test.sh [PYTEST ARGS...]
#
# Env: PYTHON (default python3), TIPOFF_VENV (default: a temporary directory, removed after).
set -euo pipefail
cd "$(dirname "$0")/.."

python="${PYTHON:-python3}"
venv="${TIPOFF_VENV:-}"
if [ -z "$venv" ]; then
  venv="$(mktemp -d)/venv"
  trap 'rm -rf "$(dirname "$venv")"' EXIT
fi
"$python" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
# The README's install command, then what the tests use.
"$venv/bin/python" -m pip install ./python
"$venv/bin/python" -m pip install --quiet pytest pandas
cargo build --release --locked --bin sweep
SWEEP="$PWD/target/release/sweep" "$venv/bin/python" -m pytest python/tests -q "$@"
