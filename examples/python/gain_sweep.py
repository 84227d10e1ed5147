"""Gain sweep: 20 decay times T_max, the 95 % settling time of the sun-pointing acquisition.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/gain_sweep.py [out.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import marsadcs

out = sys.argv[1] if len(sys.argv) > 1 else "gain_sweep.png"
s = marsadcs.Scenario.paper()
decay = np.linspace(40.0, 200.0, 20)
settle = []
for T in decay:
    s.control.decay_time = float(T)  # the design rule recomputes K and P
    a = marsadcs.analyse(marsadcs.simulate(s, case="sun", duration=1000.0))
    settle.append(a["settling_time"])
settle = np.array(settle, dtype=float)

fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(decay, settle, "o-", label="simulated")
ax.plot(decay, 3 * decay, "--", label="3 T_max (first-order decay)")
ax.set_xlabel("decay time T_max [s]")
ax.set_ylabel("95 % settling time [s]")
ax.legend()
fig.tight_layout()
fig.savefig(out, dpi=100)
for T, t in zip(decay, settle):
    print(f"T_max = {T:6.1f} s  settling = {t:7.1f} s  ({t / T:.2f} T_max)")
