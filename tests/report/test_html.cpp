// The HTML report from a fixture run folder (report/html.hpp, io/run_folder.hpp, io/sha256.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "tests/cli_util.hpp"
#include "engine/mrp.hpp"
#include "process/files.hpp"
#include "io/scenario_toml.hpp"
#include "io/trajectory_csv.hpp"
#include "report/html.hpp"
#include "analysis/number_format.hpp"
#include "io/sha256.hpp"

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
  for (Case c : all_cases()) {
    const Trajectory tr = simulate(s, c);
    fs::create_directories(L.path(RunLayout::case_dir(c)));
    write_atomically(L.path(RunLayout::csv(c)), [&](std::ostream& o) { write_trajectory_csv(o, tr.samples, s.max_torque.has_value()); });
    if (c.mission)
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
    for (const char* f : {"sigma_BN.png", "u.png"}) write_png(L.path(RunLayout::plots_dir(Case::single(Mode::sun))) + "/" + f);
    write_lines(L.path(RunLayout::plots_list(Case::single(Mode::sun))), {"u.png", "sigma_BN.png"});
    for (const char* f : {"start.png", "mid_slew.png", "settled.png"})
      write_png(L.path(RunLayout::stills_dir(Case::single(Mode::sun))) + "/" + f);
    write_bytes(L.path(RunLayout::video(Case::single(Mode::sun))), "not really a video");
    write_bytes(L.path(RunLayout::aem(Case::single(Mode::sun))), "not really an AEM");
    write_bytes(L.path(RunLayout::oem(Case::single(Mode::sun))), "not really an OEM");
    write_render_info(L.path(RunLayout::render_info(Case::single(Mode::sun))),
                      {121, 3.5, "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile) Mesa 22.3.6", true, 5.0, 960, 540,
                       "/usr/share/openuniverse/textures/mars.jpg"});
  }
  return dir;
}

// Every value of the attributes named by names ("src|href") in the page.
std::vector<std::string> attribute_values(const std::string& html, const std::string& names) {
  std::vector<std::string> out;
  const std::regex attr("(?:" + names + R"()=\"([^\"]*)\")");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attr); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

// Every src="...", href="..." and poster="..." value of the page.
std::vector<std::string> references(const std::string& html) { return attribute_values(html, "src|href|poster"); }

using marsadcs::test::has;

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
    CHECK_FALSE(has(html, "Attitude knowledge"));  // no [sensors]: no estimator lines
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
  SECTION("the mission's mode windows with the campaign defaults") {
    // The paper's four switches make five windows (sun, nadir, gmo, nadir, sun); the GMO window
    // starts at the step after the 3056.1 s crossing and counts from 600 s (the default) later.
    const auto at = html.find("<h3>Pointing accuracy and stability per mode window</h3>");
    REQUIRE(at != std::string::npos);
    const std::string table = html.substr(at, html.find("</table>", at) - at);
    std::size_t rows = 0;
    for (std::size_t p = 0; (p = table.find("<tr><th scope=\"row\">", p)) != std::string::npos; ++p) ++rows;
    CHECK(rows == 5);
    CHECK(has(table, "<th scope=\"row\">GMO</th><td>3057 &ndash; 4067</td><td>3657</td><td>410</td>"));
  }
  SECTION("verification table lists every check with a result") {
    CHECK(a.checks.size() == 8);
    // In the verification section (the requirements section above it has badges of its own).
    const std::size_t from = html.find("<section id=\"verification\"");
    REQUIRE(from != std::string::npos);
    const std::string section = html.substr(from, html.find("</section>", from) - from);
    std::size_t badges = 0;
    for (std::size_t p = 0; (p = section.find("<span class=\"badge ", p)) != std::string::npos; ++p) ++badges;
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
    CHECK(has(html, "href=\"sun/sun.aem\""));     // the CCSDS messages of the case, when there
    CHECK(has(html, "href=\"sun/sun.oem\""));
    CHECK_FALSE(has(html, "nadir/nadir.aem"));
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

TEST_CASE("report page is a pure function of the report model", "[report]") {
  const fs::path dir = make_fixture("report-model", paper_scenario(), true);
  const ReportModel m = load_report_model(dir.string());
  // The loader saw the fixture's files and render info.
  CHECK(m.has(RunLayout::csv(Case::full_mission())));
  CHECK(m.has(RunLayout::video(Case::single(Mode::sun))));
  CHECK_FALSE(m.has("no/such/file.png"));
  CHECK(m.render.count(Case::single(Mode::sun)) == 1);
  CHECK(m.scenario_sha256.size() == 64);
  const std::string before = report_html(m);
  // With the folder gone the same model gives the same page: nothing is read while formatting.
  fs::remove_all(dir);
  CHECK(report_html(m) == before);
  // And the page follows the model, not the disk: a file dropped from the model is not linked.
  ReportModel without_video = m;
  without_video.files.erase(RunLayout::video(Case::single(Mode::sun)));
  const std::string page = report_html(without_video);
  CHECK(before.find(RunLayout::video(Case::single(Mode::sun))) != std::string::npos);
  CHECK(page.find(RunLayout::video(Case::single(Mode::sun))) == std::string::npos);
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
  // r = 3896.19 km; P = 2 * 10 / 100; T_i = 2 I_i / P = 100, 50, 75 s.
  for (const char* cell : {"<td>3896.19</td>", "<td>0.200000</td>", "<td>100.00</td>", "<td>50.00</td>", "<td>75.00</td>"}) {
    INFO(cell);
    CHECK(has(html, cell));
  }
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

namespace {

// The value and note of the hero's "Paper and physics checks" card.
std::pair<std::string, std::string> verification_card(const std::string& html) {
  std::smatch m;
  const std::regex card(
      R"(<span class=\"label\">Paper and physics checks</span><span class=\"value\">([^<]*)</span><span class=\"sub\">([^<]*)</span>)");
  REQUIRE(std::regex_search(html, m, card));
  return {m[1], m[2]};
}

}  // namespace

TEST_CASE("reader_number: bounded length and 3 significant digits over the whole double range", "[report]") {
  // Known answers: the page's fixed-precision tables keep their look...
  CHECK(reader_number(3796.19, 2) == "3796.19");
  CHECK(reader_number(20424.2, 2) == "20424.20");
  CHECK(reader_number(1.0 / 6.0, 6) == "0.166667");
  CHECK(reader_number(325.2, 0) == "325");
  CHECK(reader_number(0.05, 3) == "0.050");
  // ...small values keep 3 significant digits instead of rounding to 0.00...
  CHECK(reader_number(0.0123, 2) == "0.0123");
  CHECK(reader_number(0.001, 0) == "0.001");
  CHECK(reader_number(45.0, 0) == "45");
  // ...huge and tiny ones are scientific, zero has no sign, non-finite values are named.
  CHECK(reader_number(1e300, 1) == "1.000e+300");
  CHECK(reader_number(-2.5e-310, 2) == "-2.500e-310");
  CHECK(reader_number(1e6, 0) == "1.000e+06");
  CHECK(reader_number(-0.0, 2) == "0.00");
  CHECK(reader_number(HUGE_VAL, 2) == "not finite");
  CHECK(reader_number(-HUGE_VAL, 2) == "not finite");
  CHECK(reader_number(std::nan(""), 2) == "not finite");

  // Properties on every binary exponent from the smallest denormal to the largest double, a
  // few mantissas each, both signs, decimals 0..6: the length bound holds, no "inf"/"nan", and
  // the text parses back to within kReaderNumberPrecision (3 significant digits: 0.5 % of x).
  // The denormal grid (4.9e-324 apart) adds at most 0.05 % of x for values >= 1000 grid steps
  // (4 significant digits, 0.05 %, put smaller ones on their exact grid point), still inside.
  std::size_t n = 0;
  for (int e = -1074; e <= 1023; ++e)
    for (double mantissa : {1.0, 1.2345678, 1.5, 1.999999999})
      for (double sign : {1.0, -1.0}) {
        const double x = sign * std::ldexp(mantissa, e);
        if (x == 0.0 || !std::isfinite(x)) continue;
        for (int d = 0; d <= 6; ++d, ++n) {
          const std::string t = reader_number(x, d);
          INFO(x << " with " << d << " decimals: '" << t << "'");
          REQUIRE(int(t.size()) <= reader_number_max_chars(d));
          REQUIRE(t.find("inf") == std::string::npos);
          REQUIRE(t.find("nan") == std::string::npos);
          char* end = nullptr;
          const double back = std::strtod(t.c_str(), &end);
          REQUIRE(*end == '\0');
          REQUIRE(std::abs(back - x) <= kReaderNumberPrecision * std::abs(x));
          // Fixed notation exactly in [1e-3, 1e6), scientific outside.
          REQUIRE((t.find('e') == std::string::npos) == (std::abs(x) >= 1e-3 && std::abs(x) < 1e6));
        }
      }
  CHECK(n > 50000);
}

TEST_CASE("report of a finite but extreme scenario: no inf, no 300-digit numbers", "[report]") {
  // Mars mu = 1e-320 (a denormal): the orbits stand still and their period 2 pi sqrt(r^3/mu)
  // overflows a double. Inertia 1e150 times the paper's: the same motion (the design rule scales
  // P and K with I), with gains and torques near 1e149, which %f printed with 150 digits.
  Scenario s = paper_scenario();
  s.mu = 1e-320;
  s.inertia *= 1e150;
  s.mission_duration = 2000.0;
  const fs::path dir = make_fixture("report-fixture-extreme", s, false);
  const RunAnalysis a = write_report(dir.string());
  const std::string html = slurp(dir / "index.html");
  CHECK_FALSE(std::regex_search(html, std::regex(R"(\b-?(inf|nan)\b)", std::regex::icase)));
  CHECK_FALSE(std::regex_search(html, std::regex(R"(\d{16,})")));
  // P = 2 I_max / T_max = 2e151 / 120 = 1.6667e149; shown with 4 significant digits.
  CHECK(has(html, "<td>1.667e+149</td>"));
  // The overflowed period is named, and the verification table says it.
  CHECK(has(html, "<td>not finite</td>"));
  const auto finite = std::find_if(a.checks.begin(), a.checks.end(),
                                   [](const Check& c) { return c.name == "No non-finite value"; });
  REQUIRE(finite != a.checks.end());
  CHECK(finite->status == CheckStatus::fail);
  CHECK(has(finite->measured, "LMO period"));
  CHECK(has(finite->measured, "GMO period"));
  CHECK(has(html, html_escape(finite->measured)));
}

TEST_CASE("report header counts n/a checks as neither passing nor failing", "[report]") {
  // Other orbits: the paper's switch times do not apply (n/a); every other check passes.
  Scenario s = paper_scenario();
  s.lmo.raan += 10.0 * kDeg;
  const fs::path dir = make_fixture("report-fixture-na", s, false);
  const RunAnalysis a = write_report(dir.string());
  const std::string html = slurp(dir / "index.html");
  int pass = 0, fail = 0, na = 0;
  for (const Check& c : a.checks) {
    pass += c.status == CheckStatus::pass;
    fail += c.status == CheckStatus::fail;
    na += c.status == CheckStatus::not_applicable;
  }
  REQUIRE(na >= 1);
  REQUIRE(fail == 0);
  const auto [value, note] = verification_card(html);
  CHECK(value == std::to_string(pass) + " / " + std::to_string(pass));
  CHECK(note == "checks passed, " + std::to_string(na) + " n/a");
  CHECK(has(html, "<p>" + std::to_string(pass) + " of " + std::to_string(pass) + " applicable checks pass (" +
                      std::to_string(na) + " n/a).</p>"));
}

TEST_CASE("report image alt texts describe the image, not the file", "[report]") {
  const fs::path dir = make_fixture("report-fixture-alt", paper_scenario(), true);
  write_report(dir.string());
  const auto alts = attribute_values(slurp(dir / "index.html"), "alt");
  REQUIRE(alts.size() >= 5);  // 2 plots and 3 key frames of the sun case
  for (const auto& alt : alts) {
    INFO(alt);
    CHECK_FALSE(has(alt, ".png"));
    CHECK(alt.size() > 40);
  }
  CHECK(std::count(alts.begin(), alts.end(),
                   "Sun pointing: control torque u_B, the three body-axis components [N m] vs time") == 1);
  CHECK(std::count(alts.begin(), alts.end(),
                   "Sun pointing: attitude sigma_B/N, the three MRP components [-] vs time") == 1);
}

TEST_CASE("scenario.toml of a run writes angles as the user typed them", "[report][io]") {
  // Angles are held in radians (degrees * kDeg); written back in degrees, 30 must not become
  // 29.999999999999996. Integers come back with ".0" (every number of the file is a float).
  const std::string typed =
      "[lmo]\ninclination = 30\nraan = 20\ntheta0 = 60\n"
      "[gmo]\ninclination = 12.34\nraan = 0.1\ntheta0 = 250\n"
      "[spacecraft]\nomega0 = [1.00, 1.75, -2.20]\n"
      "[modes]\ncomm_angle = 35\n";
  const Scenario s = parse_scenario(typed, "typed.toml");
  const std::string text = scenario_to_toml(s);
  for (const char* line : {"inclination = 30.0\n", "raan = 20.0\n", "theta0 = 60.0\n", "inclination = 12.34\n",
                           "raan = 0.1\n", "theta0 = 250.0\n", "omega0 = [1.0, 1.75, -2.2]\n",
                           "comm_angle = 35.0\n"}) {
    INFO(line << text);
    CHECK(has(text, line));
  }
  // Every decimal with two places in -360..360 (a 0.37 deg grid, 1947 values): written as the
  // shortest digits of that decimal, and read back to the same radians bit for bit.
  Scenario g = paper_scenario();
  for (int k = -36000; k <= 36000; k += 37) {
    const double deg = k / 100.0;  // the double nearest the decimal, as a parser reads it
    g.lmo.raan = deg * kDeg;
    const std::string out = scenario_to_toml(g);
    char expect[64];
    const auto r = std::to_chars(expect, expect + sizeof expect, deg);
    std::string want(expect, r.ptr);
    if (want.find('.') == std::string::npos) want += ".0";
    INFO(k);
    REQUIRE(has(out, "\nraan = " + want + "\n"));
    REQUIRE(parse_scenario(out, "again.toml").lmo.raan == g.lmo.raan);
  }
}

TEST_CASE("report --strict exits 1 in one line when a check fails, 0 when all pass", "[report][cli]") {
  using marsadcs::test::run_marsadcs;
  // The paper's scenario passes every check.
  const fs::path paper = make_fixture("report-strict-paper", paper_scenario(), false);
  auto r = run_marsadcs("report --strict --run '" + paper.string() + "'", paper.string());
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(has(r.out, "8 of 8 applicable checks pass"));
  CHECK(r.err.empty());
  // Overdamped (xi_max = 5): the slow root of I s^2 + P s + K, about K / P = P / (25 I_min),
  // is ~10x slower than T_max = 10 s, so 95 % settling takes far longer than the
  // 1.25 x 3 T_max = 37.5 s bound, and the 100 s cases end after the bound: the settling checks fail.
  Scenario s = paper_scenario();
  s.control.decay_time = 10.0;
  s.control.damping = 5.0;
  s.mode_duration = 100.0;
  s.mission_duration = 100.0;
  const fs::path slow = make_fixture("report-strict-slow", s, false);
  r = run_marsadcs("report --run '" + slow.string() + "'", slow.string());
  CHECK(r.exit_code == 0);  // without --strict a failed check is reported, not an error
  CHECK(has(r.err, "check FAILED: Sun case settles within 1.25 x 3 T_max"));
  fs::remove(slow / "index.html");
  r = run_marsadcs("report --strict --run '" + slow.string() + "'", slow.string());
  INFO(r.err);
  CHECK(r.exit_code == 1);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(has(r.err, "marsadcs report: error: --strict: 3 of "));
  CHECK(has(r.err, "Sun case settles within 1.25 x 3 T_max"));
  CHECK(fs::exists(slow / "index.html"));  // the report is still written
}

TEST_CASE("report: torque limit and time saturated; disturbance and steady-state error when set", "[report]") {
  Scenario s = paper_scenario();
  s.max_torque = Vec3(1e-3, 1e-3, 1e-3);
  s.gravity_gradient = true;
  const fs::path dir = make_fixture("report_actuators", s, false);
  const ReportModel m = load_report_model(dir.string());
  const std::string html = report_html(m);
  CHECK(html.find("limit 1.000 / 1.000 / 1.000") != std::string::npos);
  CHECK(html.find("time saturated [%]") != std::string::npos);
  CHECK(html.find("steady-state error [deg]") != std::string::npos);
  CHECK(html.find("Gravity-gradient torque") != std::string::npos);
  // Recomputed here from the Sun case's CSV: the share of 1 s steps whose saturated flag is 1,
  // the largest 3 mu / |R|^5 |R x [I] R| over the run, and the largest pointing error in the
  // last T_max = 120 s.
  const std::string csv = slurp(dir / "sun" / "sun.csv");
  const auto samples = parse_trajectory_csv(csv, "sun.csv");
  double saturated_steps = 0, peak_L = 0, steady = 0;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) saturated_steps += samples[k].saturated;
  for (const Sample& x : samples) {
    const Vec3 R = mrp_to_dcm(x.sigma_BN) * x.r_LMO_N * 1e3;
    const Vec3 L = 3 * s.mu * 1e9 / std::pow(R.norm(), 5) * R.cross(Vec3(s.inertia.cwiseProduct(R)));
    peak_L = std::max(peak_L, L.cwiseAbs().maxCoeff());
    if (x.t >= 600.0 - 120.0) steady = std::max(steady, 4 * std::atan(x.sigma_BR.norm()) / kDeg);
  }
  const CaseMetrics& sun = m.analysis.cases.at(Case::single(Mode::sun)).metrics;
  CHECK(saturated_steps > 0);
  // Sums of the same 1 s steps in another order: rounding only.
  CHECK(sun.saturated_share == Approx(saturated_steps / 600.0).epsilon(1e-12));
  // One formula, unit vector vs |R|^5 form: a few ulp.
  CHECK(sun.peak_disturbance.maxCoeff() == Approx(peak_L).epsilon(1e-12));
  REQUIRE(sun.steady_error_deg);
  CHECK(*sun.steady_error_deg == Approx(steady).epsilon(1e-12));
  CHECK(html.find(reader_number(100 * sun.saturated_share, 1)) != std::string::npos);
  // The linear settling bound does not apply to a clipped slew: n/a, not a failure.
  for (const Check& c : m.analysis.checks)
    if (c.name.find("settles within") != std::string::npos) {
      CHECK(c.status == CheckStatus::not_applicable);
      CHECK_THAT(c.measured, Catch::Contains("torque limit clipping"));
    }
  // The paper's report has none of these rows.
  const std::string paper = report_html(load_report_model(make_fixture("report_paper_plain", paper_scenario(), false).string()));
  for (const char* absent : {"time saturated", "steady-state", "Gravity-gradient", "limit"})
    CHECK(paper.find(absent) == std::string::npos);
}
