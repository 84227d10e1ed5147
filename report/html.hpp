#pragma once
/// The HTML mission report: DIR/index.html assembled from the report model of a run folder
/// (report/model.hpp: the analysis of its trajectories and the list of its files). Self-contained: relative links only, no
/// network; the stylesheet and the script are copied next to it. Only files that exist are linked.
/// The script only adds the time controls: without JavaScript the page shows all its content.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "report/model.hpp"

namespace marsadcs {

/// Text with & < > " ' escaped for HTML.
std::string html_escape(std::string_view text);

/// Plain text as a JSON string literal, safe inside a script: quotes and backslashes escaped,
/// '<' as \u003c (never "</script"), control characters dropped.
std::string json_string(std::string_view text);

// Parts shared by the pages that use report.css (the mission report, the campaign page).

/// Plain text with subscripts as HTML (escaped otherwise): "_{B/R}" (the plot labels' markup) and
/// "R_s" (one character) -> <sub>..</sub>; "b3" / "n2" / "r1" as a word -> b<sub>3</sub>.
std::string subscripts(std::string_view text);

/// From <!DOCTYPE html> to <body>: UTF-8, viewport, light and dark colours, the title (escaped)
/// and the stylesheet report.css next to the page.
std::string page_head(std::string_view title);

/// One summary card of a page's header: label, value and a note (escaped unless note_is_html).
std::string card_html(std::string_view cls, std::string_view label, std::string_view value, std::string_view note,
                      bool note_is_html = false);

/// A table; head and cells are HTML already (callers escape text). The first cell of a row is
/// its header (th scope=row).
struct Table {
  explicit Table(std::vector<std::string> h, std::string c = "") : head(std::move(h)), cls(std::move(c)) {}
  std::vector<std::string> head;
  std::string cls;  // the table's class ("" = none)
  std::vector<std::string> cell_cls;  // the class of column i's cells ("" or missing = none)
  std::vector<std::vector<std::string>> rows;
  std::string html() const;
};

/// A requirement verdict as the report's badge: met (pass), not met (fail), not exercised (n/a).
std::string verdict_badge(Verdict v);

/// The page as a string, a pure function of the model (files referenced relative to the run
/// folder; only files the model lists are linked).
std::string report_html(const ReportModel& m);

/// Writes DIR/index.html, DIR/report.css, DIR/report.js (assets/, embedded at build time) and
/// each case's CASE/CASE_timeline.js (report/timeline.hpp) atomically from the model.
void write_report(const std::string& run_dir, const ReportModel& m);

/// DIR/report.css (assets/report.css, embedded at build time), for every page that uses it.
void write_report_css(const std::string& dir);

/// The pages' script (assets/report.js, embedded at build time): the run report's time controls
/// and the campaign page's scatter hover. It only adds to a page; without it the page is whole.
inline constexpr const char* kReportScript = "report.js";
/// Writes DIR/report.js.
void write_report_js(const std::string& dir);

/// load_report_model, then the above. Returns the analysis (for the caller's summary of the checks).
RunAnalysis write_report(const std::string& run_dir);

}  // namespace marsadcs
