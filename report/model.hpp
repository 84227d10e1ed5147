#pragma once
/// The report model: everything the HTML page shows, built by `run` from what it holds in memory
/// (pipeline/run.cpp) or read from a run folder by one loader (`marsadcs report`), so that the
/// page itself (report_html) is a pure function of plain data and never reads the disk.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "analysis/analysis.hpp"

namespace marsadcs {

struct ReportModel {
  RunAnalysis analysis;                            // trajectories, metrics, checks (analyse_run)
  Provenance provenance;                           // provenance.toml
  std::map<Case, RenderInfo> render;               // CASE/render.toml of each rendered case
  std::map<Case, std::vector<std::string>> plots;  // plot file names in display order
  std::set<std::string> files;                     // every path in the folder (folders too), relative ("sun/sun.mp4")
  std::string scenario_sha256;                     // of scenario.toml, "" when absent
  // The axes geometry beside each listed plot ("sun/plots/u.png" -> the text of sun/plots/u.json,
  // render/plots/plots.hpp), for the page's time cursors; plots without one get no cursor.
  std::map<std::string, std::string> plot_geometry;
  bool has(const std::string& rel) const { return files.count(rel) > 0; }
};

/// Reads the run folder: analysis, provenance, render infos, plot lists (plots.txt, else the
/// folder's PNGs by name) and the list of files. InputError naming a missing or malformed file.
ReportModel load_report_model(const std::string& run_dir);

}  // namespace marsadcs
