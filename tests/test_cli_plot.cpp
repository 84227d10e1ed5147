// marsadcs plot through the real binary: outputs, default events file, --size, bad input.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "cli_util.hpp"
#include "io/trajectory_csv.hpp"
#include "render/gl/png_io.hpp"

using namespace marsadcs;
using namespace marsadcs::test;
namespace fs = std::filesystem;

TEST_CASE("plot writes the named PNGs of a mission CSV, events found beside it", "[cli]") {
  const std::string dir = scratch_dir("cli_plot_mission");
  REQUIRE(run_marsadcs("simulate --case mission --out '" + dir + "/mission.csv'", dir).exit_code == 0);
  const CmdResult r = run_marsadcs("plot --trajectory '" + dir + "/mission.csv' --out '" + dir +
                                       "/plots' --size 640x360", dir);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  for (const char* n : {"sigma_BN.png", "omega_BN.png", "sigma_BR.png", "omega_BR.png", "u.png",
                        "pointing_error.png", "mode_timeline.png", "summary.png"}) {
    INFO(n);
    const Image img = read_png(dir + "/plots/" + n);
    CHECK(img.width == (std::string(n) == "summary.png" ? 960 : 640));
  }
  CHECK(read_png(dir + "/plots/u.png").height == 360);
  CHECK_THAT(r.err, Catch::Contains("4 switch events"));
  // A single-mode case without events: no mode timeline.
  REQUIRE(run_marsadcs("simulate --case sun --duration 100 --out '" + dir + "/sun.csv'", dir).exit_code == 0);
  REQUIRE(run_marsadcs("plot --trajectory '" + dir + "/sun.csv' --out '" + dir + "/sun'", dir).exit_code == 0);
  CHECK(fs::exists(dir + "/sun/summary.png"));
  CHECK(!fs::exists(dir + "/sun/mode_timeline.png"));
}

TEST_CASE("plot: bad input exits 2 with one clear line and writes nothing", "[cli]") {
  const std::string dir = scratch_dir("cli_plot_bad");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const std::string header = trajectory_csv_header();
  std::string row = "0,sun";
  for (int i = 0; i < 21; ++i) row += ",0.1";
  std::string bad_cell = row;
  bad_cell.replace(bad_cell.find(",0.1"), 4, ",abc");
  struct Bad {
    std::string args, fragment;
  };
  const Bad cases[] = {
      {"--trajectory '" + dir + "/missing.csv'", "missing.csv"},
      {"--trajectory '" + write("empty.csv", "") + "'", "empty.csv"},
      {"--trajectory '" + write("header_only.csv", header + "\n") + "'", "header_only.csv"},
      {"--trajectory '" + write("short_header.csv", "t,mode,sigma_BN_1\n0,sun,0.1\n") + "'", "missing column"},
      {"--trajectory '" + write("nonnumeric.csv", header + "\n" + bad_cell + "\n") + "'", "not a number"},
      {"--trajectory '" + write("ok.csv", header + "\n" + row + "\n") + "' --size 10x10", "--size"},
      {"--trajectory '" + dir + "/ok.csv' --events '" + dir + "/no_events.csv'", "no_events.csv"},
      {"--trajectory '" + dir + "/ok.csv' --events '" + write("bad_events.csv", "t,x\n1,2\n") + "'", "bad_events.csv"},
  };
  for (const auto& b : cases) {
    const CmdResult r = run_marsadcs("plot " + b.args + " --out '" + dir + "/out'", dir);
    INFO(b.args << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(b.fragment));
    CHECK(count_lines(r.err) == 1);
    CHECK(!fs::exists(dir + "/out"));
  }
  // The one good row plots (a single sample: constant series, zero-width time axis).
  const CmdResult ok = run_marsadcs("plot --trajectory '" + dir + "/ok.csv' --out '" + dir + "/out'", dir);
  INFO(ok.err);
  CHECK(ok.exit_code == 0);
  CHECK(fs::exists(dir + "/out/summary.png"));
  // Missing required options are usage errors.
  CHECK(run_marsadcs("plot --out '" + dir + "/o2'", dir).exit_code == 2);
  CHECK(run_marsadcs("plot --help", dir).exit_code == 0);
}
