"""A small Monte Carlo campaign read into NumPy arrays (no files written).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/campaign.py [runs]
"""
import pathlib
import sys

import numpy as np

import marsadcs

runs = int(sys.argv[1]) if len(sys.argv) > 1 else 20
campaign = pathlib.Path(__file__).resolve().parents[2] / "assets" / "scenarios" / "paper_mc.toml"
r = marsadcs.mc(str(campaign), runs=runs, seed=1, jobs=2)
rows = r.runs  # {runs.csv column: array}
settle = rows["settle_s"]
print(f"{runs} runs, {rows['pass'].sum()} pass every requirement")
print(f"settle_s: median {np.nanmedian(settle):.1f} s, worst {np.nanmax(settle):.1f} s "
      f"(run {rows['run'][np.nanargmax(settle)]})")
worst = int(rows["run"][np.nanargmax(settle)])
print(f"worst run's inertia: {r.draw(worst).spacecraft.inertia} kg m^2")
for name, st in r.summary["metrics"].items():
    print(f"  {name:20s} p50 {st['p50']:.4g}  p95 {st['p95']:.4g}  max {st['max']:.4g}")
