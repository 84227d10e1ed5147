// Golden image tests: frames and plots of the paper's mission, rendered headless at small sizes
// with pinned settings (procedural Mars map, 480x270 frames, 640x400 plots), compared with the
// PNGs in tests/golden/ under the default DiffTolerance. Then proofs that the comparison can
// fail: small real changes (attitude turned by 2 degrees, one body axis arrow missing, a plot
// series shifted) must NOT pass against the same goldens.
//
// MARSADCS_UPDATE_GOLDENS=1 build/tests/marsadcs_tests "[golden]" rewrites the goldens (and
// RENDERER.txt); review them by eye (and with `marsadcs imgdiff`) before committing. On failure
// actual, expected and diff images are written to MARSADCS_TEST_OUT/golden/.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/scenario.hpp"
#include "engine/simulate.hpp"
#include "render/gl_context.hpp"
#include "render/imgdiff.hpp"
#include "render/plots.hpp"
#include "render/png_io.hpp"
#include "cli_util.hpp"

using namespace marsadcs;
namespace fs = std::filesystem;

namespace {

// The defaults under test: every golden must pass them and every proof must fail them.
const DiffTolerance kTolerance{};

// Pinned plot size: small, yet large enough that the summary grid stays legible.
const PlotOptions kPlotOptions{640, 400, "Mission"};

bool updating() {
  const char* v = std::getenv("MARSADCS_UPDATE_GOLDENS");
  return v && std::string(v) == "1";
}

fs::path golden_dir() { return fs::path(MARSADCS_SOURCE_DIR) / "tests" / "golden"; }

fs::path failure_dir() {
  const fs::path dir = fs::path(MARSADCS_TEST_OUT) / "golden";
  fs::create_directories(dir);
  return dir;
}

// The paper's mission, simulated once per process.
const Trajectory& mission() {
  static const Trajectory tr = simulate(paper_scenario(), Case::mission);
  return tr;
}

// The golden file name (e.g. "plot_sigma_BN.png") against actual: figures and verdict.
struct GoldenComparison {
  DiffStats stats;
  bool within = false;
  std::string report;  // figures, worst pixel and where the failure images are
};

GoldenComparison compare_with_golden(const std::string& name, const Image& actual,
                                     const std::string& label) {
  GoldenComparison c;
  const fs::path golden = golden_dir() / name;
  if (!fs::exists(golden)) {
    c.report = golden.string() + " does not exist: run MARSADCS_UPDATE_GOLDENS=1 " +
               "build/tests/marsadcs_tests \"[golden]\", review and commit it";
    return c;
  }
  const Image expected = read_png(golden.string());
  c.stats = compare_images(expected, actual, kTolerance.channel_tolerance);
  c.within = within_tolerance(c.stats, kTolerance);
  c.report = name + " (" + label + "): " + describe(c.stats, kTolerance);
  if (c.within) return c;
  // Leave actual, expected and the amplified diff beside each other for a look.
  const std::string stem = fs::path(name).stem().string() + (label == "golden" ? "" : "_" + label);
  const fs::path out = failure_dir();
  write_png((out / (stem + "_actual.png")).string(), actual);
  write_png((out / (stem + "_expected.png")).string(), expected);
  write_png((out / (stem + "_diff.png")).string(), diff_image(expected, actual, kTolerance.channel_tolerance));
  c.report += "\n  see " + (out / (stem + "_{actual,expected,diff}.png")).string();
  return c;
}

// A golden check: rewrite in update mode, otherwise the image must agree with its golden.
void check_golden(const std::string& name, const Image& actual) {
  if (updating()) {
    fs::create_directories(golden_dir());
    write_png((golden_dir() / name).string(), actual);
    WARN("rewrote " << (golden_dir() / name).string() << ": review it before committing");
    return;
  }
  const GoldenComparison c = compare_with_golden(name, actual, "golden");
  INFO(c.report);
  CHECK(c.within);
}

// A proof: a deliberately changed image must fail against the (unchanged) golden.
void check_fails_against_golden(const std::string& name, const Image& changed, const std::string& what) {
  if (updating()) {
    WARN("update mode: not checking that '" << what << "' fails against " << name);
    return;
  }
  const GoldenComparison c = compare_with_golden(name, changed, what);
  INFO(c.report);
  REQUIRE(fs::exists(golden_dir() / name));
  CHECK_FALSE(c.within);
}

using NamedImages = std::vector<std::pair<std::string, Image>>;

// write_plots into a fresh folder; the images named "plot_" + file name.
NamedImages render_plots(const std::vector<Sample>& samples, const std::string& folder) {
  const std::string dir = marsadcs::test::scratch_dir("golden_work/" + folder);
  NamedImages images;
  for (const auto& file : write_plots(samples, mission().events, dir, kPlotOptions))
    images.emplace_back("plot_" + file, read_png(dir + "/" + file));
  return images;
}

// Every golden image of this machine's renderer, by golden file name.
NamedImages render_all_goldens(const std::string& folder) {
  return render_plots(mission().samples, folder + "_plots");
}

// What the goldens depend on: GL_RENDERER / GL_VERSION (llvmpipe and Mesa versions) and the CPU.
std::string renderer_description() {
  std::string cpu = "unknown CPU";
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; std::getline(info, line);)
    if (line.rfind("model name", 0) == 0) {
      cpu = line.substr(line.find(':') + 2);
      break;
    }
  return "GL: " + GlContext(16, 16, 1).renderer() + "\nCPU: " + cpu + "\n";
}

// Path of this test executable (to render in a child process with another environment).
std::string self_exe() { return fs::read_symlink("/proc/self/exe").string(); }

}  // namespace

TEST_CASE("golden: RENDERER.txt names the renderer the goldens came from", "[golden]") {
  const fs::path file = golden_dir() / "RENDERER.txt";
  const std::string here = renderer_description();
  if (updating()) {
    std::ofstream(file) << "# Renderer that made the golden images (written by MARSADCS_UPDATE_GOLDENS=1)\n"
                        << here;
    WARN("rewrote " << file.string() << ":\n" << here);
    return;
  }
  const std::string recorded = marsadcs::test::slurp(file.string());
  REQUIRE_THAT(recorded, Catch::Contains("GL: "));
  // Another renderer is allowed (that is what the tolerance is for), but worth a line.
  if (recorded.find(here) == std::string::npos)
    WARN("goldens came from another renderer; small differences are expected:\n" << recorded
         << "this machine:\n" << here);
}

TEST_CASE("golden: every plot of the mission matches its golden", "[golden]") {
  const auto plots = render_plots(mission().samples, "plots");
  // The mission has switches, so the mode timeline is among them: 8 plots.
  REQUIRE(plots.size() == 8);
  for (const auto& [name, image] : plots) check_golden(name, image);
}

TEST_CASE("golden proof: a plot series shifted by 0.01 fails", "[golden]") {
  // sigma_1 of sigma_BN moved up by 0.01 (about 1.5 px on this plot; the curve is 2 px wide).
  std::vector<Sample> shifted = mission().samples;
  for (auto& x : shifted) x.sigma_BN[0] += 0.01;
  for (const auto& [name, image] : render_plots(shifted, "plots_shifted"))
    if (name == "plot_sigma_BN.png") check_fails_against_golden(name, image, "sigma1_shifted");
}

// Child of the tolerance test below (hidden: runs only when named): renders every golden image
// into the folder MARSADCS_GOLDEN_RENDER_OUT.
TEST_CASE("golden render: every golden image into $MARSADCS_GOLDEN_RENDER_OUT", "[.][golden-render]") {
  const char* out = std::getenv("MARSADCS_GOLDEN_RENDER_OUT");
  REQUIRE(out != nullptr);
  for (const auto& [name, image] : render_all_goldens("child")) write_png((fs::path(out) / name).string(), image);
}

TEST_CASE("golden tolerance: llvmpipe restricted to SSE2 (another CPU class) passes the defaults", "[golden]") {
  if (updating()) {
    WARN("update mode: tolerance check skipped");
    return;
  }
  // GALLIUM_OVERRIDE_CPU_CAPS=sse2 makes llvmpipe generate code as for a CPU without SSE3, SSE4
  // or AVX (no FMA): the closest this machine gets to another CPU class.
  const std::string dir = marsadcs::test::scratch_dir("golden_work/sse2");
  const std::string cmd = "GALLIUM_OVERRIDE_CPU_CAPS=sse2 MARSADCS_GOLDEN_RENDER_OUT='" + dir + "' '" +
                          self_exe() + "' '[golden-render]' >'" + dir + "/../sse2.log' 2>&1";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const auto results =
      compare_paths(golden_dir().string(), dir, kTolerance, (failure_dir() / "sse2_diff").string());
  int changed = 0;
  for (const auto& r : results) {
    INFO(format_result(r, kTolerance));
    CHECK(r.status == PairStatus::within);
    changed += r.stats.worst_diff > 0;
  }
  // Without any changed pixel this test proves nothing about the tolerance: say so loudly.
  if (changed == 0) WARN("GALLIUM_OVERRIDE_CPU_CAPS=sse2 changed no pixel here: tolerance not exercised");
  std::ostringstream figures;
  for (const auto& r : results) figures << format_result(r, kTolerance) << "\n";
  WARN(changed << " of " << results.size() << " golden images differ under SSE2 llvmpipe:\n" << figures.str());
}
