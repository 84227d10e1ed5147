#include "io/build_info.hpp"
#include "mc/campaign_run.hpp"

#include "engine/demand.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <toml++/toml.h>
#include <thread>

#include "process/files.hpp"
#include "io/scenario_toml.hpp"
#include "io/sha256.hpp"
#include "io/toml_fields.hpp"
#include "mc/figures.hpp"
#include "mc/page.hpp"
#include "render/frames/video.hpp"
#include "report/html.hpp"

namespace fs = std::filesystem;

namespace marsadcs {

namespace {

using Clock = std::chrono::steady_clock;

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// The table a header line opens ("[dispersions]  # ..." -> "dispersions"), or "" for another line.
std::string table_of(const std::string& line) {
  const std::string t = trimmed(line.substr(0, line.find('#')));
  if (t.size() < 2 || t.front() != '[' || t.back() != ']' || t[1] == '[') return "";
  return trimmed(t.substr(1, t.size() - 2));
}

// Whether a line of a table sets key ("runs = 5", "runs=5 # ...").
bool sets_key(const std::string& line, const std::string& key) {
  const std::string t = trimmed(line);
  return t.compare(0, key.size(), key) == 0 && trimmed(t.substr(key.size())).rfind('=', 0) == 0;
}

}  // namespace

std::string campaign_text_as_run(const Campaign& c, long runs, std::uint64_t seed) {
  // A seed TOML cannot hold (above 2^63 - 1) stays as the file has it: provenance.toml's command has it.
  const bool set_runs = !c.has_runs || c.runs != runs;
  const bool set_seed = (!c.has_seed || c.seed != seed) && seed <= std::uint64_t(std::numeric_limits<std::int64_t>::max());
  if (!set_runs && !set_seed) return c.text;
  std::vector<std::string> lines;
  std::istringstream in(c.text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  const std::string runs_line = "runs = " + std::to_string(runs), seed_line = "seed = " + std::to_string(seed);
  std::string table;
  std::ptrdiff_t header = -1;
  bool runs_done = !set_runs, seed_done = !set_seed;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (const std::string t = table_of(lines[i]); !t.empty()) {
      table = t;
      if (t == "dispersions") header = std::ptrdiff_t(i);
    } else if (table == "dispersions") {
      if (set_runs && sets_key(lines[i], "runs")) lines[i] = runs_line, runs_done = true;
      if (set_seed && sets_key(lines[i], "seed")) lines[i] = seed_line, seed_done = true;
    }
  }
  std::vector<std::string> add;
  if (!runs_done) add.push_back(runs_line);
  if (!seed_done) add.push_back(seed_line);
  if (header >= 0) {
    lines.insert(lines.begin() + header + 1, add.begin(), add.end());
  } else if (!add.empty()) {
    lines.push_back("[dispersions]");
    lines.insert(lines.end(), add.begin(), add.end());
  }
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// A plan's case by its name ("mission", "sun", ...). Beside Case in namespace marsadcs (not the
// anonymous one) for the field walk's argument-dependent lookup.
static std::string to_toml_value(const Case& c) { return case_name(c); }
static void from_toml_value(const toml::node& n, Case& c) { c = case_from_name(n.value_or(std::string())); }

namespace {

// The plan's one field list, walked by plan_to_text and plan_from_text (io/toml_fields.hpp). The
// campaign travels as its file's text and source and is parsed again from them.
using M = McPlan;
const auto kPlanFields = std::tuple{
    TomlField{"campaign_text", nested(&M::campaign, &Campaign::text)},
    TomlField{"campaign_source", nested(&M::campaign, &Campaign::source)},
    TomlField{"case", &M::kase}, TomlField{"runs", &M::runs}, TomlField{"seed", &M::seed}, TomlField{"out", &M::out},
    TomlField{"jobs", &M::jobs}, TomlField{"ranks", &M::ranks}, TomlField{"worst", &M::worst},
    TomlField{"frames", &M::frames}, TomlField{"command", &M::command},
    TomlField{"width", nested(&M::frame, &FrameSize::width)}, TomlField{"height", nested(&M::frame, &FrameSize::height)},
    TomlField{"plot_width", nested(&M::plot, &FrameSize::width)},
    TomlField{"plot_height", nested(&M::plot, &FrameSize::height)},
    TomlField{"video_every_single", nested(&M::video, &VideoPlan::every_single)},
    TomlField{"video_every_mission", nested(&M::video, &VideoPlan::every_mission)},
    TomlField{"video_fps_single", nested(&M::video, &VideoPlan::fps_single)},
    TomlField{"video_fps_mission", nested(&M::video, &VideoPlan::fps_mission)}};

}  // namespace

std::string plan_to_text(const McPlan& plan) {
  std::ostringstream o;
  o << fields_to_toml(plan, kPlanFields);
  return o.str();
}

McPlan plan_from_text(const std::string& text) {
  const toml::table t = toml::parse(std::string_view(text), std::string_view("campaign plan"));
  McPlan plan;
  fields_from_toml(t, plan, kPlanFields, [](const char* key) {
    throw std::runtime_error(std::string("the campaign plan from rank 0 has no ") + key);
  });
  plan.campaign = parse_campaign(plan.campaign.text, plan.campaign.source, plan.kase.mission);
  return plan;
}

std::string workers_text(const McPlan& plan) {
  if (plan.ranks > 0) return std::to_string(plan.ranks) + (plan.ranks == 1 ? " MPI rank" : " MPI ranks");
  return std::to_string(plan.jobs) + (plan.jobs == 1 ? " job" : " jobs");
}

std::vector<long> worst_runs(const Campaign& c, const std::vector<RunRow>& rows, int k) {
  const double inf = std::numeric_limits<double>::infinity();
  // Per requirement, its failing ok runs, the largest miss first, ties by the lower run.
  std::vector<std::vector<std::pair<double, long>>> failing(c.requirements.size());
  for (std::size_t q = 0; q < c.requirements.size(); ++q) {
    for (const RunRow& r : rows)
      if (r.metrics.status == RunStatus::ok)
        if (auto miss = requirement_miss(c, r, q)) failing[q].emplace_back(*miss, r.run);
    std::stable_sort(failing[q].begin(), failing[q].end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  }
  std::vector<long> out;
  auto take = [&](long run) {
    if (int(out.size()) < k && std::find(out.begin(), out.end(), run) == out.end()) out.push_back(run);
  };
  // Round by round: each failing requirement's next worst run not already taken.
  std::vector<std::size_t> next(c.requirements.size(), 0);
  for (bool more = true; more && int(out.size()) < k;) {
    more = false;
    for (std::size_t q = 0; q < failing.size() && int(out.size()) < k; ++q) {
      auto& f = failing[q];
      while (next[q] < f.size() && std::find(out.begin(), out.end(), f[next[q]].second) != out.end()) ++next[q];
      if (next[q] < f.size()) take(f[next[q]++].second), more = true;
    }
  }
  // Then the other ok runs by settle_s, the longest first (unsettled: infinite), ties by run.
  std::vector<const RunRow*> ok;
  for (const RunRow& r : rows)
    if (r.metrics.status == RunStatus::ok) ok.push_back(&r);
  std::stable_sort(ok.begin(), ok.end(), [&](const RunRow* a, const RunRow* b) {
    return a->metrics.get(Metric::settle_s).value_or(inf) > b->metrics.get(Metric::settle_s).value_or(inf);
  });
  for (const RunRow* r : ok) take(r->run);
  return out;
}

void check_mc_plan(const McPlan& plan) {
  check_output_folder(plan.out, OutputKind::mc, {plan.campaign.source}, "--out");
  if (plan.frames && plan.worst > 0 && !ffmpeg_available())
    throw std::runtime_error("ffmpeg not found on PATH: install it (apt-get install ffmpeg), or add --no-frames "
                             "for worst runs without frames and videos");
}

Trajectory simulate_nominal(const McPlan& plan) {
  const std::string what = "run 0 (the nominal scenario, simulated before the dispersed runs): ";
  try {
    return simulate(plan.campaign.nominal, plan.kase);
  } catch (const SimulationError& e) {
    throw SimulationError(what + e.what() + "; no dispersed run was computed");
  } catch (const InputError& e) {
    throw InputError(what + e.what() + "; no dispersed run was computed");
  }
}

RunBatch plan_batch(const McPlan& plan) { return RunBatch{&plan.campaign, plan.kase, plan.seed, 1, plan.runs, plan.jobs}; }

void write_worst_run(const McPlan& plan, const WorstJob& job) {
  RunPlan rp;
  rp.scenario = draw_run(plan.campaign, plan.seed, std::uint64_t(job.run)).scenario;
  rp.cases = {plan.kase};
  rp.frame = plan.frame;
  rp.video = plan.video;
  rp.frames = plan.frames;
  rp.videos = plan.frames;
  const Trajectory tr = simulate(rp.scenario, plan.kase);
  const RunLayout L{job.dir};
  fs::create_directories(L.dir);
  write_trajectories(L, rp.scenario, {{plan.kase, tr}});
  plot_case(L, rp.scenario, plan.kase, tr);
  render_case(L, rp, plan.kase, tr);
}

Task worst_task(const McPlan& plan, const WorstJob& job) {
  const double frames = plan.frames ? campaign_duration(plan.campaign, plan.kase) / plan.video.every(plan.kase) : 0.0;
  return {"worst run " + std::to_string(job.run), [&plan, job] { write_worst_run(plan, job); }, 3.0 + frames};
}

std::string renders_progress_text(int done, int total, const std::vector<std::string>& running) {
  std::string names;
  for (const auto& r : running) names += (names.empty() ? "" : ", ") + r;
  return "mc: plots and worst runs " + std::to_string(done) + "/" + std::to_string(total) + " done" +
         (names.empty() ? "" : "; running: " + names);
}

CampaignRendersDone render_in_pool(const McPlan& plan, std::vector<Task> local, const std::vector<WorstJob>& jobs,
                                   const RunProgress& say) {
  for (const WorstJob& job : jobs) local.push_back(worst_task(plan, job));
  const auto done = run_tasks(std::move(local), std::max(1, plan.jobs), [&](int n, int total, const std::vector<std::string>& running) {
    if (say) say(renders_progress_text(n, total, running));
  });
  CampaignRendersDone out;
  for (const TaskResult& r : done) {
    out.stages.push_back({r.name, r.seconds});
    out.outputs[r.name] = r.output;
  }
  return out;
}

McResult run_mc(const McPlan& plan, const RunProgress& progress, const McParts& parts) {
  const auto t0 = Clock::now();
  auto say = [&](const std::string& text) {
    if (progress) progress(text);
  };
  McResult result;
  result.out = fs::path(plan.out).lexically_normal().string();
  check_mc_plan(plan);
  const Trajectory nominal = simulate_nominal(plan);

  // The statistics part, on threads or ranks (threads joined before anything forks).
  const Campaign& c = plan.campaign;
  auto ts = Clock::now();
  const BatchResult br = parts.stats(plan_batch(plan), [&](long done, long total) {
    const double dt = seconds_since(ts);
    say("mc: " + std::to_string(done) + "/" + std::to_string(total) + " runs (" +
        std::to_string(long(dt > 0 ? double(done) / dt : 0.0)) + " runs/s)");
  });
  result.stats_seconds = seconds_since(ts);
  result.summary = summarize_campaign(c, plan.kase, br.rows);
  result.worst = worst_runs(c, br.rows, plan.worst);

  OutputFolder folder(result.out, OutputKind::mc);
  const std::string dir = folder.path();
  in_output_folder(dir, result.out, [&] {
    write_atomically(dir + "/scenario.toml", [&](std::ostream& o) { o << campaign_text_as_run(c, plan.runs, plan.seed); });
    write_atomically(dir + "/" + CampaignLayout::runs_csv(), [&](std::ostream& o) { write_runs_csv(o, c, plan.kase, br.rows); });
    write_atomically(dir + "/" + CampaignLayout::summary_csv(), [&](std::ostream& o) { write_summary_csv(o, result.summary); });

    // Figures and worst runs in forked children (each its own GL context).
    const CampaignFigureInput fin{&c, plan.kase, &br.rows, &br.envelopes, &nominal.samples, plan.plot};
    const std::vector<NamedFigure> figs = campaign_figures(fin, result.summary);
    std::vector<std::string> plot_files;
    for (const auto& f : figs) plot_files.push_back(f.file);
    std::vector<Task> local;
    // The campaign plots hand back the scatter plot's axes geometry (its NAME.json text).
    const char* const kCampaignPlotsTask = "campaign plots";
    local.push_back({kCampaignPlotsTask, [&] {
                       for (const PlotFile& f : write_plot_files(figs, dir + "/" + CampaignLayout::plots_dir()))
                         if (f.file == "scatter.png") return f.geometry_json;
                       return std::string();
                     }, 1.0});
    std::vector<WorstJob> jobs;
    for (long run : result.worst) jobs.push_back({run, dir + "/" + CampaignLayout::worst_dir(run, plan.runs)});
    const CampaignRendersDone renders = parts.renders(plan, std::move(local), jobs, say);
    throw_if_stopped();

    std::vector<StageTime> stages = {{"statistics (" + std::to_string(plan.runs) + " runs)", result.stats_seconds}};
    stages.insert(stages.end(), renders.stages.begin(), renders.stages.end());
    const Provenance pv = make_provenance(c.source, c.text, plan.command, std::move(stages), seconds_since(t0));
    write_provenance(dir + "/" + RunLayout::provenance(), pv);
    McPageInput page{&plan, &br.rows, &result.summary, plot_files, result.worst, result.stats_seconds};
    const std::string html = campaign_html(page);
    write_atomically(dir + "/" + RunLayout::index(), [&](std::ostream& o) { o << html; });
    write_report_css(dir);
    if (std::find(plot_files.begin(), plot_files.end(), "scatter.png") != plot_files.end()) {
      const auto geometry = renders.outputs.find(kCampaignPlotsTask);
      MARSADCS_DEMAND(geometry != renders.outputs.end() && !geometry->second.empty(),
                      "the campaign plots task hands back the scatter plot's geometry");
      const std::string points = campaign_points_script(page, geometry->second);
      write_atomically(dir + "/" + CampaignLayout::points_script(), [&](std::ostream& o) { o << points; });
      write_report_js(dir);
    }
    folder.commit();
  });
  result.total_seconds = seconds_since(t0);
  return result;
}

}  // namespace marsadcs
