// marsadcs compare: what changed between two run folders or two campaign folders
// (pipeline/compare.hpp); exit 0 nothing over tolerance, 1 something is, 2 bad input.
#include <cstdio>

#include "app/command.hpp"
#include "app/own_stdout.hpp"
#include "process/files.hpp"
#include "pipeline/compare.hpp"

namespace marsadcs::app::cmd_compare {
namespace {

struct CompareOptions {
  ComparePlan plan;
  bool verbose = false;
};

void bind(CLI::App* sub, CompareOptions& o) {
  sub->add_option("BASE", o.plan.base, "Reference run folder (from `marsadcs run`) or campaign folder (from `marsadcs mc`)")
      ->required();
  sub->add_option("NEW", o.plan.now, "Folder of the same kind to compare with it")->required();
  add_defaulted(sub, "--out", o.plan.out, "Folder for index.html and the changed images: new, empty or an earlier compare folder (replaced)");
  sub->add_option("--tolerances", o.plan.tolerances,
                  "TOML file: [metrics] KIND or NAME = { abs = .., rel = .. }, [images] as imgdiff's options");
  sub->add_flag("--frames", o.plan.frames, "Also compare the animation frames (CASE/frames/*.png)");
  sub->add_option("--jobs", o.plan.jobs, "Threads comparing images")->capture_default_str()->check(whole_range(1, 64));
  sub->add_flag("--verbose", o.verbose, "One line per difference on stdout");
}

int run_compare_command(const CompareOptions& o) {
  const CompareModel m = run_compare(o.plan);
  if (o.verbose)
    for (const std::string& line : difference_lines(m)) std::fprintf(own_stdout(), "%s\n", line.c_str());
  std::fprintf(own_stdout(), "%s -> %s/index.html\n", compare_summary(m).c_str(), o.plan.out.c_str());
  std::fflush(own_stdout());
  return m.differs() ? 1 : 0;
}

const RegisterCommand reg{82, "compare", "What changed between two run folders or two campaign folders: metrics with tolerances, scenario keys, images; writes DIR/index.html; exit 0 same, 1 different, 2 bad input.", "out_old out --out compare", bind, run_compare_command};

}  // namespace
}  // namespace marsadcs::app::cmd_compare
