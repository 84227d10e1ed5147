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


def test_requirements_verdicts_match_an_independent_window_share(mission):
    # The review's rule written out here from the arrays: per mode, from 600 s after each switch
    # into it (and after t = 0) to the next switch, the time-weighted share within 1 deg and within
    # 0.02 deg/s (each sample holds to the next). The module's numbers must equal it to rounding
    # of the sums (1e-12 of a share).
    a = marsadcs.analyse(mission)["requirements"]
    t = np.asarray(mission.t)
    mode = list(mission.mode)
    err = np.degrees(4 * np.arctan(np.linalg.norm(np.asarray(mission.sigma_BR), axis=1)))
    rate = np.degrees(np.linalg.norm(np.asarray(mission.omega_BR_B), axis=1))
    counted = {m: 0.0 for m in ("sun", "nadir", "gmo")}
    within_acc = dict(counted)
    within_rate = dict(counted)
    start = t[0]
    for k in range(len(t) - 1):
        if k > 0 and mode[k] != mode[k - 1]:
            start = t[k]
        w = t[k + 1] - max(t[k], start + 600.0)
        if w <= 0:
            continue
        counted[mode[k]] += w
        within_acc[mode[k]] += w if err[k] <= 1.0 else 0.0
        within_rate[mode[k]] += w if rate[k] <= 0.02 else 0.0
    for m in ("sun", "nadir", "gmo"):
        assert a[m]["counted_s"] == pytest.approx(counted[m], rel=1e-12)
        assert a[m]["accuracy_fraction"] == pytest.approx(within_acc[m] / counted[m], rel=1e-12)
        assert a[m]["stability_fraction"] == pytest.approx(within_rate[m] / counted[m], rel=1e-12)
        assert a[m]["verdict"] == "met"
    assert a["mission"]["verdict"] == "met"
    assert a["mission"]["in_spec_fraction_required"] == 0.95


def test_requirements_from_the_scenario_are_held(paper):
    # A bound far below what the PD holds: Sun is not met, with the bound named in the reason.
    s = marsadcs.Scenario.from_toml("[requirements.sun]\naccuracy_deg = 1e-4\n")
    a = marsadcs.analyse(marsadcs.simulate(s, case="mission"))["requirements"]
    assert a["sun"]["accuracy_deg"] == 1e-4
    assert a["sun"]["verdict"] == "not met"
    assert "0.0001 deg" in a["sun"]["reason"]
    assert a["nadir"]["verdict"] == "met"
