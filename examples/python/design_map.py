"""A design map: take-off pitch rate over the mass ratio M_r and the rigidity ratio R_r (the
paper's Fig. 18 on a coarser grid), launched in parallel with takeoff_many and drawn as a
matplotlib contour.

    python examples/python/design_map.py [OUT_DIR]       # writes OUT_DIR/design_map.png

M_r = rho_v A_v L_v / (rho_g A_g L_g) and R_r = E_v I_v / (E_g I_g) (studies/README.md), so
the guideway's rho_g A_g and E_g I_g follow from each pair. Needs tipoff, pandas, matplotlib.
"""

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import tipoff

out = Path(sys.argv[1] if len(sys.argv) > 1 else "results/python")
out.mkdir(parents=True, exist_ok=True)

base = tipoff.Params()
m_v = base.derived["m_v"]
mr = np.logspace(-1, 1, 21)
rr = np.logspace(-1, 1, 21)
M, R = np.meshgrid(mr, rr, indexing="ij")
designs = pd.DataFrame(
    {
        "rho_g_a_g": (m_v / (M * base.l_g)).ravel(),
        "e_g_i_g": (base.e_v_i_v / R).ravel(),
    }
)
table = tipoff.takeoff_many(designs)
print(table["status"].value_counts().to_string())
rate = table["theta_dot_deg"].to_numpy().reshape(M.shape)

fig, ax = plt.subplots(figsize=(7, 5.5))
cs = ax.contourf(R, M, rate, levels=20, cmap="viridis")
ax.contour(R, M, rate, levels=cs.levels[::4], colors="k", linewidths=0.5)
ax.set_xscale("log")
ax.set_yscale("log")
ax.set_xlabel("rigidity ratio R_r = E_v I_v / E_g I_g")
ax.set_ylabel("mass ratio M_r")
fig.colorbar(cs, label="pitch rate at take-off [deg/s]")
fig.savefig(out / "design_map.png", dpi=120)
print(f"wrote {out / 'design_map.png'}")
