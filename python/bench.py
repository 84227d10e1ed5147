"""Overheads of the Python module (a benchmark, not a test): README "Python".

    PYTHONPATH=build/python /usr/bin/python3 python/bench.py [repeats]

1. simulate() of the paper mission at dt = 0.01 s (650 001 samples) from Python against the
   engine's own time for the same call (the C++ simulate() alone, timed inside the module);
   medians of the repeats, run alternately so both see the same machine load, and in turn first
   (whichever runs first in a pair was measured 5-10 % slower: the order must not decide).
2. A Python control law (the paper's PD) against the built-in one: the extra cost per step,
   from whole-mission runs at dt = 1 s (6 501 steps).
"""
import statistics
import sys
import time

import marsadcs

repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 7
s = marsadcs.Scenario.paper()

py_s, eng_s = [], []
for i in range(repeats):
    if i % 2:
        eng_s.append(marsadcs._engine_seconds(s, case="mission", dt=0.01))
    t0 = time.perf_counter()
    tr = marsadcs.simulate(s, case="mission", dt=0.01)
    py_s.append(time.perf_counter() - t0)
    del tr
    if not i % 2:
        eng_s.append(marsadcs._engine_seconds(s, case="mission", dt=0.01))
py_m, eng_m = statistics.median(py_s), statistics.median(eng_s)
print(f"simulate(mission, dt = 0.01 s), median of {repeats}: Python {py_m * 1e3:.1f} ms, "
      f"engine {eng_m * 1e3:.1f} ms: {100 * (py_m / eng_m - 1):+.1f} %")

K, P = s.gains["K"], s.gains["P"]


def pd(x):
    return -K * x.sigma_BR - P * x.omega_BR_B


builtin, python = [], []
steps = 0
for _ in range(repeats):
    t0 = time.perf_counter()
    marsadcs.simulate(s, case="mission")
    t1 = time.perf_counter()
    steps = len(marsadcs.simulate(s, case="mission", control=pd))
    t2 = time.perf_counter()
    builtin.append(t1 - t0)
    python.append(t2 - t1)
b, p = statistics.median(builtin), statistics.median(python)
print(f"control law, mission at dt = 1 s ({steps} steps), median of {repeats}: built-in {b * 1e3:.2f} ms, "
      f"Python PD {p * 1e3:.1f} ms: {(p - b) / steps * 1e6:.2f} us per step more")
