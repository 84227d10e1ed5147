// marsadcs mc: a Monte Carlo campaign. Options become an McPlan; mc/campaign_run.hpp does the
// work; this file prints its progress and its result. --draw I prints run I's scenario.
#include <charconv>
#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

#include "app/command.hpp"
#include "engine/modes.hpp"
#include "app/own_stdout.hpp"
#include "process/files.hpp"
#include "io/scenario_toml.hpp"
#include "mc/campaign_run.hpp"
#include "mc/mpi_campaign.hpp"

namespace marsadcs::app::cmd_mc {
namespace {

struct McOptions {
  std::string scenario, kase = "mission", out = "mc", size = default_frame_size();
  std::optional<long> runs, draw;
  std::optional<std::uint64_t> seed;
  int jobs = 0, worst = 3;
  bool frames = true, strict = false;
};

void bind(CLI::App* sub, McOptions& o) {
  add_scenario_option(sub, o.scenario, "Campaign file: a scenario with [dispersions] and [requirements] "
                                       "(default: the paper's scenario, nothing dispersed)");
  sub->add_option("--runs", o.runs, "Dispersed runs (default: [dispersions] runs, else 100)")->check(whole_range(1L, kMaxRuns));
  // CLI11 alone folds "-1" and values past 2^64 - 1 onto other seeds: only plain digits that fit.
  const CLI::Validator seed_range(
      [](std::string& text) -> std::string {
        std::uint64_t v = 0;
        const char* end = text.data() + text.size();
        const auto [ptr, ec] = std::from_chars(text.data(), end, v);
        if (text.empty() || ptr != end || ec != std::errc{})
          return "--seed must be a whole number from 0 to 18446744073709551615, got '" + text + "'";
        return "";
      },
      "0..2^64-1");
  sub->add_option("--seed", o.seed, "Campaign seed 0..2^64-1 (default: [dispersions] seed, else 1)")->check(seed_range);
  // Every case but the torque-free one (nothing to control), from the mode table.
  static const std::vector<std::string> mc_cases = [] {
    std::vector<std::string> out{"mission"};
    for (Mode m : pointing_modes()) out.push_back(mode_name(m));
    return out;
  }();
  std::string case_list;
  for (const std::string& c : mc_cases) case_list += (case_list.empty() ? "" : " | ") + c;
  add_defaulted(sub, "--case", o.kase, case_list)->check(CLI::IsMember(mc_cases));
  add_defaulted(sub, "--out", o.out, "Campaign folder to write (replaced only when the campaign succeeds)");
  sub->add_option("--jobs", o.jobs, "Threads for the runs, processes for plots and renders (default: min(2, cores))")
      ->check(whole_range(1, 256));
  add_defaulted(sub, "--worst", o.worst, "Worst runs to render into DIR/worst/ (0: none)")->check(whole_range(0, 100));
  sub->add_flag("--frames,!--no-frames", o.frames, "Worst runs: animation frames and video (default: on; off: key frames only)");
  add_size_option(sub, o.size, "Worst runs' frame size WIDTHxHEIGHT [px]");
  sub->add_option("--draw", o.draw, "Print the scenario of run I (0: nominal) as TOML on stdout and exit")
      ->check(whole_range(0L, kMaxRuns));
  sub->add_flag("--strict", o.strict,
                "Exit 1 when a run fails a requirement or does not end ok (after writing the campaign; for CI)");
}

McPlan plan_from(const McOptions& o) {
  McPlan plan;
  plan.kase = case_from_name(o.kase);
  plan.campaign = o.scenario.empty() ? parse_campaign("", "built-in (paper)", plan.kase.mission)
                                     : load_campaign(o.scenario, plan.kase.mission);
  const Campaign& c = plan.campaign;
  plan.runs = o.runs ? *o.runs : c.has_runs ? c.runs : 100;
  plan.seed = o.seed ? *o.seed : c.has_seed ? c.seed : 1;
  check_campaign_seed(c, plan.seed);
  plan.out = o.out;
  plan.jobs = o.jobs > 0 ? o.jobs : std::max(1, std::min(2, int(std::thread::hardware_concurrency())));
  plan.worst = o.worst;
  plan.frames = o.frames;
  plan.frame = parse_size(o.size);
  plan.command = "marsadcs mc";
  if (!o.scenario.empty()) plan.command += " --scenario " + shell_word(o.scenario);
  plan.command += " --runs " + std::to_string(plan.runs) + " --seed " + std::to_string(plan.seed) + " --case " + o.kase +
                  " --out " + shell_word(o.out);
  plan.command += " --jobs " + std::to_string(plan.jobs) + " --worst " + std::to_string(plan.worst) + " --size " +
                  shell_word(o.size);
  if (!o.frames) plan.command += " --no-frames";
  if (o.strict) plan.command += " --strict";
  return plan;
}

// --draw: run I's scenario on stdout.
int print_draw(const McPlan& plan, long run) {
  const Draw d = draw_run(plan.campaign, plan.seed, std::uint64_t(run));
  std::fprintf(own_stdout(), "# run %ld of campaign %s, seed %llu (marsadcs mc --draw)\n%s", run, plan.campaign.source.c_str(),
              static_cast<unsigned long long>(plan.seed), scenario_to_toml(d.scenario).c_str());
  return 0;
}

// The campaign with its two parts done by parts; prints progress and the result.
int run_plan(const McPlan& plan, const McParts& parts, bool strict) {
  if (plan.campaign.dispersions.empty())
    std::fprintf(stderr, "marsadcs mc: note: nothing is dispersed (no [dispersions.SECTION.KEY] table): every run is the nominal scenario\n");
  return run_with_progress("mc", plan.out, [&](Progress& progress) {
    const McResult r = run_mc(plan, [&](const std::string& text) { progress.line(text); }, parts);
    progress.done();
    const PassStat& all = r.summary.requirements.back();
    std::fprintf(own_stdout(), "campaign: %s/index.html  (%zu runs, %zu ok", r.out.c_str(), r.summary.runs, r.summary.ok);
    if (!plan.campaign.requirements.empty())
      std::fprintf(own_stdout(), "; all requirements met by %zu of %zu = %.2f %%, at least %.2f %% with 95 %% confidence%s",
                   all.passed, all.n, 100 * all.fraction, 100 * all.lower95,
                   all.not_exercised ? ("; " + std::to_string(all.not_exercised) + " exercised none").c_str() : "");
    std::fprintf(own_stdout(), ")\nstatistics: %.2f s (%.0f runs/s on %s); total %.2f s\n", r.stats_seconds,
                r.stats_seconds > 0 ? double(r.summary.runs) / r.stats_seconds : 0.0, workers_text(plan).c_str(), r.total_seconds);
    std::fflush(own_stdout());
    if (strict && all.passed < all.n) {
      // --strict: one line naming what failed; the campaign folder is written and stays.
      std::string failed;
      for (const PassStat& p : r.summary.requirements)
        if (p.name != "pass" && p.passed < p.n) failed += (failed.empty() ? "" : ", ") + p.name + " " + std::to_string(p.n - p.passed);
      const std::size_t not_ok = r.summary.runs - r.summary.ok;
      if (not_ok) failed += (failed.empty() ? "" : ", ") + std::string("not ok ") + std::to_string(not_ok);
      throw std::runtime_error("--strict: " + std::to_string(all.n - all.passed) + " of " + std::to_string(all.n) +
                               " runs fail (" + failed + "); see " + r.out + "/index.html");
    }
    return 0;
  });
}

#if MARSADCS_HAVE_MPI
// Under mpirun / srun: rank 0 makes the plan from the options (reads the campaign file, checks
// the output folder) and sends it to every rank as text; when every rank is ready, rank 0 runs
// the campaign with the ranks doing the runs and the worst runs.
int run_mc_mpi(const McOptions& o) {
  MpiCampaign mpi;
  std::optional<McPlan> plan;
  std::exception_ptr error;
  std::string text;
  if (mpi.rank() == 0) {
    try {
      plan = plan_from(o);
      if (!o.draw) {
        check_mc_plan(*plan);
        simulate_nominal(*plan);  // a failing run 0 stops every rank before any run
      }
      text = plan_to_text(*plan);
    } catch (...) {
      error = std::current_exception();
    }
  }
  text = mpi.share(text);  // empty when rank 0 could not make the plan
  if (mpi.rank() != 0 && !text.empty()) {
    try {
      plan = plan_from_text(text);
    } catch (...) {
      error = std::current_exception();
    }
  }
  if (!mpi.agree(error)) return 2;  // rank 0 says why
  if (o.draw) return mpi.rank() == 0 ? print_draw(*plan, *o.draw) : 0;
  if (mpi.rank() != 0) {
    install_stop_handlers();
    try {
      mpi.work(plan_batch(*plan));
      mpi.render_jobs(*plan);
    } catch (const Interrupted& e) {
      // mpirun ended the job: rank 0 or mpirun says why. mpirun kills every rank as soon as one
      // exits non-zero: hold back so that rank 0 (its stop deadline is 0.5 s) removes the
      // campaign's temporary folder first.
      std::this_thread::sleep_for(std::chrono::milliseconds(700));
      return 128 + e.signal;
    } catch (const std::exception& e) {
      throw std::runtime_error("rank " + std::to_string(mpi.rank()) + ": " + e.what());
    }
    return 0;
  }
  McParts parts;
  parts.stats = [&](const RunBatch& b, const RunsProgress& p) { return mpi.stats(b, p); };
  parts.renders = [&](const McPlan& p, std::vector<Task> local, const std::vector<WorstJob>& jobs, const RunProgress& say) {
    return mpi.renders(p, std::move(local), jobs, say);
  };
  plan->ranks = mpi.size();
  const int rc = run_plan(*plan, parts, o.strict);
  if (rc == 0) std::fprintf(stderr, "marsadcs mc: envelopes reduced over %d ranks in %.2f ms (%zu bytes per rank)\n", mpi.size(),
               1e3 * mpi.reduce_seconds(), campaign_envelopes(plan_batch(*plan)).bytes());
  return rc;
}
#endif

int run_mc_command(const McOptions& o) {
  if (const int ranks = launcher_world_size(); ranks > 0) {
#if MARSADCS_HAVE_MPI
    return run_mc_mpi(o);
#else
    if (ranks > 1)
      throw InputError("this marsadcs was built without MPI, so its " + std::to_string(ranks) +
                       " processes cannot share one campaign: install Open MPI (apt-get install libopenmpi-dev "
                       "openmpi-bin, or scripts/setup.sh) and rebuild, or run mc without mpirun (--jobs N)");
#endif
  }
  const McPlan plan = plan_from(o);
  if (o.draw) return print_draw(plan, *o.draw);
  if (slurm_without_launcher())
    std::fprintf(stderr, "marsadcs mc: note: inside Slurm job %s but not started by srun: one process with %d thread%s on "
                         "this node; use `srun marsadcs mc ...` (or mpirun) to spread the runs over the allocation's ranks\n",
                 std::getenv("SLURM_JOB_ID"), plan.jobs, plan.jobs == 1 ? "" : "s");
  return run_plan(plan, McParts{}, o.strict);
}

const RegisterCommand reg{84, "mc", "Monte Carlo campaign: draw dispersed scenarios, run them, write runs.csv, summary.csv, plots, worst runs and DIR/index.html.",
                          "--scenario assets/scenarios/paper_mc.toml --runs 200 --out mc", bind, run_mc_command};

}  // namespace
}  // namespace marsadcs::app::cmd_mc
