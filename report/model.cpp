#include "report/model.hpp"

#include <algorithm>
#include <filesystem>

#include "process/files.hpp"
#include "io/sha256.hpp"
#include "render/plots/plots.hpp"

namespace fs = std::filesystem;

namespace marsadcs {

ReportModel load_report_model(const std::string& run_dir) {
  const RunLayout L{run_dir};
  ReportModel m;
  m.analysis = analyse_run(run_dir);
  m.provenance = read_provenance(L.path(RunLayout::provenance()));
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(run_dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    m.files.insert(fs::relative(it->path(), run_dir, ec).generic_string());
  for (Case c : all_cases()) {
    if (auto r = read_render_info(L.path(RunLayout::render_info(c)))) m.render[c] = *r;
    std::vector<std::string> plots = read_lines(L.path(RunLayout::plots_list(c)));
    if (plots.empty()) {
      const std::string prefix = RunLayout::plots_dir(c) + "/";
      for (const std::string& f : m.files)
        if (f.starts_with(prefix) && f.ends_with(".png") && f.find('/', prefix.size()) == std::string::npos)
          plots.push_back(f.substr(prefix.size()));  // std::set: sorted by name
    }
    for (const std::string& f : plots) {
      const std::string png = RunLayout::plots_dir(c) + "/" + f, json = RunLayout::plots_dir(c) + "/" + geometry_file_for(f);
      if (m.has(png) && m.has(json)) m.plot_geometry[png] = read_file(L.path(json), "plot geometry");
    }
    if (!plots.empty()) m.plots[c] = plots;
  }
  if (m.has(RunLayout::scenario()))
    m.scenario_sha256 = sha256_hex(read_file(L.path(RunLayout::scenario()), "scenario"));
  return m;
}

}  // namespace marsadcs
