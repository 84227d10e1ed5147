#include "io/build_info.hpp"
#include "mc/page.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include "engine/modes.hpp"
#include "process/files.hpp"
#include "io/run_folder.hpp"
#include "mc/figures.hpp"
#include "report/html.hpp"
#include "analysis/number_format.hpp"
#include "io/trajectory_csv.hpp"
#include "render/plots/plot_table.hpp"

namespace marsadcs {

namespace {

// The caption (and alt text) of a campaign figure: its row of the plot table.
std::string figure_caption(const std::string& f) {
  const PlotRow* row = plot_row(f);
  return row ? row->caption : f;
}

std::string num(double x, int decimals = 3) { return reader_number(x, decimals); }

// A JSON number (shortest round-trip; null when not finite).
std::string json_double(double v) { return std::isfinite(v) ? format_double(v) : "null"; }

std::string pct(double f, int decimals = 1) { return reader_number(100.0 * f, decimals) + " %"; }

std::string unit_of(const MetricInfo& m) { return std::string(m.unit) == "-" ? "" : std::string(" ") + m.unit; }

// A requirement of the table (HTML): what is bounded, and the bound.
struct RequirementText {
  std::string what, bound;
};

RequirementText requirement_text(const Campaign& c, const PassStat& p, const MetricInfo* m) {
  if (!m) return {"all requirements", "every requirement the run exercised"};
  if (m->metric == Metric::in_spec_fraction)
    return {"in spec (both bounds of the current mode)", "&ge; " + pct(p.bound) + " of the counted time"};
  if (m->mode == Mode::none)
    return {html_escape(m->name), (p.at_least ? "&ge; " : "&le; ") + num(p.bound) + html_escape(unit_of(*m))};
  const ModeBounds& b = *c.mode_bounds[std::size_t(m->mode)];
  const bool accuracy = m->metric == mode_metric(m->mode, ModeMetric::accuracy_fraction);
  const std::string mode = html_escape(mode_info(m->mode).short_label);
  return {mode + (accuracy ? " accuracy: pointing error &le; " + num(b.accuracy_deg) + " deg"
                           : " stability: rate error &le; " + num(b.stability_deg_s, 4) + " deg/s"),
          "&ge; " + pct(p.bound) + " of the counted time (from " + num(b.settle_allowance_s, 0) + " s after each switch)"};
}

// The link to the rendered run that misses requirement k by the most (the last row, all
// requirements: the first rendered failing run).
std::string worst_link(const McPageInput& in, std::size_t k) {
  const Campaign& c = in.plan->campaign;
  std::optional<long> best;
  double most = -1.0;
  for (long run : in.worst) {
    const RunRow& r = (*in.rows)[std::size_t(run - 1)];
    const std::optional<double> miss =
        k < c.requirements.size() ? requirement_miss(c, r, k)
                                  : (run_exercised(c, r) && !r.pass ? std::optional<double>(0.0) : std::nullopt);
    if (miss && (!best || *miss > most || (*miss == most && run < *best))) best = run, most = *miss;
    if (best && k >= c.requirements.size()) break;
  }
  if (!best) return in.worst.empty() ? "none rendered" : "none among the rendered";
  return "<a href=\"" + CampaignLayout::worst_dir(*best, in.summary->runs) + "/\">run " + std::to_string(*best) + "</a>";
}

// " (pass)", " (fails settle_s, gmo_accuracy_fraction)", or " (exercised no requirement)".
std::string verdict_text(const Campaign& c, const RunRow& r) {
  if (r.pass) return " (pass)";
  if (!run_exercised(c, r)) return " (exercised no requirement)";
  std::string fails;
  for (std::size_t k = 0; k < c.requirements.size(); ++k)
    if (requirement_miss(c, r, k)) fails += (fails.empty() ? "" : ", ") + html_escape(c.requirements[k].metric);
  return " (fails " + (fails.empty() ? std::string("the run") : fails) + ")";
}

std::string campaign_command(const McPlan& plan) {
  return "marsadcs mc --scenario " + shell_word(plan.campaign.source) + " --seed " + std::to_string(plan.seed);
}

}  // namespace

std::string campaign_points_script(const McPageInput& in, const std::string& scatter_geometry) {
  const Metric m = deciding_metric(*in.summary);
  const MetricInfo& mi = metric_info(m);
  std::string o = "// The campaign page's scatter points (marsadcs mc): run, drawn values, deciding metric.\n"
                  "window.marsadcsCampaign = {\"scatter\":{\"png\":\"plots/scatter.png\",\"geometry\":" +
                  scatter_geometry + "},\"command\":" + json_string(campaign_command(*in.plan)) + ",\"metric\":" +
                  json_string(mi.name) + ",\"points\":[";
  const auto& rows = *in.rows;
  bool first = true;
  const std::optional<std::size_t> q = axis_requirement(in.plan->campaign, m);
  for (std::size_t i : scatter_rows(rows, m, q)) {
    const RunRow& r = rows[i];
    std::string text = q ? std::string(r.req[*q] ? "meets " : "misses ") + metric_info(m).name : "";
    for (const auto& [metric, st] : in.summary->metrics)
      if (const auto v = r.metrics.get(metric))
        text += std::string(text.empty() ? "" : ", ") + metric_info(metric).name + " " + num(*v) + unit_of(metric_info(metric));
    o += std::string(first ? "" : ",") + "{\"run\":" + std::to_string(r.run) + ",\"x\":[";
    for (std::size_t k = 0; k < r.values.size(); ++k) o += (k ? "," : "") + json_double(r.values[k]);
    o += "],\"y\":" + json_double(*r.metrics.get(m)) + ",\"text\":" + json_string(text);
    const bool worst = std::find(in.worst.begin(), in.worst.end(), r.run) != in.worst.end();
    if (worst) o += ",\"folder\":" + json_string(CampaignLayout::worst_dir(r.run, in.summary->runs));
    o += "}";
    first = false;
  }
  return o + "]};\n";
}

std::string campaign_html(const McPageInput& in) {
  const McPlan& plan = *in.plan;
  const Campaign& c = plan.campaign;
  const CampaignSummary& s = *in.summary;
  const auto& rows = *in.rows;
  std::ostringstream o;
  o << page_head("marsadcs campaign: " + std::to_string(s.runs) + " runs");
  const PassStat& all = s.requirements.back();
  o << "<header class=\"hero\"><div class=\"wrap\">\n<p class=\"kicker\">marsadcs Monte Carlo campaign</p>\n"
       "<h1>" << s.runs << " dispersed runs, case " << html_escape(case_title(plan.kase)) << "</h1>\n"
       "<p class=\"lede\">Campaign file " << html_escape(c.source) << ", seed " << plan.seed
    << ". Run 0 is the nominal scenario; runs 1 .. " << s.runs
    << " draw every dispersed key from its own stream, so run I depends only on (seed, I): "
       "<code>" << html_escape(campaign_command(plan)) << " --draw I</code> prints its scenario.</p>\n<div class=\"cards\">\n";
  auto card = [&](const std::string& cls, const std::string& label, const std::string& value, const std::string& sub) {
    o << card_html(cls, label, value, sub);
  };
  if (!c.requirements.empty())
    card(all.passed == all.n ? "pass" : "fail", "All requirements", pct(all.fraction),
         "of " + std::to_string(all.n) + " runs, at least " + pct(all.lower95) + " with 95 % confidence" +
             (all.not_exercised ? "; " + std::to_string(all.not_exercised) + " exercised none" : ""));
  card("", "Runs", std::to_string(s.runs), std::to_string(s.ok) + " ok, " + std::to_string(s.runs - s.ok) + " diverged or failed");
  card("", "Statistics part", num(in.stats_seconds, 2) + " s",
       num(in.stats_seconds > 0 ? double(s.runs) / in.stats_seconds : 0.0, 0) + " runs/s on " + workers_text(plan));
  o << "</div></div></header>\n<main>\n";

  // Requirements.
  o << "<section id=\"requirements\"><h2>Requirements</h2>\n";
  if (c.requirements.empty()) {
    o << "<p>The campaign file has no <code>[requirements]</code>: statistics only.</p>\n";
  } else {
    o << "<p>A run passes a whole-run requirement when its metric does not exceed the maximum, a per-mode requirement "
         "when the share of the mode's counted time (after each switch's settle allowance) within the bound is at "
         "least the required share. A run that counted no time in a mode with a requirement did not "
         "<em>exercise</em> it: it is counted apart and left out of that requirement's pass rate, which is over the "
         "runs that exercised it. A run that diverged exercised and failed every requirement. A run passes all "
         "requirements when it met every requirement it exercised; a run that exercised none is counted apart. The "
         "lower bound is the one-sided 95 % Clopper-Pearson bound over the exercised runs: with 95 % confidence the "
         "true pass probability is at least that. The worst run is the rendered run that misses the requirement by "
         "the most."
      << (std::any_of(c.requirements.begin(), c.requirements.end(),
                      [](const Requirement& r) { return r.at_least && r.metric != "in_spec_fraction"; })
              ? " A budget's <code>[requirements.mission]</code> bound is a minimum: the run passes when its metric "
                "is at least the bound."
              : "")
      << "</p>\n<div class=\"table-wrap\"><table class=\"checks\"><thead><tr><th>requirement</th>"
         "<th>bound</th><th>pass rate (exercised)</th><th>not exercised</th><th>worst run</th></tr></thead><tbody>\n";
    for (std::size_t k = 0; k < s.requirements.size(); ++k) {
      const PassStat& p = s.requirements[k];
      const MetricInfo* m = p.metric.empty() ? nullptr : find_metric(p.metric);
      const RequirementText t = requirement_text(c, p, m);
      o << "<tr><th>" << t.what << "</th><td>" << t.bound << "</td><td>"
        << (p.n ? pct(p.fraction) + " of " + std::to_string(p.n) + " (&ge; " + pct(p.lower95) + " at 95 %)"
                : std::string("none exercised"))
        << "</td><td>" << p.not_exercised << "</td><td>" << worst_link(in, k)
        << "</td></tr>\n";
    }
    o << "</tbody></table></div>\n";
  }
  o << "</section>\n";

  // Dispersions: requested beside drawn.
  o << "<section id=\"dispersions\"><h2>Dispersions: requested and drawn</h2>\n";
  if (c.dispersions.empty()) {
    o << "<p>Nothing is dispersed: every run is the nominal scenario.</p>\n";
  } else {
    o << "<p>Drawn values over the " << s.runs << " runs, so it can be seen that every dispersion reached the runs "
         "(file units: deg, deg/s, km, kg m<sup>2</sup>).</p>\n<div class=\"table-wrap\"><table><thead><tr><th>column</th>"
         "<th>requested</th><th>drawn mean</th><th>drawn std</th><th>drawn min</th><th>drawn max</th></tr></thead><tbody>\n";
    std::size_t col = 0;
    for (const Dispersion& d : c.dispersions)
      for (int i = 0; i < d.components; ++i, ++col) {
        std::vector<double> v;
        for (const RunRow& r : rows) v.push_back(r.values[col]);
        const SummaryStats st = summarize(v);
        o << "<tr><th><code>" << html_escape(d.column(i)) << "</code></th><td>" << (i == 0 ? html_escape(d.requested) : "")
          << "</td><td>" << num(st.mean, 4) << "</td><td>" << (st.n > 1 ? num(st.std, 4) : "n/a") << "</td><td>" << num(st.min, 4) << "</td><td>"
          << num(st.max, 4) << "</td></tr>\n";
      }
    o << "</tbody></table></div>\n";
  }
  o << "</section>\n";

  // Statistics.
  o << "<section id=\"statistics\"><h2>Statistics</h2>\n<p>Over the runs where the metric is defined (n); percentiles "
       "interpolate linearly between order statistics (type 7). Also in <a href=\"summary.csv\">summary.csv</a>; every "
       "run in <a href=\"runs.csv\">runs.csv</a>.</p>\n<div class=\"table-wrap\"><table><thead><tr><th>metric</th><th>n</th>"
       "<th>mean</th><th>std</th><th>min</th><th>p05</th><th>p50</th><th>p95</th><th>p99</th><th>max</th></tr></thead><tbody>\n";
  for (const auto& [m, st] : s.metrics) {
    const MetricInfo& mi = metric_info(m);
    o << "<tr><th title=\"" << html_escape(mi.description) << "\">" << subscripts(mi.label) << html_escape(unit_of(mi).empty() ? "" : " [" + std::string(mi.unit) + "]")
      << "</th><td>" << st.n << "</td>";
    for (double v : {st.mean, st.std, st.min, st.p05, st.p50, st.p95, st.p99, st.max})
      o << "<td>" << (!st.n ? "-" : std::isfinite(v) ? num(v) : "n/a") << "</td>";  // std of one run: n/a
    o << "</tr>\n";
  }
  o << "</tbody></table></div>\n</section>\n";

  // Plots.
  o << "<section id=\"plots\"><h2>Plots</h2>\n";
  for (const std::string& f : in.plots) {
    const std::string alt = figure_caption(f);
    o << "<figure class=\"wide\"><a href=\"plots/" << f << "\"><img src=\"plots/" << f << "\" alt=\"" << html_escape(alt)
      << "\" loading=\"lazy\"></a><figcaption>" << html_escape(alt) << "</figcaption></figure>\n";
  }
  o << "</section>\n";

  // Worst runs.
  o << "<section id=\"worst\"><h2>Worst runs</h2>\n";
  if (in.worst.empty()) {
    o << "<p>No worst runs rendered (<code>--worst 0</code>, or no run completed).</p>\n";
  } else {
    o << "<p>Failing runs first, then the longest settling time. Each folder holds the drawn scenario, its trajectory, "
         "plots, key frames" << (plan.frames ? " and video" : "") << ".</p>\n<div class=\"grid frames\">\n";
    const std::string cname = case_name(plan.kase);
    for (long run : in.worst) {
      const RunRow& r = rows[std::size_t(run - 1)];
      const std::string dir = CampaignLayout::worst_dir(run, s.runs) + "/";
      const auto settle = r.metrics.get(Metric::settle_s);
      o << "<figure><a href=\"" << dir << cname << "/plots/summary.png\"><img src=\"" << dir << cname
        << "/stills/settled.png\" alt=\"Run " << run << " at its settling time\" loading=\"lazy\"></a><figcaption>Run " << run
        << verdict_text(c, r) << ": settling " << (settle ? num(*settle, 1) + " s" : std::string("not settled"))
        << ". <a href=\"" << dir << "scenario.toml\">scenario</a> &middot; <a href=\"" << dir << cname << "/" << cname
        << ".csv\">trajectory</a>";
      if (plan.frames) o << " &middot; <a href=\"" << dir << cname << "/" << cname << ".mp4\">video</a>";
      o << "</figcaption></figure>\n";
    }
    o << "</div>\n";
  }
  std::size_t bad = 0;
  for (const RunRow& r : rows) bad += r.metrics.status != RunStatus::ok;
  if (bad) {
    o << "<h3>Runs that diverged or failed</h3>\n<ul>\n";
    std::size_t shown = 0;
    for (const RunRow& r : rows)
      if (r.metrics.status != RunStatus::ok && shown++ < 20)
        o << "<li>Run " << r.run << " (" << status_name(r.metrics.status) << "): " << html_escape(r.metrics.error) << "</li>\n";
    if (bad > 20) o << "<li>... and " << bad - 20 << " more (status column of runs.csv)</li>\n";
    o << "</ul>\n";
  }
  o << "</section>\n</main>\n<footer><div class=\"wrap\">marsadcs " << html_escape(program_version())
    << " &middot; <code>" << html_escape(plan.command) << "</code></div></footer>\n";
  // The scatter plot's hover and click (report.js); without JavaScript the page is whole.
  if (std::find(in.plots.begin(), in.plots.end(), "scatter.png") != in.plots.end())
    o << "<script src=\"" << CampaignLayout::points_script() << "\"></script>\n<script src=\"" << kReportScript << "\"></script>\n";
  o << "</body>\n</html>\n";
  return o.str();
}

}  // namespace marsadcs
