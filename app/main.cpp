// marsadcs front end: parse arguments, run one subcommand, map errors to exit codes.
#include <algorithm>
#include <cstdio>
#include <exception>

#include "app/command.hpp"
#include "engine/types.hpp"
#include "io/files.hpp"

int main(int argc, char** argv) {
  using namespace marsadcs;
  CLI::App root{
      "marsadcs: attitude dynamics and control of a nanosatellite in low Mars orbit "
      "(simulate, render, plot, report), headless"};
  root.require_subcommand(1);
  root.failure_message([](const CLI::App*, const CLI::Error& e) { return "marsadcs: error: " + std::string(e.what()) + " (see --help)\n"; });
  root.set_version_flag("--version", std::string("marsadcs ") + MARSADCS_VERSION + " (" +
                                         MARSADCS_GIT_COMMIT + ")");
  auto& cmds = app::commands();
  std::sort(cmds.begin(), cmds.end(), [](auto& a, auto& b) { return a.order < b.order; });
  std::vector<CLI::App*> subs;
  for (auto& c : cmds) subs.push_back(c.setup(root));
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = root.exit(e);
    return rc == 0 ? 0 : 2;
  }
  for (size_t i = 0; i < cmds.size(); ++i) {
    if (!subs[i]->parsed()) continue;
    try {
      return cmds[i].run();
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
