// The HTML report from a fixture run folder (report/html.hpp, run_folder.hpp, sha256.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "io/files.hpp"
#include "io/scenario_toml.hpp"
#include "io/trajectory_csv.hpp"
#include "report/html.hpp"
#include "report/sha256.hpp"

using namespace marsadcs;
namespace fs = std::filesystem;

namespace {

// A 1x1 RGBA PNG (a valid file any browser decodes).
const unsigned char kTinyPng[] = {
    0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A, 0x00, 0x00, 0x00, 0x0D, 0x49, 0x48, 0x44, 0x52,
    0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x06, 0x00, 0x00, 0x00, 0x1F, 0x15, 0xC4,
    0x89, 0x00, 0x00, 0x00, 0x0A, 0x49, 0x44, 0x41, 0x54, 0x78, 0x9C, 0x63, 0x00, 0x01, 0x00, 0x00,
    0x05, 0x00, 0x01, 0x0D, 0x0A, 0x2D, 0xB4, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4E, 0x44, 0xAE,
    0x42, 0x60, 0x82};

void write_bytes(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
}
void write_png(const fs::path& p) {
  write_bytes(p, std::string(reinterpret_cast<const char*>(kTinyPng), sizeof kTinyPng));
}

std::string slurp(const fs::path& p) { return read_file(p.string(), "test"); }

// A run folder as `run` leaves it, without renders: CSVs, events, scenario, provenance, and
// optionally fake plots, stills and a video for the sun case.
fs::path make_fixture(const std::string& name, const Scenario& s, bool media) {
  const fs::path dir = fs::path(MARSADCS_TEST_OUT) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const RunLayout L{dir.string()};
  write_bytes(L.path(RunLayout::scenario()), scenario_to_toml(s));
  for (Case c : run_cases()) {
    const Trajectory tr = simulate(s, c);
    fs::create_directories(L.path(RunLayout::case_dir(c)));
    write_atomically(L.path(RunLayout::csv(c)), [&](std::ostream& o) { write_trajectory_csv(o, tr.samples); });
    if (c == Case::mission)
      write_atomically(L.path(RunLayout::events()), [&](std::ostream& o) { write_events_csv(o, tr.events); });
  }
  Provenance p;
  p.version = "9.8.7";
  p.git_commit = "abcdef123456";
  p.scenario_source = "built-in (paper)";
  p.scenario_sha256 = sha256_hex("x");
  p.date_utc = "2026-12-13T19:00:00Z";
  p.command = "marsadcs run --out <fixture>";
  p.run_seconds = 12.25;
  p.cpu_cores = 2;
  p.stages = {{"simulate (5 cases)", 0.5}, {"render mission", 11.75}};
  write_provenance(L.path(RunLayout::provenance()), p);
  if (media) {
    for (const char* f : {"sigma_BN.png", "u.png"}) write_png(L.path(RunLayout::plots_dir(Case::sun)) + "/" + f);
    write_lines(L.path(RunLayout::plots_list(Case::sun)), {"u.png", "sigma_BN.png"});
    for (const char* f : {"start.png", "mid_slew.png", "settled.png"})
      write_png(L.path(RunLayout::stills_dir(Case::sun)) + "/" + f);
    write_bytes(L.path(RunLayout::video(Case::sun)), "not really a video");
    write_render_info(L.path(RunLayout::render_info(Case::sun)),
                      {121, 3.5, "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile) Mesa 22.3.6", true, 5.0, 960, 540,
                       "/usr/share/openuniverse/textures/mars.jpg"});
  }
  return dir;
}

// Every src="..." and href="..." value of the page.
std::vector<std::string> references(const std::string& html) {
  std::vector<std::string> out;
  const std::regex attr(R"((?:src|href|poster)=\"([^\"]*)\")");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attr); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

bool has(const std::string& html, const std::string& text) { return html.find(text) != std::string::npos; }

}  // namespace

TEST_CASE("SHA-256 of the FIPS 180-2 test vectors", "[report]") {
  CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // 56 bytes: the padding spills into a second block.
  CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(sha256_hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("html_escape escapes the five special characters", "[report]") {
  CHECK(html_escape("a<b>&\"c'") == "a&lt;b&gt;&amp;&quot;c&#39;");
  CHECK(html_escape("plain") == "plain");
}

TEST_CASE("provenance and render info survive a round trip", "[report]") {
  const fs::path dir = fs::path(MARSADCS_TEST_OUT) / "provenance";
  fs::create_directories(dir);
  Provenance p;
  p.version = "1.2.3";
  p.git_commit = "deadbeef";
  p.scenario_source = "my \"odd\" scenario.toml";
  p.run_seconds = 41.5;
  p.stages = {{"a", 1.25}, {"b", 2.5}};
  write_provenance((dir / "p.toml").string(), p);
  const Provenance q = read_provenance((dir / "p.toml").string());
  CHECK(q.version == "1.2.3");
  CHECK(q.scenario_source == p.scenario_source);
  CHECK(q.run_seconds == 41.5);
  REQUIRE(q.stages.size() == 2);
  CHECK(q.stages[1].name == "b");
  CHECK(q.stages[1].seconds == 2.5);
  CHECK_FALSE(read_render_info((dir / "absent.toml").string()));
  CHECK_THROWS_AS(read_provenance((dir / "absent.toml").string()), InputError);
}

TEST_CASE("report from a fixture run folder: sections, values, links", "[report]") {
  const fs::path dir = make_fixture("report-fixture", paper_scenario(), true);
  const RunAnalysis a = write_report(dir.string());
  const std::string html = slurp(dir / "index.html");

  SECTION("the stylesheet beside the page is assets/report.css (embedded at build time)") {
    const std::string css = slurp(fs::path(MARSADCS_SOURCE_DIR) / "assets" / "report.css");
    REQUIRE(css.size() > 100);
    CHECK(slurp(dir / "report.css") == css);
  }

  SECTION("every section is there") {
    for (const char* id : {"scenario", "gains", "glance", "sun", "nadir", "gmo", "mission", "verification", "provenance"})
      CHECK(has(html, std::string("<section id=\"") + id + "\">"));
  }
  SECTION("tables show the paper's values at fixed precision") {
    // Table 1 and Eq. 31-33, independent of the program: a, T_i = 2 I_i / P, xi_i = P / sqrt(K I_i).
    CHECK(has(html, "<td>3796.19</td>"));
    CHECK(has(html, "<td>20424.20</td>"));
    const double period_min = 2 * M_PI * std::sqrt(std::pow(3796.19, 3) / 42828.3) / 60;
    char buf[32];
    std::snprintf(buf, sizeof buf, "<td>%.2f</td>", period_min);
    CHECK(has(html, buf));
    CHECK(has(html, "<td>0.166667</td>"));  // P = 1/6
    CHECK(has(html, "<td>0.005556</td>"));  // K = 1/180
    for (const char* v : {"<td>120.00</td>", "<td>60.00</td>", "<td>90.00</td>", "<td>0.7071</td>",
                          "<td>1.0000</td>", "<td>0.8165</td>"})
      CHECK(has(html, v));
    // The paper's switch times beside located ones with three decimals.
    for (const char* v : {"~1917", "~3056", "~4066", "~5469"}) CHECK(has(html, v));
    CHECK(std::regex_search(html, std::regex(R"(<td>1917\.\d{3}</td>)")));
    CHECK(std::regex_search(html, std::regex(R"(<td>5468\.\d{3}</td>|<td>5469\.\d{3}</td>)")));
  }
  SECTION("verification table lists every check with a result") {
    CHECK(a.checks.size() == 8);
    std::size_t badges = 0;
    for (std::size_t p = 0; (p = html.find("<span class=\"badge ", p)) != std::string::npos; ++p) ++badges;
    CHECK(badges == a.checks.size());
    CHECK(has(html, "Torque-free angular momentum"));
  }
  SECTION("provenance: version, commit, renderer, run time, stages") {
    CHECK(has(html, "marsadcs 9.8.7"));
    CHECK(has(html, "abcdef123456"));
    CHECK(has(html, "llvmpipe (LLVM 15.0.6, 256 bits)"));
    // 12.25 s with one decimal: 12.2 or 12.3 depending on the C library's tie rounding.
    CHECK(std::regex_search(html, std::regex(R"(<td>12\.[23]</td>)")));
    CHECK(has(html, "render mission"));
    CHECK(has(html, "<code>mars.jpg</code> from Debian's openuniverse-common"));  // map credit
    CHECK(has(html, sha256_hex(slurp(dir / "scenario.toml"))));
  }
  SECTION("media: plots in display order, stills, video with poster") {
    const auto u = html.find("sun/plots/u.png"), sig = html.find("sun/plots/sigma_BN.png");
    REQUIRE(u != std::string::npos);
    REQUIRE(sig != std::string::npos);
    CHECK(u < sig);  // plots.txt order, not alphabetical
    CHECK(has(html, "poster=\"sun/stills/start.png\""));
    CHECK(has(html, "<source src=\"sun/sun.mp4\" type=\"video/mp4\">"));
    CHECK_FALSE(has(html, "nadir/nadir.mp4"));  // not rendered, so not linked
  }
  SECTION("every referenced file exists, all links relative") {
    const auto refs = references(html);
    CHECK(refs.size() > 20);
    for (const auto& r : refs) {
      INFO(r);
      CHECK_FALSE(has(r, "://"));
      if (r.empty() || r[0] == '#') continue;
      CHECK(fs::exists(dir / r));
    }
  }
}

TEST_CASE("report of a user scenario drops the paper's comparisons", "[report]") {
  Scenario s = paper_scenario();
  s.lmo.radius = s.mars_radius + 500.0;
  s.control.decay_time = 100.0;
  s.mission_duration = 2500.0;
  s.mode_duration = 300.0;
  const fs::path dir = make_fixture("report-fixture-user", s, false);
  const RunAnalysis a = write_report(dir.string());
  const std::string html = slurp(dir / "index.html");
  CHECK(has(html, "<td>3896.19</td>"));
  CHECK(has(html, "<td>0.200000</td>"));  // P = 2 * 10 / 100
  CHECK(has(html, "<td>100.00</td>"));    // T_1 = 2 I_1 / P
  CHECK(has(html, "<td>50.00</td>"));
  CHECK(has(html, "<td>75.00</td>"));
  CHECK_FALSE(has(html, "~1917"));
  CHECK(has(html, "its switch times do not apply"));
  CHECK_FALSE(has(html, "<video"));
}

TEST_CASE("report of an incomplete run folder names the missing file", "[report]") {
  const fs::path dir = make_fixture("report-fixture-broken", paper_scenario(), false);
  fs::remove(dir / "gmo" / "gmo.csv");
  try {
    write_report(dir.string());
    FAIL("no error for a missing CSV");
  } catch (const InputError& e) {
    CHECK(has(e.what(), "gmo.csv"));
  }
  CHECK_FALSE(fs::exists(dir / "index.html"));
}

TEST_CASE("replace_dir swaps in a finished run and refuses foreign folders", "[report]") {
  const fs::path base = fs::path(MARSADCS_TEST_OUT) / "replace";
  fs::remove_all(base);
  fs::create_directories(base);
  const std::string target = (base / "out").string();
  // No target yet: a plain rename.
  std::string tmp = make_temp_dir_beside(target);
  CHECK(fs::path(tmp).parent_path() == base);
  // What proves a run folder: provenance.toml saying `marsadcs run`, index.html, scenario.toml.
  const std::string run1 = "version = \"1\"\ncommand = \"marsadcs run\"\n";
  write_bytes(fs::path(tmp) / RunLayout::provenance(), run1);
  write_bytes(fs::path(tmp) / RunLayout::index(), "");
  write_bytes(fs::path(tmp) / RunLayout::scenario(), "");
  replace_dir(tmp, target);
  CHECK(slurp(fs::path(target) / RunLayout::provenance()) == run1);
  CHECK_FALSE(fs::exists(tmp));
  // A previous run: exchanged, the old one removed.
  tmp = make_temp_dir_beside(target);
  write_bytes(fs::path(tmp) / RunLayout::provenance(), "version = \"2\"\n");
  replace_dir(tmp, target);
  CHECK(slurp(fs::path(target) / RunLayout::provenance()) == "version = \"2\"\n");
  CHECK_FALSE(fs::exists(tmp));
  // A folder that is not a run: refused and untouched.
  const fs::path foreign = base / "home";
  write_bytes(foreign / "thesis.tex", "precious");
  tmp = make_temp_dir_beside(foreign.string());
  CHECK_THROWS_AS(replace_dir(tmp, foreign.string()), InputError);
  CHECK(slurp(foreign / "thesis.tex") == "precious");
  fs::remove_all(tmp);
  CHECK(std::distance(fs::directory_iterator(base), fs::directory_iterator()) == 2);  // out, home
}
