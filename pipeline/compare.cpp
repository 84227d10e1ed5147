#include "pipeline/compare.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <thread>

#include "analysis/metrics.hpp"
#include "engine/types.hpp"
#include "process/files.hpp"
#include "io/run_folder.hpp"
#include "pipeline/pool.hpp"
#include "render/plots/plots.hpp"
#include "report/html.hpp"

namespace fs = std::filesystem;

namespace marsadcs {

namespace {

// What one side contributes: its metrics, the relative paths of its files and, for a run, its
// report model (the trajectories the overlays draw).
struct Side {
  std::vector<NamedMetric> metrics;
  std::set<std::string> files;
  std::optional<ReportModel> model;
};

Side load_side(const std::string& dir, FolderKind kind) {
  Side s;
  if (kind == FolderKind::run) {
    s.model = load_report_model(dir);
    s.metrics = run_metrics(*s.model);
    s.files = s.model->files;
    return s;
  }
  s.metrics = campaign_metrics((fs::path(dir) / CampaignLayout::summary_csv()).string());
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    s.files.insert(fs::relative(it->path(), dir, ec).generic_string());
  return s;
}

void copy_into(const fs::path& from, const fs::path& to) {
  fs::create_directories(to.parent_path());
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

// Compares the pairs on `jobs` threads; for a changed pair writes the base, new and difference
// images where the page links them (image_copies), for a one-sided one the image it has.
std::vector<ImageComparison> compare_images_of(const ComparePlan& plan, const std::vector<std::string>& names,
                                               const std::set<std::string>& in_base,
                                               const std::set<std::string>& in_new, const DiffTolerance& tol,
                                               const std::string& out) {
  std::vector<ImageComparison> results(names.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next++) < names.size();) {
      const std::string& name = names[i];
      const fs::path b = fs::path(plan.base) / name, n = fs::path(plan.now) / name;
      const ImageCopies c = image_copies(name);
      ImageComparison& r = results[i];
      try {
        if (!in_base.count(name) || !in_new.count(name)) {
          r.pair.name = name;
          r.pair.status = in_base.count(name) ? PairStatus::missing_actual : PairStatus::missing_expected;
          copy_into(in_base.count(name) ? b : n, fs::path(out) / (in_base.count(name) ? c.base : c.now));
          continue;
        }
        r.pair = compare_png_files(name, b.string(), n.string(), tol, (fs::path(out) / c.diff).string(), 8,
                                   DiffWhen::different);
        if (r.pair.status != PairStatus::different) continue;
        r.figures = describe(r.pair.stats, tol);
        copy_into(b, fs::path(out) / c.base);
        copy_into(n, fs::path(out) / c.now);
      } catch (const std::exception& e) {
        r.pair.status = PairStatus::error;
        r.pair.message = e.what();
      }
      if (r.pair.status == PairStatus::within) r.figures = describe(r.pair.stats, tol);
    }
  };
  const int jobs = std::clamp(plan.jobs, 1, int(std::max<std::size_t>(1, names.size())));
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  return results;
}

// The pointing error of every controlled case both runs have, base grey under new in colour;
// each figure's case and file (relative to the page) are added to overlays.
std::vector<NamedFigure> overlay_figures(const ReportModel& base, const ReportModel& now,
                                         std::vector<CurveOverlay>& overlays) {
  std::vector<NamedFigure> out;
  for (const auto& [c, b] : base.analysis.cases) {
    const auto n = now.analysis.cases.find(c);
    if (c.is_free() || n == now.analysis.cases.end() || b.samples.empty() || n->second.samples.empty()) continue;
    Panel p;
    p.title = "Pointing error \u03a6, " + case_title(c) + ": base and new";
    p.x.label = "t [s]";
    p.y.label = "\u03a6 [deg]";
    p.y.scale = ScaleKind::log10;
    const auto curve = [](const std::vector<Sample>& samples, const char* label, Rgba color, float width) {
      Series s;
      s.label = label;
      s.color = color;
      s.width = width;
      for (const Sample& x : samples) {
        s.x.push_back(x.t);
        s.y.push_back(pointing_error_deg(x));
      }
      return s;
    };
    p.series.push_back(curve(b.samples, "base", {150, 150, 150, 255}, 3.0f));
    p.series.push_back(curve(n->second.samples, "new", {193, 68, 14, 255}, 1.5f));
    NamedFigure f;
    overlays.push_back({case_name(c), overlay_file(case_name(c))});
    f.file = fs::path(overlays.back().file).filename().string();
    f.figure.width = 1000;
    f.figure.height = 500;
    f.figure.panels.push_back(std::move(p));
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

CompareModel run_compare(const ComparePlan& plan) {
  const FolderKind kind = folder_kind(plan.base), kind_new = folder_kind(plan.now);
  if (kind != kind_new)
    throw InputError(plan.base + " is a " + folder_kind_name(kind) + " folder and " + plan.now + " a " +
                     folder_kind_name(kind_new) + " folder: compare two runs or two campaigns");
  check_output_folder(plan.out, OutputKind::compare, {plan.base, plan.now}, "--out");
  CompareModel m;
  m.kind = kind;
  m.base_dir = plan.base;
  m.new_dir = plan.now;
  m.frames = plan.frames;
  m.tolerances = plan.tolerances.empty() ? default_tolerances() : read_tolerances(plan.tolerances);
  m.image_rule = describe_rule(m.tolerances.images);
  m.base_provenance = read_provenance((fs::path(plan.base) / RunLayout::provenance()).string());
  m.new_provenance = read_provenance((fs::path(plan.now) / RunLayout::provenance()).string());
  const Side base = load_side(plan.base, kind), now = load_side(plan.now, kind);
  m.metrics = compare_metrics(base.metrics, now.metrics, m.tolerances);
  const auto scenario = [](const std::string& dir) {
    const std::string path = (fs::path(dir) / RunLayout::scenario()).string();
    return std::pair{read_file(path, "scenario"), path};
  };
  const auto [base_text, base_path] = scenario(plan.base);
  const auto [new_text, new_path] = scenario(plan.now);
  m.scenario = compare_scenarios(base_text, base_path, new_text, new_path);

  std::vector<std::string> names = images_to_compare(base.files, kind, plan.frames);
  const std::vector<std::string> new_names = images_to_compare(now.files, kind, plan.frames);
  const std::set<std::string> in_base(names.begin(), names.end()), in_new(new_names.begin(), new_names.end());
  for (const std::string& n : new_names)
    if (!in_base.count(n)) names.push_back(n);
  std::sort(names.begin(), names.end());

  install_stop_handlers();
  OutputFolder folder(plan.out, OutputKind::compare);
  if (base.model && now.model) {
    // Drawn in this process (its own GL context), before the image threads start: a forked child
    // of a process with threads can inherit a lock held by one of them (seen with ASan's allocator).
    const std::vector<NamedFigure> figs = overlay_figures(*base.model, *now.model, m.overlays);
    if (!figs.empty()) {
      const std::string dir = (fs::path(folder.path()) / fs::path(m.overlays.front().file).parent_path()).string();
      write_figures(figs, dir);
    }
  }
  m.images = compare_images_of(plan, names, in_base, in_new, m.tolerances.images, folder.path());
  throw_if_stopped();
  write_report_css(folder.path());
  write_atomically((fs::path(folder.path()) / "index.html").string(), [&](std::ostream& o) { o << compare_html(m); });
  folder.commit();
  return m;
}

}  // namespace marsadcs
