// marsadcs report: re-assemble DIR/index.html from the files of a run folder.
#include <cstdio>

#include "app/command.hpp"
#include "report/html.hpp"

namespace marsadcs::app {
namespace {

struct ReportOptions {
  std::string run;
  bool strict = false;
} opt;

int run_report() {
  const RunAnalysis a = write_report(opt.run);
  const std::string index = opt.run + "/" + RunLayout::index();
  std::printf("report: %s  (%s)\n", index.c_str(), tally_text(print_failed_checks(a.checks, opt.strict)).c_str());
  strict_verdict(a.checks, opt.strict, index);
  return 0;
}

const RegisterCommand reg{{50,
                           [](CLI::App& root) {
                             auto* sub = root.add_subcommand(
                                 "report",
                                 "Re-assemble DIR/index.html from the CSVs, plots, frames and videos of a "
                                 "run folder. Example: marsadcs report --run out");
                             sub->add_option("--run", opt.run, "Run folder written by `marsadcs run`")->required();
                             add_strict_flag(sub, opt.strict);
                             return sub;
                           },
                           run_report}};

}  // namespace
}  // namespace marsadcs::app
