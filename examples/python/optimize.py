"""SciPy's minimize over takeoff: the shoe spacing d (2-4 m, the paper's Sec. 4.2 range) and
the rear shoe's distance to the CG r_1 d (1-3 m) that bring the take-off pitch rate of Table
1's launcher closest to zero.

    python examples/python/optimize.py [OUT_DIR]         # writes OUT_DIR/optimize.png

Each evaluation is one launch (~5 ms); a design outside the model's validity (OutOfRegime) or
breaking a rule (ValueError: e.g. r_1 d > d) is given a large cost. Needs tipoff, scipy,
matplotlib.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from scipy.optimize import minimize

import tipoff

out = Path(sys.argv[1] if len(sys.argv) > 1 else "results/python")
out.mkdir(parents=True, exist_ok=True)
base = tipoff.Params.case3()
trace = []


def cost(x):
    d, r1_d = x
    try:
        s = tipoff.takeoff(base.replace(d=float(d), r1_d=float(r1_d)))
    except (ValueError, tipoff.SolveError):
        return 1e6
    trace.append((d, r1_d, s.theta_dot_deg))
    return s.theta_dot_deg**2


res = minimize(cost, x0=[base.d, base.r1_d], method="Powell",
               bounds=[(2.0, 4.0), (1.0, 3.0)], options={"xtol": 1e-4, "maxfev": 300})
d, r1_d = res.x
best = tipoff.takeoff(base.replace(d=float(d), r1_d=float(r1_d)))
print(f"Table 1: d = {base.d} m, r1_d = {base.r1_d} m -> {tipoff.takeoff(base).theta_dot_deg:.3f} deg/s")
print(f"best:    d = {d:.4f} m, r1_d = {r1_d:.4f} m -> {best.theta_dot_deg:.4f} deg/s "
      f"({res.nfev} launches)")

fig, ax = plt.subplots(figsize=(6, 4))
ax.plot([abs(t[2]) for t in trace])
ax.set_yscale("log")
ax.set_xlabel("launch")
ax.set_ylabel("|pitch rate at take-off| [deg/s]")
fig.tight_layout()
fig.savefig(out / "optimize.png", dpi=120)
print(f"wrote {out / 'optimize.png'}")
