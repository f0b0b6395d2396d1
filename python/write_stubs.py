#!/usr/bin/env python3
"""Writes python/tipoff/__init__.pyi, the type stubs of the package, from the installed
extension: the parameters (their names, types and Table 1 defaults) and the outputs (names,
units, descriptions) come from the engine itself, so the stubs cannot drift from it
(python/tests/test_stubs.py checks that they match).

    python python/write_stubs.py [--check]   # with the package installed (pip install ./python)
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
# The installed package, not the sources beside this script (they lack the extension).
sys.path = [p for p in sys.path if Path(p or ".").resolve() != HERE]

import tipoff  # noqa: E402
from tipoff import _native  # noqa: E402

OUT = HERE / "tipoff" / "__init__.pyi"

PARAM_TYPES = {
    "d_r": "Optional[float]",
    "j": "Optional[float]",
    "zeta_f": "Optional[float]",
    "thrust_curve": "Optional[Dict[str, List[List[float]]]]",
    "shoes": "Union[str, Dict[str, str]]",
    "solver": "Dict[str, Any]",
    "regime": "Dict[str, float]",
    "aero": "Optional[Dict[str, float]]",
    "e_g_i_g_lateral": "Optional[float]",
}


def param_type(name: str, value) -> str:
    if name in PARAM_TYPES:
        return PARAM_TYPES[name]
    return type(value).__name__


def output_type(name: str, unit: str, flag: bool, value) -> str:
    if flag:
        return "bool"
    if name == "t_first_lift_off" or value is None:
        # Empty for the launch sampled (the wind's outputs without aerodynamics).
        return "Optional[float]"
    return "int" if isinstance(value, int) else "float"


def main() -> int:
    defaults = tipoff.Params().to_dict()
    sample = tipoff.takeoff(tipoff.Params.case3()).to_dict()
    lines = [
        '"""Type stubs of tipoff (written by python/write_stubs.py from the engine; do not edit)."""',
        "",
        "import os",
        "from typing import Any, Dict, Iterable, List, Mapping, NamedTuple, Optional, Tuple, Union",
        "",
        "import numpy as np",
        "",
        "__version__: str",
        "OUTPUTS: Tuple[str, ...]",
        "",
        "class SolveError(Exception):",
        '    """A launch that could not be computed; the message says why, where and when."""',
        "",
        "class OutOfRegime(SolveError):",
        '    """A launch that left the model\'s validity regime (docs/REGIME.md): not a result."""',
        "    check: str",
        "    beam: Optional[str]",
        "    value: float",
        "    limit: float",
        "    field: Optional[str]",
        "    at: str",
        "    t: Optional[float]",
        "    phase: Optional[str]",
        "    x: Optional[float]",
        "    takeoff: Optional[Dict[str, Any]]",
        "",
        "class Params:",
        '    """One launch\'s parameters (Table 1 unless changed); see help(tipoff.Params)."""',
    ]
    for k, v in defaults.items():
        lines.append(f"    {k}: {param_type(k, v)}  # default {v!r}")
    lines += [
        "    def __init__(self, **params: Any) -> None: ...",
        "    @classmethod",
        '    def case1(cls) -> "Params": ...',
        "    @classmethod",
        '    def case2(cls) -> "Params": ...',
        "    @classmethod",
        '    def case3(cls) -> "Params": ...',
        "    @classmethod",
        '    def from_dict(cls, params: Mapping[str, Any]) -> "Params": ...',
        '    def replace(self, **changes: Any) -> "Params": ...',
        "    def to_dict(self) -> Dict[str, Any]: ...",
        "    @property",
        "    def derived(self) -> Dict[str, float]: ...",
        "",
        "class Takeoff:",
        '    """The take-off summary: every output of the study catalogue (units as the table\'s)."""',
        "    status: str",
    ]
    for name, unit, desc, flag in _native.CATALOG:
        u = f"[{unit}] " if unit else ""
        lines.append(f"    {name}: {output_type(name, unit, flag, sample[name])}  # {u}{desc}")
    lines += [
        "    def __init__(self, values: Mapping[str, Any]) -> None: ...",
        "    def to_dict(self) -> Dict[str, Any]: ...",
        "",
        "class Launch:",
        '    """One launch with its full history (simulate)."""',
        "    params: Params",
        "    takeoff: Takeoff",
        "    history: Dict[str, np.ndarray]",
        "    events: List[Dict[str, Any]]",
        "    takeoff_state: Dict[str, Any]",
        "    def __getitem__(self, column: str) -> np.ndarray: ...",
        "    def __len__(self) -> int: ...",
        "    def rocketpy_initial_solution(self) -> List[float]: ...",
        "    def to_pandas(self) -> Any: ...",
        "    def events_to_pandas(self) -> Any: ...",
        "",
        "class Matrix(NamedTuple):",
        "    output: str",
        "    row_axis: str",
        "    rows: np.ndarray",
        "    column_axis: str",
        "    columns: np.ndarray",
        "    values: np.ndarray",
        "",
        "class StudyResult:",
        '    """What run_study ran and wrote."""',
        "    out_dir: os.PathLike",
        "    report: Dict[str, Any]",
        "    metadata: Dict[str, Any]",
        "    columns: Dict[str, np.ndarray]",
        "    matrices: Dict[str, Matrix]",
        "    stats: Optional[Dict[str, Any]]",
        "    sensitivity: Optional[Dict[str, Any]]",
        "    def table(self, pandas: Optional[bool] = ...) -> Any: ...",
        "",
        "def takeoff(params: Params) -> Takeoff: ...",
        "def simulate(params: Params) -> Launch: ...",
        "def takeoff_many(",
        "    designs: Union[Iterable[Params], Mapping[str, Any], Any],",
        "    jobs: Optional[int] = ...,",
        "    pandas: Optional[bool] = ...,",
        ") -> Any: ...",
        "def run_study(",
        "    path: Union[str, os.PathLike],",
        "    out: Union[str, os.PathLike, None] = ...,",
        "    jobs: Optional[int] = ...,",
        "    progress: bool = ...,",
        "    force: bool = ...,",
        ") -> StudyResult: ...",
        "",
    ]
    text = "\n".join(lines)
    if "--check" in sys.argv:
        return 0 if OUT.read_text() == text else 1
    OUT.write_text(text)
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
