"""The budgets in Python: analyse()["budget"] against sums computed here from the trajectory's
columns (each row's power and flags held over the step that follows), and the page's rows."""
import math

import numpy as np
import pytest

import marsadcs


def test_budget_numbers_equal_sums_of_the_columns():
    from conftest import ROOT
    s = marsadcs.Scenario.load(str(ROOT / "assets" / "scenarios" / "mars_budget.toml"))
    tr = marsadcs.simulate(s, case="mission")
    cols = tr.as_dict()
    t = np.asarray(cols["t"])
    h = np.diff(t)
    duration = t[-1] - t[0]
    r = s["lmo.radius"]
    period = 2 * math.pi * r * math.sqrt(r / s["mars.mu"])
    e_in = float(np.sum(np.asarray(cols["P_in"])[:-1] * h)) / 3600.0
    e_out = float(np.sum(np.asarray(cols["P_load"])[:-1] * h)) / 3600.0
    up = float(np.sum(np.asarray(cols["link_up"])[:-1] * h))
    sci = float(np.sum(np.asarray(cols["science"])[:-1] * h))
    b = marsadcs.analyse(tr)["budget"]
    # Sums in another order: a few roundings apart.
    assert b["energy_in_per_orbit_Wh"] == pytest.approx(e_in * period / duration, rel=1e-12)
    assert b["energy_out_per_orbit_Wh"] == pytest.approx(e_out * period / duration, rel=1e-12)
    assert b["energy_margin"] == pytest.approx(e_in / e_out - 1.0, rel=1e-10)
    assert b["min_soc"] == float(np.min(cols["soc"]))
    assert b["link_minutes_per_sol"] == pytest.approx(up / 60.0 * 88775.244 / duration, rel=1e-12)
    assert b["data_mbit_per_sol"] == pytest.approx(256.0 * up / 1000.0 * 88775.244 / duration, rel=1e-12)
    assert b["science_minutes_per_orbit"] == pytest.approx(sci / 60.0 * period / duration, rel=1e-12)
    rows = {row["key"]: row for row in b["mission_close"] if row["key"]}
    assert set(rows) == {"min_soc", "energy_margin", "link_minutes_per_sol", "data_mbit_per_sol",
                         "science_minutes_per_orbit"}
    for row in rows.values():
        assert row["pass"] == (row["value"] >= row["requirement"])
    # The example meets every requirement it gives.
    assert all(row["pass"] for row in rows.values())


def test_no_budget_without_the_tables(mission):
    assert marsadcs.analyse(mission)["budget"] is None
    assert "P_in" not in mission.columns
