// [requirements.mission] momentum_margin and propellant_g_per_year (io/requirements_toml.*):
// read, written back for the run folder's scenario.toml, and their ranges refused.
#include <catch2/catch.hpp>

#include "engine/scenario.hpp"
#include "io/requirements_toml.hpp"
#include "io/scenario_toml.hpp"

using namespace marsadcs;

namespace mission_budget_requirements_test {

const char* kWheelsAndMomentum = R"(
[wheels]
axes = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
inertia = 6e-4
max_torque = 0.01
max_speed = 6000
[momentum]
thruster_torque = 5e-3
arm = 0.15
isp = 70
)";

}  // namespace mission_budget_requirements_test

TEST_CASE("momentum budget requirements: read, range-checked and written back", "[io][momentum]") {
  using namespace mission_budget_requirements_test;
  const std::string text = std::string(kWheelsAndMomentum) + "[requirements.mission]\nmomentum_margin = 0.25\npropellant_g_per_year = 40\n";
  const Scenario s = parse_scenario(text, "s.toml");
  REQUIRE(s.requirements.momentum_margin);
  CHECK(*s.requirements.momentum_margin == 0.25);
  REQUIRE(s.requirements.propellant_g_per_year);
  CHECK(*s.requirements.propellant_g_per_year == 40.0);
  const std::string back = requirements_to_toml(s.requirements);
  CHECK(back.find("momentum_margin = 0.25") != std::string::npos);
  CHECK(back.find("propellant_g_per_year = 40") != std::string::npos);
  // What is written back reads back the same.
  const Scenario again = parse_scenario(std::string(kWheelsAndMomentum) + back, "back.toml");
  CHECK(again.requirements.momentum_margin == s.requirements.momentum_margin);
  CHECK(again.requirements.propellant_g_per_year == s.requirements.propellant_g_per_year);
  CHECK_THROWS_AS(parse_scenario(std::string(kWheelsAndMomentum) + "[requirements.mission]\nmomentum_margin = 1\n", "s.toml"), InputError);
  CHECK_THROWS_AS(parse_scenario(std::string(kWheelsAndMomentum) + "[requirements.mission]\npropellant_g_per_year = 0\n", "s.toml"), InputError);
  CHECK_THROWS_AS(parse_scenario(std::string(kWheelsAndMomentum) + "[requirements.mission]\nmomentum_margn = 0.2\n", "s.toml"), InputError);
}
