// Pieces several subcommands share: the command registry, common options, --size parsing,
// scenario and trajectory inputs, the summary of failed checks.
#include "app/command.hpp"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <tuple>

#include "engine/orbit.hpp"
#include "engine/types.hpp"
#include "io/ccsds.hpp"
#include "process/files.hpp"
#include "io/scenario_toml.hpp"
#include "io/trajectory_csv.hpp"
#include "render/frames/frames.hpp"
#include "render/plots/plots.hpp"
#include "analysis/checks.hpp"

namespace marsadcs::app {

std::vector<Command>& commands() {
  static std::vector<Command> all;
  return all;
}

std::string example_help(const std::string& name, const std::string& summary, const std::string& example) {
  return summary + " Example: marsadcs " + name + (example.empty() ? "" : " " + example);
}

void add_strict_flag(CLI::App* sub, bool& strict) {
  sub->add_flag("--strict", strict,
                "Exit 1 when a requirement is not met or a verification check fails (the report is still written); for CI");
}

CLI::Option* add_scenario_option(CLI::App* sub, std::string& path, const std::string& help) {
  return sub->add_option("--scenario", path, help);
}

CLI::Option* add_size_option(CLI::App* sub, std::string& size, const std::string& help) {
  return add_defaulted(sub, "--size", size, help);
}

CLI::Option* add_output_folder_option(CLI::App* sub, std::string& out, const std::string& what,
                                      const std::string& kind) {
  return sub->add_option("--out", out, "Folder for " + what + ": new, empty or an earlier " + kind + " folder (replaced)")
      ->required();
}

std::string default_frame_size() { return size_text(FrameSize{}); }

std::string default_plot_size() { return size_text(PlotOptions{}.size); }

CLI::Validator whole_range(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        long long v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || ptr != end || ec != std::errc{} || v < lo || v > hi)
          return "must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got '" +
                 excerpt(text) + "'";
        return "";
      },
      std::to_string(lo) + ".." + std::to_string(hi));
}

void refuse_empty_values(CLI::App* sub) {
  static const CLI::Validator non_empty(
      [](std::string& value) {
        return value.empty() ? std::string("empty value; give a value or leave the option out") : std::string();
      },
      "", "non_empty");
  for (CLI::Option* o : sub->get_options())
    if (o->get_expected_min() > 0) o->transform(non_empty);  // first, before the option's own checks
}

CLI::Option* add_case_option(CLI::App* sub, std::string& target) {
  std::vector<std::string> names;
  std::string help;
  for (Case c : all_cases()) {
    names.push_back(case_name(c));
    help += (help.empty() ? "" : " | ") + names.back();
  }
  return sub->add_option("--case", target, help + " (free: torque-free; mission: switching by Table 2)")
      ->capture_default_str()
      ->check(CLI::IsMember(names));
}

FrameSize parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X'))
    throw InputError("--size '" + text + "': expected WIDTHxHEIGHT, e.g. " + default_frame_size());
  return FrameSize{w, h}.checked("--size '" + text + "'");
}

Scenario scenario_or_paper(const std::string& path) {
  return path.empty() ? paper_scenario() : load_scenario(path);
}

void TrajectoryInput::add_options(CLI::App* sub) {
  auto* csv = sub->add_option("--trajectory", trajectory, "Trajectory CSV (from simulate)");
  auto* ev = sub->add_option("--events", events,
                             "Switch events CSV (default: TRAJECTORY with _events.csv, when that file exists)");
  auto* a = sub->add_option("--aem", aem, "CCSDS AEM (attitude ephemeris, KVN 1.0/2.0) instead of --trajectory");
  sub->add_option("--oem", oem, "CCSDS OEM (orbit ephemeris) with the craft positions for --aem")->needs(a);
  a->excludes(csv)->excludes(ev);
  sub->callback([this] {
    if (trajectory.empty() && aem.empty())
      throw CLI::RequiredError("--trajectory FILE.csv or --aem FILE.aem: one of them");
  });
}

std::vector<std::string> TrajectoryInput::paths(const LoadedTrajectory& tr) const {
  return {trajectory, tr.events_path, aem, oem};
}

LoadedTrajectory TrajectoryInput::load(const Scenario& s, double every) const {
  LoadedTrajectory out;
  if (!aem.empty()) {
    const Aem a = read_aem(aem);
    std::optional<Oem> o;
    if (!oem.empty()) o = read_oem(oem);
    std::vector<double> times = aem_record_times(a);
    if (every != 0.0) {
      // Frame times t0 + k every over the attitude's span; frame_sample_indices checks every
      // and the frame count on the two ends before anything is allocated.
      std::vector<Sample> ends(2);
      ends[0].t = times.front();
      ends[1].t = times.back();
      const std::size_t n = frame_sample_indices(ends, every).size();
      times.resize(n);
      for (std::size_t k = 0; k < n; ++k) times[k] = ends[0].t + double(k) * every;
    }
    try {
      out.samples = ccsds_samples(a, o ? &*o : nullptr, s, times);
    } catch (const InputError& e) {
      throw InputError(oem + ":" + e.what());  // "OEM:LINE: ..."
    }
    return out;
  }
  Trajectory tr = read_trajectory(trajectory);
  out.samples = std::move(tr.samples);
  out.estimates = std::move(tr.estimates);
  out.wheels = std::move(tr.wheels);
  out.environment = std::move(tr.environment);
  out.events_path = events;
  if (out.events_path.empty() && std::filesystem::exists(events_path_for(trajectory)))
    out.events_path = events_path_for(trajectory);
  if (!out.events_path.empty()) out.events = read_events_csv(out.events_path, &out.samples);
  return out;
}

void check_trajectory_orbits(const Scenario& s, const std::vector<Sample>& samples,
                             const std::string& csv, const std::string& scenario_name) {
  if (samples.empty()) return;
  // The orbits as the run flew them (with [environment] j2 their node regresses: 18.6 km off the
  // two-body LMO after 1800 s in the Mars-environment example).
  const Orbit lmo = scenario_orbit(s, s.lmo), gmo = scenario_orbit(s, s.gmo);
  // The CSV holds the simulator's positions in shortest round-trip form (exact doubles); the
  // same orbit recomputed differs by libm rounding, ~1e-15 of the radius even at t = 1e9 s
  // (phase error ~1e-16 x theta_dot t). 1e-6 of the radius (4 mm on the paper's LMO) also
  // accepts a CSV rounded to 7 significant digits, and is far below any real scenario change.
  const std::size_t n = samples.size();
  for (std::size_t i : {std::size_t{0}, n / 4, n / 2, 3 * n / 4, n - 1}) {
    const Sample& smp = samples[i];
    for (const auto& [name, orbit, r] : {std::tuple{"r_LMO_N", &lmo, smp.r_LMO_N}, std::tuple{"r_GMO_N", &gmo, smp.r_GMO_N}}) {
      const double off = (orbit->r_N(smp.t) - r).norm();
      if (off <= 1e-6 * orbit->radius()) continue;
      char msg[160];
      std::snprintf(msg, sizeof msg, ": %s at t = %s s is %.6g km from the orbit of %s", name,
                    format_double(smp.t).c_str(), off, scenario_name.c_str());
      throw InputError(csv + msg + "; pass the scenario the trajectory was simulated with (--scenario FILE)");
    }
  }
}

CheckTally print_failed_checks(const std::vector<Check>& checks, bool strict) {
  if (!strict)
    for (const Check& c : checks)
      if (c.status == CheckStatus::fail)
        std::fprintf(stderr, "check FAILED: %s: %s (%s)\n", c.name.c_str(), c.measured.c_str(), c.requirement.c_str());
  return tally(checks);
}

void strict_verdict(const std::vector<Check>& checks, const RunVerdicts& verdicts, bool strict, const std::string& report,
                    const std::vector<MissionRow>& mission_close) {
  const CheckTally t = tally(checks);
  if (strict && any_row_missed(mission_close))
    throw std::runtime_error("--strict: " + mission_close_text(mission_close) +
                             "; see the \"Does the mission close\" table of " + report);
  if (!strict || (t.fail == 0 && !verdicts.any_missed())) return;
  std::string failed;
  for (const Check& c : checks)
    if (c.status == CheckStatus::fail) failed += (failed.empty() ? "" : "; ") + c.name + ": " + c.measured;
  if (verdicts.any_missed())
    throw std::runtime_error("--strict: " + verdicts_text(verdicts) + (t.fail ? "; and checks failed: " + failed : "") +
                             "; see the requirements table of " + report);
  throw std::runtime_error("--strict: " + std::to_string(t.fail) + " of " + std::to_string(t.pass + t.fail) +
                           " applicable checks failed (" + failed + "); see the verification table of " + report);
}

namespace {
double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

Progress::Progress() : t0_(now_s()), tty_(::isatty(2)) {}

void Progress::line(const std::string& text) {
  const double s = now_s() - t0_;
  if (tty_)
    std::fprintf(stderr, "\r\033[K[%6.1f s] %s", s, text.c_str()), open_ = true;
  else
    std::fprintf(stderr, "[%6.1f s] %s\n", s, text.c_str());
  std::fflush(stderr);
}

void Progress::done() {
  if (open_) std::fprintf(stderr, "\n");
  open_ = false;
}

int run_with_progress(const std::string& name, const std::string& out, const std::function<int(Progress&)>& body) {
  install_stop_handlers();
  Progress progress;
  try {
    const int rc = body(progress);
    progress.done();
    return rc;
  } catch (const Interrupted& e) {
    progress.done();
    std::fprintf(stderr, "marsadcs %s: %s; %s left as it was\n", name.c_str(), e.what(), out.c_str());
    return 128 + e.signal;
  } catch (...) {
    progress.done();
    throw;
  }
}

}  // namespace marsadcs::app
