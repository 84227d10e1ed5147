// The budgets' numbers (analysis/budget_metrics.hpp) from hand-made rows whose sums are known:
// energies and times as sums of held steps, scaled per orbit and per sol, and the "Does the
// mission close" rows held to [requirements.mission].
#include <catch2/catch.hpp>

#include "analysis/budget_metrics.hpp"

using namespace marsadcs;

namespace budget_metrics_test {

// 101 samples 10 s apart (1000 s): P_in 20 W for the first 40 steps, then 0; P_load 10 W; the
// link up on steps 10 .. 29 (200 s), science on steps 50 .. 54 (50 s); soc falling to 0.25.
Trajectory synthetic(Scenario& s) {
  s.power = Power{};
  s.power->battery_capacity = 3600.0;
  s.link = Link{};
  s.link->rate = 256.0;
  s.science = Science{};
  Trajectory tr;
  for (int k = 0; k <= 100; ++k) {
    Sample x{};
    x.t = 10.0 * k;
    tr.samples.push_back(x);
    BudgetSample b;
    b.P_in = k < 40 ? 20.0 : 0.0;
    b.P_load = 10.0;
    b.soc = k == 70 ? 0.25 : 0.5;
    b.link_up = k >= 10 && k < 30;
    b.science = k >= 50 && k < 55;
    tr.budget.push_back(b);
  }
  return tr;
}

}  // namespace budget_metrics_test

TEST_CASE("Budget metrics are sums of held steps scaled per orbit and per sol", "[budget][analysis]") {
  Scenario s = paper_scenario();
  const Trajectory tr = budget_metrics_test::synthetic(s);
  const double orbit = 5000.0;  // a round period: the run is a fifth of it
  const BudgetMetrics m = budget_metrics(s, tr.samples, tr.budget, orbit);
  // 40 steps x 10 s x 20 W = 8000 J; 100 steps x 10 s x 10 W = 10000 J (the last row holds no step).
  CHECK(m.energy_in_Wh == Approx(8000.0 / 3600.0).epsilon(1e-14));
  CHECK(m.energy_out_Wh == Approx(10000.0 / 3600.0).epsilon(1e-14));
  CHECK(m.energy_in_per_orbit_Wh == Approx(5.0 * 8000.0 / 3600.0).epsilon(1e-14));
  CHECK(m.energy_margin == Approx(-0.2).epsilon(1e-14));
  CHECK(m.min_soc == 0.25);
  CHECK(m.link_minutes == Approx(200.0 / 60.0).epsilon(1e-14));
  CHECK(m.link_minutes_per_sol == Approx(200.0 / 60.0 * 88775.244 / 1000.0).epsilon(1e-14));
  // 256 kbit/s x 200 s = 51.2 Mbit in the run.
  CHECK(m.data_mbit_per_orbit == Approx(5.0 * 51.2).epsilon(1e-14));
  CHECK(m.data_mbit_per_sol == Approx(51.2 * 88775.244 / 1000.0).epsilon(1e-14));
  CHECK(m.science_minutes_per_orbit == Approx(5.0 * 50.0 / 60.0).epsilon(1e-14));

  // The rows: without requirements nothing is judged; with them each bound is a lower one.
  std::vector<MissionRow> rows = budget_rows(m, s.requirements.budget);
  REQUIRE(rows.size() == 9);
  CHECK_FALSE(any_row_missed(rows));
  for (const MissionRow& r : rows) CHECK_FALSE(r.pass.has_value());
  BudgetRequirements req;
  req.min_soc = 0.3;                     // 0.25 misses
  req.energy_margin = -0.25;             // -0.2 meets
  req.data_mbit_per_sol = 4000.0;        // 4545 meets
  req.science_minutes_per_orbit = 5.0;   // 4.17 misses
  rows = budget_rows(m, req);
  CHECK(any_row_missed(rows));
  int judged = 0, missed = 0;
  for (const MissionRow& r : rows)
    if (r.pass) {
      ++judged;
      missed += !*r.pass;
      CHECK(*r.pass == (r.value >= *r.requirement));
    }
  CHECK(judged == 4);
  CHECK(missed == 2);
  // The line run and report print, naming what is missed.
  const std::string line = mission_close_text(rows);
  CHECK(line.rfind("budgets: 2 of 4 requirements met (not met: min_soc ", 0) == 0);
  CHECK(line.find(", science_minutes_per_orbit ") != std::string::npos);
  CHECK(mission_close_text(budget_rows(m, BudgetRequirements{})).empty());
  // A mismatch of rows and samples is refused.
  std::vector<BudgetSample> short_rows(tr.budget.begin(), tr.budget.end() - 1);
  CHECK_THROWS_AS(budget_metrics(s, tr.samples, short_rows, orbit), InputError);
}
