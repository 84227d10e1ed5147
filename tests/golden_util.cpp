// Golden test helpers (tests/golden_util.hpp).
#include "golden_util.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>

#include "cli_util.hpp"
#include "engine/scenario.hpp"
#include "render/gl/gl_context.hpp"
#include "render/plots/plots.hpp"
#include "render/gl/png_io.hpp"

namespace marsadcs::golden {

namespace fs = std::filesystem;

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

const Trajectory& mission() {
  static const Trajectory tr = simulate(paper_scenario(), Case::full_mission());
  return tr;
}

std::size_t sample_at(double t) {
  const auto& samples = mission().samples;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (samples[i].t == t) return i;
  FAIL("no mission sample at t = " << t << " s");
  return 0;
}

RenderOptions frame_options() {
  RenderOptions opt;
  opt.size = {480, 270};
  opt.procedural_mars = true;
  opt.progress = false;
  return opt;
}

// One settled frame per pointing mode, and one 15 s after the first switch (sun -> nadir) while
// the body and reference axes are still apart.
std::vector<std::pair<std::string, double>> frame_shots() {
  return {{"frame_sun.png", 1500.0},
          {"frame_nadir.png", 2600.0},
          {"frame_gmo.png", 3600.0},
          {"frame_switch.png", mission().events.at(0).t_step + 15.0}};
}

NamedImages render_frames_at(const std::vector<Sample>& samples,
                             const std::vector<std::pair<std::string, double>>& shots,
                             const std::string& folder) {
  const std::string dir = marsadcs::test::scratch_dir("golden_work/" + folder);
  std::vector<std::pair<double, std::string>> stills;
  for (const auto& [name, t] : shots) stills.emplace_back(t, dir + "/" + name);
  render_stills(paper_scenario(), samples, mission().events, stills, frame_options());
  NamedImages images;
  for (const auto& [name, t] : shots) images.emplace_back(name, read_png(dir + "/" + name));
  return images;
}

NamedImages render_plots(const std::vector<Sample>& samples, const std::string& folder) {
  // Small, yet large enough that the summary grid stays legible.
  const PlotOptions opt{{640, 400}, "Mission", std::nullopt};
  const std::string dir = marsadcs::test::scratch_dir("golden_work/" + folder);
  NamedImages images;
  for (const auto& file : write_plots(samples, mission().events, dir, opt))
    images.emplace_back("plot_" + file, read_png(dir + "/" + file));
  return images;
}

NamedImages render_all_goldens(const std::string& folder) {
  NamedImages all = render_frames_at(mission().samples, frame_shots(), folder + "_frames");
  for (auto& plot : render_plots(mission().samples, folder + "_plots")) all.push_back(std::move(plot));
  return all;
}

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

namespace {

struct GoldenComparison {
  bool within = false;
  std::string report;  // figures, worst pixel and where the failure images are
};

// actual against golden name under kTolerance; on failure actual, expected and diff go to
// failure_dir() as STEM[_label]_{actual,expected,diff}.png.
GoldenComparison compare_with_golden(const std::string& name, const Image& actual, const std::string& label) {
  GoldenComparison c;
  const fs::path golden = golden_dir() / name;
  if (!fs::exists(golden)) {
    c.report = golden.string() + " does not exist: run MARSADCS_UPDATE_GOLDENS=1 " +
               "build/tests/marsadcs_tests \"[golden]\", review and commit it";
    return c;
  }
  const Image expected = read_png(golden.string());
  const DiffStats d = compare_images(expected, actual, kTolerance.channel_tolerance);
  c.within = within_tolerance(d, kTolerance);
  c.report = name + " (" + label + "): " + describe(d, kTolerance);
  if (c.within) return c;
  const std::string stem = fs::path(name).stem().string() + (label == "golden" ? "" : "_" + label);
  const fs::path out = failure_dir();
  write_png((out / (stem + "_actual.png")).string(), actual);
  write_png((out / (stem + "_expected.png")).string(), expected);
  write_png((out / (stem + "_diff.png")).string(), diff_image(expected, actual, kTolerance.channel_tolerance));
  c.report += "\n  see " + (out / (stem + "_{actual,expected,diff}.png")).string();
  return c;
}

}  // namespace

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

void check_fails_against_golden(const std::string& name, const Image& changed, const std::string& what) {
  if (updating()) {
    WARN("update mode: not checking that '" << what << "' fails against " << name);
    return;
  }
  REQUIRE(fs::exists(golden_dir() / name));
  const GoldenComparison c = compare_with_golden(name, changed, what);
  INFO(c.report);
  CHECK_FALSE(c.within);
}

}  // namespace marsadcs::golden
