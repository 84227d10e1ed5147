// marsadcs report: re-assemble DIR/index.html from the files of a run folder.
#include <cstdio>

#include "app/command.hpp"
#include "app/own_stdout.hpp"
#include "io/run_folder.hpp"
#include "report/html.hpp"

namespace marsadcs::app::cmd_report {
namespace {

struct ReportOptions {
  std::string run;
  bool strict = false;
};

int run_report(const ReportOptions& o) {
  // Another command's folder is named as such, not as a run with a missing trajectory.
  if (const auto kind = output_kind_of(o.run); kind && *kind != OutputKind::run)
    throw InputError("--run " + o.run + ": is a `marsadcs " + output_kind_name(*kind) +
                     "` folder, not a run folder; `marsadcs report` rebuilds the report of a folder written by "
                     "`marsadcs run`");
  const RunAnalysis a = write_report(o.run);
  const std::string index = o.run + "/" + RunLayout::index();
  std::fprintf(own_stdout(), "report: %s  (%s)\n", index.c_str(), tally_text(print_failed_checks(a.checks, o.strict)).c_str());
  std::fprintf(own_stdout(), "%s\n", verdicts_text(a.verdicts).c_str());
  if (const std::string b = mission_close_text(a.mission_close); !b.empty()) std::fprintf(own_stdout(), "%s\n", b.c_str());
  strict_verdict(a.checks, a.verdicts, o.strict, index, a.mission_close);
  return 0;
}

void bind(CLI::App* sub, ReportOptions& o) {
  sub->add_option("--run", o.run, "Run folder written by `marsadcs run`")->required();
  add_strict_flag(sub, o.strict);
}

const RegisterCommand reg{50, "report", "Re-assemble DIR/index.html from the CSVs, plots, frames and videos of a run folder.", "--run out", bind, run_report};

}  // namespace
}  // namespace marsadcs::app::cmd_report
