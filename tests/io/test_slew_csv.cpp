// The planned slews' trajectory columns (io/trajectory_csv.*): `slew`, sigma_PN_1..3,
// omega_PN_N_1..3 written only with [guidance] slew = "eigenaxis", last, and read back bit for bit.
#include <catch2/catch.hpp>

#include <sstream>
#include <string>

#include "engine/simulate.hpp"
#include "engine/units.hpp"
#include "io/trajectory_csv.hpp"

using namespace marsadcs;

namespace slew_csv_test {

std::string csv_of(const Trajectory& tr) {
  std::ostringstream o;
  write_trajectory_csv(o, tr);
  return o.str();
}

std::string header_of(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace slew_csv_test

TEST_CASE("slew CSV: the plan's columns come last with eigenaxis, read back bit for bit, absent with step",
          "[io][guidance]") {
  using namespace slew_csv_test;
  Scenario s = paper_scenario();
  s.omega0_BN_B.setZero();  // at rest: the plan starts at t = 0
  s.guidance.slew = SlewGuidance::Slew::eigenaxis;
  const Trajectory tr = simulate(s, Case::single(Mode::sun), 400.0);
  const std::string text = csv_of(tr);
  CHECK(header_of(text) == trajectory_csv_header() + ",slew,sigma_PN_1,sigma_PN_2,sigma_PN_3,omega_PN_N_1,omega_PN_N_2,omega_PN_N_3");
  const Trajectory back = parse_trajectory(text, "slew.csv");
  CHECK(back.planned);
  REQUIRE(back.samples.size() == tr.samples.size());
  std::size_t slewing = 0, differ = 0;
  for (std::size_t k = 0; k < tr.samples.size(); ++k) {
    slewing += tr.samples[k].slew;
    differ += back.samples[k].slew != tr.samples[k].slew || back.samples[k].sigma_PN != tr.samples[k].sigma_PN ||
              back.samples[k].omega_PN_N != tr.samples[k].omega_PN_N;
  }
  CHECK(differ == 0);
  // The slew of 169 deg at 1 deg/s and 2 / 120 deg/s^2 (the default): 169 + 60 = 229 s; some
  // samples slew, the last ones do not.
  CHECK(slewing > 200);
  CHECK(slewing < 240);
  CHECK_FALSE(tr.samples.back().slew);
  // The default (step): the paper's header.
  CHECK(header_of(csv_of(simulate(paper_scenario(), Case::single(Mode::sun), 5.0))) == trajectory_csv_header());
}

TEST_CASE("slew CSV: a slew flag other than 0 or 1 is refused with its line and column", "[io][guidance]") {
  std::string cells = "0,sun";
  for (int i = 0; i < 21; ++i) cells += ",0";
  const std::string head = trajectory_csv_header() + ",slew,sigma_PN_1,sigma_PN_2,sigma_PN_3,omega_PN_N_1,omega_PN_N_2,omega_PN_N_3\n";
  CHECK_THROWS_WITH(parse_trajectory(head + cells + ",2,0,0,0,0,0,0\n", "bad.csv"),
                    Catch::Contains("bad.csv:2") && Catch::Contains("'slew'"));
  CHECK_THROWS_WITH(parse_trajectory(trajectory_csv_header() + ",slew,sigma_PN_1\n" + cells + ",1,0\n", "cut.csv"),
                    Catch::Contains("cut.csv:1") && Catch::Contains("expected 'sigma_PN_2'"));
}
