"""Studies: :func:`run_study`, :class:`StudyResult`, :class:`Matrix`."""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path
from typing import Any, Dict, List, NamedTuple, Optional, Union

import numpy as np

from . import _native


class Matrix(NamedTuple):
    """A contour matrix of a two-axis study (``<output>.csv``): ``values[i, j]`` is the
    output at ``rows[i]`` of the first axis and ``columns[j]`` of the second (``NaN`` where
    the point is not ok)."""

    #: The output's name.
    output: str
    #: The first axis's name and values (down).
    row_axis: str
    rows: np.ndarray
    #: The second axis's name and values (across).
    column_axis: str
    columns: np.ndarray
    #: The matrix.
    values: np.ndarray


def _number(cell: str) -> float:
    return float(cell) if cell else float("nan")


def _axis(cells: List[str]) -> np.ndarray:
    """An axis's values: numbers, or the labels of a categorical axis."""
    try:
        return np.array([_number(c) for c in cells])
    except ValueError:
        return np.array(cells, dtype=object)


def _read_matrix(path: Path) -> Matrix:
    with open(path, newline="") as f:
        lines = list(csv.reader(f))
    corner, *across = lines[0]
    row_axis, _, column_axis = corner.partition("\\")
    body = lines[1:]
    return Matrix(
        output=path.stem,
        row_axis=row_axis,
        rows=_axis([r[0] for r in body]),
        column_axis=column_axis,
        columns=_axis(across),
        values=np.array([[_number(c) for c in r[1:]] for r in body]),
    )


def _columns(table: Dict[str, Any]) -> Dict[str, np.ndarray]:
    """The rows of ``table.json`` as columns: numbers as float (``NaN`` for an empty cell),
    integer columns as int64 when complete, flags as bool when complete, words as objects."""
    names = [c["name"] for c in table["columns"]]
    rows = table["rows"]
    out: Dict[str, np.ndarray] = {}
    for n in names:
        vals = [r.get(n) for r in rows]
        present = [v for v in vals if v is not None]
        if present and len(present) == len(vals) and all(isinstance(v, bool) for v in vals):
            out[n] = np.array(vals, dtype=bool)
        elif present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
            if len(present) == len(vals) and all(isinstance(v, int) for v in vals):
                out[n] = np.array(vals, dtype=np.int64)
            else:
                out[n] = np.array([np.nan if v is None else v for v in vals], dtype=float)
        else:
            out[n] = np.array(vals, dtype=object)
    return out


def _read_json(path: Path) -> Optional[Dict[str, Any]]:
    if not path.exists():
        return None
    with open(path) as f:
        return json.load(f)


class StudyResult:
    """What :func:`run_study` ran and wrote.

    Attributes: ``out_dir`` (the results directory), ``report`` (points, resumed, computed,
    totals per status, wall time, threads), ``metadata`` (``table.json``'s: the study, the
    solver, the axes, the fixed quantities), ``columns`` (the table's columns as numpy
    arrays), ``matrices`` (a :class:`Matrix` per ``<output>.csv`` of a two-axis study),
    ``stats`` and ``sensitivity`` (``stats.json``, ``sensitivity.json`` of a sampled design,
    else ``None``). :meth:`table` gives the table as a DataFrame.
    """

    def __init__(self, out_dir: Path, report: Dict[str, Any]) -> None:
        self.out_dir = out_dir
        self.report = report
        table = _read_json(out_dir / "table.json") or {"metadata": {}, "columns": [], "rows": []}
        self.metadata: Dict[str, Any] = table["metadata"]
        self.columns: Dict[str, np.ndarray] = _columns(table)
        names = self.metadata.get("matrices") or []
        self.matrices: Dict[str, Matrix] = {
            n: _read_matrix(out_dir / f"{n}.csv") for n in names if (out_dir / f"{n}.csv").exists()
        }
        self.stats = _read_json(out_dir / "stats.json")
        self.sensitivity = _read_json(out_dir / "sensitivity.json")

    def table(self, pandas: Optional[bool] = None):
        """The table (``table.csv``'s columns and rows) as a pandas DataFrame, or as a dict
        of numpy arrays without pandas or with ``pandas=False``."""
        if pandas is not False:
            try:
                import pandas as pd

                return pd.DataFrame(self.columns)
            except ImportError:
                if pandas:
                    raise
        return dict(self.columns)

    def __repr__(self) -> str:
        t = self.report.get("totals", {})
        return f"StudyResult({str(self.out_dir)!r}, {t})"


def run_study(
    path: Union[str, "os.PathLike[str]"],
    out: Union[str, "os.PathLike[str]", None] = None,
    jobs: Optional[int] = None,
    progress: bool = True,
    force: bool = False,
) -> StudyResult:
    """Run a study file as ``sweep run`` does: the same plan, the same results files
    (byte for byte), resuming what an earlier run left in the results directory.

    ``out``: the results directory (default ``results/<study name>``, relative to the working
    directory, as ``sweep run``); ``jobs``: threads (default every core); ``progress``: a
    progress bar on a terminal's stderr; ``force``: discard earlier results and start over.
    A bad study file raises ``ValueError`` with ``sweep``'s message; a run that cannot proceed
    (a results directory in use or of another study) ``RuntimeError``. Ctrl-C stops the run
    once the launches in flight are recorded and raises ``KeyboardInterrupt``; no tables are
    written, and a rerun resumes from the records.
    """
    if jobs is not None and (int(jobs) != jobs or jobs < 1):
        raise ValueError(f"`jobs`: expected a number of threads, at least 1, not {jobs!r}")
    report = _native.run_study(
        os.fspath(path), None if out is None else os.fspath(out), jobs, progress, force
    )
    return StudyResult(Path(report["out_dir"]), report)


__all__: List[str] = ["Matrix", "StudyResult", "run_study"]
