"""Shared helpers: the repository, the `sweep` binary the values are compared with, and
study files written for a test."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path
from typing import Any, Dict, List

import pytest

REPO = Path(__file__).resolve().parents[2]


def sweep_binary() -> Path:
    """`$SWEEP`, or the release build in the repository's target directory (built by
    scripts/python_test.sh). Missing, the comparison tests fail rather than skip."""
    path = Path(os.environ.get("SWEEP", REPO / "target" / "release" / "sweep"))
    if not path.exists():
        pytest.fail(f"no sweep binary at {path}: run `cargo build --release --bin sweep` or set SWEEP")
    return path


def sweep(*args: str, cwd: Path = REPO, check: bool = True) -> subprocess.CompletedProcess:
    """Run `sweep ARGS` in `cwd`; with `check`, fail on a non-zero exit."""
    out = subprocess.run(
        [str(sweep_binary()), *args], cwd=cwd, capture_output=True, text=True
    )
    if check and out.returncode != 0:
        pytest.fail(f"sweep {' '.join(args)} exited {out.returncode}: {out.stderr}")
    return out


def toml_value(v: Any) -> str:
    """A Python value as TOML (numbers in repr, which TOML reads back exactly)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {toml_value(x)}" for k, x in v.items()) + " }"
    raise TypeError(v)


def sets_study(path: Path, designs: List[Dict[str, Any]]) -> Path:
    """A study file of one categorical axis, a set per design, every output tabulated."""
    sets = ",\n".join(
        "  { " + ", ".join([f'label = "d{i}"'] + [f"{k} = {toml_value(v)}" for k, v in d.items()]) + " }"
        for i, d in enumerate(designs)
    )
    path.write_text(
        f'[study]\non_invalid = "record"\n\n[[axis]]\nname = "design"\nsets = [\n{sets},\n]\n\n'
        '[outputs]\ncolumns = "all"\n'
    )
    return path


def table_rows(out_dir: Path) -> List[Dict[str, Any]]:
    with open(out_dir / "table.json") as f:
        return json.load(f)["rows"]
