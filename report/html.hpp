#pragma once
/// The HTML mission report: DIR/index.html assembled from the files of a run folder
/// (RunLayout) and the analysis of its trajectories. Self-contained: relative links only, no
/// scripts, no network; the stylesheet is copied next to it. Only files that exist are linked.
#include <string>
#include <string_view>

#include "report/analysis.hpp"

namespace marsadcs {

/// Text with & < > " ' escaped for HTML.
std::string html_escape(std::string_view text);

/// The page as a string (files referenced relative to a.dir).
std::string report_html(const RunAnalysis& a, const Provenance& p);

/// Reads the run folder, writes DIR/index.html and DIR/report.css (assets/report.css, embedded
/// at build time) atomically. Returns the analysis (for the caller's summary of the checks).
RunAnalysis write_report(const std::string& run_dir);

}  // namespace marsadcs
