#include "html.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <tuple>
#include <vector>

#include "process/files.hpp"
#include "report/css_embedded.hpp"
#include "report/js_embedded.hpp"
#include "report/timeline.hpp"
#include "analysis/number_format.hpp"
#include "io/trajectory_csv.hpp"
#include "io/sha256.hpp"
#include "analysis/mode_requirements.hpp"
#include "engine/step/torques.hpp"
#include "render/plots/plot_table.hpp"

namespace fs = std::filesystem;

namespace marsadcs {

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += ch;
    }
  }
  return out;
}

std::string json_string(std::string_view text) {
  std::string o = "\"";
  for (char ch : text) {
    if (ch == '"' || ch == '\\') o += '\\';
    if (ch == '<')
      o += "\\u003c";
    else if (static_cast<unsigned char>(ch) >= 0x20)
      o += ch;
  }
  return o + "\"";
}

std::string subscripts(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const bool word_start = i == 0 || !std::isalnum(static_cast<unsigned char>(text[i - 1]));
    const bool next_digit = i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1]));
    const bool word_end = i + 2 >= text.size() || !std::isalnum(static_cast<unsigned char>(text[i + 2]));
    if (const std::size_t end = text.find('}', i); c == '_' && i + 1 < text.size() && text[i + 1] == '{' && end != text.npos) {
      out += "<sub>" + html_escape(text.substr(i + 2, end - i - 2)) + "</sub>";
      i = end;
    } else if (c == '_' && i + 1 < text.size()) {
      out += "<sub>" + html_escape(text.substr(i + 1, 1)) + "</sub>";
      ++i;
    } else if ((c == 'b' || c == 'n' || c == 'r') && word_start && next_digit && word_end) {
      out += std::string(1, c) + "<sub>" + text[i + 1] + "</sub>";
      ++i;
    } else {
      out += html_escape(text.substr(i, 1));
    }
  }
  return out;
}

std::string page_head(std::string_view title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         "<meta name=\"color-scheme\" content=\"light dark\">\n"
         "<title>" + html_escape(title) + "</title>\n"
         "<link rel=\"stylesheet\" href=\"" + RunLayout::css() + "\">\n</head>\n<body>\n";
}

std::string card_html(std::string_view cls, std::string_view label, std::string_view value, std::string_view note,
                      bool note_is_html) {
  return "<div class=\"card " + std::string(cls) + "\"><span class=\"label\">" + html_escape(label) +
         "</span><span class=\"value\">" + html_escape(value) + "</span><span class=\"sub\">" +
         (note_is_html ? std::string(note) : html_escape(note)) + "</span></div>\n";
}

std::string Table::html() const {
  std::ostringstream o;
  o << "<div class=\"table-wrap\"><table" << (cls.empty() ? "" : " class=\"" + cls + "\"") << "><thead><tr>";
  for (const auto& h : head) o << "<th scope=\"col\">" << h << "</th>";
  o << "</tr></thead><tbody>\n";
  for (const auto& r : rows) {
    o << "<tr>";
    for (std::size_t i = 0; i < r.size(); ++i) {
      const std::string c = i < cell_cls.size() && !cell_cls[i].empty() ? " class=\"" + cell_cls[i] + "\"" : "";
      o << (i == 0 ? "<th scope=\"row\"" + c + ">" : "<td" + c + ">") << r[i] << (i == 0 ? "</th>" : "</td>");
    }
    o << "</tr>\n";
  }
  o << "</tbody></table></div>\n";
  return o.str();
}

std::string verdict_badge(Verdict v) {
  const char* cls = v == Verdict::met ? "pass" : v == Verdict::not_met ? "fail" : "na";
  return std::string("<span class=\"badge ") + cls + "\">" + verdict_name(v) + "</span>";
}

namespace {

// Every number on the page goes through reader_number (analysis/number_format.hpp): at least 3
// significant digits, scientific notation for huge and tiny values, "not finite" for inf/NaN.
std::string num(double x, int decimals) { return reader_number(x, decimals); }

// With an explicit sign for differences ("+0.426").
std::string signed_num(double x, int decimals) { return (x > 0 ? "+" : "") + num(x, decimals); }

std::string opt_s(const std::optional<double>& v, int decimals = 1) {
  return v ? num(*v, decimals) : std::string("not settled");
}

// The header's settling times: "325 / 319 / 284 s" when all settled, "not settled / 319 s /
// 284 s" when some did not, "not settled" when none did.
std::string settling_card(const std::vector<std::optional<double>>& times) {
  bool all = true, none = true;
  for (const auto& t : times) (t ? none : all) = false;
  if (none) return "not settled";
  std::string text;
  for (const auto& t : times)
    text += (text.empty() ? "" : " / ") + (t ? num(*t, 0) + (all ? "" : " s") : std::string("not settled"));
  return all ? text + " s" : text;
}

std::string vec3(const Vec3& v, int decimals, double scale = 1.0) {
  return num(v[0] * scale, decimals) + " / " + num(v[1] * scale, decimals) + " / " + num(v[2] * scale, decimals);
}

const char* mode_label(Mode m) { return mode_info(m).short_label; }


std::string badge(CheckStatus s) {
  const char* cls = s == CheckStatus::pass ? "pass" : s == CheckStatus::fail ? "fail" : "na";
  return std::string("<span class=\"badge ") + cls + "\">" + check_status_name(s) + "</span>";
}

// Caption (HTML) and alternative text (plain: what the image shows, for a reader who cannot
// see it) of a plot file: its row of the plot table, the case's title before the alt text.
struct PlotText {
  std::string caption, alt;
};
PlotText plot_text(Case c, const std::string& file) {
  const std::string prefix = std::string(case_title(c)) + ": ";
  if (const PlotRow* row = plot_row(file)) return {row->caption, prefix + row->alt};
  const std::string stem = fs::path(file).stem().string();
  return {html_escape(stem), prefix + "plot " + stem};
}

// What a key frame shows, for its alternative text.
std::string key_frame_alt(Case c, const KeyFrame& f) {
  std::string label = f.label;
  if (!label.empty()) label[0] = char(std::tolower(static_cast<unsigned char>(label[0])));
  return std::string(case_title(c)) + ", " + label + " frame at t = " + reader_number(f.t, 0) +
         " s: Mars with both orbits and the craft, and a close-up of the nanosatellite with its body "
         "axes (solid) and the reference axes (dashed)";
}

// Per-mode accuracy and stability of every mode window, against the run's requirements
// ([requirements.MODE] or the defaults, README "Pointing requirements per mode"), so one run and a
// campaign speak the same language.
std::string mode_windows_html(const ModeRequirementMetrics& r, const ModeBoundsSet& bounds) {
  if (r.windows.empty()) return "";
  Table t{{"mode", "window [s]", "counted from [s]", "counted [s]", "settled after [s]", "pointing error p99 [deg]",
           "within bound", "rate error p99 [deg/s]", "within bound"}};
  auto share = [](const std::optional<double>& f) { return f ? num(100.0 * *f, 1) + " %" : std::string("&mdash;"); };
  auto opt = [](const std::optional<double>& v, int decimals) { return v ? num(*v, decimals) : std::string("&mdash;"); };
  for (const ModeWindow& w : r.windows) {
    const ModeBounds& b = *bounds[std::size_t(w.mode)];
    t.rows.push_back({mode_label(w.mode), num(w.t_switch, 0) + " &ndash; " + num(w.t_end, 0), num(w.t_count, 0),
                      num(w.stats.counted_s, 0), w.settle_s ? num(*w.settle_s, 0) : std::string("not settled"),
                      opt(w.stats.accuracy_p99_deg, 3), share(w.stats.accuracy_fraction) + " (&le; " + num(b.accuracy_deg, 2) + " deg)",
                      opt(w.stats.stability_p99_deg_s, 4),
                      share(w.stats.stability_fraction) + " (&le; " + num(b.stability_deg_s, 3) + " deg/s)"});
  }
  std::ostringstream o;
  o << "<h3>Pointing accuracy and stability per mode window</h3>\n<p>Each window from the switch into the mode to "
       "the next switch; counted from the mode's settle allowance on (the verdicts above give each mode's bounds): "
       "time-weighted p99 of the pointing and rate error and the share of the counted time within each bound; "
       "settled after = the time from the switch until both errors enter their bounds and stay there to the "
       "window's end (a window shorter than the allowance counts nothing).";
  if (r.in_spec_fraction) o << " In spec (both bounds) " << share(r.in_spec_fraction) << " of the counted time.";
  o << "</p>\n" << t.html();
  return o.str();
}


// A share against its required fraction: "99.8 % (&ge; 99 %, +0.8 pp)".
std::string share_vs(const std::optional<double>& share, double required) {
  if (!share) return "&mdash;";
  return num(100.0 * *share, 1) + " % (&ge; " + num(100.0 * required, 1) + " %, " + signed_num(100.0 * (*share - required), 1) +
         " pp)";
}

class Page {
 public:
  explicit Page(const ReportModel& m) : m_(m), a_(m.analysis), p_(m.provenance) {}

  std::string build() {
    head();
    hero();
    nav();
    o_ << "<main>\n";
    closing_section();
    verdict_section();
    scenario_section();
    gains_section();
    glance_section();
    for (Mode m : pointing_modes()) case_section(Case::single(m));
    mission_section();
    verification_section();
    provenance_section();
    o_ << "</main>\n";
    footer();
    return o_.str();
  }

 private:
  const ReportModel& m_;
  const RunAnalysis& a_;
  const Provenance& p_;
  std::ostringstream o_;

  bool exists(const std::string& rel) const { return m_.has(rel); }
  // The optional models beyond the paper: their rows and columns appear only when set.
  bool limited() const { return a_.scenario.max_torque.has_value(); }
  bool disturbed() const { return any_environment_torque(a_.scenario); }
  std::string limit_text() const { return vec3(*a_.scenario.max_torque, 3, 1e3); }
  const CaseAnalysis* kase(Case c) const {
    auto it = a_.cases.find(c);
    return it == a_.cases.end() ? nullptr : &it->second;
  }
  // The first render info of the run (renderer string, Mars map), if anything was rendered.
  std::optional<RenderInfo> render_info() const {
    for (const auto& [c, r] : m_.render)
      if (!r.renderer.empty()) return r;
    return std::nullopt;
  }
  std::string renderer() const {
    const auto r = render_info();
    return r ? r->renderer : "";
  }

  void head() { o_ << page_head("marsadcs report: LMO nanosatellite attitude control"); }

  void hero() {
    const Scenario& s = a_.scenario;
    o_ << "<header class=\"hero\"><div class=\"wrap\">\n"
          "<p class=\"kicker\">marsadcs mission report</p>\n"
          "<h1>Attitude control of a nanosatellite in low Mars orbit</h1>\n"
          "<p class=\"lede\">"
       << (s.control.law == ControlDesign::Law::pd_gyro ? "Reaction-wheel tracking control (PD with the gyroscopic and "
                                                          "feed-forward terms)"
                                                        : "PD control")
       << " on MRPs tracking Sun, nadir and GMO (communication) "
          "references, with autonomous mode switching (Savidge, <em>Attitude Dynamics and "
          "Control of a Nano-Satellite Orbiting Mars</em>). Scenario: "
       << html_escape(p_.scenario_source.empty() ? "unknown" : p_.scenario_source)
       << "; GMO secondary axis " << axis_name(s.modes.gmo_secondary_axis) << "; RK4 step "
       << num(s.dt, 0) << " s.</p>\n<div class=\"cards\">\n";
    // n/a checks (e.g. the paper's switch times for other orbits) neither pass nor fail.
    int met = 0, missed = 0;
    for (const ModeVerdict& m : a_.verdicts.modes) met += m.verdict == Verdict::met, missed += m.verdict == Verdict::not_met;
    const bool mission_missed = a_.verdicts.mission.verdict == Verdict::not_met;
    card(missed || mission_missed ? "fail" : "pass", "Requirements (modes met)",
         std::to_string(met) + " / " + std::to_string(a_.verdicts.modes.size()),
         (missed ? std::to_string(missed) + " not met" : std::string("every exercised mode met")) + "; mission in spec " +
             (a_.verdicts.mission.in_spec_fraction ? num(100.0 * *a_.verdicts.mission.in_spec_fraction, 1) + " %" : "n/a") +
             " (&ge; " + num(100.0 * a_.verdicts.mission.bound, 0) + " %)",
         true);
    const CheckTally n = tally(a_.checks);
    card(n.fail ? "fail" : "pass", "Paper and physics checks",
         std::to_string(n.pass) + " / " + std::to_string(n.pass + n.fail),
         (n.fail ? std::to_string(n.fail) + " failed" : std::string("checks passed")) +
             (n.not_applicable ? ", " + std::to_string(n.not_applicable) + " n/a" : ""));
    std::vector<std::optional<double>> times;
    std::string names;
    for (Mode m : pointing_modes())
      if (auto* k = kase(Case::single(m))) {
        times.push_back(k->metrics.settling_time);
        names += (names.empty() ? "" : " / ") + std::string(mode_info(m).short_label);
      }
    card("", "Paper's 95 % settling, " + names, settling_card(times),
         "3 T<sub>max</sub> = " + num(3 * a_.T_max, 0) + " s" +
             (limited() ? "; torque limit " + limit_text() + " mN m" : std::string()),
         true);
    card("", "Mode switches", std::to_string(a_.events.size()),
         a_.events.empty() ? std::string("none") : switch_list(), true);
    if (const ControlPlugin& law = a_.scenario.plugin; !law.path.empty())
      card("", "Control law (plug-in)", std::filesystem::path(law.path).filename().string(),
           "SHA-256 " + law.sha256.substr(0, 12) + "...");
    else
      card("", a_.scenario.control.law == ControlDesign::Law::pd_gyro ? "Gains (law pd_gyro)" : "PD gains (Eq. 29)",
           "P = " + num(a_.gains.P, 4) + " N m s", "K = " + num(a_.gains.K, 4) + " N m");
    o_ << "</div></div></header>\n";
  }

  std::string switch_list() const {
    std::string s;
    for (const auto& e : a_.events) s += (s.empty() ? "" : ", ") + num(e.t_located, 0);
    return "at " + s + " s";
  }

  void card(const std::string& cls, const std::string& label, const std::string& value,
            const std::string& note, bool note_is_html = false) {
    o_ << card_html(cls, label, value, note, note_is_html);
  }

  // The section links; one per pointing mode from the mode table (each case's section id is its
  // case_name).
  void nav() {
    o_ << "<nav class=\"toc\" aria-label=\"Sections\"><div class=\"wrap\">"
       << (a_.mission_close.empty() ? "" : "<a href=\"#closing\">Budgets</a>")
       << "<a href=\"#requirements\">Requirements</a><a href=\"#scenario\">Scenario</a><a href=\"#gains\">Gains</a>"
          "<a href=\"#glance\">At a glance</a>";
    for (Mode m : pointing_modes())
      o_ << "<a href=\"#" << case_name(Case::single(m)) << "\">" << mode_info(m).short_label << "</a>";
    o_ << "<a href=\"#mission\">Mission</a>"
          "<a href=\"#verification\">Verification</a><a href=\"#provenance\">Provenance</a>"
          "</div></nav>\n";
  }

  // The first screen, with budgets: "Does the mission close", one row per budget number (and any
  // other source's rows) with its [requirements.mission] bound and verdict.
  void closing_section() {
    const std::vector<MissionRow>& rows = a_.mission_close;
    if (rows.empty()) return;
    o_ << "<section id=\"closing\"><h2>Does the mission close</h2>\n<p>The mission's budgets (power, link, science, "
          "momentum) over the run ("
       << num(a_.lmo_period, 0) << " s per LMO orbit, " << num(kSolSeconds, 0)
       << " s per sol, each scaled from the run's totals), each held to its <code>[requirements.mission]</code> "
          "bound when the scenario gives one (README \"Power, the relay link and science time\").</p>\n";
    Table t{{"quantity", "value", "requirement", "verdict"}};
    for (const MissionRow& r : rows) {
      const std::string unit = r.unit == "-" ? "" : " " + r.unit;
      t.rows.push_back({html_escape(r.quantity), num(r.value, r.digits) + unit,
                        r.requirement ? (r.at_least ? "&ge; " : "&le; ") + num(*r.requirement, r.digits) + unit + " (<code>" + r.key + "</code>)"
                                      : std::string("&mdash;"),
                        r.pass ? verdict_badge(*r.pass ? Verdict::met : Verdict::not_met) : std::string("&mdash;")});
    }
    o_ << t.html() << "</section>\n";
  }

  // The first screen: one verdict per mode (met / not met / not exercised) with the value, the
  // bound and the margin, and why when not met; the mission's share of time in spec.
  void verdict_section() {
    const RunVerdicts& v = a_.verdicts;
    const bool file = a_.scenario.requirements.any();
    o_ << "<section id=\"requirements\"><h2>Requirements: one verdict per mode</h2>\n<p>"
       << (file ? "Held to the scenario's <code>[requirements.MODE]</code> and <code>[requirements.mission]</code> "
                  "(a mode or key it does not give takes the default)."
                : "The scenario gives no <code>[requirements]</code>: every mode is held to the defaults.")
       << " Defaults: settled within 600 s of each switch, then the pointing error within 1 deg and the rate error "
          "within 0.02 deg/s for 99 % of the counted time; the mission in spec 95 % of its counted time. A mode is "
          "judged over its windows in the mission, where it is flown as designed; the single-mode cases are "
          "acquisitions from the initial tumble, shown in the last column and not part of the verdict (README "
          "\"Pointing requirements per mode\").</p>\n";
    Table t{{"mode", "verdict", "requirement", "pointing error within bound", "rate error within bound",
             "worst settling in the mission [s]", "mission windows", "why", "acquisition from t = 0 (single-mode case)"}};
    for (const ModeVerdict& m : v.modes) {
      const ModeBounds& b = m.bounds;
      const std::string req = "&le; " + num(b.accuracy_deg, 2) + " deg, &le; " + num(b.stability_deg_s, 3) +
                              " deg/s, settled by " + num(b.settle_allowance_s, 0) + " s" + (m.from_file ? "" : " (default)");
      std::string settle = "&mdash;";
      if (m.windows)
        settle = (m.not_settled ? std::to_string(m.not_settled) + " of " + std::to_string(m.windows) + " not settled"
                                : num(*m.worst_settle_s, 0) + " (allowance " + num(b.settle_allowance_s, 0) + ", " +
                                      signed_num(*m.settle_margin_s(), 0) + ")");
      t.rows.push_back({mode_label(m.mode), verdict_badge(m.verdict), req,
                        share_vs(m.mission.accuracy_fraction, b.accuracy_fraction),
                        share_vs(m.mission.stability_fraction, b.accuracy_fraction), settle, std::to_string(m.windows),
                        m.reason.empty() ? (m.verdict == Verdict::not_exercised ? "no window as long as the allowance"
                                                                                  : std::string("&mdash;"))
                                         : html_escape(m.reason),
                        !m.acquisition_run          ? std::string("not run")
                        : m.acquisition_settle_s ? "settled after " + num(*m.acquisition_settle_s, 0) + " s"
                                                 : "not settled by " + num(m.acquisition_end_s, 0) + " s"});
    }
    const MissionVerdict& mv = v.mission;
    t.rows.push_back({"Mission", verdict_badge(mv.verdict),
                      "in spec &ge; " + num(100.0 * mv.bound, 1) + " % of the counted time" + (mv.from_file ? "" : " (default)"),
                      share_vs(mv.in_spec_fraction, mv.bound), "both bounds of the current mode", "&mdash;", "&mdash;",
                      mv.verdict == Verdict::not_met ? "the modes' windows above" : "&mdash;", "&mdash;"});
    o_ << t.html() << "</section>\n";
  }

  void scenario_section() {
    const Scenario& s = a_.scenario;
    o_ << "<section id=\"scenario\"><h2>Scenario as run</h2>\n"
          "<p>Two circular Mars orbits (Table 1 of the paper; inertial frame N with n<sub>2</sub> "
          "towards the Sun and n<sub>3</sub> the Mars pole), the LMO craft's inertia and initial "
          "attitude state (Eq. 2-3). The full scenario file is <a href=\""
       << RunLayout::scenario() << "\">" << RunLayout::scenario() << "</a>.</p>\n";
    Table orbits{{"Craft", "a [km]", "altitude [km]", "e [-]", "i [deg]", "&Omega; [deg]",
                  "&theta;<sub>0</sub> [deg]", "period [min]"}};
    for (auto [name, o, period] : {std::tuple{"LMO", &s.lmo, a_.lmo_period}, std::tuple{"GMO", &s.gmo, a_.gmo_period}})
      orbits.rows.push_back({name, num(o->radius, 2), num(o->radius - s.mars_radius, 2),
                             "0", num(o->inclination / kDeg, 2), num(o->raan / kDeg, 2),
                             num(o->theta0 / kDeg, 2), num(period / 60.0, 2)});
    o_ << "<h3>Orbits</h3>\n" << orbits.html();
    Table body{{"Quantity", "Value", "Unit"}};
    body.rows = {
        {"Inertia diag(I<sub>1</sub>, I<sub>2</sub>, I<sub>3</sub>)", vec3(s.inertia, 3), "kg m<sup>2</sup>"},
        {"Initial attitude &sigma;<sub>B/N</sub>(0)", vec3(s.sigma0_BN, 4), "-"},
        {"Initial rate &omega;<sub>B/N</sub>(0) in B", vec3(s.omega0_BN_B, 3, 1.0 / kDeg), "deg/s"},
        {"Mars &mu;", num(s.mu, 1), "km<sup>3</sup>/s<sup>2</sup>"},
        {"Mars radius", num(s.mars_radius, 2), "km"}};
    o_ << "<h3>Spacecraft</h3>\n" << body.html();
    Table rules{{"Rule", "Value", "Unit"}};
    rules.rows = {
        {"Sun pointing (R<sub>s</sub>)", "r<sub>LMO,2</sub> &gt; 0 (sunlit half)", ""},
        {"GMO pointing (R<sub>c</sub>)", "r<sub>LMO,2</sub> &le; 0 and &phi; &lt; " + num(s.modes.comm_angle / kDeg, 2), "deg"},
        {"Nadir pointing (R<sub>n</sub>)", "r<sub>LMO,2</sub> &le; 0 and &phi; &ge; " + num(s.modes.comm_angle / kDeg, 2), "deg"},
        {"GMO frame secondary axis", std::string("r<sub>2</sub> = &Delta;r &times; ") +
                                         axis_name(s.modes.gmo_secondary_axis) + " / |&hellip;|", ""},
        {"Integrator", "RK4, fixed step " + num(s.dt, 0) + ", torque held over each step", "s"},
        {"Mission duration", num(s.mission_duration, 0), "s"},
        {"Single-mode case duration", num(s.mode_duration, 0), "s"}};
    if (limited())
      rules.rows.push_back({"Actuator torque limit |u<sub>i</sub>| &le; (clipped per axis)", limit_text(), "mN m"});
    if (s.gravity_gradient)
      rules.rows.push_back({"Gravity-gradient torque", "3 &mu; / |R|<sup>5</sup> (R<sub>B</sub> &times; [I] "
                                                       "R<sub>B</sub>), at every RK4 stage", ""});
    if (s.disturbance_torque)
      rules.rows.push_back({"Constant disturbance torque L<sub>B</sub>", vec3(*s.disturbance_torque, 3, 1e6), "&micro;N m"});
    o_ << "<h3>Mode rules and simulation</h3>\n" << rules.html() << "</section>\n";
  }

  void gains_section() {
    const Scenario& s = a_.scenario;
    const bool rule = !s.control.K && !s.control.P;
    o_ << "<section id=\"gains\"><h2>Gains and linear response</h2>\n";
    if (!s.plugin.path.empty())
      o_ << "<p>Control law: the plug-in <code>" << html_escape(std::filesystem::path(s.plugin.path).filename().string())
         << "</code> (SHA-256 <code>" << s.plugin.sha256 << "</code>, loaded from <code>" << html_escape(s.plugin.path)
         << "</code>). The built-in PD law below, with the scenario's gains, was not used in this run.</p>\n";
    if (s.control.law == ControlDesign::Law::pd_gyro)
      o_ << "<p>Control law <code>pd_gyro</code> (Schaub &amp; Junkins' reaction-wheel tracking law): u<sub>B</sub> = "
            "&minus;K &sigma;<sub>B/R</sub> &minus; P &omega;<sub>B/R</sub> + [I](&omega;&#775;<sub>R/N</sub> &minus; "
            "&omega; &times; &omega;<sub>R/N</sub>) + &omega; &times; ([I<sub>RW</sub>] &omega; + [G<sub>s</sub>] "
            "h<sub>s</sub>): the paper's PD plus the gyroscopic term of the momentum on board and the reference's "
            "feed-forward. ";
    else
      o_ << "<p>" << (s.plugin.path.empty() ? "Control law: the built-in PD, " : "Built-in PD law: ")
         << "u<sub>B</sub> = &minus;K &sigma;<sub>B/R</sub> &minus; P &omega;<sub>B/R</sub> (Eq. 29). ";
    if (s.control.detumble_rate)
      o_ << "First the thrusters detumble the craft until |&omega;<sub>B/N</sub>| &lt; "
         << num(*s.control.detumble_rate / kDeg, 3) << " deg/s (wheels idle), then the law takes over. ";
    if (s.wheels && s.wheels->friction_compensation)
      o_ << "The motor commands compensate the wheels' friction model. ";
    if (s.wheels && s.wheels->null_time_constant)
      o_ << "Null-space management: the wheel speeds' part in the null space of [G<sub>s</sub>] is driven to its "
            "target with a time constant of "
         << num(*s.wheels->null_time_constant, 0)
         << " s, by motor torques in that null space (no torque on the body), within the headroom the body's "
            "command leaves. ";
    if (rule)
      o_ << "Design rule (Eq. 32-33): the largest decay time is T<sub>max</sub> = " << num(s.control.decay_time, 0)
         << " s, so P = 2 I<sub>max</sub> / T<sub>max</sub>; the largest damping ratio is &xi;<sub>max</sub> = "
         << num(s.control.damping, 0)
         << ", so K = P<sup>2</sup> / (&xi;<sub>max</sub><sup>2</sup> I<sub>min</sub>).";
    else
      o_ << "Explicit gains from the scenario file (the design rule is not used).";
    o_ << "</p>\n";
    const bool paper = a_.paper_control;
    Table g{{"Gain", "Value", "Unit", "Paper (Eq. 32-33)"}};
    g.rows = {{"P", num(a_.gains.P, 6), "N m s", paper ? num(1.0 / 6.0, 6) + " (1/6)" : "&mdash;"},
              {"K", num(a_.gains.K, 6), "N m", paper ? num(1.0 / 180.0, 6) + " (1/180)" : "&mdash;"}};
    o_ << g.html();
    Table ax{{"Axis", "I<sub>i</sub> [kg m<sup>2</sup>]", "T<sub>i</sub> [s]", "paper T<sub>i</sub> [s]",
              "&xi;<sub>i</sub> [-]", "paper &xi;<sub>i</sub> [-]", "&omega;<sub>n,i</sub> [rad/s]"}};
    for (int i = 0; i < 3; ++i)
      ax.rows.push_back({"b<sub>" + std::to_string(i + 1) + "</sub>", num(s.inertia[i], 3),
                         num(a_.axes.decay_time[i], 2),
                         paper ? num(a_.paper.decay_time[i], 0) : "&mdash;",
                         num(a_.axes.damping[i], 4),
                         paper ? num(a_.paper.damping[i], 4) : "&mdash;",
                         num(a_.axes.natural_frequency[i], 6)});
    o_ << "<h3>Per-axis closed loop (Eq. 30-31)</h3>\n"
          "<p>T<sub>i</sub> = 2 I<sub>i</sub> / P, &xi;<sub>i</sub> = P / &radic;(K I<sub>i</sub>), "
          "&omega;<sub>n,i</sub> = &radic;(K I<sub>i</sub>) / (2 I<sub>i</sub>).</p>\n"
       << ax.html() << "</section>\n";
  }

  std::vector<std::string> metric_cells(const CaseMetrics& m) const {
    std::vector<std::string> cells{opt_s(m.settling_time), num(m.initial_error_deg, 2),
                                   num(100 * m.peak_overshoot, 1), num(1e3 * m.peak_torque.maxCoeff(), 3),
                                   num(m.final_error_deg, 3), num(m.final_rate_error_deg_s, 4)};
    for (auto& cell : optional_cells(m)) cells.push_back(cell);
    return cells;
  }

  // Columns of the torque limit and the environment, when the scenario has them.
  std::vector<std::string> optional_heads() const {
    std::vector<std::string> h;
    if (limited()) h.push_back("time saturated [%]");
    if (disturbed()) h.insert(h.end(), {"peak |L<sub>i</sub>| [&micro;N m]", "steady-state error [deg]"});
    return h;
  }
  std::vector<std::string> optional_cells(const CaseMetrics& m) const {
    std::vector<std::string> c;
    if (limited()) c.push_back(num(100 * m.saturated_share, 1));
    if (disturbed()) c.insert(c.end(), {num(1e6 * m.peak_disturbance.maxCoeff(), 3), opt_s(m.steady_error_deg, 3)});
    return c;
  }

  void glance_section() {
    o_ << "<section id=\"glance\"><h2>Results at a glance</h2>\n<p>Metrics from the "
          "trajectories (not from images). The pointing error is the principal angle of [BR], "
          "4 atan |&sigma;<sub>B/R</sub>|; the 95 % settling time is when it last enters 5 % of its "
          "largest value; overshoot is the largest swing of a &sigma;<sub>B/R</sub> component past "
          "zero, in % of the largest |&sigma;<sub>B/R</sub>|. Mission: the initial acquisition, up "
          "to the first switch.</p>\n";
    if (limited())
      o_ << "<p>The torque is clipped per axis to the actuator limit; &ldquo;time saturated&rdquo; is the "
            "share of the time in which it clipped. Settling times are those with the limit.</p>\n";
    if (disturbed())
      o_ << "<p>The environment's torque (gravity gradient and/or the constant disturbance) acts "
            "beside the control; the steady-state error is the largest pointing error over the last "
            "T<sub>max</sub> = "
         << num(a_.T_max, 0) << " s of the window (any transient left included).</p>\n";
    Table t{{"Case", "95 % settling [s]", "initial error [deg]", "peak overshoot [%]",
             limited() ? "peak |u<sub>i</sub>| [mN m] (limit " + limit_text() + ")" : "peak |u<sub>i</sub>| [mN m]",
             "final error [deg]", "final rate error [deg/s]"}};
    for (auto& h : optional_heads()) t.head.push_back(h);
    for (Case c : all_cases())
      if (auto* k = c.is_free() ? nullptr : kase(c)) {
        std::vector<std::string> r{std::string("<a href=\"#") + case_name(c) + "\">" + case_title(c) + "</a>"};
        for (auto& cell : metric_cells(k->metrics)) r.push_back(cell);
        t.rows.push_back(r);
      }
    o_ << t.html() << "<p class=\"note\">Linear estimate: 3 T<sub>max</sub> = " + num(3 * a_.T_max, 0) + " s.</p>\n"
       << "</section>\n";
  }

  void metrics_table(const CaseMetrics& m) {
    Table t{{"Metric", "Value", "Unit"}};
    t.rows = {{"95 % settling time of the pointing error", opt_s(m.settling_time),
               "s (3 T<sub>max</sub> = " + num(3 * a_.T_max, 0) + " s)"},
              {"Initial / peak pointing error", num(m.initial_error_deg, 2) + " / " + num(m.peak_error_deg, 2), "deg"},
              {"Overshoot past zero, &sigma;<sub>1</sub> / &sigma;<sub>2</sub> / &sigma;<sub>3</sub>",
               vec3(m.overshoot, 1, 100.0), "% of max |&sigma;<sub>B/R</sub>|"},
              {"Peak torque |u<sub>1</sub>| / |u<sub>2</sub>| / |u<sub>3</sub>|", vec3(m.peak_torque, 3, 1e3),
               limited() ? "mN m (limit " + limit_text() + ")" : "mN m"},
              {"Final pointing error", num(m.final_error_deg, 3), "deg"},
              {"Final rate error |&omega;<sub>B/R</sub>|", num(m.final_rate_error_deg_s, 4), "deg/s"}};
    if (limited())
      t.rows.push_back({"Time with the torque limit clipping", num(100 * m.saturated_share, 1), "%"});
    if (disturbed()) {
      t.rows.push_back({"Peak disturbance torque |L<sub>1</sub>| / |L<sub>2</sub>| / |L<sub>3</sub>|",
                        vec3(m.peak_disturbance, 3, 1e6), "&micro;N m"});
      t.rows.push_back({"Steady-state pointing error (largest over the last T<sub>max</sub>)",
                        opt_s(m.steady_error_deg, 3), "deg"});
    }
    o_ << t.html();
  }

  // Video (with poster), key frames, plots and downloads of one case.
  void media(Case c) {
    const auto* k = kase(c);
    const std::string video = RunLayout::video(c), stills = RunLayout::stills_dir(c);
    std::string poster;
    if (k && !k->key_frames.empty() && exists(stills + "/" + k->key_frames.front().file))
      poster = stills + "/" + k->key_frames.front().file;
    if (exists(video)) {
      const auto it = m_.render.find(c);
      const RenderInfo* info = it == m_.render.end() ? nullptr : &it->second;
      o_ << "<figure class=\"video\"><video controls muted playsinline preload=\"metadata\""
         << (poster.empty() ? "" : " poster=\"" + poster + "\"") << "><source src=\"" << video
         << "\" type=\"video/mp4\">Your browser cannot play H.264 video; <a href=\"" << video
         << "\">download it</a>.</video><figcaption>Animation";
      if (info && info->every > 0)
        o_ << ": one frame every " << num(info->every, 0) << " s of simulated time, " << info->frames << " frames";
      o_ << ".</figcaption></figure>\n";
    } else if (!c.is_free()) {  // the torque-free case never has a video: no note for it
      o_ << "<p class=\"note\">No video in this run folder.</p>\n";
    }
    if (k) {
      std::string frames;
      for (const KeyFrame& f : k->key_frames)
        if (exists(stills + "/" + f.file))
          frames += "<figure><a href=\"" + stills + "/" + f.file + "\"><img src=\"" + stills + "/" +
                    f.file + "\" alt=\"" + html_escape(key_frame_alt(c, f)) +
                    "\" loading=\"lazy\"></a><figcaption>" + html_escape(f.label) +
                    ", t = " + num(f.t, 0) + " s" + "</figcaption></figure>\n";
      if (!frames.empty()) o_ << "<h3>Key frames</h3>\n<div class=\"grid frames\">\n" << frames << "</div>\n";
    }
    plots(c, c.mission ? "mode_timeline.png" : "");
    o_ << "<p class=\"downloads\">";
    if (exists(RunLayout::csv(c)))
      o_ << "<a class=\"button\" href=\"" << RunLayout::csv(c) << "\">Trajectory CSV</a>";
    if (c.mission && exists(RunLayout::events()))
      o_ << "<a class=\"button\" href=\"" << RunLayout::events() << "\">Switch events CSV</a>";
    if (exists(RunLayout::aem(c)))
      o_ << "<a class=\"button\" href=\"" << RunLayout::aem(c) << "\" title=\"CCSDS attitude ephemeris message (KVN)\">Attitude (CCSDS AEM)</a>";
    if (exists(RunLayout::oem(c)))
      o_ << "<a class=\"button\" href=\"" << RunLayout::oem(c) << "\" title=\"CCSDS orbit ephemeris message (KVN)\">Orbits (CCSDS OEM)</a>";
    if (exists(video)) o_ << "<a class=\"button\" href=\"" << video << "\">Video (MP4)</a>";
    if (exists(RunLayout::frames_dir(c))) o_ << "<a class=\"button\" href=\"" << RunLayout::frames_dir(c) << "/\">Animation frames (PNG)</a>";
    o_ << "</p>\n";
  }

  // One plot of a case as a linked figure with its caption (the summary grid full width).
  static std::string plot_figure(Case c, const std::string& f) {
    const std::string rel = RunLayout::plots_dir(c) + "/" + f;
    const PlotText text = plot_text(c, f);
    return "<figure" + std::string(f == "summary.png" ? " class=\"wide\"" : "") + "><a href=\"" + rel +
           "\"><img src=\"" + rel + "\" alt=\"" + html_escape(text.alt) + "\" loading=\"lazy\"></a><figcaption>" +
           text.caption + "</figcaption></figure>\n";
  }

  // A section's plots of the plot table that the case's folder holds, as a grid (or nothing).
  std::string section_figures(Case c, PlotSection section) const {
    std::string figs;
    for (const std::string& f : plot_files(section))
      if (exists(RunLayout::plots_dir(c) + "/" + f)) figs += plot_figure(c, f);
    return figs.empty() ? "" : "<div class=\"grid plots\">\n" + figs + "</div>\n";
  }

  // A NEES verdict as a badge: consistent (pass), pessimistic or optimistic (fail).
  static std::string consistency_badge(const std::optional<NeesVerdict>& v) {
    if (!v) return "<span class=\"badge na\">no samples</span>";
    return std::string("<span class=\"badge ") + (v->verdict == Consistency::consistent ? "pass" : "fail") + "\">" +
           consistency_name(v->verdict) + "</span>";
  }
  // "2.91 in [2.14, 3.97], N = 85" (the mean, its interval and the decorrelated count).
  static std::string nees_cell(const std::optional<NeesVerdict>& v) {
    if (!v) return "&mdash;";
    return num(v->mean, 2) + " " + (v->verdict == Consistency::pessimistic ? "&lt;" : v->verdict == Consistency::optimistic ? "&gt;" : "in") +
           " [" + num(v->lo, 2) + ", " + num(v->hi, 2) + "], N = " + num(v->n_independent, 0);
  }
  // Why a verdict is what it is, in words.
  static std::string nees_reason(const char* states, const std::optional<NeesVerdict>& v) {
    if (!v) return "";
    const std::string head = std::string("<b>") + states + ": " + consistency_name(v->verdict) + "</b> (NEES mean " + nees_cell(v) + ")";
    switch (v->verdict) {
      case Consistency::consistent: return head + ": the filter's covariance matches its errors.";
      case Consistency::pessimistic: return head + ": the errors are smaller than the filter's covariance says (P too large: safe, but the filter weighs its measurements too little).";
      case Consistency::optimistic: return head + ": the errors are larger than the filter's covariance says (P too small: its 3&sigma; cannot be trusted).";
    }
    return head;
  }

  // What the estimator knew of a case (with [sensors]): the consistency verdicts with their
  // reasons, the expected (Farrenkopf) against the measured steady knowledge error, the tracker's
  // outages, the metrics, then the knowledge error beside the control error and the bias.
  void estimation_section(Case c) {
    const auto* k = kase(c);
    if (!k || !k->estimation) return;
    const EstimationMetrics& e = *k->estimation;
    constexpr double arcsec = 3600.0 / kDeg;  // per rad
    o_ << "<h3>Attitude knowledge (estimator)</h3>\n";
    if (k->verdicts) {
      const EstimationVerdicts& v = *k->verdicts;
      o_ << "<p class=\"verdict\">" << nees_reason("Attitude states", v.whole.attitude) << "<br>"
         << nees_reason("Bias states", v.whole.bias);
      if (v.whole.bias && v.whole.bias->verdict == Consistency::pessimistic && a_.scenario.sensors) {
        // The usual reason: a fixed true start inside a wide prior.
        const Vec3& b0 = a_.scenario.sensors->gyro.bias0;
        const double s0 = a_.scenario.estimation.bias_sigma0;
        o_ << " The run's true initial bias b<sub>0</sub> = (" << vec3(b0, 2, 1.0 / kRadPerSecPerDegPerHour)
           << ") deg/h is fixed, and its NEES at t = 0 against the filter's prior (b&#770;<sub>0</sub> = 0, "
           << num(s0 / kRadPerSecPerDegPerHour, 1) << " deg/h 1&sigma; per axis) is " << num(b0.squaredNorm() / (s0 * s0), 3)
           << " where a draw of the prior averages 3: the prior is wider than this truth. A campaign with "
              "<code>[dispersions] bias0_from_prior = true</code> draws b<sub>0</sub> from the prior instead.";
      }
      o_ << "</p>\n";
      o_ << "<p>NEES of 3 error states at a time (the attitude &delta;&theta; with the attitude block of P, the bias "
            "b &minus; b&#770; with the bias block): for a consistent filter each follows &chi;<sup>2</sup>(3), mean 3. "
            "Consecutive samples are correlated, so the mean of n samples is held to the 95 % interval of the mean of "
            "N independent &chi;<sup>2</sup>(3), [&chi;<sup>2</sup><sub>3N</sub>(2.5 %), &chi;<sup>2</sup><sub>3N</sub>(97.5 %)] / N, "
            "with N = n / &tau; and &tau; = 1 + 2 &Sigma; &rho;<sub>k</sub> the series' integrated autocorrelation time "
            "(lags up to its first non-positive autocorrelation). Below the interval: pessimistic; above: optimistic.</p>\n";
      Table t{{"Stretch", "t [s]", "Attitude NEES mean", "Attitude", "Bias NEES mean", "Bias", "Steady knowledge RMS |&delta;&theta;| [arcsec]"}};
      auto row = [&](const EstimationStretch& s, const std::string& name) {
        t.rows.push_back({name, num(s.t0, 0) + " &ndash; " + num(s.t1, 0), nees_cell(s.attitude), consistency_badge(s.attitude),
                          nees_cell(s.bias), consistency_badge(s.bias),
                          s.steady.samples ? num(s.steady.rms_angle * arcsec, 2) + " (" + std::to_string(s.steady.samples) + " samples)"
                                           : std::string("&mdash; (never steady)")});
      };
      row(v.whole, "Whole case");
      for (const EstimationStretch& s : v.windows) row(s, std::string(mode_label(s.mode)) + " window");
      o_ << t.html();
      o_ << "<p>Steady-state knowledge error expected from the sensors' specifications (Farrenkopf's closed form per "
            "tracker axis: gyro angle and rate random walk, the tracker's noise at its update interval, turned into "
            "the body axes) beside the measured one over the steady samples (the tracker sees and has seen for "
         << num(kSteadyAfterS, 0) << " s since its last outage).</p>\n";
      Table f{{"Body axis", "Expected 1&sigma; / 3&sigma; (Farrenkopf)", "Measured RMS / 3 &times; RMS", "Filter's own 1&sigma; (RMS)", "Measured / expected"}};
      for (int i = 0; i < 3; ++i) {
        const double x = v.expected.sigma_B[i], m = v.whole.steady.rms_B[i];
        f.rows.push_back({"b" + std::to_string(i + 1), num(x * arcsec, 2) + " / " + num(3 * x * arcsec, 2) + " arcsec",
                          v.whole.steady.samples ? num(m * arcsec, 2) + " / " + num(3 * m * arcsec, 2) + " arcsec" : "&mdash;",
                          v.whole.steady.samples ? num(v.whole.steady.filter_sigma_B[i] * arcsec, 2) + " arcsec" : "&mdash;",
                          v.whole.steady.samples && x > 0 ? num(m / x, 2) : "&mdash;"});
      }
      f.rows.push_back({"|&delta;&theta;| (RMS)", num(v.expected.rms_angle * arcsec, 2) + " arcsec",
                        v.whole.steady.samples ? num(v.whole.steady.rms_angle * arcsec, 2) + " arcsec" : "&mdash;", "",
                        v.whole.steady.samples && v.expected.rms_angle > 0 ? num(v.whole.steady.rms_angle / v.expected.rms_angle, 2) : "&mdash;"});
      o_ << f.html();
      if (v.outages.empty()) {
        o_ << "<p>The star tracker had a solution at every sample.</p>\n";
      } else {
        o_ << "<p>The star tracker's outages (from the first sample without a solution to the next sample with one; cause: "
              "what was in the exclusion cones over the outage).</p>\n";
        Table o{{"#", "Start [s]", "End [s]", "Duration [s]", "Cause"}};
        for (std::size_t i = 0; i < v.outages.size(); ++i) {
          const Outage& u = v.outages[i];
          o.rows.push_back({std::to_string(i + 1), num(u.t0, 0), num(u.t1, 0), num(u.duration(), 0), blinding_name(u.cause)});
        }
        o_ << o.html();
      }
    }
    o_ << "<p>The control law acts on the filter's estimate; the knowledge "
          "error &delta;&theta; is the small rotation from the true to the estimated attitude, "
          "[B&#770;N] = exp(&minus;[&delta;&theta;&times;]) [BN], its angle |&delta;&theta;| taken over every sample. "
          "The pointing error splits into a knowledge part and a control part: the true error &Phi; (truth vs "
          "reference, [BR]) is the composition of the knowledge error and of the control error &Phi;&#770; (estimate vs "
          "reference, [B&#770;R], what the control law saw), [BR] = [BB&#770;] [B&#770;R], so at each sample, and in the "
          "mean, it is at most their sum.</p>\n";
    Table t{{"Metric", "Value", "Unit"}};
    t.rows = {{"Pointing error |&Phi;| (truth vs reference), mean / 99th percentile",
               num(e.pointing_mean_deg, 4) + " / " + num(e.pointing_p99_deg, 4), "deg"},
              {"Knowledge error |&delta;&theta;|, mean / 99th percentile",
               num(e.knowledge_mean_deg, 4) + " / " + num(e.knowledge_p99_deg, 4), "deg"},
              {"Control error |&Phi;&#770;| (estimate vs reference), mean / 99th percentile",
               num(e.control_mean_deg, 4) + " / " + num(e.control_p99_deg, 4), "deg"},
              {"Star-tracker outages: count / longest / total",
               std::to_string(e.outages) + " / " + num(e.outage_longest_s, 1) + " / " + num(e.outage_total_s, 1), "s"},
              {"All 6 states: mean NEES (6 when consistent); samples with NEES in &chi;<sup>2</sup>(6)'s 95 % interval [" +
                   num(kNeesLo, 3) + ", " + num(kNeesHi, 3) + "]",
               num(e.nees_mean, 2) + "; " + num(100 * e.nees_inside, 1) + " %", "-; %"}};
    o_ << t.html();
    o_ << section_figures(c, PlotSection::estimation);
  }

  // The reaction wheels of a case (with [wheels]): peak speed, saturation, unloading and
  // propellant, then the wheel plots.
  void wheels_section(Case c) {
    const auto* k = kase(c);
    if (!k || !k->wheel || !a_.scenario.wheels) return;
    const WheelMetrics& w = *k->wheel;
    const Wheels& set = *a_.scenario.wheels;
    const bool unloads = a_.scenario.momentum && !c.is_free();
    o_ << "<h3>Reaction wheels</h3>\n<p>" << set.count() << " wheels, max_speed "
       << num(set.max_speed / kRadPerSecPerRpm, 0) << " rpm, max_torque " << num(1e3 * set.max_torque, 1)
       << " mN m. A wheel is saturated at a sample where its |&Omega;<sub>i</sub>| &ge; max_speed (each sample counts "
          "until the next); an unload is a phase of the trajectory's <code>unloading</code> flag.</p>\n";
    Table t{{"Metric", "Value", "Unit"}};
    t.rows = {{"Peak wheel speed max |&Omega;<sub>i</sub>| (of max_speed)",
               num(w.peak_speed / kRadPerSecPerRpm, 0) + " (" + num(w.peak_speed_pct, 1) + " %)",
               "rpm (%)"},
              {"Time to the first saturation", w.first_saturation_s ? num(*w.first_saturation_s, 1) : "never", "s"},
              {"Time saturated", num(w.saturated_s, 1), "s"}};
    if (w.null_speed_start && w.null_speed_end)
      t.rows.push_back({"Null-space speed error |P<sub>N</sub> (&Omega; &minus; &Omega;<sub>target</sub>)|, first / last sample",
                        num(*w.null_speed_start / kRadPerSecPerRpm, 1) + " / " + num(*w.null_speed_end / kRadPerSecPerRpm, 3),
                        "rpm"});
    if (unloads) {
      t.rows.push_back({"Unloads (phases begun)", std::to_string(w.unloads), "-"});
      if (a_.scenario.control.detumble_rate) t.rows.push_back({"Detumble on thrusters (wheels idle)", num(w.detumble_s, 0), "s"});
      t.rows.push_back({"Propellant used (unloading and detumble)", num(w.propellant_g, 3), "g"});
    } else {
      const std::string why = a_.scenario.momentum ? "the torque-free case never unloads" : "no [momentum]";
      t.rows.push_back({"Unloads / propellant used", "&mdash; (" + why + ")", "-"});
    }
    o_ << t.html();
    o_ << section_figures(c, PlotSection::wheels);
  }

  // The Mars environment of a case (with its keys): the eclipse table from the lit column, the
  // beta angle, each disturbance's peak and momentum, what the wheels must store, the plots.
  void environment_section(Case c) {
    const auto* k = kase(c);
    if (!k || !k->environment_metrics) return;
    const EnvironmentMetrics& e = *k->environment_metrics;
    o_ << "<h3>Mars environment</h3>\n<p>Shadow <code>" << shadow_name(a_.scenario.environment.shadow)
       << "</code>, Sun <code>" << sun_model_name(a_.scenario.environment.sun) << "</code>. LMO beta angle "
       << num(e.beta_min / kDeg, 2);
    if (e.beta_max - e.beta_min > 0.005 * kDeg) o_ << " to " << num(e.beta_max / kDeg, 2);
    o_ << " deg. A pass is a run of samples with the lit fraction &nu; &lt; 1 (each sample holds until the next: "
          "durations to one step).</p>\n";
    if (!e.passes.empty()) {
      Table t{{"Pass", "Entry [s]", "Exit [s]", "Umbra [s]", "Penumbra [s]"}};
      int i = 0;
      for (const ShadowPass& p : e.passes)
        t.rows.push_back({std::to_string(++i),
                          p.entry == k->samples.front().t ? num(p.entry, 1) + " (starts in shadow)" : num(p.entry, 1),
                          p.exit ? num(*p.exit, 1) : "(run ends in shadow)",
                          num(p.umbra_s, 1), num(p.penumbra_s, 1)});
      o_ << t.html();
    } else {
      o_ << "<p>No shadow over the run.</p>\n";
    }
    Table d{{"Source", "Peak |L| [N m]", "Momentum |&int; L dt| in N at the end [N m s]"}};
    for (int i = 0; i < kDisturbanceSources; ++i) {
      const DisturbanceSummary& s = e.source[std::size_t(i)];
      if (!(s.peak_Nm > 0.0)) continue;
      d.rows.push_back({disturbance_label(DisturbanceSource(i)), num(s.peak_Nm, 3), num(s.secular_Nms, 3)});
    }
    if (!d.rows.empty()) {
      d.rows.push_back({"all sources", "", num(e.total_secular_Nms, 3)});
      o_ << d.html();
      if (a_.scenario.wheels && !c.is_free()) {
        const Wheels& w = *a_.scenario.wheels;
        const double capacity = w.J_s.maxCoeff() * w.max_speed;
        o_ << "<p>The wheels must store what the disturbances put in: " << num(e.total_secular_Nms, 3)
           << " N m s over the run, " << num(100.0 * e.total_secular_Nms / capacity, 2)
           << " % of the largest wheel's J<sub>s</sub> &times; max_speed (" << num(capacity, 3) << " N m s).</p>\n";
      }
    }
    o_ << section_figures(c, PlotSection::environment);
  }

  // The momentum budget of a case (with [wheels] and the environment's rows): secular and cyclic
  // momentum per source, the first unload, the unload cycle extrapolated, the envelope margin;
  // its rows (quantity, value, unit, requirement, pass) as momentum_budget_rows gives them.
  void momentum_budget_section(Case c) {
    const auto* k = kase(c);
    if (!k || !k->momentum_budget) return;
    const MomentumBudget& b = *k->momentum_budget;
    o_ << "<h3>Momentum budget</h3>\n<p>Secular = the mean rate over " ;
    if (b.whole_orbits >= 1) o_ << b.whole_orbits << " whole orbit" << (b.whole_orbits > 1 ? "s" : "") << " (" << num(b.window_s, 0) << " s)";
    else o_ << "the run (" << num(b.window_s, 0) << " s, shorter than one orbit: the rate still holds part of the "
               "cyclic momentum, so the extrapolations below are estimates; a run of whole orbits separates them)";
    o_ << "; cyclic = half the peak-to-peak per axis of what is left (README \"Momentum budget\").</p>\n";
    auto vec = [&](const Vec3& v, int digits) {
      return "(" + num(v[0], digits) + ", " + num(v[1], digits) + ", " + num(v[2], digits) + ")";
    };
    Table t{{"Source", "Secular in B [N m]", "Secular in N [N m]", "Cyclic in B [N m s]", "Cyclic in N [N m s]"}};
    for (const SourceBudget& src : b.sources)
      t.rows.push_back({src.label, vec(src.secular_B, 3), vec(src.secular_N, 3), vec(src.cyclic_B, 3), vec(src.cyclic_N, 3)});
    t.rows.push_back({"all sources", vec(b.secular_B, 3), vec(b.secular_N, 3), "", ""});
    o_ << t.html();
    Table r{{"Quantity", "Value", "Unit", "Requirement", "Pass"}};
    for (const BudgetRow& row : momentum_budget_rows(b, a_.scenario.requirements))
      r.rows.push_back({row.quantity, row.unit == "s" ? num(row.value, 0) : num(row.value, 4), row.unit,
                        row.requirement ? std::string(row.at_least ? "&ge; " : "&le; ") + num(*row.requirement, 4) : "&mdash;",
                        row.requirement ? verdict_badge(row.pass() ? Verdict::met : Verdict::not_met) : "&mdash;"});
    o_ << r.html();
    o_ << "<p>Envelope of the wheel array (J<sub>s</sub> &times; max_speed per wheel) along b<sub>1</sub>, b<sub>2</sub>, "
          "b<sub>3</sub>: " << num(b.envelope_axes[0], 4) << ", " << num(b.envelope_axes[1], 4) << ", "
       << num(b.envelope_axes[2], 4) << " N m s; peak |h<sub>B</sub>| " << num(b.peak_h_Nms, 4)
       << " N m s; the least margin " << num(b.margin, 4) << " (|h<sub>B</sub>| " << num(b.peak_h_B.norm(), 4)
       << " N m s against " << num(b.envelope_at_peak, 4) << " N m s along it).";
    if (b.simulated_first_unload_s) o_ << " The run's first unload: " << num(*b.simulated_first_unload_s, 1) << " s.";
    o_ << "</p>\n";
    o_ << section_figures(c, PlotSection::momentum_budget);
  }

  // Plot images of a case in the plotter's display order (skip: shown elsewhere).
  void plots(Case c, const std::string& skip) {
    const auto listed = m_.plots.find(c);
    if (listed == m_.plots.end()) return;
    const std::vector<std::string>& files = listed->second;
    // The summary grid full width first, then the single plots two by two.
    std::string summary, figs;
    const bool estimated = kase(c) && kase(c)->estimation;
    for (const auto& f : files) {
      if (f == skip || !exists(RunLayout::plots_dir(c) + "/" + f)) continue;
      // A model's plots are in the model's part of the case when the case has the model.
      const PlotRow* row = plot_row(f);
      const PlotSection section = row ? row->section : PlotSection::attitude;
      if ((section == PlotSection::estimation && estimated) || (section == PlotSection::wheels && kase(c) && kase(c)->wheel) ||
          (section == PlotSection::environment && kase(c) && kase(c)->environment_metrics) ||
          (section == PlotSection::momentum_budget && kase(c) && kase(c)->momentum_budget))
        continue;
      (f == "summary.png" ? summary : figs) += plot_figure(c, f);
    }
    if (summary.empty() && figs.empty()) return;
    o_ << "<h3>Plots</h3>\n" << summary;
    if (summary.empty())
      o_ << "<div class=\"grid plots\">\n" << figs << "</div>\n";
    else if (!figs.empty())
      o_ << "<details><summary>Each plot at full size</summary>\n<div class=\"grid plots\">\n" << figs
         << "</div></details>\n";
  }

  void case_section(Case c) {
    const auto* k = kase(c);
    if (!k) return;
    const ModeInfo& m = mode_info(c.mode);
    o_ << "<section id=\"" << case_name(c) << "\"><h2>" << case_title(c) << "</h2>\n<p>Tracks "
       << subscripts(m.frame) << ": " << subscripts(m.description) << " from t = 0 for " << num(k->samples.back().t, 0) << " s, starting from Eq. 2.</p>\n";
    metrics_table(k->metrics);
    estimation_section(c);
    wheels_section(c);
    environment_section(c);
    momentum_budget_section(c);
    media(c);
    o_ << "</section>\n";
  }

  void mission_section() {
    const auto* k = kase(Case::full_mission());
    if (!k) return;
    o_ << "<section id=\"mission\"><h2>Full mission</h2>\n"
       << "<p>" << num(k->samples.back().t, 0)
       << " s from Table 1 and Eq. 2 with autonomous switching by Table 2. Each switch is located on "
          "the continuous orbit geometry (root finding, reported to 1 ms); the controller switches at "
          "the first step after it.</p>\n";
    const std::string timeline = RunLayout::plots_dir(Case::full_mission()) + "/mode_timeline.png";
    if (exists(timeline))
      o_ << "<figure class=\"wide\"><img src=\"" << timeline << "\" alt=\""
         << html_escape(plot_text(Case::full_mission(), "mode_timeline.png").alt)
         << "\"><figcaption>Mode timeline</figcaption></figure>\n";
    Table sw{{"#", "located crossing [s]", "controller step [s]", "from", "to", "paper [s]",
              "difference [s]"}};
    for (std::size_t i = 0; i < a_.switches.size(); ++i) {
      const auto& r = a_.switches[i];
      sw.rows.push_back({std::to_string(i + 1), num(r.event.t_located, 3), num(r.event.t_step, 1),
                         mode_label(r.event.from), mode_label(r.event.to),
                         r.has_paper ? "~" + num(r.paper_time, 0) : "&mdash;",
                         r.has_paper ? signed_num(r.difference, 3) : "&mdash;"});
    }
    o_ << "<h3>Mode switches</h3>\n";
    if (!a_.paper_orbits)
      o_ << "<p class=\"note\">The orbits or mode rules differ from the paper's: its switch times do not apply.</p>\n";
    o_ << sw.html();
    Table sl{{"#", "slew", "from step [s]", "error at switch [deg]", "95 % settled after [s]",
              "peak overshoot [%]", "peak |u<sub>i</sub>| [mN m]", "paper [s]"}};
    for (std::size_t i = 0; i < a_.slews.size(); ++i) {
      const auto& s = a_.slews[i];
      sl.rows.push_back({std::to_string(i + 1), std::string(mode_label(s.event.from)) + " &rarr; " + mode_label(s.event.to),
                         num(s.metrics.t_begin, 1), num(s.metrics.initial_error_deg, 2),
                         opt_s(s.metrics.settling_time), num(100 * s.metrics.peak_overshoot, 1),
                         num(1e3 * s.metrics.peak_torque.maxCoeff(), 3),
                         a_.paper_orbits ? "~" + num(a_.paper.slew, 0) : "&mdash;"});
      for (auto& cell : optional_cells(s.metrics)) sl.rows.back().push_back(cell);
    }
    for (auto& h : optional_heads()) sl.head.push_back(h);
    o_ << "<h3>Slew after each switch</h3>\n<p>From the controller's switch step to the next switch "
          "(or the end); settled = 95 % of the pointing error at that step.</p>\n"
       << sl.html();
    o_ << mode_windows_html(k->windows, a_.scenario.requirements.run_bounds());
    o_ << "<h3>Initial acquisition (t = 0 to the first switch)</h3>\n";
    metrics_table(k->metrics);
    const Sample& last = k->samples.back();
    o_ << "<p>At the end (t = " << num(last.t, 0) << " s, mode " << mode_label(last.mode) << "): pointing error "
       << num(pointing_error_deg(last), 4) << " deg, rate error " << num(rate_error_deg_s(last), 5) << " deg/s.</p>\n";
    estimation_section(Case::full_mission());
    wheels_section(Case::full_mission());
    environment_section(Case::full_mission());
    momentum_budget_section(Case::full_mission());
    media(Case::full_mission());
    o_ << "</section>\n";
  }

  void verification_section() {
    o_ << "<section id=\"verification\"><h2>Verification</h2>\n"
       << "<p>" << tally_text(tally(a_.checks)) << ".</p>\n";
    Table t{{"Check", "Criterion", "Measured", "Result"}, "checks"};
    for (const Check& c : a_.checks)
      t.rows.push_back({html_escape(c.name), html_escape(c.requirement), html_escape(c.measured), badge(c.status)});
    o_ << t.html();
    if (const auto* k = kase(Case::free())) {
      o_ << "<details><summary>Torque-free case (momentum and energy check)</summary>\n"
         << "<p>No control torque for " << num(k->samples.back().t, 0)
         << " s from Eq. 2. Largest relative drift of the inertial angular momentum "
         << (a_.conservation.with_wheels
                 ? "of body and wheels H<sub>N</sub> = [NB] ([I<sub>RW</sub>] &omega; + [G<sub>s</sub>] h<sub>s</sub>) "
                   "(the wheels spinning at speed0, no motor torque"
                       + std::string(a_.conservation.friction ? "; their friction is internal" : "") + ")"
                 : "H<sub>N</sub> = [NB] I &omega;")
         << ": " << num(a_.conservation.momentum_drift, 2) << "; of the kinetic energy: "
         << num(a_.conservation.energy_drift, 2) << ".</p>\n";
      estimation_section(Case::free());
      wheels_section(Case::free());
      media(Case::free());
      o_ << "</details>\n";
    }
    o_ << "</section>\n";
  }

  void provenance_section() {
    const std::string& scen_hash = m_.scenario_sha256;
    Table t{{"Item", "Value"}};
    t.rows = {{"Program", html_escape("marsadcs " + p_.version)},
              {"Git commit", "<code>" + html_escape(p_.git_commit) + "</code>"},
              {"Scenario source", html_escape(p_.scenario_source)},
              {"Scenario source SHA-256", "<code>" + html_escape(p_.scenario_sha256) + "</code>"},
              {"scenario.toml SHA-256", "<code>" + html_escape(scen_hash) + "</code>"},
              {"Renderer (GL_RENDERER / GL_VERSION)", html_escape(renderer().empty() ? "not rendered" : renderer())},
              {"Date (UTC)", html_escape(p_.date_utc)},
              {"Run time [s]", num(p_.run_seconds, 1)},
              {"CPU cores", std::to_string(p_.cpu_cores)},
              {"Command", "<code>" + html_escape(p_.command) + "</code>"}};
    o_ << "<section id=\"provenance\"><h2>Provenance</h2>\n" << t.html();
    if (!p_.stages.empty()) {
      double total = 0.0;
      for (const auto& s : p_.stages) total += s.seconds;
      Table st{{"Stage", "Wall time [s]", "Share of stage time"}};
      for (const auto& s : p_.stages) {
        double pct = total > 0 ? 100.0 * s.seconds / total : 0.0;
        if (!(pct >= 0.0 && pct <= 100.0)) pct = 0.0;  // an edited provenance.toml: no bar
        st.rows.push_back({html_escape(s.name), num(s.seconds, 2),
                           "<span class=\"bar\"><span style=\"width:" + std::to_string(int(std::lround(pct))) +
                               "%\"></span></span> " + num(pct, 0) + " %"});
      }
      o_ << "<h3>Where the time went</h3>\n<p>Stages run in parallel on the available cores, so "
            "their sum exceeds the run time.</p>\n"
         << st.html();
    }
    o_ << "</section>\n";
  }

  void footer() {
    o_ << "<footer><div class=\"wrap\"><p>Generated by marsadcs " << html_escape(p_.version)
       << " on " << html_escape(p_.date_utc)
       << ". ";
    const auto r = render_info();
    if (r && !r->mars_map.empty() && r->mars_map != "procedural")
      o_ << "Mars surface map: <code>" << html_escape(fs::path(r->mars_map).filename().string())
         << "</code> from Debian's openuniverse-common package (GPL-2+). ";
    else if (r)
      o_ << "Mars surface: marsadcs' procedural map. ";
    o_ << "Paper: G. Savidge, <em>Attitude Dynamics and Control of a Nano-Satellite Orbiting "
          "Mars</em>, University of Colorado Boulder.</p></div></footer>\n";
    // The time controls: each case's data, then the script that adds the controls at load
    // (without JavaScript the page is the static report above).
    for (Case c : all_cases())
      if (kase(c)) o_ << "<script src=\"" << timeline_script_path(c) << "\"></script>\n";
    o_ << "<script src=\"" << kReportScript << "\"></script>\n</body>\n</html>\n";
  }
};

}  // namespace

std::string report_html(const ReportModel& m) { return Page(m).build(); }

void write_report(const std::string& run_dir, const ReportModel& m) {
  const RunLayout L{run_dir};
  const std::string page = report_html(m);
  write_report_css(run_dir);
  write_report_js(run_dir);
  for (Case c : all_cases())
    if (m.analysis.cases.count(c)) {
      const std::string text = timeline_script(m, c);
      write_atomically(L.path(timeline_script_path(c)), [&](std::ostream& o) { o << text; });
    }
  write_atomically(L.path(RunLayout::index()), [&](std::ostream& o) { o << page; });
}

void write_report_css(const std::string& dir) {
  write_atomically(dir + "/" + RunLayout::css(), [&](std::ostream& o) { o << kReportCss; });
}

void write_report_js(const std::string& dir) {
  write_atomically(dir + "/" + kReportScript, [&](std::ostream& o) { o << kReportJs; });
}

RunAnalysis write_report(const std::string& run_dir) {
  const ReportModel m = load_report_model(run_dir);
  write_report(run_dir, m);
  return m.analysis;
}

}  // namespace marsadcs
