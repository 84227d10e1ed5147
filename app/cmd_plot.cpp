// marsadcs plot: time-history PNGs of one trajectory CSV (and its switch events).
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/command.hpp"
#include "process/files.hpp"
#include "io/trajectory_csv.hpp"
#include "render/plots/plots.hpp"
#include "io/run_folder.hpp"

namespace marsadcs::app::cmd_plot {
namespace {

struct PlotCmdOptions {
  TrajectoryInput in;
  std::string out, size = default_plot_size(), title;
};

void bind(CLI::App* sub, PlotCmdOptions& o) {
  o.in.add_options(sub);
  add_output_folder_option(sub, o.out, "the PNGs", "plot");
  add_size_option(sub, o.size, "WIDTHxHEIGHT of each plot [px]; the summary grid is 1.5 W x 2 H");
  sub->add_option("--title", o.title, "Title prefix (default: from the CSV name; mission.csv -> 'Full mission')");
}

// Title prefix from the CSV name: a case name (sun.csv, mission.csv, ...) gives the case's title.
std::string title_for(const std::string& stem) {
  for (Case c : all_cases())
    if (stem == case_name(c)) return case_title(c);
  return stem;
}

int run_plot(const PlotCmdOptions& opt) {
  namespace fs = std::filesystem;
  const auto t0 = std::chrono::steady_clock::now();
  // Read and check every input before anything is written.
  const FrameSize size = parse_size(opt.size);
  const LoadedTrajectory tr = opt.in.load(paper_scenario());
  const std::vector<Sample>& samples = tr.samples;
  const std::vector<SwitchEvent>& events = tr.events;
  const std::string& events_path = tr.events_path;
  check_output_folder(opt.out, OutputKind::plot, opt.in.paths(tr), "--out");

  PlotOptions po;
  po.size = size;
  po.title_prefix = opt.title.empty() ? title_for(fs::path(opt.in.primary()).stem().string()) : opt.title;
  install_stop_handlers();
  OutputFolder folder(opt.out, OutputKind::plot);
  // The plots of `run` (case_figures): the estimator's and the environment's columns when the CSV
  // has them (the wheel plots need the scenario's [wheels], which plot does not read).
  const auto names = write_plots(samples, events, folder.path(), po, tr.estimates, tr.wheels, tr.environment);
  throw_if_stopped();  // Ctrl-C while drawing: the temporary folder goes, exit 128 + signal
  folder.commit();

  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "%s: %zu plots (%dx%d) from %zu samples%s in %.2f s:", opt.out.c_str(),
               names.size(), size.width, size.height, samples.size(),
               events_path.empty() ? "" : (", " + std::to_string(events.size()) + " switch events").c_str(), s);
  for (const auto& n : names) std::fprintf(stderr, " %s", n.c_str());
  std::fprintf(stderr, "\n");
  return 0;
}

const RegisterCommand reg{40, "plot", "Time-history plots (PNG) of a trajectory CSV: sigma_BN, omega_BN, sigma_BR, omega_BR, u, pointing_error, mode_timeline, summary.", "--trajectory mission.csv --out plots", bind, run_plot};

}  // namespace
}  // namespace marsadcs::app::cmd_plot
