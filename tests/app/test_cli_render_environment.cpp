// `marsadcs render` of a Mars-environment trajectory CSV (J2 on): its orbit check follows the
// orbit the run flew, so the CSV renders with the scenario it came from.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/cli_util.hpp"
#include "engine/simulate.hpp"
#include "io/scenario_toml.hpp"
#include "io/trajectory_csv.hpp"

using namespace marsadcs;

TEST_CASE("render: a J2 run's CSV renders with its scenario and is refused against the paper's", "[cli]") {
  const std::string dir = test::scratch_dir("render_environment_csv");
  const std::string scenario = std::string(MARSADCS_SOURCE_DIR) + "/assets/scenarios/mars_environment.toml";
  const Scenario s = load_scenario(scenario);
  REQUIRE(s.environment.j2);
  // 3000 s: the LMO's node has regressed some 30 km off the two-body orbit by the end, far past the
  // check's 1e-6 of the radius (3.8 m), so a check on the two-body orbit refuses this CSV.
  const Trajectory tr = simulate(s, Case::full_mission(), 3000.0);
  const std::string csv = dir + "/env.csv";
  {
    std::ofstream o(csv, std::ios::binary);
    write_trajectory_csv(o, tr, csv_saturated_column(s), csv_environment_columns(s));
  }
  const test::CmdResult ok = test::run_marsadcs("render --trajectory '" + csv + "' --scenario '" + scenario + "' --out '" + dir +
                                                    "/frames' --every 1500 --size 320x180 --procedural-mars --quiet",
                                                dir);
  INFO(ok.err);
  CHECK(ok.exit_code == 0);
  for (const char* f : {"frame_00000.png", "frame_00001.png", "frame_00002.png"})
    CHECK(std::filesystem::exists(dir + "/frames/" + f));
  // The paper's scenario (no J2, no environment) is not the one the CSV flew: exit 2, one line.
  const test::CmdResult bad =
      test::run_marsadcs("render --trajectory '" + csv + "' --out '" + dir + "/frames2' --every 1500 --size 320x180 --quiet", dir);
  CHECK(bad.exit_code == 2);
  CHECK(test::has(bad.err, "from the orbit of the paper's scenario"));
  CHECK_FALSE(std::filesystem::exists(dir + "/frames2"));
}
