"""analyse(): the momentum budget keys (README "Momentum budget") are the run page's numbers."""
import marsadcs

from conftest import ROOT


def test_momentum_budget_keys_of_the_environment_example():
    s = marsadcs.Scenario.load(ROOT / "assets" / "scenarios" / "mars_environment.toml")
    a = marsadcs.analyse(marsadcs.simulate(s, case="sun"))
    b = a["momentum_budget"]
    assert b is not None
    # runs.csv's names carry the same numbers as the budget's dict (one computation).
    assert a["momentum_margin"] == b["margin"]
    assert a["propellant_g_per_year"] == b["propellant_g_per_year"]
    assert 0.0 < b["margin"] < 1.0
    assert [x["source"] for x in b["sources"]] == ["gravity gradient", "solar pressure", "drag"]
    # The rows: (quantity, value, unit, requirement, pass); none is held to a requirement here.
    assert all(len(r) == 5 and r[3] is None and r[4] for r in b["rows"])
    # The secular rate of all sources is the sum of the sources' (in B).
    total = [sum(x["secular_B"][i] for x in b["sources"]) for i in range(3)]
    assert all(abs(total[i] - b["secular_B"][i]) <= 1e-18 for i in range(3))


def test_no_momentum_budget_without_wheels(paper):
    a = marsadcs.analyse(marsadcs.simulate(paper, case="sun"))
    assert a["momentum_budget"] is None
    assert a["momentum_margin"] is None
