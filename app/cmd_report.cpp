// marsadcs report: re-assemble DIR/index.html from the files of a run folder.
#include <cstdio>

#include "app/command.hpp"
#include "report/html.hpp"

namespace marsadcs::app {
namespace {

struct ReportOptions {
  std::string run;
} opt;

int run_report() {
  const RunAnalysis a = write_report(opt.run);
  const auto [pass, fail] = print_failed_checks(a.checks);
  std::printf("report: %s/%s  (%d checks pass, %d fail)\n", opt.run.c_str(), RunLayout::index().c_str(), pass, fail);
  return 0;
}

const RegisterCommand reg{{50,
                           [](CLI::App& root) {
                             auto* sub = root.add_subcommand(
                                 "report",
                                 "Re-assemble DIR/index.html from the CSVs, plots, frames and videos of a "
                                 "run folder. Example: marsadcs report --run out");
                             sub->add_option("--run", opt.run, "Run folder written by `marsadcs run`")->required();
                             return sub;
                           },
                           run_report}};

}  // namespace
}  // namespace marsadcs::app
