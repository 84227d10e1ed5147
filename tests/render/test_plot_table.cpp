// The plot table (render/plots/plot_table.hpp) against what the writer draws and the pages show:
// every PNG write_plots makes has its row (its title the one drawn), and every run row is made by
// some set-up, so a plot added to the writer without its row, or a row left for a plot that is
// gone, fails here.
#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "engine/simulate.hpp"
#include "io/scenario_toml.hpp"
#include "render/plots/plot_table.hpp"
#include "render/plots/plots.hpp"
#include "tests/test_paths.hpp"

using namespace marsadcs;

namespace {

// The figures of a short mission (modes vary) of an example scenario, with every option its
// keys turn on, as `run` sets them.
std::vector<NamedFigure> plot_table_figures_of(const std::string& example) {
  const Scenario s = load_scenario(std::string(MARSADCS_SOURCE_DIR) + "/assets/scenarios/" + example);
  const Trajectory tr = simulate(s, Case::full_mission(), 120.0);
  PlotOptions opt;
  opt.size = {320, 200};
  opt.wheels = s.wheels;
  opt.momentum = s.momentum;
  opt.budgets = {s.power.has_value(), s.link.has_value(), s.science.has_value()};
  if (s.wheels && !tr.environment.empty())
    opt.momentum_budget = momentum_budget(s, tr);  // the run's momentum budget (wheels and environment rows)
  std::vector<SwitchEvent> events = tr.events;
  if (events.empty()) events.push_back({60.0, 60.0, Mode::sun, Mode::nadir});  // a mode timeline needs a switch
  return case_figures(tr.samples, events, opt, tr.estimates, tr.wheels, tr.environment, tr.budget);
}

// Every run plot the writer can draw: the example with every model on (wheels, sensors and the
// Mars environment) and the budgets' example.
std::vector<NamedFigure> plot_table_every_figure() {
  std::vector<NamedFigure> figs = plot_table_figures_of("mars_environment.toml");
  for (NamedFigure& f : plot_table_figures_of("mars_budget.toml")) {
    bool seen = false;
    for (const NamedFigure& g : figs) seen = seen || g.file == f.file;
    if (!seen) figs.push_back(std::move(f));
  }
  return figs;
}

}  // namespace

TEST_CASE("plot table: every plot the writer draws has its row and every run row is drawn", "[plot]") {
  const std::vector<NamedFigure> figs = plot_table_every_figure();
  std::set<std::string> drawn;
  for (const NamedFigure& f : figs) {
    INFO(f.file);
    const PlotRow* row = plot_row(f.file);
    REQUIRE(row != nullptr);
    CHECK(row->section != PlotSection::campaign);
    CHECK(std::string(row->caption).size() > 10);
    // The alt text names the unit of what it plots (the mode timeline plots names, not values).
    if (f.file != "mode_timeline.png") CHECK(std::string(row->alt).find('[') != std::string::npos);
    drawn.insert(f.file);
  }
  for (const PlotRow& r : plot_table()) {
    INFO(r.file);
    if (r.section == PlotSection::campaign) continue;
    CHECK(drawn.count(r.file) == 1);
  }
  CHECK(drawn.size() == figs.size());  // no file drawn twice
}

TEST_CASE("plot table: the single-panel plots carry the table's title", "[plot]") {
  const std::vector<NamedFigure> figs = plot_table_every_figure();
  int checked = 0;
  for (const NamedFigure& f : figs) {
    if (f.file == "summary.png" || f.figure.panels.size() != 1) continue;
    INFO(f.file);
    CHECK(f.figure.panels.front().title == plot_row(f.file)->title);
    ++checked;
  }
  CHECK(checked >= 8);  // the six without the summary, the log knowledge plot, wheel momentum, the environment's
}

TEST_CASE("plot table: sections list their files in table order, sigma_BR beside the knowledge error", "[plot]") {
  const std::vector<std::string> est = plot_files(PlotSection::estimation);
  REQUIRE(est.size() == 4);
  CHECK(est[0] == "sigma_BR.png");
  CHECK(est[1] == "knowledge_error.png");
  const std::vector<std::string> wheels = plot_files(PlotSection::wheels);
  CHECK(wheels == std::vector<std::string>{"wheel_speeds.png", "wheel_torques.png", "wheel_momentum.png"});
  CHECK(plot_row("no_such_plot.png") == nullptr);
}
