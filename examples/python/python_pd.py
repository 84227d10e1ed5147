"""A control law in Python: the paper's PD (Eq. 29), which reproduces the built-in law.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/python_pd.py

The callable gets a marsadcs.ControlInput once per step (the C plug-in ABI's inputs: t, dt, mode,
sigma_BN, omega_BN_B, sigma_BR, omega_BR_B, omega_RN_B, inertia) and returns the torque u_B [N m].
"""
import time

import numpy as np

import marsadcs

s = marsadcs.Scenario.paper()
K, P = s.gains["K"], s.gains["P"]


def pd(x):
    return -K * x.sigma_BR - P * x.omega_BR_B


t0 = time.perf_counter()
builtin = marsadcs.simulate(s, case="mission")
t1 = time.perf_counter()
python = marsadcs.simulate(s, case="mission", control=pd)
t2 = time.perf_counter()
diff = max(np.max(np.abs(builtin.as_dict()[c] - python.as_dict()[c])) for c in builtin.columns if c != "mode")
print(f"largest difference to the built-in PD over every column: {diff:g}")
print(f"built-in: {(t1 - t0) * 1e3:.2f} ms, Python law: {(t2 - t1) * 1e3:.1f} ms for {len(python)} steps "
      f"({(t2 - t1 - (t1 - t0)) / len(python) * 1e6:.1f} us per step more)")
