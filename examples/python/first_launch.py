"""A first launch: the paper's Case 3 (Table 1), its take-off numbers and its pitch history.

    python examples/python/first_launch.py [OUT_DIR]     # writes OUT_DIR/first_launch.png

Needs tipoff (pip install ./python) and matplotlib.
"""

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import tipoff

out = Path(sys.argv[1] if len(sys.argv) > 1 else "results/python")
out.mkdir(parents=True, exist_ok=True)

p = tipoff.Params.case3()
s = tipoff.takeoff(p)
print(f"t_F = {s.t_f:.4f} s, t_R = {s.t_r:.4f} s")
print(f"pitch at take-off {s.theta_deg:.4f} deg, rate {s.theta_dot_deg:.3f} deg/s")  # -2.3505, -27.836

launch = tipoff.simulate(p)
h = launch.history
fig, (a, b) = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
a.plot(h["t"], [math.degrees(x) for x in h["theta"]])
a.axvline(s.t_f, ls=":", c="grey")
a.set_ylabel("pitch angle theta [deg]")
b.plot(h["t"], h["lambda_1"], label="rear shoe")
b.plot(h["t"], h["lambda_2"], label="front shoe")
b.axvline(s.t_f, ls=":", c="grey")
b.set_xlabel("t [s]")
b.set_ylabel("shoe force [N]")
b.legend()
fig.suptitle("Case 3 (Table 1): elastic vehicle on an elastic guideway")
fig.savefig(out / "first_launch.png", dpi=120)
print(f"wrote {out / 'first_launch.png'}")
