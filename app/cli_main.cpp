// marsadcs front end: parse arguments, run one subcommand, map errors to exit codes (main() of
// the marsadcs binary and of the tests' marsadcs_faultable is only a call of run_cli).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>

#include "io/build_info.hpp"
#include "app/cli_main.hpp"
#include "app/command.hpp"
#include "app/own_stdout.hpp"
#include "process/process_guard.hpp"
#include "engine/types.hpp"
#include "process/files.hpp"
#include "process/launcher.hpp"

namespace {

// --help without CLI11's flag values: "--frames,--no-frames" rather than
// "--frames,--no-frames{false}" (the negation is plain from the name).
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_name(const CLI::Option* opt, bool is_positional) const override {
    std::string name = CLI::Formatter::make_option_name(opt, is_positional);
    for (const char* value : {"{false}", "{true}"})
      for (std::size_t p; (p = name.find(value)) != std::string::npos;) name.erase(p, std::string(value).size());
    return name;
  }
};

}  // namespace

namespace marsadcs::app {

namespace {

int run_command(int argc, char** argv) {
  // Before any user code can run: a plug-in's stdout goes to stderr, marsadcs' own to stdout.
  separate_stdout();
  CLI::App root{
      "marsadcs: attitude dynamics and control of a nanosatellite in low Mars orbit "
      "(simulate, render, plot, report), headless"};
  root.formatter(std::make_shared<HelpFormatter>());
  root.require_subcommand(1);
  root.failure_message([](const CLI::App*, const CLI::Error& e) {
    // CLI11 says "--a excludes --b"; say what to do about it too.
    const char* advice = dynamic_cast<const CLI::ExcludesError*>(&e) ? ": give only one of them" : "";
    return "marsadcs: error: " + std::string(e.what()) + advice + " (see --help)\n";
  });
  root.set_version_flag("--version", std::string("marsadcs ") + program_version() + " (" +
                                         git_commit() + ")");
  auto& cmds = commands();
  std::sort(cmds.begin(), cmds.end(), [](auto& a, auto& b) { return a.order < b.order; });
  std::vector<CLI::App*> subs;
  std::vector<CommandRun> runs;
  std::string names;  // the public subcommands, for messages
  for (auto& c : cmds) {
    subs.push_back(root.add_subcommand(c.name, c.help));
    if (c.hidden) subs.back()->group("");
    runs.push_back(c.setup(subs.back()));
    refuse_empty_values(subs.back());
    if (!subs.back()->get_group().empty()) names += (names.empty() ? "" : ", ") + subs.back()->get_name();
  }
  // The first word names the subcommand: say so when it is none, before CLI11's "A subcommand
  // is required" or "arguments were not expected".
  const std::string first = argc > 1 ? argv[1] : "";
  const bool known = std::any_of(subs.begin(), subs.end(), [&](CLI::App* s) { return s->get_name() == first; });
  // Under mpirun / srun every rank parses the same command line: only rank 0 speaks of it.
  const bool quiet_rank = launcher_rank() > 0;
  if (argc < 2 || (!known && (first.empty() || first[0] != '-'))) {
    if (quiet_rank) return 2;
    std::fprintf(stderr, "marsadcs: error: %s; one of: %s (see marsadcs --help)\n",
                 argc < 2 ? "a subcommand is required" : ("unknown subcommand '" + first + "'").c_str(),
                 names.c_str());
    return 2;
  }
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (quiet_rank) return e.get_exit_code() == 0 ? 0 : 2;
    const int rc = root.exit(e);
    return rc == 0 ? 0 : 2;
  }
  for (size_t i = 0; i < cmds.size(); ++i) {
    if (!subs[i]->parsed()) continue;
    try {
      return runs[i]();
    } catch (const Interrupted& e) {
      // Temporary outputs are gone by now (their guards ran while the exception unwound).
      std::fprintf(stderr, "marsadcs %s: %s; nothing written\n", subs[i]->get_name().c_str(), e.what());
      return 128 + e.signal;
    } catch (const InputError& e) {
      std::fprintf(stderr, "marsadcs %s: error: %s\n", subs[i]->get_name().c_str(), e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "marsadcs %s: error: %s\n", subs[i]->get_name().c_str(), e.what());
      return 1;
    }
  }
  return 2;
}

}  // namespace

int run_cli(int argc, char** argv) {
  // The work runs in a child process that the parent supervises (process/process_guard.hpp): only
  // the completion handshake below tells the parent the command finished, so a plug-in that ends
  // the process (_exit, abort, ...) is an error naming it, never a silent exit 0. Under an MPI
  // launcher each rank stays the launcher's own process (it tracks and signals the ranks).
  if (launcher_world_size() <= 0) supervise_process();
  const int rc = run_command(argc, argv);
  finish_process(rc);
  return rc;
}

}  // namespace marsadcs::app
