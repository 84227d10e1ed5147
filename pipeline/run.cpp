#include "io/build_info.hpp"
#include "pipeline/run.hpp"

#include <sys/resource.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "io/ccsds.hpp"
#include "io/files.hpp"
#include "io/run_folder.hpp"
#include "io/scenario_toml.hpp"
#include "io/sha256.hpp"
#include "io/trajectory_csv.hpp"
#include "pipeline/pool.hpp"
#include "render/frames/frames.hpp"
#include "render/plots/plots.hpp"
#include "render/frames/video.hpp"
#include "report/html.hpp"

namespace fs = std::filesystem;

namespace marsadcs {

namespace {

using Clock = std::chrono::steady_clock;


}  // namespace

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void in_output_folder(const std::string& tmp, const std::string& target, const std::function<void()>& body) {
  try {
    body();
  } catch (const Interrupted&) {
    throw;
  } catch (const InputError& e) {
    throw InputError(replace_all(e.what(), tmp, target) + "; " + target + " left as it was");
  } catch (const std::exception& e) {
    throw std::runtime_error(replace_all(e.what(), tmp, target) + "; " + target + " left as it was");
  }
}

std::map<Case, Trajectory> simulate_cases(const Scenario& s, const std::vector<Case>& cases) {
  std::map<Case, Trajectory> traj;
  for (Case c : cases) {
    traj[c] = simulate(s, c);
    throw_if_stopped();
  }
  return traj;
}

void write_trajectories(const RunLayout& L, const Scenario& s, const std::map<Case, Trajectory>& traj) {
  const std::string scenario_text = scenario_to_toml(s);
  write_atomically(L.path(RunLayout::scenario()), [&](std::ostream& o) { o << scenario_text; });
  for (const auto& [c, tr] : traj) {
    fs::create_directories(L.path(RunLayout::case_dir(c)));
    write_atomically(L.path(RunLayout::csv(c)), [&](std::ostream& o) { write_trajectory_csv(o, tr, csv_saturated_column(s)); });
    write_atomically(L.path(RunLayout::aem(c)), [&](std::ostream& o) { write_aem(o, tr.samples, scenario_epoch(s)); });
    write_atomically(L.path(RunLayout::oem(c)), [&](std::ostream& o) { write_oem(o, s, tr.samples, scenario_epoch(s)); });
    if (c.mission)
      write_atomically(L.path(RunLayout::events()), [&](std::ostream& o) { write_events_csv(o, tr.events, unloading_phases(tr)); });
    throw_if_stopped();
  }
}

void plot_case(const RunLayout& L, const Scenario& s, Case c, const Trajectory& tr) {
  fs::create_directories(L.path(RunLayout::plots_dir(c)));
  PlotOptions po;
  po.title_prefix = case_title(c);
  po.torque_limit = s.max_torque;
  po.wheels = s.wheels;
  po.momentum = s.momentum;
  const auto files = write_plots(tr.samples, tr.events, L.path(RunLayout::plots_dir(c)), po, tr.estimates, tr.wheels);
  write_lines(L.path(RunLayout::plots_list(c)), files);
}

void render_case(const RunLayout& L, const RunPlan& plan, Case c, const Trajectory& tr) {
  RenderOptions ro;
  ro.size = plan.frame;
  ro.every = plan.video.every(c);
  ro.fps = plan.video.fps(c);
  ro.progress = false;
  // Key frames with one context, then the frames and the video.
  fs::create_directories(L.path(RunLayout::stills_dir(c)));
  std::vector<std::pair<double, std::string>> shots;
  for (const KeyFrame& k : key_frames(c, tr.samples, tr.events))
    shots.emplace_back(k.t, L.path(RunLayout::stills_dir(c) + "/" + k.file));
  render_stills(plan.scenario, tr.samples, tr.events, shots, ro, frame_rows(tr));
  RenderInfo info{0, 0.0, "", false, ro.every, ro.size, ""};
  if (plan.frames || plan.videos) {
    if (plan.videos) ro.video_path = L.path(RunLayout::video(c));
    if (plan.frames) {
      ro.frames_dir = L.path(RunLayout::frames_dir(c));
      fs::create_directories(ro.frames_dir);
    }
    const RenderStats st = render_frames(plan.scenario, tr.samples, tr.events, ro, frame_rows(tr));
    info = {st.frames, st.seconds, st.renderer, st.video_written, ro.every, ro.size, st.mars_map};
  }
  write_render_info(L.path(RunLayout::render_info(c)), info);
}

RunResult run_pipeline(const RunPlan& plan, const RunProgress& progress) {
  const auto t0 = Clock::now();
  RunResult result;
  result.out = fs::path(plan.out).lexically_normal().string();
  auto say = [&](const std::string& text) {
    if (progress) progress(text);
  };
  // Everything that can be wrong with the plan is found before any work.
  check_output_folder(plan.out, OutputKind::run, {}, "--out");
  // Without ffmpeg there would be no videos: refuse now rather than after the whole run.
  if (plan.videos && !ffmpeg_available())
    throw std::runtime_error("ffmpeg not found on PATH: install it (apt-get install ffmpeg), or add "
                             "--no-video for a report without videos");
  OutputFolder folder(result.out, OutputKind::run);
  const RunLayout L{folder.path()};
  in_output_folder(folder.path(), result.out, [&] {
    // Stage 1: simulate every case and write its CSV (+ events, scenario as run).
    auto ts = Clock::now();
    say("simulating " + std::to_string(plan.cases.size()) + " cases");
    const std::map<Case, Trajectory> traj = simulate_cases(plan.scenario, plan.cases);
    result.stages.push_back({"simulate (" + std::to_string(plan.cases.size()) + " cases)", seconds_since(ts)});
    ts = Clock::now();
    write_trajectories(L, plan.scenario, traj);
    result.stages.push_back({"write CSVs", seconds_since(ts)});

    // Stage 2: plots and renders in child processes that inherit plan and trajectories.
    std::vector<Task> tasks;
    for (const auto& [c, tr] : traj) {
      const double duration = tr.samples.back().t;
      tasks.push_back({"plots " + case_name(c), [&L, &plan, c, &tr] { plot_case(L, plan.scenario, c, tr); }, 1.0 + duration / 6500.0});
      if (!c.is_free())
        tasks.push_back({"render " + case_name(c), [&L, &plan, c, &tr] { render_case(L, plan, c, tr); },
                         3.0 + duration / plan.video.every(c)});
    }
    ts = Clock::now();
    const auto done = run_tasks(std::move(tasks), plan.jobs, [&](int n, int total, const std::vector<std::string>& running) {
      std::string names;
      for (const auto& r : running) names += (names.empty() ? "" : ", ") + r;
      say("plots and renders: " + std::to_string(n) + "/" + std::to_string(total) + " done" +
          (names.empty() ? "" : "; running: " + names));
    });
    for (const auto& r : done) {
      result.stages.push_back({r.name, r.seconds});
      result.max_task_rss_kb = std::max(result.max_task_rss_kb, r.max_rss_kb);
    }
    result.parallel_wall = seconds_since(ts);
    throw_if_stopped();

    // Stage 3: provenance, then the report from the folder just written.
    ts = Clock::now();
    say("writing the report");
    Provenance p;
    p.version = program_version();
    p.git_commit = git_commit();
    p.scenario_source = plan.scenario_source.empty() ? "built-in (paper)" : plan.scenario_source;
    p.scenario_sha256 = sha256_hex(plan.scenario_source.empty() ? scenario_to_toml(plan.scenario) : plan.scenario_source_text);
    p.date_utc = utc_now_iso();
    p.command = plan.command;
    p.cpu_cores = int(std::thread::hardware_concurrency());
    p.stages = result.stages;
    p.run_seconds = seconds_since(t0);
    write_provenance(L.path(RunLayout::provenance()), p);
    const ReportModel model = load_report_model(folder.path());
    write_report(folder.path(), model);
    result.stages.push_back({"report (index.html)", seconds_since(ts)});
    result.checks = model.analysis.checks;
    result.switches = model.analysis.events.size();
    throw_if_stopped();

    // Stage 4: move the finished folder into place.
    folder.commit();
  });
  result.total_seconds = seconds_since(t0);
  return result;
}

}  // namespace marsadcs
