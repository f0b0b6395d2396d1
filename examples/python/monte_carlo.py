"""A Monte Carlo of your own: draw the thrust level and the guideway stiffness with numpy,
launch every draw in parallel, look at the spread of the take-off pitch rate.

    python examples/python/monte_carlo.py [OUT_DIR] [N]  # writes OUT_DIR/monte_carlo.png

The tolerances are those of studies/dispersion.toml for these two quantities (thrust sd 2.5 %,
guideway EI log-normal sd 10 %); `sweep run studies/dispersion.toml` does the full study with
every tolerance, confidence intervals and exceedance probabilities. Needs tipoff, matplotlib.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import tipoff

out = Path(sys.argv[1] if len(sys.argv) > 1 else "results/python")
n = int(sys.argv[2]) if len(sys.argv) > 2 else 400
out.mkdir(parents=True, exist_ok=True)

rng = np.random.default_rng(7)
p_max = rng.normal(7.0e4, 1750.0, n)
sigma = np.sqrt(np.log1p(0.1**2))  # log-normal with mean 1.2e7 and sd 10 %
e_g_i_g = 1.2e7 * np.exp(rng.normal(-sigma**2 / 2, sigma, n))

rows = tipoff.takeoff_many({"p_max": p_max, "e_g_i_g": e_g_i_g}, pandas=False)
ok = rows["status"] == "ok"
rate = rows["theta_dot_deg"][ok]
print(f"{ok.sum()} of {n} ok; pitch rate mean {rate.mean():.3f} deg/s, sd {rate.std(ddof=1):.3f} deg/s")
print(f"P(|rate| > 30 deg/s) = {(np.abs(rate) > 30).mean():.4f}")

fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
a.hist(rate, bins=30)
a.set_xlabel("pitch rate at take-off [deg/s]")
a.set_ylabel("launches")
b.scatter(p_max[ok] / 1e3, rate, s=6)
b.set_xlabel("plateau thrust P_max [kN]")
b.set_ylabel("pitch rate at take-off [deg/s]")
fig.tight_layout()
fig.savefig(out / "monte_carlo.png", dpi=120)
print(f"wrote {out / 'monte_carlo.png'}")
