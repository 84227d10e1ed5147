// The budgets' CSV columns (io/trajectory_csv.hpp): written only with their tables, after the
// environment's, and read back into Trajectory::budget bit for bit.
#include <catch2/catch.hpp>

#include <sstream>

#include "io/trajectory_csv.hpp"

using namespace marsadcs;

TEST_CASE("The budget columns are written only with their tables and read back", "[budget][io]") {
  Scenario s = paper_scenario();
  s.power = Power{};
  s.link = Link{};
  Trajectory tr;
  for (int k = 0; k < 20; ++k) {
    Sample x{};
    x.t = 0.5 * k;
    tr.samples.push_back(x);
    BudgetSample b;
    b.P_in = 19.7 * (k % 3) / 3.0;  // digits that must round-trip
    b.P_load = 8.0 + 0.1 * k;
    b.soc = 1.0 / (k + 1.0);
    b.link_up = k % 4 == 1;
    b.science = true;  // no [science]: not written
    tr.budget.push_back(b);
  }
  std::ostringstream os;
  write_trajectory_csv(os, tr, false, csv_environment_columns(s));
  const std::string text = os.str();
  CHECK_THAT(text.substr(0, text.find('\n')), Catch::EndsWith(",lit,P_in,P_load,soc,link_up") ||
                                                   Catch::EndsWith(",r_GMO_N_3,P_in,P_load,soc,link_up"));
  EnvironmentColumns found;
  const Trajectory back = parse_trajectory(text, "budget.csv", &found);
  CHECK((found.power && found.link && !found.science));
  REQUIRE(back.budget.size() == tr.budget.size());
  for (std::size_t k = 0; k < tr.budget.size(); ++k) {
    CHECK(back.budget[k].P_in == tr.budget[k].P_in);
    CHECK(back.budget[k].P_load == tr.budget[k].P_load);
    CHECK(back.budget[k].soc == tr.budget[k].soc);
    CHECK(back.budget[k].link_up == tr.budget[k].link_up);
    CHECK_FALSE(back.budget[k].science);
  }
  // A flag other than 0 or 1 is refused, naming the column.
  std::string bad = text;
  bad.replace(bad.rfind(",0\n"), 3, ",2\n");
  CHECK_THROWS_WITH(parse_trajectory(bad, "bad.csv"), Catch::Contains("column 'link_up'"));
  // The paper's scenario writes none of them.
  std::ostringstream paper;
  write_trajectory_csv(paper, tr, false, csv_environment_columns(paper_scenario()));
  CHECK(paper.str().find("P_in") == std::string::npos);
}
