#pragma once
/// The main job as one pipeline in memory: a plain-data RunPlan goes in, a plain-data RunResult
/// comes out. Stages are functions of plain values (Scenario, Trajectory); plots and renders run
/// in forked child processes (llvmpipe's parallelism across cores) that inherit the plan and the
/// trajectories in memory, so a child never re-reads the scenario, a CSV or its own argv; each
/// hands back what it made through the pool (TaskResult::output), and the report is built from
/// the trajectories in memory and those outputs: nothing written is read back. All of it
/// is written into a temporary folder beside the output folder and moved into place only when
/// every stage succeeded (OutputFolder, io/run_folder.hpp).
#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "engine/simulate.hpp"
#include "io/run_folder.hpp"
#include "render/frames/frames.hpp"
#include "render/plots/plots.hpp"
#include "analysis/checks.hpp"
#include "analysis/budget_metrics.hpp"
#include "analysis/verdicts.hpp"

namespace marsadcs {

/// Frames and videos per case, sized for the 60 s budget on 2 cores (llvmpipe, 4x MSAA at
/// 1280x720: the whole run takes about 29 s here): simulated seconds per frame and frame rate.
struct VideoPlan {
  double every_single = 6.0;    // single-mode cases, 600 s -> 101 frames
  double every_mission = 20.0;  // mission, 6500 s -> 326 frames
  double fps_single = 15.0;     // -> a 6.7 s video
  double fps_mission = 24.0;    // -> a 13.6 s video
  double every(Case c) const { return c.mission ? every_mission : every_single; }
  double fps(Case c) const { return c.mission ? fps_mission : fps_single; }
};

/// Everything the main job needs, decided before any work.
struct RunPlan {
  Scenario scenario;                      // validated
  std::string scenario_source;            // the file given, or "" for the built-in scenario
  std::string scenario_source_text;       // its bytes (for the provenance hash), "" when built-in
  std::vector<Case> cases = all_cases();  // report order
  FrameSize frame;                        // frames and key frames [px]
  VideoPlan video;
  bool frames = true;                     // keep the animation frames as PNG files
  bool videos = true;                     // encode one MP4 per pointing case (needs ffmpeg)
  std::string out = "out";                // the run folder
  int jobs = 2;                           // plot/render processes at a time
  std::string command;                    // the command line, for provenance
};

/// What the main job did.
struct RunResult {
  std::string out;                   // the run folder written
  std::vector<StageTime> stages;     // per stage and per child task
  double parallel_wall = 0.0;        // wall time of the plots + renders stage [s]
  double total_seconds = 0.0;
  long max_task_rss_kb = 0;          // largest child's peak resident memory [kB]
  std::vector<Check> checks;         // the report's verification checks
  RunVerdicts verdicts;              // the requirements per mode and of the mission
  std::vector<MissionRow> mission_close;  // "Does the mission close" (empty without budgets)
  std::size_t switches = 0;          // mission mode switches
  /// With an estimator: per case "CASE: " + estimation_verdicts_text, in the report's case order.
  std::vector<std::string> estimation;
};

/// One line of progress text ("simulating 5 cases", ...).
using RunProgress = std::function<void(const std::string& text)>;

/// Runs the plan: simulate, write the CSVs, plots and renders in child processes, report, move
/// into place. Throws InputError / std::runtime_error naming plan.out (never the temporary
/// folder) or Interrupted; the previous plan.out is then as it was.
RunResult run_pipeline(const RunPlan& plan, const RunProgress& progress);

/// Wall time since t0 [s].
double seconds_since(std::chrono::steady_clock::time_point t0);

/// Runs body, which writes into the temporary folder tmp of target: an InputError or other
/// failure is rethrown (same kind) with tmp replaced by target and "; TARGET left as it was"
/// added; Interrupted passes through.
void in_output_folder(const std::string& tmp, const std::string& target, const std::function<void()>& body);

// The stages, each usable alone.

/// Simulates every case of the plan.
std::map<Case, Trajectory> simulate_cases(const Scenario& s, const std::vector<Case>& cases);

/// scenario.toml, every CASE/CASE.csv (+ .aem, .oem) and mission/mission_events.csv. Returns
/// the paths written (folders too), relative to L.dir.
std::vector<std::string> write_trajectories(const RunLayout& L, const Scenario& s, const std::map<Case, Trajectory>& traj);

/// What a case's plot task wrote.
struct CasePlots {
  std::vector<PlotFile> plots;       // in display order, each with its axes geometry
  std::vector<std::string> written;  // every path written (folders too), relative to the run folder
};

/// CASE/plots/*.png (each with its NAME.json) and CASE/plots/plots.txt (u.png with the
/// scenario's torque limits, if any).
CasePlots plot_case(const RunLayout& L, const Scenario& s, Case c, const Trajectory& tr);

/// What a case's render task wrote.
struct CaseRender {
  RenderInfo info;                   // as in CASE/render.toml
  std::vector<std::string> written;  // every path written (folders too), relative to the run folder
};

/// CASE/stills/*.png, CASE/frames/*.png, CASE/CASE.mp4 (as the plan says) and CASE/render.toml.
CaseRender render_case(const RunLayout& L, const RunPlan& plan, Case c, const Trajectory& tr);

/// The two above as a task's output (pipeline/pool.hpp) and back, for tasks in child processes.
std::string to_task_output(const CasePlots& p);
std::string to_task_output(const CaseRender& r);
CasePlots case_plots_from(std::string_view task_output);
CaseRender case_render_from(std::string_view task_output);

/// The one provenance builder of a run and of a campaign: this program's version and commit,
/// the scenario's source and the SHA-256 of hashed_bytes (the source file's bytes, or the
/// scenario as written when built in), the time now (UTC), the command, this machine's cores,
/// the stages and the wall time.
Provenance make_provenance(std::string scenario_source, const std::string& hashed_bytes, std::string command,
                           std::vector<StageTime> stages, double run_seconds);

}  // namespace marsadcs
