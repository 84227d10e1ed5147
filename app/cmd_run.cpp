// marsadcs run: the main job. Options become a RunPlan; the pipeline (pipeline/run.hpp) does
// the work; this file prints its progress and its result.
#include <sys/resource.h>
#include <cstdio>
#include <thread>

#include "app/command.hpp"
#include "app/own_stdout.hpp"
#include "process/files.hpp"
#include "mc/campaign.hpp"
#include "pipeline/run.hpp"

namespace marsadcs::app::cmd_run {
namespace {

struct RunOptions {
  std::string scenario, out = "out", size = default_frame_size();
  int jobs = 0;
  bool frames = true, video = true, strict = false;
};

void bind(CLI::App* sub, RunOptions& o) {
  add_scenario_option(sub, o.scenario);
  add_defaulted(sub, "--out", o.out, "Run folder to write (replaced only when the run succeeds)");
  add_size_option(sub, o.size, "Video and key-frame size WIDTHxHEIGHT [px]");
  sub->add_option("--jobs", o.jobs, "Parallel plot/render processes (default: min(2, cores))")->check(whole_range(1, 64));
  sub->add_flag("--frames,!--no-frames", o.frames, "Also keep the animation frames as PNG files (default: on)");
  sub->add_flag("--video,!--no-video", o.video,
                "Encode one MP4 per pointing case (default: on; needs ffmpeg, else the run stops before "
                "any work: --no-video for a report without videos)");
  add_strict_flag(sub, o.strict);
}

// The options as a plan: everything decided here, nothing re-derived later.
RunPlan plan_from(const RunOptions& o) {
  RunPlan plan;
  plan.scenario = scenario_or_paper(o.scenario);  // checked by the reader
  plan.scenario_source = o.scenario;
  if (!o.scenario.empty()) {
    plan.scenario_source_text = read_file(o.scenario, "scenario");
    // A campaign file's whole-run maxima are not judged here, but one the set-up cannot produce is refused as in mc.
    check_whole_run_requirements(plan.scenario_source_text, o.scenario, plan.scenario);
  }
  plan.frame = parse_size(o.size);
  plan.frames = o.frames;
  plan.videos = o.video;
  plan.out = o.out;
  plan.jobs = o.jobs > 0 ? o.jobs : std::max(1, std::min(2, int(std::thread::hardware_concurrency())));
  // Every option that shapes the folder, each word quoted for bash (shell_word).
  plan.command = "marsadcs run";
  if (!o.scenario.empty()) plan.command += " --scenario " + shell_word(o.scenario);
  plan.command += " --out " + shell_word(o.out);
  if (o.size != default_frame_size()) plan.command += " --size " + shell_word(o.size);
  if (o.strict) plan.command += " --strict";
  if (!o.frames) plan.command += " --no-frames";
  if (!o.video) plan.command += " --no-video";
  return plan;
}

void print_result(const RunResult& r, int jobs, bool strict) {
  rusage self{};
  ::getrusage(RUSAGE_SELF, &self);
  std::fprintf(own_stdout(), "report: %s/index.html  (%s, %zu switches)\n", r.out.c_str(),
              tally_text(print_failed_checks(r.checks, strict)).c_str(), r.switches);
  std::fprintf(own_stdout(), "%s\n", verdicts_text(r.verdicts).c_str());
  if (const std::string b = mission_close_text(r.mission_close); !b.empty()) std::fprintf(own_stdout(), "%s\n", b.c_str());
  for (const std::string& line : r.estimation) std::fprintf(own_stdout(), "estimation %s\n", line.c_str());
  std::fprintf(own_stdout(), "%-34s %9s\n", "stage", "wall [s]");
  for (const auto& st : r.stages) std::fprintf(own_stdout(), "%-34s %9.2f\n", st.name.c_str(), st.seconds);
  std::fprintf(own_stdout(), "%-34s %9.2f  (%d parallel jobs)\n", "plots + renders, wall", r.parallel_wall, jobs);
  std::fprintf(own_stdout(), "%-34s %9.2f\n", "total", r.total_seconds);
  std::fprintf(own_stdout(), "peak memory: run %.0f MB, largest task %.0f MB\n", self.ru_maxrss / 1024.0, r.max_task_rss_kb / 1024.0);
  std::fflush(own_stdout());
}

int run_run(const RunOptions& o) {
  const RunPlan plan = plan_from(o);
  return run_with_progress("run", plan.out, [&](Progress& progress) {
    const RunResult r = run_pipeline(plan, [&](const std::string& text) { progress.line(text); });
    progress.done();
    print_result(r, plan.jobs, o.strict);
    strict_verdict(r.checks, r.verdicts, o.strict, r.out + "/index.html", r.mission_close);
    return 0;
  });
}

const RegisterCommand reg{10, "run", "The main job: simulate sun, nadir, gmo, mission and torque-free cases, write CSVs, plots, key frames, videos and DIR/index.html.", "--out out", bind, run_run};

}  // namespace
}  // namespace marsadcs::app::cmd_run
