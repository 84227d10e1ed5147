"""analyse(): the report's metrics against closed forms of the PD design."""
import math

import numpy as np
import pytest

import marsadcs


def test_paper_design_response(paper, mission):
    a = marsadcs.analyse(mission)
    I = np.array(paper.spacecraft.inertia)
    # Design rule: P = 2 I_max / T_max, K = P^2 / (xi^2 I_min) with T_max = 120 s, xi = 1, so
    # T_i = T_max I_i / I_max and xi_i = sqrt(I_min / I_i) (Eq. 30-33).
    assert a["decay_time"] == pytest.approx(120.0 * I / I.max(), rel=1e-14)  # a few roundings
    assert a["damping"] == pytest.approx(np.sqrt(I.min() / I), rel=1e-14)
    assert a["T_max"] == pytest.approx(120.0, rel=1e-15)
    # Pointing error 4 atan |sigma_BR| at the first sample, computed here from the arrays.
    e0 = 4 * math.degrees(math.atan(np.linalg.norm(mission.sigma_BR[0])))
    assert a["initial_error_deg"] == pytest.approx(e0, rel=1e-14)
    assert a["settling_time"] is not None and 0 < a["settling_time"] < 1917.0
    assert [s["to"] for s in a["slews"]] == ["nadir", "gmo", "nadir", "sun"]
    assert all(c["status"] in ("pass", "FAIL", "n/a") for c in a["checks"])


def test_gain_sweep_settling_is_monotone(paper):
    # 20 decay times: a slower design settles later (95 % settling ~ 3 T_max for the
    # critically damped slowest axis), so the settling time must increase with T_max.
    s = paper.copy()
    settle = []
    decay = np.linspace(40.0, 200.0, 20)
    for T in decay:
        s.control.decay_time = float(T)
        a = marsadcs.analyse(marsadcs.simulate(s, case="sun", duration=1000.0))
        settle.append(a["settling_time"])
    assert None not in settle
    assert all(b > a for a, b in zip(settle, settle[1:])), settle
