#pragma once
/// Subcommand registry: each app/cmd_*.cpp registers one subcommand with a static Command
/// object, so the front end (main.cpp) never changes when a stage is added.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "engine/simulate.hpp"

#include "report/checks.hpp"

namespace marsadcs::app {

struct Command {
  int order;  // position in --help
  // Adds the subcommand and its options to the root app; returns the subcommand.
  std::function<CLI::App*(CLI::App& root)> setup;
  // Runs it after parsing; returns the exit code (0 ok, 1 runtime failure, 2 bad input).
  std::function<int()> run;
};

std::vector<Command>& commands();

struct RegisterCommand {
  RegisterCommand(Command c) { commands().push_back(std::move(c)); }
};

/// --strict of run and report: failed verification checks make the command exit 1 (for CI).
void add_strict_flag(CLI::App* sub, bool& strict);

/// Refuses an empty value ("--dt ''") for every option of sub that takes one, with a message
/// naming the option; main applies it to every subcommand.
void refuse_empty_values(CLI::App* sub);
/// --case NAME, one of the cases of the mode table (sun, nadir, gmo, ...), mission or free.
CLI::Option* add_case_option(CLI::App* sub, std::string& target);

/// "WxH" -> (w, h) with 16 <= w, h <= 8192; throws InputError otherwise.
std::pair<int, int> parse_size(const std::string& text);

/// The scenario at path, or the built-in (paper) scenario when path is empty.
Scenario scenario_or_paper(const std::string& path);

struct LoadedTrajectory {
  std::vector<Sample> samples;
  std::vector<SwitchEvent> events;
  std::string events_path;  // empty when no events file was read
};

/// --trajectory FILE (required) and --events FILE, shared by plot and render.
struct TrajectoryInput {
  std::string trajectory, events;
  void add_options(CLI::App* sub);
  /// Reads the CSV and the events file (given, or TRAJECTORY_events.csv when it exists).
  LoadedTrajectory load() const;
};

/// Refuses (InputError) a trajectory whose r_LMO_N / r_GMO_N columns do not follow the orbits
/// of scenario s (render draws the orbits from s and the craft from the CSV): compared at five
/// sample times, with a tolerance of 1e-6 of each orbit radius. scenario_name says which
/// scenario was used ("FILE" or the paper's) in the message.
void check_trajectory_orbits(const Scenario& s, const std::vector<Sample>& samples,
                             const std::string& csv, const std::string& scenario_name);

/// Prints each failed check to stderr, one line each (none with strict: strict_verdict says it
/// in one line); returns how many pass, fail and do not apply.
CheckTally print_failed_checks(const std::vector<Check>& checks, bool strict);

/// --strict of run and report: when a check failed, throws the one-line error (exit 1) naming
/// every failed check and the report that shows them. Call it after the report is written.
void strict_verdict(const std::vector<Check>& checks, bool strict, const std::string& report);

}  // namespace marsadcs::app
