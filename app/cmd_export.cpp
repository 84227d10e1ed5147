// marsadcs export: a trajectory CSV as CCSDS messages, the attitude as an AEM and the orbits as
// an OEM (io/ccsds.hpp).
#include <cstdio>

#include "app/command.hpp"
#include "io/ccsds.hpp"
#include "process/files.hpp"
#include "io/trajectory_csv.hpp"

namespace marsadcs::app::cmd_export {
namespace {

struct ExportOptions {
  std::string trajectory, scenario, aem, oem, epoch;
};

void bind(CLI::App* sub, ExportOptions& o) {
  sub->add_option("--trajectory", o.trajectory, "Trajectory CSV (from simulate or a run folder)")->required();
  add_scenario_option(sub, o.scenario,
                      "Scenario TOML the trajectory came from: its orbits give the OEM velocities and its "
                      "[simulation] epoch the time of t = 0 (default: the paper's)");
  sub->add_option("--aem", o.aem, "Attitude Ephemeris Message (CCSDS AEM 2.0, KVN) to write");
  sub->add_option("--oem", o.oem, "Orbit Ephemeris Message (CCSDS OEM 2.0, KVN) to write");
  sub->add_option("--epoch", o.epoch,
                  std::string("UTC time of t = 0, ISO 8601 (default: the scenario's epoch, else ") + kDefaultEpoch + ")");
}

int run_export(const ExportOptions& opt) {
  if (opt.aem.empty() && opt.oem.empty())
    throw InputError("nothing to write: give --aem FILE.aem, --oem FILE.oem or both");
  const Scenario s = scenario_or_paper(opt.scenario);
  const std::string epoch = opt.epoch.empty() ? scenario_epoch(s) : opt.epoch;
  try {
    parse_ccsds_time(epoch);
  } catch (const InputError& e) {
    throw InputError("--epoch: " + std::string(e.what()));
  }
  const std::vector<Sample> samples = read_trajectory_csv(opt.trajectory);
  std::vector<std::pair<std::string, FileWriter>> files;
  const std::vector<std::string> inputs{opt.trajectory, opt.scenario};
  if (!opt.aem.empty()) {
    check_output_file(opt.aem, inputs, "--aem");
    files.emplace_back(opt.aem, [&](std::ostream& o) { write_aem(o, samples, epoch); });
  }
  if (!opt.oem.empty()) {
    // The velocities come from the scenario's orbits: they must be the trajectory's.
    check_trajectory_orbits(s, samples, opt.trajectory, opt.scenario.empty() ? "the paper's scenario" : opt.scenario);
    check_output_file(opt.oem, {opt.trajectory, opt.scenario, opt.aem}, "--oem");
    files.emplace_back(opt.oem, [&](std::ostream& o) { write_oem(o, s, samples, epoch); });
  }
  install_stop_handlers();
  write_all_atomically(files);  // both or neither
  for (const auto& [path, w] : files) std::fprintf(stderr, "%s: %zu samples from t = %s\n", path.c_str(), samples.size(), epoch.c_str());
  return 0;
}

const RegisterCommand reg{85, "export", "Write a trajectory CSV as CCSDS messages: the attitude as an AEM, the orbits as an OEM.", "--trajectory mission.csv --aem mission.aem --oem mission.oem", bind, run_export};

}  // namespace
}  // namespace marsadcs::app::cmd_export
