#include "io/build_info.hpp"
#include "pipeline/run.hpp"

#include "analysis/momentum_budget.hpp"

#include <sys/resource.h>

#include <charconv>
#include <chrono>
#include <filesystem>
#include <thread>

#include "io/ccsds.hpp"
#include "process/files.hpp"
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

Provenance make_provenance(std::string scenario_source, const std::string& hashed_bytes, std::string command,
                           std::vector<StageTime> stages, double run_seconds) {
  Provenance p;
  p.version = program_version();
  p.git_commit = git_commit();
  p.scenario_source = std::move(scenario_source);
  p.scenario_sha256 = sha256_hex(hashed_bytes);
  p.date_utc = utc_now_iso();
  p.command = std::move(command);
  p.cpu_cores = int(std::thread::hardware_concurrency());
  p.stages = std::move(stages);
  p.run_seconds = run_seconds;
  return p;
}


namespace {

using Clock = std::chrono::steady_clock;

// A number of a task's output back (shortest round-trip text: exact).
template <class T>
T number_from(const std::string& text) {
  T v{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size())
    throw std::runtime_error("a task's output has '" + text + "' for a number");
  return v;
}

// The report's model from what the stages hold and returned: the analysis of the trajectories
// in memory, the provenance as written, the render infos and plot lists the tasks handed back,
// and the paths every stage wrote.
ReportModel model_in_memory(const std::string& dir, const Scenario& s, std::map<Case, Trajectory> traj, Provenance p,
                            const std::map<Case, CasePlots>& plots, const std::map<Case, CaseRender>& renders,
                            const std::vector<std::string>& written) {
  ReportModel m;
  std::map<Case, std::vector<Sample>> samples;
  std::map<Case, std::vector<EstimateSample>> estimates;
  std::map<Case, std::vector<WheelSample>> wheels;
  std::map<Case, std::vector<EnvironmentSample>> environment;
  std::map<Case, std::vector<BudgetSample>> budget;
  std::vector<SwitchEvent> events;
  for (auto& [c, tr] : traj) {
    samples[c] = std::move(tr.samples);
    estimates[c] = std::move(tr.estimates);
    wheels[c] = std::move(tr.wheels);
    environment[c] = std::move(tr.environment);
    budget[c] = std::move(tr.budget);
    if (c.mission) events = std::move(tr.events);
  }
  m.analysis = analyse(s, std::move(samples), std::move(events), std::move(estimates), std::move(wheels),
                       std::move(environment), std::move(budget));
  m.analysis.dir = dir;
  m.provenance = std::move(p);
  m.files.insert(written.begin(), written.end());
  for (const auto& [c, r] : renders) {
    m.render[c] = r.info;
    m.files.insert(r.written.begin(), r.written.end());
  }
  for (const auto& [c, cp] : plots) {
    m.files.insert(cp.written.begin(), cp.written.end());
    for (const PlotFile& f : cp.plots) {
      m.plots[c].push_back(f.file);
      m.plot_geometry[RunLayout::plots_dir(c) + "/" + f.file] = f.geometry_json;
    }
  }
  m.scenario_sha256 = sha256_hex(scenario_to_toml(s));
  return m;
}

}  // namespace

std::string to_task_output(const CasePlots& p) {
  std::vector<std::string> parts{std::to_string(p.plots.size())};
  for (const PlotFile& f : p.plots) parts.insert(parts.end(), {f.file, f.geometry_json});
  parts.insert(parts.end(), p.written.begin(), p.written.end());
  return pack_strings(parts);
}

CasePlots case_plots_from(std::string_view task_output) {
  const std::vector<std::string> parts = unpack_strings(task_output);
  const std::size_t n = parts.empty() ? 0 : number_from<std::size_t>(parts[0]);
  if (parts.empty() || parts.size() < 1 + 2 * n) throw std::runtime_error("a plot task's output is incomplete");
  CasePlots p;
  for (std::size_t i = 0; i < n; ++i) p.plots.push_back({parts[1 + 2 * i], parts[2 + 2 * i]});
  p.written.assign(parts.begin() + static_cast<long>(1 + 2 * n), parts.end());
  return p;
}

// The render info in render.toml's own text (its one field list), then the paths written.
std::string to_task_output(const CaseRender& r) {
  std::vector<std::string> parts{render_info_text(r.info)};
  parts.insert(parts.end(), r.written.begin(), r.written.end());
  return pack_strings(parts);
}

CaseRender case_render_from(std::string_view task_output) {
  const std::vector<std::string> parts = unpack_strings(task_output);
  if (parts.empty()) throw std::runtime_error("a render task's output is incomplete");
  CaseRender r;
  r.info = render_info_from_text(parts[0], "a render task's output");
  r.written.assign(parts.begin() + 1, parts.end());
  return r;
}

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

std::vector<std::string> write_trajectories(const RunLayout& L, const Scenario& s, const std::map<Case, Trajectory>& traj) {
  std::vector<std::string> written{RunLayout::scenario()};
  const std::string scenario_text = scenario_to_toml(s);
  write_atomically(L.path(RunLayout::scenario()), [&](std::ostream& o) { o << scenario_text; });
  for (const auto& [c, tr] : traj) {
    fs::create_directories(L.path(RunLayout::case_dir(c)));
    write_atomically(L.path(RunLayout::csv(c)), [&](std::ostream& o) { write_trajectory_csv(o, tr, csv_saturated_column(s), csv_environment_columns(s)); });
    write_atomically(L.path(RunLayout::aem(c)), [&](std::ostream& o) { write_aem(o, tr.samples, scenario_epoch(s)); });
    write_atomically(L.path(RunLayout::oem(c)), [&](std::ostream& o) { write_oem(o, s, tr.samples, scenario_epoch(s)); });
    written.insert(written.end(), {RunLayout::case_dir(c), RunLayout::csv(c), RunLayout::aem(c), RunLayout::oem(c)});
    if (c.mission) {
      write_atomically(L.path(RunLayout::events()), [&](std::ostream& o) { write_events_csv(o, tr.events, unloading_phases(tr)); });
      written.push_back(RunLayout::events());
    }
    throw_if_stopped();
  }
  return written;
}

CasePlots plot_case(const RunLayout& L, const Scenario& s, Case c, const Trajectory& tr) {
  const std::string dir = RunLayout::plots_dir(c);
  fs::create_directories(L.path(dir));
  PlotOptions po;
  po.title_prefix = case_title(c);
  po.torque_limit = s.max_torque;
  po.wheels = s.wheels;
  po.momentum = s.momentum;
  if (!c.is_free()) po.requirements = s.requirements.run_bounds();
  po.budgets = {s.power.has_value(), s.link.has_value(), s.science.has_value()};
  // The momentum budget's plots, as the run page's section (analysis/analysis.cpp).
  if (s.wheels && !c.is_free() && tr.samples.size() >= 2 && tr.wheels.size() == tr.samples.size() &&
      tr.environment.size() == tr.samples.size())
    po.momentum_budget = momentum_budget(s, tr);
  CasePlots out;
  out.plots = write_plot_files(case_figures(tr.samples, tr.events, po, tr.estimates, tr.wheels, tr.environment, tr.budget), L.path(dir));
  std::vector<std::string> names;
  for (const PlotFile& f : out.plots) names.push_back(f.file);
  write_lines(L.path(RunLayout::plots_list(c)), names);
  out.written = {RunLayout::case_dir(c), dir, RunLayout::plots_list(c)};
  for (const PlotFile& f : out.plots)
    out.written.insert(out.written.end(), {dir + "/" + f.file, dir + "/" + geometry_file_for(f.file)});
  return out;
}

CaseRender render_case(const RunLayout& L, const RunPlan& plan, Case c, const Trajectory& tr) {
  RenderOptions ro;
  ro.size = plan.frame;
  ro.every = plan.video.every(c);
  ro.fps = plan.video.fps(c);
  ro.progress = false;
  // Key frames with one context, then the frames and the video.
  fs::create_directories(L.path(RunLayout::stills_dir(c)));
  CaseRender out;
  out.written = {RunLayout::case_dir(c), RunLayout::stills_dir(c)};
  std::vector<std::pair<double, std::string>> shots;
  for (const KeyFrame& k : key_frames(c, tr.samples, tr.events, plan.scenario.requirements.run_bounds())) {
    shots.emplace_back(k.t, L.path(RunLayout::stills_dir(c) + "/" + k.file));
    out.written.push_back(RunLayout::stills_dir(c) + "/" + k.file);
  }
  render_stills(plan.scenario, tr.samples, tr.events, shots, ro, frame_rows(tr));
  out.info = {0, 0.0, "", false, ro.every, ro.size, ""};
  if (plan.frames || plan.videos) {
    if (plan.videos) ro.video_path = L.path(RunLayout::video(c));
    if (plan.frames) {
      ro.frames_dir = L.path(RunLayout::frames_dir(c));
      fs::create_directories(ro.frames_dir);
    }
    const RenderStats st = render_frames(plan.scenario, tr.samples, tr.events, ro, frame_rows(tr));
    out.info = {st.frames, st.seconds, st.renderer, st.video_written, ro.every, ro.size, st.mars_map};
    if (plan.frames) {
      out.written.push_back(RunLayout::frames_dir(c));
      for (int k = 0; k < st.frames; ++k) out.written.push_back(RunLayout::frames_dir(c) + "/" + frame_file_name(std::size_t(k)));
    }
    if (st.video_written) out.written.push_back(RunLayout::video(c));
  }
  write_render_info(L.path(RunLayout::render_info(c)), out.info);
  out.written.push_back(RunLayout::render_info(c));
  return out;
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
    std::map<Case, Trajectory> traj = simulate_cases(plan.scenario, plan.cases);
    result.stages.push_back({"simulate (" + std::to_string(plan.cases.size()) + " cases)", seconds_since(ts)});
    ts = Clock::now();
    std::vector<std::string> written = write_trajectories(L, plan.scenario, traj);
    result.stages.push_back({"write CSVs", seconds_since(ts)});

    // Stage 2: plots and renders in child processes that inherit plan and trajectories; each
    // hands back what it wrote (plot lists, render infos) as its output.
    std::vector<Task> tasks;
    std::map<std::string, Case> plot_tasks, render_tasks;  // task name -> its case
    for (const auto& [c, tr] : traj) {
      const double duration = tr.samples.back().t;
      const std::string plots = "plots " + case_name(c), render = "render " + case_name(c);
      tasks.push_back({plots, [&L, &plan, c, &tr] { return to_task_output(plot_case(L, plan.scenario, c, tr)); },
                       1.0 + duration / 6500.0});
      plot_tasks.emplace(plots, c);
      if (!c.is_free()) {
        tasks.push_back({render, [&L, &plan, c, &tr] { return to_task_output(render_case(L, plan, c, tr)); },
                         3.0 + duration / plan.video.every(c)});
        render_tasks.emplace(render, c);
      }
    }
    ts = Clock::now();
    const auto done = run_tasks(std::move(tasks), plan.jobs, [&](int n, int total, const std::vector<std::string>& running) {
      std::string names;
      for (const auto& r : running) names += (names.empty() ? "" : ", ") + r;
      say("plots and renders: " + std::to_string(n) + "/" + std::to_string(total) + " done" +
          (names.empty() ? "" : "; running: " + names));
    });
    std::map<Case, CasePlots> plots;
    std::map<Case, CaseRender> renders;
    for (const auto& r : done) {
      result.stages.push_back({r.name, r.seconds});
      result.max_task_rss_kb = std::max(result.max_task_rss_kb, r.max_rss_kb);
      if (auto p = plot_tasks.find(r.name); p != plot_tasks.end()) plots[p->second] = case_plots_from(r.output);
      if (auto p = render_tasks.find(r.name); p != render_tasks.end()) renders[p->second] = case_render_from(r.output);
    }
    result.parallel_wall = seconds_since(ts);
    throw_if_stopped();

    // Stage 3: provenance, then the report from what the stages hold and handed back (nothing
    // written above is read back).
    ts = Clock::now();
    say("writing the report");
    const bool built_in = plan.scenario_source.empty();
    Provenance p = make_provenance(built_in ? "built-in (paper)" : plan.scenario_source,
                                   built_in ? scenario_to_toml(plan.scenario) : plan.scenario_source_text, plan.command,
                                   result.stages, seconds_since(t0));
    write_provenance(L.path(RunLayout::provenance()), p);
    written.push_back(RunLayout::provenance());
    const ReportModel model = model_in_memory(folder.path(), plan.scenario, std::move(traj), std::move(p), plots, renders, written);
    write_report(folder.path(), model);
    result.stages.push_back({"report (index.html)", seconds_since(ts)});
    result.checks = model.analysis.checks;
    result.verdicts = model.analysis.verdicts;
    result.mission_close = model.analysis.mission_close;
    result.switches = model.analysis.events.size();
    for (const auto& [c, ca] : model.analysis.cases)
      if (ca.verdicts) result.estimation.push_back(std::string(case_name(c)) + ": " + estimation_verdicts_text(*ca.verdicts));
    throw_if_stopped();

    // Stage 4: move the finished folder into place.
    folder.commit();
  });
  result.total_seconds = seconds_since(t0);
  return result;
}

}  // namespace marsadcs
