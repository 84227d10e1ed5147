// A pointing mode added through exactly its two places, a row (inertial_hold.def) and a
// reference function (inertial_hold.cpp), reaches every list of modes the engine keeps, the
// plug-in header's numbering, and is simulated like the paper's modes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <marsadcs/controller.h>

#include "engine/modes.hpp"
#include "engine/scenario.hpp"
#include "engine/simulate.hpp"

using namespace marsadcs;

TEST_CASE("fifth mode: its row reaches the enum, the table, the lists and the plug-in header", "[modes]") {
  REQUIRE(kModeCount == 5);
  REQUIRE(mode_table().size() == 5);
  const Mode m = mode_from_name("inertial");
  CHECK(m == Mode::inertial);
  CHECK(int(Mode::inertial) == MARSADCS_MODE_inertial);
  CHECK(std::string(mode_info(m).label) == "Inertial hold");
  CHECK(mode_info(m).reference != nullptr);
  // Pointing modes in table order: the paper's three, then the new one; none is not one.
  const std::vector<Mode> expected{Mode::sun, Mode::nadir, Mode::gmo, Mode::inertial};
  CHECK(pointing_modes() == expected);
  CHECK(case_name(case_from_name("inertial")) == "inertial");
  const auto& cases = all_cases();
  CHECK(std::count(cases.begin(), cases.end(), Case::single(Mode::inertial)) == 1);
  CHECK_THROWS_WITH(mode_from_name("hold"), Catch::Contains("inertial"));  // the allowed list names it
}

TEST_CASE("fifth mode: the PD law holds the craft on N in inertial hold", "[modes]") {
  const Scenario s = paper_scenario();
  const Trajectory tr = simulate(s, Case::single(Mode::inertial), 3000.0);
  REQUIRE(tr.samples.size() > 100);
  double worst_diff = 0.0;
  for (const Sample& x : tr.samples) {
    REQUIRE(x.mode == Mode::inertial);
    // R = N: the attitude error is the attitude itself; both are short rotations, so they agree
    // to the DCM round trip's rounding (a few 1e-16 per element; 1e-12 leaves a wide margin).
    worst_diff = std::max(worst_diff, (x.sigma_BR - x.sigma_BN).cwiseAbs().maxCoeff());
  }
  CHECK(worst_diff < 1e-12);
  // The design rule's gains give every axis a decay time of at most 120 s, so the linear
  // regime's error falls as exp(-t / 120 s): 1.4e-11 of its start by 3000 s. 1e-6 leaves five
  // decades for the slower large-angle start from the paper's sigma0 (|sigma| = 0.71).
  const Sample& last = tr.samples.back();
  CHECK(last.t == Approx(3000.0));
  CHECK(last.sigma_BN.norm() < 1e-6);
  CHECK(last.omega_BN_B.norm() < 1e-6);
  // The start is the paper's initial attitude, far from N: the hold did the work.
  CHECK(tr.samples.front().sigma_BN.norm() > 0.5);
}
