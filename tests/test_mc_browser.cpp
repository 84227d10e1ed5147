// The campaign page opened from disk in headless Chromium: every image loads (the three plots
// and the worst run's key frame), no script or load error.
#include <catch2/catch.hpp>

#include "browser_util.hpp"
#include "cli_util.hpp"

using namespace marsadcs::test;

namespace {
int occurrences(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("mc: the campaign page loads every image from disk in headless Chromium", "[browser][mc]") {
  const std::string dir = scratch_dir("mc_browser");
  std::ofstream(dir + "/c.toml") << "[simulation]\nmission_duration = 2500.0\n[dispersions.lmo.theta0]\n"
                                    "distribution = \"uniform\"\nmin = 40.0\nmax = 80.0\n[requirements]\nsettle_s = 330.0\n";
  const auto r = run_marsadcs("mc --scenario '" + dir + "/c.toml' --runs 6 --worst 1 --no-frames --size 160x90 --out '" +
                                  dir + "/m'", dir);
  REQUIRE(r.exit_code == 0);
  const PageCheck page = check_page(dir + "/m/index.html", dir + "/shot.png", "", dir);
  INFO(page.json.substr(0, 4000));
  INFO(page.err);
  CHECK(page.exit_code == 0);
  CHECK(occurrences(page.json, "\"brokenImages\":[]") == 1);
  CHECK(occurrences(page.json, "\"errors\":[]") == 1);
  CHECK(occurrences(page.json, "\"naturalWidth\"") >= 4);  // envelope, histograms, scatter, worst key frame
  for (const char* id : {"\"requirements\"", "\"dispersions\"", "\"statistics\"", "\"plots\"", "\"worst\""})
    CHECK(occurrences(page.json, id) >= 1);
}
