// marsadcs simulate: one case to CSV (plus switch events for the mission).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "app/command.hpp"
#include "process/files.hpp"
#include "io/scenario_toml.hpp"
#include "io/trajectory_csv.hpp"

namespace marsadcs::app::cmd_simulate {

namespace {

struct SimulateOptions {
  std::string scenario, kase = "mission", out, events;
  std::optional<double> dt, duration;
};

void bind(CLI::App* sub, SimulateOptions& o) {
  add_scenario_option(sub, o.scenario);
  add_case_option(sub, o.kase);
  sub->add_option("--dt", o.dt, "RK4 step [s] (overrides the scenario)");
  sub->add_option("--duration", o.duration,
                  "Simulated time [s] (default: mission_duration or mode_duration of the scenario)");
  sub->add_option("--out", o.out, "Trajectory CSV to write");
  sub->add_option("--events", o.events, "Switch events CSV for the mission (default: OUT with _events.csv)");
}

// The trajectory (or stdout) and, for the mission, the events file; every path is checked
// before the simulation starts (an option given is never empty: main refuses empty values).
// Returns the events path ("" when none is written).
std::string check_outputs(const SimulateOptions& o, Case c) {
  if (!o.out.empty()) check_output_file(o.out, {o.scenario}, "--out");
  if (!c.mission) {
    if (!o.events.empty())
      throw InputError("--events: only the mission case has mode switches; drop --events, or use --case mission");
    return "";
  }
  const std::string events = !o.events.empty() ? o.events : o.out.empty() ? "" : events_path_for(o.out);
  if (!events.empty()) check_output_file(events, {o.scenario, o.out}, "--events");
  return events;
}

int run_simulate(const SimulateOptions& opt) {
  Scenario s = scenario_or_paper(opt.scenario);
  const Case c = case_from_name(opt.kase);
  if (opt.dt) {
    if (!std::isfinite(*opt.dt) || *opt.dt <= 0.0)
      throw InputError("--dt must be a finite number > 0 s");
    s.dt = *opt.dt;
  }
  if (opt.duration) {
    if (!std::isfinite(*opt.duration) || *opt.duration <= 0.0)
      throw InputError("--duration must be a finite number > 0 s");
    (c.mission ? s.mission_duration : s.mode_duration) = *opt.duration;
  }
  validate_values(s);  // --dt / --duration changed numbers only: the plug-in was loaded with the scenario
  const std::string events = check_outputs(opt, c);
  const Trajectory tr = simulate(s, c);
  install_stop_handlers();  // from here on outputs exist: Ctrl-C removes them (exit 128 + signal)
  std::vector<std::pair<std::string, FileWriter>> files;
  const FileWriter trajectory = [&](std::ostream& o) { write_trajectory_csv(o, tr, csv_saturated_column(s), csv_environment_columns(s)); };
  if (!opt.out.empty()) files.emplace_back(opt.out, trajectory);
  if (!events.empty()) files.emplace_back(events, [&](std::ostream& o) { write_events_csv(o, tr.events, unloading_phases(tr)); });
  write_all_atomically(files);  // both files or neither
  if (opt.out.empty()) {
    trajectory(std::cout);
    std::cout.flush();
    if (!std::cout) throw std::runtime_error("stdout: write failed (disk full or closed pipe?)");
  }
  if (c.mission) {
    for (const auto& e : tr.events)
      std::fprintf(stderr, "switch %-5s -> %-5s located at t = %.3f s, controller switched at step t = %g s\n",
                   mode_name(e.from), mode_name(e.to), e.t_located, e.t_step);
    if (!events.empty()) std::fprintf(stderr, "events: %s\n", events.c_str());
  }
  if (!opt.out.empty())
    std::fprintf(stderr, "%s: %zu samples, t = 0 .. %g s, dt = %g s, case %s, GMO secondary axis %s\n",
                 opt.out.c_str(), tr.samples.size(), tr.samples.back().t, s.dt, case_name(c).c_str(),
                 axis_name(s.modes.gmo_secondary_axis));
  return 0;
}

const RegisterCommand reg{20, "simulate", "Simulate one case and write its trajectory CSV (stdout when no --out).", "--case mission --out mission.csv", bind, run_simulate};

}  // namespace
}  // namespace marsadcs::app::cmd_simulate
