"""run_study: the same files as `sweep run`, byte for byte; resume; the table, matrices,
statistics and sensitivity read back; bad study files; Ctrl-C keeps the records."""

from __future__ import annotations

import _thread
import filecmp
import json
import shutil
import signal
import threading

import numpy as np
import pytest

import tipoff
from conftest import REPO, sweep

# Files a run writes whose bytes depend on the run (dates, wall times, threads): never compared.
RUN_SPECIFIC = {"run.json", "points.jsonl"}


def compare_dirs(a, b):
    names = sorted(p.name for p in a.iterdir() if p.is_file() and p.name not in RUN_SPECIFIC)
    assert names == sorted(p.name for p in b.iterdir() if p.is_file() and p.name not in RUN_SPECIFIC)
    for n in names:
        assert filecmp.cmp(a / n, b / n, shallow=False), n
    return names


def test_a_grid_study_writes_sweeps_bytes_and_resumes(tmp_path):
    study = REPO / "studies" / "guideway_length.toml"  # 243 launches, Figs. 13-14
    sweep("run", str(study), "--out", str(tmp_path / "cli"), "--quiet", check=False)
    r = tipoff.run_study(study, out=tmp_path / "py", jobs=2, progress=False)
    names = compare_dirs(tmp_path / "cli", tmp_path / "py")
    assert "table.csv" in names and "theta_deg.csv" in names
    assert r.report["points"] == 243 and r.report["computed"] == 243 and r.report["resumed"] == 0
    assert sum(r.report["totals"][k] for k in ("ok", "failed", "out_of_regime", "invalid")) == 243
    # The committed table too (the same study and solver give the same bytes anywhere).
    assert filecmp.cmp(tmp_path / "py" / "table.csv", REPO / "results/guideway_length/table.csv", shallow=False)
    # Rerun: everything resumed, nothing launched, the same bytes.
    again = tipoff.run_study(study, out=tmp_path / "py", jobs=1, progress=False)
    assert again.report["computed"] == 0 and again.report["resumed"] == 243
    compare_dirs(tmp_path / "cli", tmp_path / "py")


def test_the_table_and_matrices_read_back(tmp_path):
    study = REPO / "studies" / "shoe_distance.toml"  # 123 launches, Figs. 15-16
    r = tipoff.run_study(study, out=tmp_path / "out", progress=False)
    with open(tmp_path / "out" / "table.json") as f:
        rows = json.load(f)["rows"]
    cols = r.columns
    assert len(cols["status"]) == len(rows) == 123
    ok = [i for i, row in enumerate(rows) if row["status"] == "ok"]
    for i in ok:
        assert cols["theta_deg"][i] == rows[i]["theta_deg"]
    assert r.metadata["study"] == "shoe_distance"
    m = r.matrices["theta_deg"]
    assert m.values.shape == (len(m.rows), len(m.columns))
    # The matrix holds the table's values at its axes' coordinates.
    d_col = m.row_axis
    for i in ok[:10]:
        row = rows[i]
        ri = int(np.flatnonzero(m.rows == row[d_col])[0])
        ci = int(np.flatnonzero(m.columns == row[m.column_axis])[0])
        assert m.values[ri, ci] == row["theta_deg"]
    pd = pytest.importorskip("pandas")
    df = r.table()
    assert isinstance(df, pd.DataFrame) and len(df) == 123
    assert isinstance(r.table(pandas=False), dict)
    assert r.stats is None and r.sensitivity is None


def test_a_sampled_study_has_its_statistics_and_sensitivity(tmp_path):
    text = """
[study]
name = "tiny_saltelli"
design = "saltelli"
samples = 8
seed = 3

[[uncertain]]
param = "p_max"
distribution = "normal"
sd = 1750.0

[[uncertain]]
param = "e_g_i_g"
distribution = "lognormal"
sd = 1.2e6

[[uncertain]]
param = "xi_v"
distribution = "uniform"
low = 0.01
high = 0.05

[limits]
theta_dot_deg = { abs_max = 30.0 }
"""
    study = tmp_path / "tiny.toml"
    study.write_text(text)
    sweep("run", str(study), "--out", str(tmp_path / "cli"), "--quiet", check=False)
    r = tipoff.run_study(study, out=tmp_path / "py", progress=False)
    names = compare_dirs(tmp_path / "cli", tmp_path / "py")
    assert {"stats.csv", "stats.json", "sensitivity.csv", "sensitivity.json"} <= set(names)
    assert r.report["points"] == 8 * (3 + 2)  # Saltelli: N (d + 2) rows
    with open(tmp_path / "py" / "stats.json") as f:
        assert r.stats == json.load(f)
    with open(tmp_path / "py" / "sensitivity.json") as f:
        assert r.sensitivity == json.load(f)


def test_bad_study_files(tmp_path):
    with pytest.raises(ValueError, match="cannot read"):
        tipoff.run_study(tmp_path / "missing.toml", out=tmp_path / "o")
    bad = tmp_path / "bad.toml"
    bad.write_text('[[axis]]\nparam = "l_g"\nvalues = [-1.0, 8.0]\n')
    with pytest.raises(ValueError) as e:
        tipoff.run_study(bad, out=tmp_path / "o")
    out = sweep("run", str(bad), "--out", str(tmp_path / "o2"), check=False)
    assert out.returncode == 2
    assert str(e.value).split(":")[0] in out.stderr
    with pytest.raises(ValueError, match="`jobs`"):
        tipoff.run_study(bad, jobs=0)


def test_a_results_directory_of_another_study_is_refused(tmp_path):
    shutil.copytree(REPO / "studies", tmp_path / "studies")
    tipoff.run_study(tmp_path / "studies" / "shoe_distance.toml", out=tmp_path / "o", progress=False)
    with pytest.raises(RuntimeError):
        tipoff.run_study(tmp_path / "studies" / "guideway_length.toml", out=tmp_path / "o", progress=False)


def test_ctrl_c_stops_a_run_keeping_its_records(tmp_path):
    # mass_rigidity: 1681 launches, ~10 s on one thread here; Ctrl-C after 0.5 s. (Python's
    # own SIGINT handler is installed for the test: a suite started in the background by a
    # non-interactive shell inherits SIGINT ignored, and `interrupt_main` then does nothing.)
    study = REPO / "studies" / "mass_rigidity.toml"
    out = tmp_path / "o"
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        timer = threading.Timer(0.5, _thread.interrupt_main)
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            tipoff.run_study(study, out=out, jobs=1, progress=False)
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)
    # Stopped early: some launches recorded, whole lines only, no tables.
    lines = (out / "points.jsonl").read_bytes().split(b"\n")
    assert lines[-1] == b"", "the record file ends with a whole line"
    done = len(lines) - 1
    assert 0 < done < 1681, done
    for line in lines[:-1]:
        json.loads(line)
    assert not (out / "table.csv").exists()
    # The rerun resumes every record and launches only the rest; its tables are the
    # committed ones, byte for byte.
    r = tipoff.run_study(study, out=out, jobs=2, progress=False)
    assert (r.report["resumed"], r.report["computed"]) == (done, 1681 - done)
    for name in ("table.csv", "theta_deg.csv", "theta_dot_deg.csv"):
        assert filecmp.cmp(out / name, REPO / "results" / "mass_rigidity" / name, shallow=False), name
