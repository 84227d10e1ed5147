#pragma once
/// The HTML mission report: DIR/index.html assembled from the report model of a run folder
/// (report/model.hpp: the analysis of its trajectories and the list of its files). Self-contained: relative links only, no
/// scripts, no network; the stylesheet is copied next to it. Only files that exist are linked.
#include <string>
#include <string_view>

#include "report/model.hpp"

namespace marsadcs {

/// Text with & < > " ' escaped for HTML.
std::string html_escape(std::string_view text);

/// The page as a string, a pure function of the model (files referenced relative to the run
/// folder; only files the model lists are linked).
std::string report_html(const ReportModel& m);

/// Writes DIR/index.html and DIR/report.css (assets/report.css, embedded at build time)
/// atomically from the model.
void write_report(const std::string& run_dir, const ReportModel& m);

/// DIR/report.css (assets/report.css, embedded at build time), for every page that uses it.
void write_report_css(const std::string& dir);

/// load_report_model, then the above. Returns the analysis (for the caller's summary of the checks).
RunAnalysis write_report(const std::string& run_dir);

}  // namespace marsadcs
