#include "pipeline/compare.hpp"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <thread>

#include "engine/types.hpp"
#include "io/files.hpp"
#include "io/run_folder.hpp"

namespace fs = std::filesystem;

namespace marsadcs {

namespace {

// What one side contributes: its metrics and the relative paths of its files.
struct Side {
  std::vector<NamedMetric> metrics;
  std::set<std::string> files;
};

Side load_side(const std::string& dir, FolderKind kind) {
  Side s;
  if (kind == FolderKind::run) {
    ReportModel m = load_report_model(dir);
    s.metrics = run_metrics(m);
    s.files = std::move(m.files);
    return s;
  }
  s.metrics = campaign_metrics((fs::path(dir) / "summary.csv").string());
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
  m.images = compare_images_of(plan, names, in_base, in_new, m.tolerances.images, folder.path());
  throw_if_stopped();
  write_atomically((fs::path(folder.path()) / "index.html").string(), [&](std::ostream& o) { o << compare_html(m); });
  folder.commit();
  return m;
}

}  // namespace marsadcs
