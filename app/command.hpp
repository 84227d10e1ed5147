#pragma once
/// Subcommand registry: each app/cmd_*.cpp registers one subcommand with a static
/// RegisterCommand, so the front end (main.cpp) never changes when a stage is added. A command's
/// options live in a plain struct that its setup function creates and binds to the parser; the
/// run function it returns owns them (no file-static option state).
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "engine/simulate.hpp"
#include "render/frame_size.hpp"

#include "analysis/checks.hpp"
#include "analysis/budget_metrics.hpp"
#include "analysis/verdicts.hpp"

namespace marsadcs::app {

/// Runs a parsed subcommand; returns the exit code (0 ok, 1 runtime failure, 2 bad input).
using CommandRun = std::function<int()>;

struct Command {
  int order;                // position in --help
  std::string name, help;   // subcommand name; one-line help with an example
  bool hidden = false;      // internal subcommand, not listed in --help
  /// Binds the command's options to sub; returns the function that runs it with those options.
  std::function<CommandRun(CLI::App* sub)> setup;
};

/// setup for an options struct O: make_shared<O>(), bind(sub, O&), then run(const O&).
template <class O>
std::function<CommandRun(CLI::App*)> with_options(void (*bind)(CLI::App*, O&), int (*run)(const O&)) {
  return [bind, run](CLI::App* sub) -> CommandRun {
    auto o = std::make_shared<O>();
    bind(sub, *o);
    return [o, run] { return run(*o); };
  };
}

std::vector<Command>& commands();

/// "SUMMARY Example: marsadcs NAME EXAMPLE" (no EXAMPLE part when it is empty).
std::string example_help(const std::string& name, const std::string& summary, const std::string& example);

struct RegisterCommand {
  RegisterCommand(Command c) { commands().push_back(std::move(c)); }
  /// A listed command whose options struct O is bound by bind and run by run (with_options);
  /// its help reads "SUMMARY Example: marsadcs NAME EXAMPLE".
  template <class O>
  RegisterCommand(int order, const std::string& name, const std::string& summary, const std::string& example,
                  void (*bind)(CLI::App*, O&), int (*run)(const O&))
      : RegisterCommand(Command{order, name, example_help(name, summary, example), false, with_options(bind, run)}) {}
};

/// The check of a whole-number option: plain digits (a leading '-' for lo < 0) in lo..hi, else
/// "must be a whole number from LO to HI, got 'TEXT'" (CLI::Range says "Value abc not in range"
/// for a word, and takes "1e3" or "5.0").
CLI::Validator whole_range(long long lo, long long hi);

/// --strict of run and report: failed verification checks make the command exit 1 (for CI).
void add_strict_flag(CLI::App* sub, bool& strict);

/// An option whose default value --help shows.
template <class T>
CLI::Option* add_defaulted(CLI::App* sub, const std::string& name, T& value, const std::string& help) {
  return sub->add_option(name, value, help)->capture_default_str();
}

/// --scenario FILE, read with scenario_or_paper (empty: the paper's scenario).
CLI::Option* add_scenario_option(CLI::App* sub, std::string& path,
                                 const std::string& help = "Scenario TOML file (default: the paper's scenario)");
/// --size WxH with its default shown; read with parse_size.
CLI::Option* add_size_option(CLI::App* sub, std::string& size, const std::string& help = "Frame size WxH [px]");
/// --out DIR (required) for a command that writes one output folder of the given kind ("plot",
/// "render"): new, empty or an earlier folder of that kind, which is replaced.
CLI::Option* add_output_folder_option(CLI::App* sub, std::string& out, const std::string& what,
                                      const std::string& kind);

/// "WxH" of a default RenderOptions (render/frames/frames.hpp): the frame size of render, bench-render and run.
std::string default_frame_size();
/// "WxH" of a default PlotOptions (render/plots/plots.hpp): the size of one plot.
std::string default_plot_size();

/// Refuses an empty value ("--dt ''") for every option of sub that takes one, with a message
/// naming the option; main applies it to every subcommand.
void refuse_empty_values(CLI::App* sub);
/// --case NAME, one of the cases of the mode table (sun, nadir, gmo, ...), mission or free.
CLI::Option* add_case_option(CLI::App* sub, std::string& target);

/// "WxH" -> FrameSize with 16 <= width, height <= 8192 (the one parser of a size); throws InputError otherwise.
FrameSize parse_size(const std::string& text);

/// The scenario at path, or the built-in (paper) scenario when path is empty.
Scenario scenario_or_paper(const std::string& path);

struct LoadedTrajectory {
  std::vector<Sample> samples;
  std::vector<SwitchEvent> events;
  std::string events_path;  // empty when no events file was read
  std::vector<EstimateSample> estimates;  // a trajectory CSV with the estimator's columns: one per sample
  std::vector<WheelSample> wheels;        // a trajectory CSV with the wheel columns: one per sample
  std::vector<EnvironmentSample> environment;  // a trajectory CSV with the environment's columns: one per sample
};

/// The input of plot and render: --trajectory FILE (and --events FILE), or --aem FILE (and
/// --oem FILE), exactly one of --trajectory and --aem.
struct TrajectoryInput {
  std::string trajectory, events, aem, oem;
  void add_options(CLI::App* sub);
  /// The file named by --trajectory or --aem (titles come from its name).
  const std::string& primary() const { return aem.empty() ? trajectory : aem; }
  /// Every input file given (for the output-path checks), events_path included.
  std::vector<std::string> paths(const LoadedTrajectory& tr) const;
  /// Reads the CSV and the events file (given, or TRAJECTORY_events.csv when it exists), or the
  /// AEM (and OEM) as samples (io/ccsds.hpp ccsds_samples) at every `every` seconds from the
  /// first attitude (every = 0: at the AEM's data lines), placed with scenario s when no OEM
  /// gives the positions.
  LoadedTrajectory load(const Scenario& s, double every = 0.0) const;
};

/// Refuses (InputError) a trajectory whose r_LMO_N / r_GMO_N columns do not follow the orbits
/// of scenario s (render draws the orbits from s and the craft from the CSV): compared at five
/// sample times, with a tolerance of 1e-6 of each orbit radius. scenario_name says which
/// scenario was used ("FILE" or the paper's) in the message.
void check_trajectory_orbits(const Scenario& s, const std::vector<Sample>& samples,
                             const std::string& csv, const std::string& scenario_name);

/// One progress line on stderr, with the elapsed time: rewritten in place on a terminal, one
/// line per change otherwise. done() ends the line (once; again is a no-op).
class Progress {
 public:
  Progress();
  void line(const std::string& text);
  void done();

 private:
  double t0_;
  bool tty_;
  bool open_ = false;  // a line is shown on the terminal and not yet ended
};

/// Runs body with the stop handlers installed and a Progress line (ended on every exit): Ctrl-C
/// or SIGTERM ends it with "marsadcs NAME: <signal>; OUT left as it was" and exit 128 + signal.
int run_with_progress(const std::string& name, const std::string& out, const std::function<int(Progress&)>& body);

/// Prints each failed check to stderr, one line each (none with strict: strict_verdict says it
/// in one line); returns how many pass, fail and do not apply.
CheckTally print_failed_checks(const std::vector<Check>& checks, bool strict);

/// --strict of run and report: when a requirement is not met or a check failed, throws the
/// one-line error (exit 1) naming each and the report that shows them. Call it after the report
/// is written.
/// With budgets (mission_close), a budget requirement not met counts too.
void strict_verdict(const std::vector<Check>& checks, const RunVerdicts& verdicts, bool strict, const std::string& report,
                    const std::vector<MissionRow>& mission_close = {});

}  // namespace marsadcs::app
