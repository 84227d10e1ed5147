// The estimator's plots and report lines (render/plots/plots.hpp, report/html.hpp,
// analysis/estimation_metrics.hpp): made only for a run with [sensors]; the report's numbers
// recomputed here from the trajectory CSV's own columns.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "tests/cli_util.hpp"
#include "process/files.hpp"
#include "io/scenario_toml.hpp"
#include "io/trajectory_csv.hpp"
#include "render/plots/plots.hpp"
#include "report/html.hpp"

using namespace marsadcs;
namespace fs = std::filesystem;

namespace {

// The example scenario with its tracker along -b1 (the example's boresight until 2026-12-22),
// cut to a mission that holds its whole outage (the tracker is blinded from 476 to 2001 s) and
// short single-mode cases, so that the tests stay fast.
Scenario short_sensor_scenario() {
  Scenario s = load_scenario(std::string(MARSADCS_SOURCE_DIR) + "/assets/scenarios/sensors_mekf.toml");
  s.sensors->star_tracker.boresight_B = Vec3(-1, 0, 0);
  s.mission_duration = 2400.0;
  s.mode_duration = 120.0;
  return s;
}

bool has_file(const std::vector<NamedFigure>& figs, const std::string& file) {
  return std::any_of(figs.begin(), figs.end(), [&](const NamedFigure& f) { return f.file == file; });
}

// A trajectory CSV as columns by header name (parsed here, not by the program's reader).
std::map<std::string, std::vector<double>> csv_columns(const std::string& text) {
  std::istringstream in(text);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::istringstream h(line); std::getline(h, cell, ',');) names.push_back(cell);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    for (std::size_t i = 0; std::getline(r, cell, ','); ++i)
      if (names.at(i) != "mode") cols[names[i]].push_back(std::stod(cell));
  }
  return cols;
}

// The number after `label` in the page's table row that starts with it: "<th ...>label...</th><td>N".
std::vector<double> row_numbers(const std::string& html, const std::string& label) {
  const auto at = html.find(label);
  REQUIRE(at != std::string::npos);
  const auto td = html.find("<td>", at), end = html.find("</td>", td);
  const std::string cell = html.substr(td + 4, end - td - 4);
  std::vector<double> v;
  const std::regex number(R"([0-9]+(\.[0-9]+)?(e[-+][0-9]+)?)");
  for (auto it = std::sregex_iterator(cell.begin(), cell.end(), number); it != std::sregex_iterator(); ++it)
    v.push_back(std::stod(it->str()));
  return v;
}

// Mean and 99th percentile (type 7: interpolated between order statistics) of values.
std::pair<double, double> mean_p99(std::vector<double> values) {
  double mean = 0.0;
  for (double v : values) mean += v / double(values.size());
  std::sort(values.begin(), values.end());
  const double h = 0.99 * double(values.size() - 1);
  const std::size_t lo = std::size_t(h);
  return {mean, values[lo] + (h - double(lo)) * (values[std::min(lo + 1, values.size() - 1)] - values[lo])};
}

// [AB] of the MRP sigma_AB (Schaub & Junkins Eq. 3.152), from the CSV's three columns NAME_1..3 at row k.
Eigen::Matrix3d csv_dcm(const std::map<std::string, std::vector<double>>& cols, const std::string& name, std::size_t k) {
  const Eigen::Vector3d s(cols.at(name + "_1")[k], cols.at(name + "_2")[k], cols.at(name + "_3")[k]);
  Eigen::Matrix3d S;
  S << 0, -s.z(), s.y(), s.z(), 0, -s.x(), -s.y(), s.x(), 0;
  const double s2 = s.squaredNorm();
  return Eigen::Matrix3d::Identity() + (8 * S * S - 4 * (1 - s2) * S) / ((1 + s2) * (1 + s2));
}

// The principal angle of a DCM [deg], from its trace and its skew part (atan2: accurate at every angle).
double dcm_angle_deg(const Eigen::Matrix3d& c) {
  const Eigen::Vector3d v(c(2, 1) - c(1, 2), c(0, 2) - c(2, 0), c(1, 0) - c(0, 1));
  return std::atan2(0.5 * v.norm(), 0.5 * (c.trace() - 1)) * 180 / M_PI;
}

}  // namespace

TEST_CASE("estimation plots: knowledge error and gyro bias only with estimates, outages shaded", "[plot]") {
  const Scenario s = short_sensor_scenario();
  const Trajectory tr = simulate(s, Case::full_mission());
  REQUIRE(tr.estimates.size() == tr.samples.size());
  PlotOptions opt;
  opt.size = {640, 400};
  const auto with = case_figures(tr.samples, tr.events, opt, tr.estimates);
  const auto without = case_figures(tr.samples, tr.events, opt);
  CHECK(has_file(with, "knowledge_error.png"));
  CHECK(has_file(with, "gyro_bias.png"));
  CHECK_FALSE(has_file(without, "knowledge_error.png"));
  CHECK_FALSE(has_file(without, "gyro_bias.png"));
  CHECK(has_file(with, "knowledge_log.png"));
  CHECK(with.size() == without.size() + 3);
  // The summary grid: the six panels, then the knowledge error and the gyro bias.
  CHECK(with.back().file == "summary.png");
  CHECK(with.back().figure.panels.size() == 8);
  CHECK(without.back().figure.panels.size() == 6);
  // The paper's run (no [sensors]) has no estimates and so no estimation plots.
  const Trajectory paper = simulate(paper_scenario(), Case::single(Mode::sun), 60.0);
  CHECK(paper.estimates.empty());
  CHECK_FALSE(has_file(case_figures(paper.samples, paper.events, opt, paper.estimates), "knowledge_error.png"));

  // The outages, found here from the availability flags: each band spans from a sample without a
  // solution to the next with one (the time axis is in seconds: the run is under 3 h).
  std::vector<std::pair<double, double>> outages;
  for (std::size_t k = 0; k < tr.estimates.size(); ++k) {
    const bool blind = !tr.estimates[k].star_tracker, was = k > 0 && !tr.estimates[k - 1].star_tracker;
    if (blind && !was) outages.emplace_back(tr.samples[k].t, tr.samples.back().t);
    if (!blind && was) outages.back().second = tr.samples[k].t;
  }
  REQUIRE(!outages.empty());
  for (const char* file : {"knowledge_error.png", "gyro_bias.png"}) {
    const auto f = std::find_if(with.begin(), with.end(), [&](const NamedFigure& n) { return n.file == file; });
    REQUIRE(f != with.end());
    REQUIRE(f->figure.panels.size() == 3);  // one per body axis
    for (const Panel& p : f->figure.panels) {
      INFO(file << ": " << p.y.label);
      REQUIRE(p.bands.size() == outages.size());
      for (std::size_t i = 0; i < outages.size(); ++i) {
        CHECK(p.bands[i].x0 == outages[i].first);  // the same sample times: exact
        CHECK(p.bands[i].x1 == outages[i].second);
      }
      CHECK(std::regex_search(p.y.label, std::regex(R"(\[(arcsec|deg|deg/h)\])")));  // units on the axis
      CHECK(p.x.label == "t [s]");
    }
  }
  // The bias panels: the true bias in deg/h, b = bias0 at t = 0 (3, -2, 1 deg/h in the scenario).
  const auto bias = std::find_if(with.begin(), with.end(), [](const NamedFigure& n) { return n.file == "gyro_bias.png"; });
  const double bias0[3] = {3.0, -2.0, 1.0};
  for (int i = 0; i < 3; ++i) {
    const Panel& p = bias->figure.panels[i];
    const auto truth = std::find_if(p.series.begin(), p.series.end(), [](const Series& x) { return x.label.rfind("true", 0) == 0; });
    REQUIRE(truth != p.series.end());
    CHECK(truth->y.front() == Approx(bias0[i]).epsilon(1e-9));  // a unit conversion only: round-off
  }

  // Drawn: both PNGs exist (the plot path of every other figure).
  const std::string dir = test::scratch_dir("estimation-plots");
  std::vector<NamedFigure> two;
  for (const auto& f : with)
    if (f.file == "knowledge_error.png" || f.file == "gyro_bias.png") two.push_back(f);
  CHECK(write_figures(two, dir).size() == 2);
  CHECK(fs::file_size(dir + "/knowledge_error.png") > 1000);
  CHECK(fs::file_size(dir + "/gyro_bias.png") > 1000);
}

TEST_CASE("estimation report: knowledge, outages and NEES lines recomputed from the CSV", "[report]") {
  const Scenario s = short_sensor_scenario();
  const fs::path dir = test::scratch_dir("estimation-report");
  const RunLayout L{dir.string()};
  write_atomically(L.path(RunLayout::scenario()), [&](std::ostream& o) { o << scenario_to_toml(s); });
  for (Case c : all_cases()) {
    const Trajectory tr = simulate(s, c);
    fs::create_directories(L.path(RunLayout::case_dir(c)));
    write_atomically(L.path(RunLayout::csv(c)), [&](std::ostream& o) { write_trajectory_csv(o, tr, csv_saturated_column(s)); });
    if (c.mission) write_atomically(L.path(RunLayout::events()), [&](std::ostream& o) { write_events_csv(o, tr.events); });
  }
  write_provenance(L.path(RunLayout::provenance()), Provenance{});
  write_report(dir.string());
  const std::string html = test::slurp((dir / "index.html").string());

  // The mission's part of the page and its CSV, read here.
  const std::string mission = html.substr(html.find("<section id=\"mission\">"));
  REQUIRE(mission.find("<h3>Attitude knowledge (estimator)</h3>") != std::string::npos);
  auto cols = csv_columns(test::slurp(L.path(RunLayout::csv(Case::full_mission()))));
  const auto& t = cols.at("t");
  const auto& st = cols.at("star_tracker");
  const auto& know = cols.at("knowledge_deg");
  const auto& nees = cols.at("nees");
  REQUIRE(st.size() == t.size());

  // Outages from the star_tracker column: from a 0 to the next 1 (or the last sample).
  int count = 0;
  double longest = 0.0, total = 0.0, start = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const bool blind = st[k] == 0.0, was = k > 0 && st[k - 1] == 0.0;
    if (blind && !was) start = t[k], ++count;
    if ((!blind && was) || (blind && k + 1 == t.size())) {
      longest = std::max(longest, t[k] - start);
      total += t[k] - start;
    }
  }
  REQUIRE(longest > 1000.0);  // the scenario's outage: 476 .. 2001 s
  const auto outage = row_numbers(mission, "Star-tracker outages");
  REQUIRE(outage.size() == 3);
  CHECK(outage[0] == count);
  CHECK(outage[1] == Approx(longest).margin(0.05));  // shown with one decimal
  CHECK(outage[2] == Approx(total).margin(0.05));

  // Knowledge error mean and p99.
  const auto [mean, p99] = mean_p99(know);
  const auto knowledge = row_numbers(mission, "Knowledge error |&delta;&theta;|");
  REQUIRE(knowledge.size() >= 2);
  // Shown with 4 decimals (or 3 significant digits); the CSV's knowledge_deg and the per-axis
  // columns the report reads agree to round-off: 0.5 % covers the display rounding.
  CHECK(knowledge[0] == Approx(mean).epsilon(5e-3).margin(5e-5));
  CHECK(knowledge[1] == Approx(p99).epsilon(5e-3).margin(5e-5));

  // The pointing error split: the true error [BR] from sigma_BR, the control error [B^R] =
  // [B^N] [BN]^T [BR] from sigma_BN_hat, sigma_BN and sigma_BR, angles from the trace here.
  std::vector<double> pointing, control;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const Eigen::Matrix3d BR = csv_dcm(cols, "sigma_BR", k);
    pointing.push_back(dcm_angle_deg(BR));
    control.push_back(dcm_angle_deg(csv_dcm(cols, "sigma_BN_hat", k) * csv_dcm(cols, "sigma_BN", k).transpose() * BR));
    // [BR] = [BB^] [B^R]: its angle is at most the sum (triangle inequality on rotations); 1e-9
    // deg covers the round-off of three products of round-trip doubles.
    INFO("t = " << t[k]);
    CHECK(pointing[k] <= know[k] + control[k] + 1e-9);
  }
  const auto [pointing_mean, pointing_p99] = mean_p99(pointing);
  const auto [control_mean, control_p99] = mean_p99(control);
  CHECK(pointing_mean <= mean + control_mean);
  CHECK(pointing_p99 > 10 * p99);  // the mission slews: its pointing error is mostly control
  const auto shown_pointing = row_numbers(mission, "Pointing error |&Phi;|");
  const auto shown_control = row_numbers(mission, "Control error |&Phi;&#770;|");
  REQUIRE(shown_pointing.size() == 2);
  REQUIRE(shown_control.size() == 2);
  // Display rounding as above.
  CHECK(shown_pointing[0] == Approx(pointing_mean).epsilon(5e-3).margin(5e-5));
  CHECK(shown_pointing[1] == Approx(pointing_p99).epsilon(5e-3).margin(5e-5));
  CHECK(shown_control[0] == Approx(control_mean).epsilon(5e-3).margin(5e-5));
  CHECK(shown_control[1] == Approx(control_p99).epsilon(5e-3).margin(5e-5));

  // NEES: mean and the share inside the chi-square(6) 95 % interval [1.237, 14.449].
  double nees_mean = 0.0;
  int inside = 0;
  for (double v : nees) {
    nees_mean += v / double(nees.size());
    inside += v >= 1.237 && v <= 14.449;
  }
  const double share = 100.0 * inside / double(nees.size());
  const auto consistency = row_numbers(mission, "All 6 states: mean NEES");
  REQUIRE(consistency.size() == 2);  // "MEAN; SHARE %"
  CHECK(consistency[0] == Approx(nees_mean).epsilon(5e-3));  // 3 significant digits shown
  CHECK(consistency[1] == Approx(share).margin(0.05));       // one decimal shown
  // The verdicts (tests/test_estimation_verdicts.cpp) come first, one badge per group of states.
  CHECK(mission.find("<b>Attitude states: ") < mission.find("All 6 states"));
  CHECK(mission.find("<b>Bias states: ") < mission.find("All 6 states"));

  // The plots of the estimation part are linked only when they exist (no plots in this folder).
  CHECK(mission.find("knowledge_error.png") == std::string::npos);
  // Every other case with [sensors] gets its own lines (the torque-free one in the verification).
  for (const char* id : {"sun", "nadir", "gmo", "verification"}) {
    const auto at = html.find(std::string("<section id=\"") + id + "\">");
    REQUIRE(at != std::string::npos);
    CHECK(html.find("<h3>Attitude knowledge (estimator)</h3>", at) < html.find("</section>", at));
  }
}

TEST_CASE("plot --trajectory of a CSV with the estimator's columns adds the estimation plots", "[cli]") {
  const std::string dir = test::scratch_dir("estimation-cli-plot");
  const std::string scenario = std::string(MARSADCS_SOURCE_DIR) + "/assets/scenarios/sensors_mekf.toml";
  REQUIRE(test::run_marsadcs("simulate --scenario '" + scenario + "' --case sun --duration 60 --out '" + dir + "/sun.csv'", dir)
              .exit_code == 0);
  REQUIRE(test::run_marsadcs("simulate --case sun --duration 60 --out '" + dir + "/paper.csv'", dir).exit_code == 0);
  REQUIRE(test::run_marsadcs("plot --trajectory '" + dir + "/sun.csv' --size 480x300 --out '" + dir + "/p1'", dir).exit_code == 0);
  REQUIRE(test::run_marsadcs("plot --trajectory '" + dir + "/paper.csv' --size 480x300 --out '" + dir + "/p0'", dir).exit_code == 0);
  for (const char* f : {"knowledge_error.png", "gyro_bias.png"}) {
    CHECK(fs::exists(dir + "/p1/" + f));
    CHECK_FALSE(fs::exists(dir + "/p0/" + f));
  }
}
