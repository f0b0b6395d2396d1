"""takeoff_many over the 1681 designs of studies/mass_rigidity.toml against `sweep run` of the
same study, alternating, on the same machine; checks that the values are the table's.

    python python/bench/takeoff_many_vs_sweep.py [--rounds 3] [--jobs 2] [--sweep target/release/sweep]

Run from the repository root with the package installed. `sweep run` is timed as a process
(plan, launches, records, tables); takeoff_many as the call, plus the construction of the
1681 Params from the table's parameter columns (reported apart). Results go in
crates/tipoff-py/README.md.
"""

import argparse
import csv
import subprocess
import tempfile
import time
from pathlib import Path

import tipoff

ap = argparse.ArgumentParser()
ap.add_argument("--rounds", type=int, default=3)
ap.add_argument("--jobs", type=int, default=2)
ap.add_argument("--sweep", default="target/release/sweep")
args = ap.parse_args()

with open("results/mass_rigidity/table.csv", newline="") as f:
    table = list(csv.DictReader(f))
cols = {"e_g_i_g": [float(r["e_g_i_g"]) for r in table], "rho_g_a_g": [float(r["rho_g_a_g"]) for r in table]}

for k in range(args.rounds):
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        subprocess.run(
            [args.sweep, "run", "studies/mass_rigidity.toml", "--out", tmp, "--quiet", "--jobs", str(args.jobs)],
            check=True,
        )
        t_sweep = time.perf_counter() - t0
    t0 = time.perf_counter()
    params = [tipoff.Params(e_g_i_g=e, rho_g_a_g=r) for e, r in zip(cols["e_g_i_g"], cols["rho_g_a_g"])]
    t1 = time.perf_counter()
    out = tipoff.takeoff_many(params, jobs=args.jobs, pandas=False)
    t2 = time.perf_counter()
    same = all(repr(float(v)) == r["theta_dot_deg"] for v, r in zip(out["theta_dot_deg"], table))
    print(
        f"round {k}: sweep run {t_sweep:.2f} s; Params {t1 - t0:.2f} s + takeoff_many {t2 - t1:.2f} s "
        f"= {t2 - t0:.2f} s; ratio (all) {(t2 - t0) / t_sweep:.3f}, (takeoff_many) {(t2 - t1) / t_sweep:.3f}; "
        f"theta_dot_deg equal to the table: {same}"
    )
