"""takeoff_many: the study's numbers for every row, statuses and reasons, frames and dicts,
the interpreter released while it runs, Ctrl-C."""

from __future__ import annotations

import _thread
import csv
import signal
import threading
import time

import numpy as np
import pytest

import tipoff
from conftest import REPO


def committed_table(name):
    """A committed study table (results/<name>/table.csv) as columns of strings."""
    with open(REPO / "results" / name / "table.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [r[k] for r in rows] for k in rows[0]}


def cell(v):
    """A value as table.csv writes it: shortest round-trip digits, empty for missing."""
    if v is None or (isinstance(v, float) and np.isnan(v)):
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    return repr(float(v))


def test_mass_rigidity_equals_the_committed_table():
    # The 1681 designs of studies/mass_rigidity.toml: the table's parameter columns in, the
    # table's outputs out, every cell the same digits (results/mass_rigidity/table.csv).
    t = committed_table("mass_rigidity")
    designs = {"e_g_i_g": [float(x) for x in t["e_g_i_g"]], "rho_g_a_g": [float(x) for x in t["rho_g_a_g"]]}
    out = tipoff.takeoff_many(designs, pandas=False)
    assert len(out["status"]) == 1681
    assert list(out["status"]) == t["status"]
    outputs = [c for c in t if c in tipoff.OUTPUTS]
    assert len(outputs) == 14
    for c in outputs:
        assert [cell(v) for v in out[c]] == t[c], c


def test_rows_are_the_same_on_one_thread_and_many():
    ps = [tipoff.Params(l_g=8.0 + 0.25 * i) for i in range(8)]
    one = tipoff.takeoff_many(ps, jobs=1, pandas=False)
    many = tipoff.takeoff_many(ps, jobs=3, pandas=False)
    for k in one:
        assert np.array_equal(one[k], many[k], equal_nan=one[k].dtype == float), k
    for i, p in enumerate(ps):
        assert one["theta_dot_deg"][i] == tipoff.takeoff(p).theta_dot_deg


def test_statuses_and_reasons():
    ps = [
        tipoff.Params.case3(),
        tipoff.Params(e_g_i_g=1e5),  # out of regime at rest (README)
        tipoff.Params(**{"solver.max_steps": 10}),  # fails: step budget
    ]
    out = tipoff.takeoff_many(ps, pandas=False)
    assert list(out["status"]) == ["ok", "out_of_regime", "failed"]
    assert out["error"][0] is None
    with pytest.raises(tipoff.OutOfRegime) as e:
        tipoff.takeoff(ps[1])
    assert out["error"][1] == str(e.value)
    assert "max_steps" in out["error"][2]
    # As in a study table, only ok rows carry outputs.
    assert np.isnan(out["theta_deg"][1]) and np.isnan(out["theta_deg"][2])
    assert list(out["contact_pulled"]) == [False, None, None]
    assert out["steps"].dtype == float and np.isnan(out["steps"][1])
    ok = tipoff.takeoff_many(ps[:1], pandas=False)
    assert ok["steps"].dtype == np.int64 and ok["contact_pulled"].dtype == bool


def test_data_frame_in_and_out():
    pd = pytest.importorskip("pandas")
    df = pd.DataFrame({"l_g": [8.0, 9.0, 10.0], "d": [3.7, 3.5, 3.0]}, index=["a", "b", "c"])
    out = tipoff.takeoff_many(df)
    assert isinstance(out, pd.DataFrame) and list(out.index) == ["a", "b", "c"]
    assert list(out.columns) == ["status", *tipoff.OUTPUTS, "error"]
    assert out.loc["b", "theta_deg"] == tipoff.takeoff(tipoff.Params(l_g=9.0, d=3.5)).theta_deg
    gaps = tipoff.takeoff_many(pd.DataFrame({"l_g": [9.0, np.nan]}), pandas=False)
    assert gaps["theta_deg"][1] == tipoff.takeoff(tipoff.Params()).theta_deg  # NaN: the default
    bad = pd.DataFrame({"l_g": [8.0, -1.0]})
    with pytest.raises(ValueError, match=r"^row 1: `l_g`: invalid parameter"):
        tipoff.takeoff_many(bad)


def test_bad_arguments():
    with pytest.raises(ValueError, match="`jobs`"):
        tipoff.takeoff_many([tipoff.Params()], jobs=0)
    with pytest.raises(TypeError, match="design 1"):
        tipoff.takeoff_many([tipoff.Params(), {"l_g": 8.0}])
    with pytest.raises(ValueError, match="different lengths"):
        tipoff.takeoff_many({"l_g": [8.0, 9.0], "d": [3.0]})
    assert len(tipoff.takeoff_many([], pandas=False)["status"]) == 0


def test_the_interpreter_is_released_while_launches_run():
    # A Python thread ticks every millisecond; while takeoff_many holds the interpreter it
    # could not tick at all. 40 launches take ~0.1 s a core here, so a released interpreter
    # lets it tick many times within the call.
    ps = [tipoff.Params(l_g=8.0 + 0.05 * i) for i in range(40)]
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    th = threading.Thread(target=tick)
    th.start()
    try:
        t0 = time.perf_counter()
        tipoff.takeoff_many(ps, jobs=1, pandas=False)
        t1 = time.perf_counter()
    finally:
        stop.set()
        th.join()
    inside = [t for t in ticks if t0 < t < t1]
    assert len(inside) >= 20, (len(inside), t1 - t0)


def test_ctrl_c_stops_the_launches():
    ps = [tipoff.Params(l_g=8.0 + 0.001 * i) for i in range(2000)]  # ~10 s of launches on 1 thread
    # A process started in the background by a non-interactive shell (`cmd &`, as CI may start
    # the suite) inherits SIGINT ignored, and then Python installs no handler for it and
    # `interrupt_main` does nothing: install Python's own handler for the test.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        timer = threading.Timer(0.2, _thread.interrupt_main)
        timer.start()
        t0 = time.perf_counter()
        with pytest.raises(KeyboardInterrupt):
            tipoff.takeoff_many(ps, jobs=1, pandas=False)
        elapsed = time.perf_counter() - t0
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)
    # Stopped after the launch in flight, long before the 2000 were done (a generous bound,
    # not a speed figure: 2000 launches take ~10 s on one thread here); the pool is not
    # left running, and the next call works.
    assert elapsed < 5.0, elapsed
    assert list(tipoff.takeoff_many(ps[:2], pandas=False)["status"]) == ["ok", "ok"]
