#pragma once
/// `marsadcs mc`: a campaign from plan to folder. The statistics part (mc/runner.hpp) runs on
/// threads (or MPI ranks); then, with every thread joined, the figures and the worst runs run in
/// forked children (pipeline/pool.hpp; under MPI the worst runs spread over the ranks), and the
/// page is assembled. Everything is written into a
/// temporary folder moved into place at the end (OutputFolder), like `run`.
///   DIR/index.html, report.css, scenario.toml (the campaign file), provenance.toml
///   DIR/runs.csv, DIR/summary.csv, DIR/plots/{envelope,histograms,scatter}.png
///   DIR/worst/run_NNN/ scenario.toml, CASE/CASE.csv (+ events), CASE/plots, CASE/stills, CASE/CASE.mp4
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "io/run_folder.hpp"
#include "mc/outputs.hpp"
#include "pipeline/pool.hpp"
#include "pipeline/run.hpp"
#include "render/plots/plots.hpp"

namespace marsadcs {

struct McPlan {
  Campaign campaign;
  Case kase = Case::full_mission();
  long runs = 100;
  std::uint64_t seed = 1;
  std::string out = "mc";
  int jobs = 2;
  int ranks = 0;                        // MPI ranks doing the runs (0: not under MPI; then jobs threads)
  int worst = 3;                        // worst runs rendered (0: none)
  bool frames = true;                   // worst runs: frames and video (false: key frames only)
  FrameSize frame;                      // worst runs' frames [px]
  FrameSize plot = PlotOptions{}.size;  // the campaign plots [px]
  VideoPlan video;
  std::string command;
};

struct McResult {
  std::string out;
  CampaignSummary summary;
  std::vector<long> worst;              // runs rendered, worst first
  double stats_seconds = 0.0;           // the statistics part [s]
  double total_seconds = 0.0;
};

/// The plan as text for another process (an MPI rank): every field of McPlan as TOML, from one
/// field list that plan_from_text walks too; the campaign as its file's text and source, parsed
/// from that text again (every rank needs the parsed tables), never from the command line or the
/// file. plan_from_text throws std::runtime_error naming a field the text lacks.
/// The campaign file's text with [dispersions] runs and seed set to the values the campaign ran
/// with (--runs and --seed override the file's; an absent key is written), every other line as
/// the file has it: what the campaign folder's scenario.toml holds.
std::string campaign_text_as_run(const Campaign& c, long runs, std::uint64_t seed);

std::string plan_to_text(const McPlan& plan);
McPlan plan_from_text(const std::string& text);

/// Who does the runs, for the page and the output: "2 jobs" or "4 MPI ranks".
std::string workers_text(const McPlan& plan);

/// The K worst runs, chosen per failing requirement: in rounds, each requirement in table order
/// with failing runs adds its next run by the largest miss (requirement_miss; ties by the lower
/// run) not already chosen, so each failing requirement's worst run comes first; when the
/// failing runs are exhausted, the other runs by settle_s, largest first (unsettled counts as
/// infinite), ties by run. Runs that diverged or failed are not rendered (they have nothing to
/// draw: their scenario is reproduced by `mc --draw`).
std::vector<long> worst_runs(const Campaign& c, const std::vector<RunRow>& rows, int k);

/// The checks made before any run: the output folder may be written (the output-folder rule) and
/// ffmpeg is there when videos are asked for. InputError / std::runtime_error otherwise.
void check_mc_plan(const McPlan& plan);

/// Run 0, the nominal scenario, simulated before any dispersed run: its failure (divergence, a
/// plug-in error) fails the campaign at once, naming run 0 (the same exception type, so the same
/// exit code).
Trajectory simulate_nominal(const McPlan& plan);

/// The statistics part: every run's row (in run order) and the envelope of a batch. run_batch
/// (threads in this process) or the MPI ranks' (mc/mpi_campaign.hpp): both give the same result.
using CampaignStats = std::function<BatchResult(const RunBatch&, const RunsProgress&)>;

/// The batch of all runs of a plan.
RunBatch plan_batch(const McPlan& plan);

/// One worst run to write: its run index and its folder (DIR/worst/run_NNN in the campaign's
/// temporary folder). Any process that has the plan can do it: it draws and simulates the run again.
struct WorstJob {
  long run = 0;
  std::string dir;
};

/// Writes a worst run's folder in this process: the drawn scenario, CASE/CASE.csv (+ events,
/// AEM, OEM), the plots, the key frames, and the frames and video when plan.frames.
void write_worst_run(const McPlan& plan, const WorstJob& job);

/// write_worst_run as a task for the pool (named "worst run N", weighted by its frame count).
Task worst_task(const McPlan& plan, const WorstJob& job);

/// What the renders part hands back: each task's wall time as a provenance stage, and what each
/// local task returned (TaskResult::output), by task name.
struct CampaignRendersDone {
  std::vector<StageTime> stages;
  std::map<std::string, std::string> outputs;
};

/// The figures and worst runs: local are the tasks only this process can do (the campaign plots:
/// they need every row; they hand back the scatter plot's axes geometry through the pool, so the
/// page never reads its own file back).
using CampaignRenders = std::function<CampaignRendersDone(const McPlan&, std::vector<Task> local,
                                                          const std::vector<WorstJob>&, const RunProgress&)>;

/// The progress line of the renders part: "mc: plots and worst runs 2/4 done; running: A, B".
std::string renders_progress_text(int done, int total, const std::vector<std::string>& running);

/// CampaignRenders in this process's pool, plan.jobs children at a time.
CampaignRendersDone render_in_pool(const McPlan& plan, std::vector<Task> local, const std::vector<WorstJob>& jobs,
                                   const RunProgress& say);

/// Who does the two parts of a campaign: threads and this process's pool, or the MPI ranks.
struct McParts {
  CampaignStats stats = run_batch;
  CampaignRenders renders = render_in_pool;
};

/// Runs the plan (InputError / std::runtime_error naming plan.out; the previous folder is then
/// as it was).
McResult run_mc(const McPlan& plan, const RunProgress& progress, const McParts& parts = {});

}  // namespace marsadcs
