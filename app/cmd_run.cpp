// marsadcs run: the main job. Simulate every case, then plots and renders as parallel child
// processes (hidden subcommand run-task), then the HTML report; all in a temporary folder
// beside --out, moved into place only when everything succeeded.
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <csignal>
#include <filesystem>
#include <map>
#include <thread>

#include "app/command.hpp"
#include "io/files.hpp"
#include "io/scenario_toml.hpp"
#include "io/trajectory_csv.hpp"
#include "report/html.hpp"
#include "report/jobs.hpp"
#include "report/run_folder.hpp"
#include "report/sha256.hpp"
#include "render/frames.hpp"
#include "render/plots.hpp"
#include "render/video.hpp"

namespace fs = std::filesystem;

namespace marsadcs::app {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }


// Video settings per case, sized for the 60 s budget on 2 cores (llvmpipe, 4x MSAA at
// 1280x720: the whole run took 29 s here, 20 s at 960x540): simulated seconds per frame and
// frame rate.
struct VideoPlan {
  double every_single = 6.0;    // single-mode cases, 600 s -> 101 frames
  double every_mission = 20.0;  // mission, 6500 s -> 326 frames
  double fps_single = 15.0;     // -> a 6.7 s video
  double fps_mission = 24.0;    // -> a 13.6 s video
  double every(Case c) const { return c.mission ? every_mission : every_single; }
  double fps(Case c) const { return c.mission ? fps_mission : fps_single; }
};

struct RunOptions {
  std::string scenario, out = "out", size = "1280x720";
  int jobs = 0;
  bool frames = true, video = true, strict = false;
} opt;

struct TaskOptions {
  std::string dir, kind, kase, size = "1280x720";
  double every = 10.0, fps = 30.0;
  bool frames = true, video = true;
} task;


// One progress line on stderr: rewritten in place on a terminal, one line per change otherwise.
class Progress {
 public:
  explicit Progress(Clock::time_point t0) : t0_(t0), tty_(::isatty(2)) {}
  void line(const std::string& text) {
    if (tty_)
      std::fprintf(stderr, "\r\033[K[%6.1f s] %s", since(t0_), text.c_str());
    else
      std::fprintf(stderr, "[%6.1f s] %s\n", since(t0_), text.c_str());
    std::fflush(stderr);
  }
  void done() {
    if (tty_) std::fprintf(stderr, "\n");
  }

 private:
  Clock::time_point t0_;
  bool tty_;
};

std::string command_line() {
  std::string cmd = "marsadcs run";
  if (!opt.scenario.empty()) cmd += " --scenario " + opt.scenario;
  cmd += " --out " + opt.out;
  if (opt.size != "1280x720") cmd += " --size " + opt.size;
  if (opt.strict) cmd += " --strict";
  if (!opt.video) cmd += " --no-video";
  return cmd;
}

int run_run() {
  const auto t0 = Clock::now();
  std::vector<StageTime> stages;
  // Everything that can be wrong with the input is found before any work.
  Scenario s = scenario_or_paper(opt.scenario);
  validate(s);
  parse_size(opt.size);
  check_output_folder(opt.out, OutputKind::run, {}, "--out");
  const std::string out = fs::path(opt.out).lexically_normal().string();
  // Without ffmpeg there would be no videos: refuse now rather than after the whole run.
  if (opt.video && !ffmpeg_available())
    throw std::runtime_error("ffmpeg not found on PATH: install it (apt-get install ffmpeg), or add "
                             "--no-video for a report without videos");
  const int jobs = opt.jobs > 0 ? opt.jobs : std::max(1, std::min(2, int(std::thread::hardware_concurrency())));

  install_stop_handlers();
  OutputFolder folder(out, OutputKind::run);
  const std::string& tmp = folder.path();
  Progress progress(t0);
  const RunLayout L{tmp};
  try {
    // Stage 1: simulate every case and write its CSV (+ events, scenario as run).
    auto ts = Clock::now();
    progress.line("simulating 5 cases");
    std::map<Case, Trajectory> traj;
    for (Case c : all_cases()) {
      traj[c] = simulate(s, c);
      throw_if_stopped();
    }
    stages.push_back({"simulate (5 cases)", since(ts)});
    ts = Clock::now();
    const std::string scenario_text = scenario_to_toml(s);
    write_atomically(L.path(RunLayout::scenario()), [&](std::ostream& o) { o << scenario_text; });
    for (Case c : all_cases()) {
      fs::create_directories(L.path(RunLayout::case_dir(c)));
      write_atomically(L.path(RunLayout::csv(c)), [&](std::ostream& o) { write_trajectory_csv(o, traj[c].samples); });
      throw_if_stopped();
    }
    write_atomically(L.path(RunLayout::events()), [&](std::ostream& o) { write_events_csv(o, traj[Case::full_mission()].events); });
    stages.push_back({"write CSVs", since(ts)});

    // Stage 2: plots and renders as child processes, at most `jobs` at a time.
    const VideoPlan plan{};
    std::vector<Job> work;
    const std::string exe = self_exe();
    for (Case c : all_cases()) {
      const double duration = traj[c].samples.back().t;
      work.push_back({std::string("plots ") + case_name(c),
                      {exe, "run-task", "--dir", tmp, "--kind", "plots", "--case", case_name(c)},
                      1.0 + duration / 6500.0});
      if (!c.is_free()) {
        const double every = plan.every(c);
        work.push_back({std::string("render ") + case_name(c),
                        {exe, "run-task", "--dir", tmp, "--kind", "render", "--case", case_name(c),
                         "--size", opt.size, "--every", format_double(every), "--fps", format_double(plan.fps(c)),
                         opt.frames ? "--frames" : "--no-frames", opt.video ? "--video" : "--no-video"},
                        3.0 + duration / every});
      }
    }
    ts = Clock::now();
    long max_child_rss = 0;
    const auto results = run_jobs(work, jobs, [&](int done, int total, const std::vector<std::string>& running) {
      std::string names;
      for (const auto& n : running) names += (names.empty() ? "" : ", ") + n;
      progress.line("plots and renders: " + std::to_string(done) + "/" + std::to_string(total) +
                    " done" + (names.empty() ? "" : "; running: " + names));
    });
    for (const auto& r : results) {
      stages.push_back({r.name, r.seconds});
      max_child_rss = std::max(max_child_rss, r.max_rss_kb);
    }
    const double parallel_wall = since(ts);
    throw_if_stopped();

    // Stage 3: provenance, then the report from the files just written.
    ts = Clock::now();
    progress.line("writing the report");
    Provenance p;
    p.version = MARSADCS_VERSION;
    p.git_commit = MARSADCS_GIT_COMMIT;
    p.scenario_source = opt.scenario.empty() ? "built-in (paper)" : opt.scenario;
    p.scenario_sha256 = sha256_hex(opt.scenario.empty() ? scenario_text : read_file(opt.scenario, "scenario"));
    p.date_utc = utc_now_iso();
    p.command = command_line();
    p.cpu_cores = int(std::thread::hardware_concurrency());
    p.stages = stages;
    p.run_seconds = since(t0);
    write_provenance(L.path(RunLayout::provenance()), p);
    const RunAnalysis a = write_report(tmp);
    stages.push_back({"report (index.html)", since(ts)});
    throw_if_stopped();

    // Stage 4: move the finished folder into place.
    folder.commit();
    progress.done();

    // Summary: checks, then where the time went.
    const CheckTally checks = print_failed_checks(a.checks, opt.strict);
    rusage self{};
    ::getrusage(RUSAGE_SELF, &self);
    std::printf("report: %s/index.html  (%s, %zu switches)\n", out.c_str(), tally_text(checks).c_str(),
                a.events.size());
    std::printf("%-34s %9s\n", "stage", "wall [s]");
    for (const auto& st : stages) std::printf("%-34s %9.2f\n", st.name.c_str(), st.seconds);
    std::printf("%-34s %9.2f  (%d parallel jobs)\n", "plots + renders, wall", parallel_wall, jobs);
    std::printf("%-34s %9.2f\n", "total", since(t0));
    std::printf("peak memory: run %.0f MB, largest task %.0f MB\n", self.ru_maxrss / 1024.0, max_child_rss / 1024.0);
    std::fflush(stdout);
    strict_verdict(a.checks, opt.strict, out + "/index.html");
    return 0;
  } catch (const Interrupted& e) {
    progress.done();
    std::fprintf(stderr, "marsadcs run: %s; %s left as it was\n", e.what(), out.c_str());
    return 128 + e.signal;
  } catch (const std::exception& e) {
    // One line, naming the output folder rather than the temporary one that is removed now.
    progress.done();
    const std::string why = replace_all(e.what(), tmp, out) + "; " + out + " left as it was";
    if (dynamic_cast<const InputError*>(&e)) throw InputError(why);
    throw std::runtime_error(why);
  }
}

// One plots or render task inside a run folder (a child of run).
int run_task() {
  // Die with the parent run, whatever killed it.
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  const RunLayout L{task.dir};
  const Case c = case_from_name(task.kase);
  const Scenario s = load_scenario(L.path(RunLayout::scenario()));
  const std::vector<Sample> samples = read_trajectory_csv(L.path(RunLayout::csv(c)));
  const std::vector<SwitchEvent> events =
      c.mission ? read_events_csv(L.path(RunLayout::events())) : std::vector<SwitchEvent>{};
  if (task.kind == "plots") {
    fs::create_directories(L.path(RunLayout::plots_dir(c)));
    PlotOptions po;
    po.title_prefix = case_title(c);
    const auto files = write_plots(samples, events, L.path(RunLayout::plots_dir(c)), po);
    write_lines(L.path(RunLayout::plots_list(c)), files);
    return 0;
  }
  const auto [w, h] = parse_size(task.size);
  RenderOptions ro;
  ro.width = w;
  ro.height = h;
  ro.every = task.every;
  ro.fps = task.fps;
  ro.progress = false;
  // Key frames with one context, then the frames and the video.
  fs::create_directories(L.path(RunLayout::stills_dir(c)));
  std::vector<std::pair<double, std::string>> shots;
  for (const KeyFrame& k : key_frames(c, samples, events))
    shots.emplace_back(k.t, L.path(RunLayout::stills_dir(c) + "/" + k.file));
  render_stills(s, samples, events, shots, ro);
  if (task.video) ro.video_path = L.path(RunLayout::video(c));
  if (!task.frames && !task.video) {
    write_render_info(L.path(RunLayout::render_info(c)), {0, 0.0, "", false, task.every, w, h, ""});
    return 0;
  }
  if (task.frames) {
    ro.frames_dir = L.path(RunLayout::frames_dir(c));
    fs::create_directories(ro.frames_dir);
  }
  const RenderStats st = render_frames(s, samples, events, ro);
  write_render_info(L.path(RunLayout::render_info(c)),
                    {st.frames, st.seconds, st.renderer, st.video_written, task.every, w, h, st.mars_map});
  return 0;
}

const RegisterCommand reg{
    {10, "run",
     "The main job: simulate sun, nadir, gmo, mission and torque-free cases, write CSVs, plots, "
     "key frames, videos and DIR/index.html. Example: marsadcs run --out out",
     false,
     [](CLI::App* sub) -> CommandRun {
       sub->add_option("--scenario", opt.scenario, "Scenario TOML file (default: the paper's scenario)");
       sub->add_option("--out", opt.out, "Run folder to write (replaced only when the run succeeds)")
           ->capture_default_str();
       sub->add_option("--size", opt.size, "Video and key-frame size WIDTHxHEIGHT [px]")->capture_default_str();
       sub->add_option("--jobs", opt.jobs, "Parallel plot/render processes (default: min(2, cores))")
           ->check(CLI::Range(1, 64));
       sub->add_flag("--frames,!--no-frames", opt.frames,
                     "Also keep the animation frames as PNG files (default: on)");
       add_strict_flag(sub, opt.strict);
       sub->add_flag("--video,!--no-video", opt.video,
                     "Encode one MP4 per pointing case (default: on; needs ffmpeg, else the run "
                     "stops before any work: --no-video for a report without videos)");
       return run_run;
     }}};

const RegisterCommand reg_task{
    {11, "run-task", "Internal: one plots or render task of `run`", true,
     [](CLI::App* sub) -> CommandRun {
       sub->add_option("--dir", task.dir)->required();
       sub->add_option("--kind", task.kind)->required()->check(CLI::IsMember({"plots", "render"}));
       sub->add_option("--case", task.kase)->required();
       sub->add_option("--size", task.size);
       sub->add_option("--every", task.every);
       sub->add_option("--fps", task.fps);
       sub->add_flag("--frames,!--no-frames", task.frames);
       sub->add_flag("--video,!--no-video", task.video);
       return run_task;
     }}};

}  // namespace
}  // namespace marsadcs::app
