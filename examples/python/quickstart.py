"""Quick start: simulate the paper's mission and plot the pointing error with matplotlib.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/quickstart.py [out.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt
import numpy as np

import marsadcs

out = sys.argv[1] if len(sys.argv) > 1 else "quickstart.png"
s = marsadcs.Scenario.paper()
tr = marsadcs.simulate(s, case="mission")

# Pointing error: the principal angle of [BR], 4 atan |sigma_B/R| [deg].
error_deg = np.degrees(4 * np.arctan(np.linalg.norm(tr.sigma_BR, axis=1)))

fig, ax = plt.subplots(figsize=(9, 4))
ax.semilogy(tr.t, error_deg, lw=1)
for e in tr.events:
    ax.axvline(e["t_located_s"], color="grey", lw=0.8, ls="--")
    ax.text(e["t_located_s"], error_deg.max(), f" {e['to']}", fontsize=8, va="top")
ax.set_xlabel("t [s]")
ax.set_ylabel("pointing error [deg]")
ax.set_title("Paper mission: pointing error, mode switches dashed")
fig.tight_layout()
fig.savefig(out, dpi=100)
a = marsadcs.analyse(tr)
print(f"{out}: {len(tr)} samples; settled after {a['settling_time']:.1f} s; "
      f"switches at {', '.join('%.3f' % e['t_located_s'] for e in tr.events)} s")
