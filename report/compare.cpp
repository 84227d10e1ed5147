#include "report/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <toml++/toml.h>

#include "engine/types.hpp"
#include "process/files.hpp"
#include "io/summary_csv.hpp"
#include "report/html.hpp"

namespace fs = std::filesystem;

namespace marsadcs {

const char* folder_kind_name(FolderKind k) { return k == FolderKind::run ? "run" : "campaign"; }

namespace {

bool regular(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(fs::symlink_status(p, ec));
}

}  // namespace

FolderKind folder_kind(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a folder; give a run folder (from `marsadcs run`) or a campaign folder (from `marsadcs mc`)");
  const fs::path d(dir);
  const std::optional<OutputKind> kind = output_kind_of(dir);
  if (kind == OutputKind::run) return FolderKind::run;  // its provenance.toml, index.html and scenario.toml
  if (kind == OutputKind::mc) {
    for (const std::string& file : {CampaignLayout::summary_csv(), RunLayout::scenario()})
      if (!regular(d / file))
        throw InputError(dir + ": a campaign folder without " + file + "; give a complete folder (rerun the command that wrote it)");
    return FolderKind::campaign;
  }
  if (kind)
    throw InputError(dir + ": a marsadcs " + output_kind_name(*kind) +
                     " folder, not a run or campaign folder (give a folder written by `marsadcs run` or `marsadcs mc`)");
  if (!regular(d / RunLayout::provenance()))
    throw InputError(dir + ": no provenance.toml: not a run or campaign folder (give a folder written by `marsadcs run` or `marsadcs mc`)");
  throw InputError(dir + ": not a complete run or campaign folder (a run folder holds the provenance.toml, index.html and "
                   "scenario.toml of `marsadcs run`, a campaign folder the " + output_marker_name(OutputKind::mc) +
                   " marker of `marsadcs mc`); give a folder written by one of them");
}

// ---------------------------------------------------------------------------------------------
// Tolerances

const std::vector<MetricKind>& metric_kinds() {
  static const std::vector<MetricKind> kinds = {
      {"settle_s", "s", "95 % settling time of the pointing error"},
      {"overshoot", "-", "overshoot of sigma_B/R per axis, fraction of its largest value"},
      {"peak_u_Nm", "N m", "peak |u_B,i| per body axis"},
      {"initial_error_deg", "deg", "pointing error at the start of the window"},
      {"peak_error_deg", "deg", "largest pointing error in the window"},
      {"final_error_deg", "deg", "pointing error at the end"},
      {"final_rate_deg_s", "deg/s", "rate error |omega_B/R| at the end"},
      {"switch_s", "s", "mission switch times (located and step)"},
      {"switch_modes", "", "the modes of each switch (text: must match)"},
      {"gain", "", "the PD gains K [N m] and P [N m s]"},
      {"drift", "-", "torque-free momentum and energy drift"},
      {"verdict", "", "requirement verdicts per mode and of the mission (text: must match)"},
      {"share", "-", "share of a mode's counted time within its accuracy or stability bound, of the mission's in spec"},
      {"review_settle_s", "s", "worst review settling time after a switch into the mode (enter and stay within both bounds)"},
      {"check", "", "verification check verdicts (text: must match)"},
      {"pass_fraction", "-", "campaign pass fraction and its 95 % lower bound"},
      {"n", "-", "campaign run count"},
  };
  return kinds;
}

CompareTolerances default_tolerances() {
  // Far above the round-off by which two machines or compilers may differ (relative 1e-12 on
  // the states) and far below a change made on purpose (decay_time 120 -> 100 s moves the
  // settling times by tens of seconds, the peak torques by 20 %).
  CompareTolerances t;
  t.fallback = {1e-9, 1e-6};
  t.rules = {
      {"settle_s", {1e-3, 1e-6}},           // 1 ms: the report shows 0.1 s, switches 1 ms
      {"switch_s", {1e-3, 0.0}},            // located to 1e-7 s, reported to 1 ms
      {"overshoot", {1e-6, 1e-4}},          // of a fraction
      {"peak_u_Nm", {1e-9, 1e-6}},
      {"initial_error_deg", {1e-6, 1e-6}},
      {"peak_error_deg", {1e-6, 1e-6}},
      {"final_error_deg", {1e-6, 1e-3}},    // residuals of 1e-3..1e-6 deg: relatively sensitive
      {"final_rate_deg_s", {1e-6, 1e-3}},
      {"gain", {0.0, 1e-9}},
      {"drift", {1e-9, 0.0}},               // the check's own limit is 1e-6
      {"share", {1e-6, 0.0}},               // of a fraction: 1e-6 of the counted time is a few ms of 6500 s
      {"review_settle_s", {1e-3, 0.0}},     // a whole number of steps: any change is a step
      {"pass_fraction", {0.0, 0.0}},        // one run changing its verdict is a change
      {"n", {0.0, 0.0}},
  };
  return t;
}

namespace {

std::string at(const std::string& file, const toml::node& n) {
  return file + ":" + std::to_string(n.source().begin.line);
}

double nonnegative(const std::string& file, const std::string& key, const toml::node& n) {
  const std::optional<double> v = n.value<double>();
  if (!v || !std::isfinite(*v) || *v < 0.0)
    throw InputError(at(file, n) + ": " + key + ": must be a finite number >= 0");
  return *v;
}

}  // namespace

CompareTolerances read_tolerances(const std::string& path) {
  CompareTolerances t = default_tolerances();
  t.source = path;
  const std::string text = read_file(path, "tolerances", 1u << 20);
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  for (const auto& [section, node] : root) {
    const std::string s(section.str());
    const toml::table* tab = node.as_table();
    if (!tab || (s != "metrics" && s != "images"))
      throw InputError(at(path, node) + ": " + s + ": unknown; the sections are [metrics] and [images]");
    for (const auto& [k, v] : *tab) {
      const std::string key(k.str()), full = s + "." + key;
      if (s == "images") {
        if (key == "channel_tolerance") {
          const double c = nonnegative(path, full, v);
          if (c > 255 || c != std::floor(c)) throw InputError(at(path, v) + ": " + full + ": a whole number of levels in 0..255");
          t.images.channel_tolerance = int(c);
        } else if (key == "max_fraction") {
          t.images.max_fraction = nonnegative(path, full, v);
          if (t.images.max_fraction > 1.0) throw InputError(at(path, v) + ": " + full + ": a fraction in 0..1");
        } else if (key == "max_mean") {
          t.images.max_mean = nonnegative(path, full, v);
        } else if (key == "min_ssim") {
          const std::optional<double> m = v.value<double>();
          if (!m || !(*m >= -1.0 && *m <= 1.0)) throw InputError(at(path, v) + ": " + full + ": a number in -1..1 (-1 = no threshold)");
          t.images.min_ssim = *m;
        } else {
          throw InputError(at(path, v) + ": " + full + ": unknown; allowed: channel_tolerance, max_fraction, max_mean, min_ssim");
        }
        continue;
      }
      const toml::table* rule = v.as_table();
      if (!rule) throw InputError(at(path, v) + ": " + full + ": must be a table { abs = .., rel = .. }");
      MetricTolerance m = key == "default" ? t.fallback : t.rules.count(key) ? t.rules.at(key) : t.fallback;
      for (const auto& [rk, rv] : *rule) {
        const std::string r(rk.str());
        if (r == "abs") m.abs = nonnegative(path, full + ".abs", rv);
        else if (r == "rel") m.rel = nonnegative(path, full + ".rel", rv);
        else throw InputError(at(path, rv) + ": " + full + "." + r + ": unknown; allowed: abs, rel");
      }
      if (key == "default") {
        t.fallback = m;
      } else {
        t.rules[key] = m;
        t.where[key] = at(path, v);
      }
    }
  }
  return t;
}

// ---------------------------------------------------------------------------------------------
// Metrics

namespace {

MetricValue number(double x) { return {x, ""}; }
MetricValue text(std::string s) { return {std::nullopt, std::move(s)}; }

void add_window(std::vector<NamedMetric>& out, const std::string& prefix, const CaseMetrics& m) {
  const auto add = [&](const std::string& name, const char* kind, MetricValue v) {
    out.push_back({prefix + "." + name, kind, std::move(v)});
  };
  add("settle_s", "settle_s", m.settling_time ? number(*m.settling_time) : text("not settled"));
  for (int i = 0; i < 3; ++i) add("overshoot[" + std::to_string(i + 1) + "]", "overshoot", number(m.overshoot[i]));
  for (int i = 0; i < 3; ++i) add("peak_u_Nm[" + std::to_string(i + 1) + "]", "peak_u_Nm", number(m.peak_torque[i]));
  add("initial_error_deg", "initial_error_deg", number(m.initial_error_deg));
  add("peak_error_deg", "peak_error_deg", number(m.peak_error_deg));
  add("final_error_deg", "final_error_deg", number(m.final_error_deg));
  add("final_rate_deg_s", "final_rate_deg_s", number(m.final_rate_error_deg_s));
}

}  // namespace

std::vector<NamedMetric> run_metrics(const ReportModel& m) {
  const RunAnalysis& a = m.analysis;
  std::vector<NamedMetric> out;
  out.push_back({"gains.K", "gain", number(a.gains.K)});
  out.push_back({"gains.P", "gain", number(a.gains.P)});
  for (const auto& [c, ca] : a.cases) {
    if (!c.mission && c.mode == Mode::none) continue;  // torque-free: the drifts below
    add_window(out, case_name(c), ca.metrics);
  }
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    const SwitchEvent& e = a.events[i];
    const std::string p = "mission.switch" + std::to_string(i + 1);
    out.push_back({p + ".modes", "switch_modes", text(std::string(mode_info(e.from).name) + " -> " + mode_info(e.to).name)});
    out.push_back({p + ".t_located_s", "switch_s", number(e.t_located)});
    out.push_back({p + ".t_step_s", "switch_s", number(e.t_step)});
  }
  for (std::size_t i = 0; i < a.slews.size(); ++i)
    add_window(out, "mission.slew" + std::to_string(i + 1), a.slews[i].metrics);
  if (a.cases.count(Case::single(Mode::none))) {
    out.push_back({"free.momentum_drift", "drift", number(a.conservation.momentum_drift)});
    out.push_back({"free.energy_drift", "drift", number(a.conservation.energy_drift)});
  }
  // The requirements: per mode its verdict, the two shares and the worst settling; the mission's.
  for (const ModeVerdict& v : a.verdicts.modes) {
    const std::string p = std::string("requirements.") + mode_name(v.mode);
    out.push_back({p + ".verdict", "verdict", text(verdict_name(v.verdict))});
    if (v.mission.accuracy_fraction) out.push_back({p + ".accuracy_fraction", "share", number(*v.mission.accuracy_fraction)});
    if (v.mission.stability_fraction) out.push_back({p + ".stability_fraction", "share", number(*v.mission.stability_fraction)});
    if (v.worst_settle_s) out.push_back({p + ".worst_settle_s", "review_settle_s", number(*v.worst_settle_s)});
  }
  out.push_back({"requirements.mission.verdict", "verdict", text(verdict_name(a.verdicts.mission.verdict))});
  if (a.verdicts.mission.in_spec_fraction)
    out.push_back({"requirements.mission.in_spec_fraction", "share", number(*a.verdicts.mission.in_spec_fraction)});
  for (const Check& c : a.checks) out.push_back({"check: " + c.name, "check", text(check_status_name(c.status))});
  return out;
}

std::vector<NamedMetric> campaign_metrics(const std::string& summary_csv) {
  std::vector<NamedMetric> out;
  for (const SummaryRow& r : read_summary_csv(summary_csv))
    for (std::size_t i = 1; i < kSummaryCsvColumns.size(); ++i)
      if (const std::optional<double> v = r.cells[i - 1]) {
        const std::string column = kSummaryCsvColumns[i];
        const std::string kind = i == kSummaryCsvN ? "n" : i >= kSummaryCsvPassFraction ? "pass_fraction" : r.name;
        out.push_back({r.name + "." + column, kind, number(*v)});
      }
  return out;
}

std::optional<double> MetricDelta::delta() const {
  if (base && now && base->number && now->number) return *now->number - *base->number;
  return std::nullopt;
}

std::optional<double> MetricDelta::relative_change() const {
  const std::optional<double> d = delta();
  if (!d || *base->number == 0.0 || !std::isfinite(*base->number) || !std::isfinite(*d)) return std::nullopt;
  return *d / std::abs(*base->number);
}

std::string metric_unit(const std::string& kind) {
  for (const MetricKind& k : metric_kinds())
    if (kind == k.name) return k.unit;
  return "";
}

std::vector<VerdictChange> verdict_changes(const std::vector<MetricDelta>& metrics) {
  static const std::string prefix = "requirements.";
  std::vector<VerdictChange> out;
  const auto text = [](const std::optional<MetricValue>& v) { return v ? v->text : std::string("(absent)"); };
  for (const MetricDelta& d : metrics) {
    if (!d.name.starts_with(prefix)) continue;
    const std::size_t dot = d.name.find('.', prefix.size());
    if (dot == std::string::npos) continue;
    const std::string what = d.name.substr(prefix.size(), dot - prefix.size()), field = d.name.substr(dot + 1);
    auto it = std::find_if(out.begin(), out.end(), [&](const VerdictChange& v) { return v.what == what; });
    if (it == out.end()) it = out.insert(out.end(), VerdictChange{what, "(absent)", "(absent)", {}});
    if (field == "verdict") {
      it->base = text(d.base);
      it->now = text(d.now);
    } else {
      it->figures.push_back(&d);
    }
  }
  return out;
}

std::string overlay_file(const std::string& kase) { return "overlays/" + kase + "_pointing_error.png"; }

namespace {

bool agrees(const MetricValue& b, const MetricValue& n, const MetricTolerance& t) {
  if (b.number && n.number) {
    const double x = *b.number, y = *n.number;
    if (!std::isfinite(x) || !std::isfinite(y)) return x == y || (std::isnan(x) && std::isnan(y));
    return std::abs(y - x) <= t.abs + t.rel * std::abs(x);
  }
  return !b.number && !n.number && b.text == n.text;
}

}  // namespace

std::vector<MetricDelta> compare_metrics(const std::vector<NamedMetric>& base, const std::vector<NamedMetric>& now,
                                         const CompareTolerances& tol) {
  // A rule must judge a metric of these two folders: a kind of the table that neither folder has
  // (pass_fraction for two run folders) would be accepted and never used.
  std::set<std::string> known;
  for (const auto* side : {&base, &now})
    for (const NamedMetric& m : *side) known.insert(m.kind), known.insert(m.name);
  for (const auto& [key, where] : tol.where)
    for (const MetricKind& k : metric_kinds())
      if (key == k.name && !known.count(key))
        throw InputError(where + ": metrics." + key + ": neither folder has a " + key + " metric (" + k.what +
                         "); " + (key == "pass_fraction" || key == "n" ? "it is a campaign folder's, these are run folders"
                                                                        : "these folders do not measure it") +
                         "; remove the rule");
  for (const auto& [key, where] : tol.where)
    if (!known.count(key)) {
      std::string kinds;
      for (const MetricKind& k : metric_kinds()) kinds += (kinds.empty() ? "" : ", ") + std::string(k.name);
      throw InputError(where + ": metrics." + key + ": no such metric or metric kind here; kinds: " + kinds +
                       " (or a full name such as sun.settle_s; --verbose lists the names that differ)");
    }
  const auto rule = [&](const NamedMetric& m) {
    if (auto it = tol.rules.find(m.name); it != tol.rules.end()) return it->second;
    if (auto it = tol.rules.find(m.kind); it != tol.rules.end()) return it->second;
    return tol.fallback;
  };
  std::map<std::string, const NamedMetric*> in_new;
  for (const NamedMetric& m : now) in_new[m.name] = &m;
  std::vector<MetricDelta> out;
  std::set<std::string> seen;
  for (const NamedMetric& b : base) {
    MetricDelta d{b.name, b.kind, b.value, std::nullopt, rule(b), true};
    seen.insert(b.name);
    if (auto it = in_new.find(b.name); it != in_new.end()) {
      d.now = it->second->value;
      d.exceeded = !agrees(*d.base, *d.now, d.tol);
    }
    out.push_back(std::move(d));
  }
  for (const NamedMetric& n : now)
    if (!seen.count(n.name)) out.push_back({n.name, n.kind, std::nullopt, n.value, rule(n), true});
  return out;
}

// ---------------------------------------------------------------------------------------------
// Scenarios

namespace {

void flatten(const toml::table& t, const std::string& prefix, std::map<std::string, std::string>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix + std::string(k.str());
    if (const toml::table* sub = v.as_table()) {
      flatten(*sub, key + ".", out);
    } else {
      std::ostringstream os;
      v.visit([&](const auto& x) { os << toml::toml_formatter{x, toml::format_flags::none}; });
      out[key] = os.str();
    }
  }
}

std::map<std::string, std::string> flat_keys(const std::string& text, const std::string& source) {
  try {
    std::map<std::string, std::string> out;
    flatten(toml::parse(text, source), "", out);
    return out;
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
}

}  // namespace

std::vector<ScenarioKeyDiff> compare_scenarios(const std::string& base_text, const std::string& base_source,
                                               const std::string& new_text, const std::string& new_source) {
  const auto b = flat_keys(base_text, base_source), n = flat_keys(new_text, new_source);
  std::set<std::string> keys;
  for (const auto* side : {&b, &n})
    for (const auto& kv : *side) keys.insert(kv.first);
  std::vector<ScenarioKeyDiff> out;
  for (const std::string& k : keys) {
    const std::string bv = b.count(k) ? b.at(k) : "", nv = n.count(k) ? n.at(k) : "";
    if (bv != nv) out.push_back({k, bv, nv});
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Images

std::vector<std::string> images_to_compare(const std::set<std::string>& files, FolderKind kind, bool frames) {
  std::vector<std::string> out;
  for (const std::string& f : files) {
    if (!f.ends_with(".png")) continue;
    const fs::path p(f);
    const std::string folder = p.parent_path().generic_string();
    const std::size_t slash = folder.find('/');
    bool take = false;
    if (kind == FolderKind::campaign) {
      take = folder == "plots";
    } else if (slash != std::string::npos && folder.find('/', slash + 1) == std::string::npos) {
      const std::string sub = folder.substr(slash + 1);
      take = sub == "plots" || sub == "stills" || (frames && sub == "frames");
    }
    if (take) out.push_back(f);
  }
  return out;
}

ImageCopies image_copies(const std::string& name) {
  const std::string stem = "images/" + name.substr(0, name.size() - 4);  // without ".png"
  return {stem + ".base.png", stem + ".new.png", stem + ".diff.png"};
}

// ---------------------------------------------------------------------------------------------
// The model's verdicts and the page

int CompareModel::metrics_exceeded() const {
  return int(std::count_if(metrics.begin(), metrics.end(), [](const MetricDelta& d) { return d.exceeded; }));
}

int CompareModel::images_changed() const {
  return int(std::count_if(images.begin(), images.end(),
                           [](const ImageComparison& i) { return i.pair.status != PairStatus::within; }));
}

namespace {

std::string plural(int n, const char* one, const char* many) { return std::to_string(n) + " " + (n == 1 ? one : many); }

std::string value_text(const std::optional<MetricValue>& v) {
  if (!v) return "(absent)";
  if (!v->number) return v->text;
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.7g", *v->number);
  return buf;
}

std::string delta_text(const MetricDelta& d) {
  const std::optional<double> x = d.delta();
  if (!x) return "";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%+.3g", *x);
  return buf;
}

// "+-0.001" for abs + rel |base| at this base value.
std::string tolerance_text(const MetricDelta& d) {
  if (!(d.base && d.base->number)) return d.base && d.now ? "must match" : "";
  char buf[48];
  std::snprintf(buf, sizeof buf, "&plusmn;%.3g", d.tol.abs + d.tol.rel * std::abs(*d.base->number));
  return buf;
}

std::string image_status(const PairResult& r) {
  switch (r.status) {
    case PairStatus::within: return "unchanged";
    case PairStatus::different: return "changed";
    case PairStatus::missing_actual: return "only in base";
    case PairStatus::missing_expected: return "only in new";
    case PairStatus::error: break;
  }
  return "unreadable";
}

}  // namespace

std::string compare_summary(const CompareModel& m) {
  return std::string("compare: ") + (m.differs() ? "DIFFERENT" : "SAME") + ": " +
         std::to_string(m.metrics_exceeded()) + " of " + plural(int(m.metrics.size()), "metric", "metrics") +
         " over tolerance, " + std::to_string(m.images_changed()) + " of " +
         plural(int(m.images.size()), "image", "images") + " changed, " +
         plural(int(m.scenario.size()), "scenario key", "scenario keys") + " changed";
}

std::vector<std::string> difference_lines(const CompareModel& m) {
  std::vector<std::string> out;
  for (const ScenarioKeyDiff& k : m.scenario)
    out.push_back("scenario " + k.key + ": " + (k.base.empty() ? "(absent)" : k.base) + " -> " +
                  (k.now.empty() ? "(absent)" : k.now));
  for (const MetricDelta& d : m.metrics)
    if (d.exceeded) {
      const std::string delta = delta_text(d);
      out.push_back("metric " + d.name + ": " + value_text(d.base) + " -> " + value_text(d.now) +
                    (delta.empty() ? "" : " (" + delta + ")"));
    }
  for (const ImageComparison& i : m.images) {
    const PairResult& r = i.pair;
    if (r.status == PairStatus::within) continue;
    const std::string why = r.status == PairStatus::different ? i.figures : r.status == PairStatus::error ? r.message : "";
    out.push_back("image " + r.name + ": " + image_status(r) + (why.empty() ? "" : ": " + why));
  }
  return out;
}

namespace {

// Drives every .flip: the slider sets the new image's opacity (0 = base, 100 = new); the button
// and a click on the picture flip between the two. data-showing says which one is on top.
constexpr const char* kFlipScript = R"js(
for (const f of document.querySelectorAll('.flip')) {
  const img = f.querySelector('img.new'), range = f.querySelector('input[type=range]');
  const button = f.querySelector('button'), label = f.querySelector('.showing');
  const set = (v) => {
    range.value = v; img.style.opacity = String(v / 100);
    f.dataset.showing = v >= 50 ? 'new' : 'base';
    label.textContent = v === 0 ? 'base' : v === 100 ? 'new' : v + ' % new';
    button.textContent = v >= 50 ? 'Show base' : 'Show new';
  };
  range.addEventListener('input', () => set(Number(range.value)));
  const flip = () => set(Number(range.value) >= 50 ? 0 : 100);
  button.addEventListener('click', flip);
  f.querySelector('.stack').addEventListener('click', flip);
  set(0);
}
)js";

std::string side_line(const char* label, const std::string& dir, const Provenance& p) {
  std::string s = std::string("<li>") + label + ": <code>" + html_escape(dir) + "</code>";
  if (!p.command.empty()) s += " &mdash; <code>" + html_escape(p.command) + "</code>";
  if (!p.date_utc.empty()) s += ", " + html_escape(p.date_utc);
  if (!p.git_commit.empty()) s += ", commit " + html_escape(p.git_commit);
  return s + "</li>\n";
}

// "+12.5 %" for the relative change, "&mdash;" without one (base 0 or not a number).
std::string percent_text(const MetricDelta& d) {
  const std::optional<double> r = d.relative_change();
  if (!r) return "&mdash;";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%+.3g %%", 100.0 * *r);
  return buf;
}

std::string metric_rows(const std::vector<MetricDelta>& ds, bool exceeded) {
  Table t{{"metric", "base", "new", "unit", "delta", "delta %", "tolerance", "verdict"}};
  t.cell_cls = {"", "num", "num", "", "num", "num", "num", ""};
  for (const MetricDelta& d : ds)
    if (d.exceeded == exceeded)
      t.rows.push_back({"<code>" + html_escape(d.name) + "</code>", html_escape(value_text(d.base)),
                        html_escape(value_text(d.now)), html_escape(metric_unit(d.kind)), delta_text(d),
                        percent_text(d), tolerance_text(d),
                        d.exceeded ? "<span class=\"bad\">over</span>" : "<span class=\"good\">within</span>"});
  return t.html();
}

std::string verdict_cell(const std::string& text) {
  for (Verdict v : {Verdict::met, Verdict::not_met, Verdict::not_exercised})
    if (text == verdict_name(v)) return verdict_badge(v);
  return html_escape(text);
}

// One share or settling time of a requirement: "accuracy share: 99.8 % / 97.1 % (-2.7 pp)".
std::string requirement_figure(const MetricDelta& d) {
  const std::string field = d.name.substr(d.name.rfind('.') + 1);
  const bool share = d.kind == "share";
  const auto side = [&](const std::optional<MetricValue>& v) {
    if (!v || !v->number) return std::string("&mdash;");
    char buf[48];
    std::snprintf(buf, sizeof buf, share ? "%.4g %%" : "%.4g s", share ? 100.0 * *v->number : *v->number);
    return std::string(buf);
  };
  std::string s = html_escape(field) + ": " + side(d.base) + " / " + side(d.now);
  if (const std::optional<double> x = d.delta()) {
    char buf[48];
    std::snprintf(buf, sizeof buf, share ? " (%+.3g pp)" : " (%+.3g s)", share ? 100.0 * *x : *x);
    s += d.exceeded ? "<span class=\"bad\">" + std::string(buf) + "</span>" : std::string(buf);
  }
  return s;
}

std::string verdict_section(const std::vector<VerdictChange>& vs) {
  std::ostringstream o;
  o << "<section id=\"requirements\"><h2>Requirements per mode</h2>\n";
  if (vs.empty()) return o.str() + "<p class=\"note\">Neither folder holds requirement verdicts.</p></section>\n";
  for (const VerdictChange& v : vs)
    if (v.regressed())
      o << "<p class=\"headline bad\">" << html_escape(v.what) << ": met in base, not met in new</p>\n";
  o << "<p class=\"note\">Each mode's verdict and the mission's (the run report's requirements), base and new; "
       "the shares of the counted time within the bounds and the worst review settling, base / new (delta).</p>\n";
  Table t{{"requirement", "base", "new", "changed", "shares and settling: base / new (delta)"}};
  for (const VerdictChange& v : vs) {
    std::string figures;
    for (const MetricDelta* d : v.figures) figures += (figures.empty() ? "" : "<br>") + requirement_figure(*d);
    t.rows.push_back({html_escape(v.what), verdict_cell(v.base), verdict_cell(v.now),
                      v.regressed()  ? "<span class=\"bad\">yes: met &rarr; not met</span>"
                      : v.changed() ? "<span class=\"bad\">yes</span>"
                                    : "<span class=\"good\">no</span>",
                      figures.empty() ? "&mdash;" : figures});
  }
  return o.str() + t.html() + "</section>\n";
}

std::string figure(const std::string& src, const std::string& caption, const std::string& alt) {
  return "<figure><img src=\"" + html_escape(src) + "\" alt=\"" + html_escape(alt) + "\" loading=\"lazy\"><figcaption>" +
         caption + "</figcaption></figure>";
}

std::string overlay_section(const std::vector<CurveOverlay>& overlays) {
  if (overlays.empty()) return "";
  std::string s = "<section id=\"overlays\"><h2>Pointing error, base and new</h2>\n<p class=\"note\">Each case's "
                  "pointing error &Phi; of both folders on one axis: base grey, new in colour.</p>\n<div class=\"row\">";
  for (const CurveOverlay& c : overlays)
    s += figure(c.file, html_escape(c.kase), c.kase + ": pointing error, base (grey) and new (colour)");
  return s + "</div></section>\n";
}

std::string changed_image(const ImageComparison& i) {
  const PairResult& r = i.pair;
  const ImageCopies c = image_copies(r.name);
  const std::string n = html_escape(r.name);
  std::string s = "<div class=\"pair\" id=\"img-" + n + "\"><h3><code>" + n + "</code>: " + image_status(r) + "</h3>\n";
  if (r.status != PairStatus::different) {
    const std::string present = r.status == PairStatus::missing_actual ? c.base : r.status == PairStatus::missing_expected ? c.now : "";
    if (r.status == PairStatus::error) s += "<p class=\"figures\">" + html_escape(r.message) + "</p>\n";
    if (!present.empty()) s += "<div class=\"row\">" + figure(present, image_status(r), r.name + ", " + image_status(r)) + "</div>\n";
    return s + "</div>\n";
  }
  s += "<p class=\"figures\">" + html_escape(i.figures) + "</p>\n<div class=\"row\">";
  s += figure(c.base, "base", r.name + " in the base folder");
  s += figure(c.now, "new", r.name + " in the new folder");
  s += figure(c.diff, "difference (red: over the channel tolerance, blue: within, grey: unchanged)",
              r.name + ": amplified difference, changed pixels red or blue on the dimmed base image");
  s += "<figure class=\"flip\"><div class=\"stack\"><img class=\"base\" src=\"" + html_escape(c.base) + "\" alt=\"" + n +
       ", base (flip view)\"><img class=\"new\" src=\"" + html_escape(c.now) + "\" alt=\"" + n +
       ", new (flip view)\"></div><div class=\"flip-controls\"><button type=\"button\">Show new</button>"
       "<input type=\"range\" min=\"0\" max=\"100\" value=\"0\" aria-label=\"Blend from base (0) to new (100)\">"
       "<span class=\"showing\">base</span></div><figcaption>flip: click the picture or the button, or slide "
       "to blend base into new</figcaption></figure>";
  return s + "</div></div>\n";
}

}  // namespace

std::string compare_html(const CompareModel& m) {
  std::ostringstream o;
  const bool differs = m.differs();
  const std::vector<VerdictChange> verdicts = verdict_changes(m.metrics);
  int changed = 0, regressed = 0;
  for (const VerdictChange& v : verdicts) changed += v.changed(), regressed += v.regressed();
  const std::string summary = compare_summary(m);
  o << page_head(std::string("marsadcs compare: ") + (differs ? "DIFFERENT" : "SAME"));
  o << "<header class=\"hero\"><div class=\"wrap\">\n<p class=\"kicker\">marsadcs compare (" << folder_kind_name(m.kind)
    << " folders)</p>\n<h1 class=\"verdict " << (differs ? "different\">DIFFERENT" : "same\">SAME") << "</h1>\n"
    << "<p class=\"lede\">" << html_escape(summary.substr(summary.find(": ", 9) + 2)) << ".</p>\n<ul class=\"lede\">"
    << side_line("base", m.base_dir, m.base_provenance) << side_line("new", m.new_dir, m.new_provenance) << "<li>tolerances: "
    << (m.tolerances.source.empty() ? std::string("built-in defaults") : "<code>" + html_escape(m.tolerances.source) + "</code>")
    << "; images: imgdiff's rule (" << html_escape(m.image_rule) << ")"
    << (m.frames ? "; animation frames included" : "; animation frames not compared (--frames)") << "</li></ul>\n"
    << "<div class=\"cards\">\n";
  std::string regressions;
  for (const VerdictChange& v : verdicts)
    if (v.regressed()) regressions += (regressions.empty() ? "" : ", ") + v.what;
  o << card_html(regressed ? "fail" : changed ? "" : "pass", "Requirement verdicts changed",
                 std::to_string(changed) + " / " + std::to_string(verdicts.size()),
                 regressed ? "met -> not met: " + regressions : changed ? "none met -> not met" : "every verdict as in base");
  o << card_html(m.metrics_exceeded() ? "fail" : "pass", "Metrics over tolerance",
                 std::to_string(m.metrics_exceeded()) + " / " + std::to_string(m.metrics.size()), "");
  o << card_html(m.images_changed() ? "fail" : "pass", "Images changed",
                 std::to_string(m.images_changed()) + " / " + std::to_string(m.images.size()), m.image_rule);
  o << card_html("", "Scenario keys changed", std::to_string(m.scenario.size()), "the cause, not counted as a difference");
  o << "</div></div></header>\n<main>\n" << verdict_section(verdicts);

  o << "<section id=\"metrics\"><h2>Changed metrics (" << m.metrics_exceeded() << ")</h2>\n";
  if (m.metrics_exceeded() > 0)
    o << "<p>A metric is over when |new &minus; base| &gt; abs + rel &middot; |base|; a metric on one side only, "
         "or a text (check verdict, switch modes, &ldquo;not settled&rdquo;) that differs, is over too.</p>\n"
      << "<div class=\"changed-metrics\">" << metric_rows(m.metrics, true) << "</div>";
  else
    o << "<p>Every metric is within its tolerance.</p>\n";
  o << "<details><summary>" << int(m.metrics.size()) - m.metrics_exceeded() << " metrics within tolerance</summary>\n"
    << metric_rows(m.metrics, false) << "</details></section>\n";

  o << "<section id=\"scenario\"><h2>Changed scenario keys (" << m.scenario.size() << ")</h2>\n";
  if (m.scenario.empty()) {
    o << "<p>The two scenario.toml files hold the same keys and values.</p>\n";
  } else {
    Table t{{"key", "base", "new"}};
    const auto code = [](const std::string& v) { return "<code>" + html_escape(v.empty() ? "(absent)" : v) + "</code>"; };
    for (const ScenarioKeyDiff& k : m.scenario) t.rows.push_back({code(k.key), code(k.base), code(k.now)});
    o << t.html();
  }
  o << "</section>\n" << overlay_section(m.overlays) << "<section id=\"images\"><h2>Changed images ("
    << m.images_changed() << " of " << m.images.size() << ")</h2>\n";
  for (const ImageComparison& i : m.images)
    if (i.pair.status != PairStatus::within) o << changed_image(i);
  o << "<details><summary>" << int(m.images.size()) - m.images_changed() << " unchanged images</summary><ul>\n";
  for (const ImageComparison& i : m.images)
    if (i.pair.status == PairStatus::within)
      o << "<li><code>" << html_escape(i.pair.name) << "</code>: " << html_escape(i.figures) << "</li>\n";
  o << "</ul></details></section>\n</main>\n<script>" << kFlipScript << "</script>\n</body></html>\n";
  return o.str();
}

}  // namespace marsadcs
