#pragma once
/// `marsadcs compare BASE NEW`: what changed between two run folders (from `run`) or two campaign
/// folders (from `mc`). This part is the plain-data model and its pure functions: the folder
/// kind, the metrics of each folder (the report model's for runs, summary.csv for campaigns),
/// their comparison under absolute + relative tolerances, the scenario keys that differ, the
/// image names to compare, and the HTML page (compare_html, a pure function of the model). The
/// images themselves are compared by the caller with render/imgdiff (pipeline/compare.hpp).
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "render/gl/imgdiff.hpp"  // DiffTolerance and PairResult: plain data only, nothing linked
#include "report/model.hpp"

namespace marsadcs {

enum class FolderKind { run, campaign };
const char* folder_kind_name(FolderKind k);  // "run", "campaign"

/// The kind of dir by output_kind_of (io/run_folder.hpp): a run folder (what proves one: its
/// provenance.toml, index.html and scenario.toml), or a campaign folder (the `.marsadcs-mc`
/// marker `marsadcs mc` writes) holding summary.csv and scenario.toml. InputError (naming what
/// is missing or what the folder is) for anything else.
FolderKind folder_kind(const std::string& dir);

/// A metric agrees when |new - base| <= abs + rel * |base| (both finite), or when both are the
/// same non-number (e.g. "not settled").
struct MetricTolerance {
  double abs = 0.0, rel = 0.0;
};

/// Tolerances by metric kind ("settle_s") or by full metric name ("sun.settle_s"); a full name
/// wins over its kind, a kind over the default.
struct CompareTolerances {
  MetricTolerance fallback;                         // metrics of a kind not listed
  std::map<std::string, MetricTolerance> rules;     // kind or full name -> tolerance
  std::map<std::string, std::string> where;         // rule key -> "FILE:LINE" (from a file)
  DiffTolerance images;                             // imgdiff's rule for every image pair
  std::string source;                               // the file, "" for the built-in defaults
};

/// The built-in tolerances (README "marsadcs compare"), kind by kind.
CompareTolerances default_tolerances();

/// The kinds of metric there are, with their unit and what they measure (for --help, the page
/// and messages).
struct MetricKind {
  const char* name;
  const char* unit;
  const char* what;
};
const std::vector<MetricKind>& metric_kinds();

/// Reads a tolerances TOML file over the defaults:
///   [metrics]  default = { abs = .., rel = .. }, KIND = {..}, "CASE.NAME" = {..}
///              (a missing abs or rel keeps the default of that metric kind)
///   [images]   channel_tolerance, max_fraction, max_mean, min_ssim (as imgdiff's options)
/// InputError "FILE:LINE: key: what is allowed" for syntax errors, unknown sections or keys,
/// negative or non-finite values.
CompareTolerances read_tolerances(const std::string& path);

/// One value of a metric: a number, or a text when there is none ("not settled", "pass",
/// "sun -> nadir").
struct MetricValue {
  std::optional<double> number;
  std::string text;
};

struct NamedMetric {
  std::string name;  // "sun.settle_s", "mission.switch1.t_located_s", "settle_s.p95"
  std::string kind;  // tolerance key: "settle_s", "switch_s", "pass_fraction", ...
  MetricValue value;
};

/// Every metric of a run's report: per case (and per mission slew) the settling time, overshoot
/// per axis, peak torque per axis, initial, peak and final pointing error and final rate error;
/// the switch times and modes; the gains; the torque-free drifts; the verification checks.
std::vector<NamedMetric> run_metrics(const ReportModel& m);

/// The unit of a metric kind as metric_kinds lists it ("s", "N m"; "" for a text or an unknown kind).
std::string metric_unit(const std::string& kind);

/// Every number of a campaign's summary.csv (header
/// metric,mean,std,min,p01,p05,p50,p95,p99,max,n,pass_fraction,pass_lower95): "ROW.COLUMN",
/// kind ROW for the statistics, "n" for the count, "pass_fraction" for the two pass columns.
/// InputError naming FILE:LINE as read_summary_csv (io/summary_csv.hpp) refuses.
std::vector<NamedMetric> campaign_metrics(const std::string& summary_csv);

struct MetricDelta {
  std::string name, kind;
  std::optional<MetricValue> base, now;  // nullopt: the metric exists only on the other side
  MetricTolerance tol;
  bool exceeded = false;
  std::optional<double> delta() const;  // now - base when both are numbers
  /// (now - base) / |base| when both are numbers and base is not 0 (finite); else nullopt.
  std::optional<double> relative_change() const;
};

/// Pairs the metrics by name (base order first, then those only in new) and judges each one.
/// InputError when a rule of a tolerances file names neither a metric kind nor a metric here.
std::vector<MetricDelta> compare_metrics(const std::vector<NamedMetric>& base, const std::vector<NamedMetric>& now,
                                         const CompareTolerances& tol);

/// A scenario key whose value differs (or exists on one side only: the other is "").
struct ScenarioKeyDiff {
  std::string key;  // "control.decay_time"
  std::string base, now;
};

/// The keys of two scenario TOML texts (flattened "section.key", values as TOML writes them)
/// whose values differ. InputError naming the source on a TOML syntax error.
std::vector<ScenarioKeyDiff> compare_scenarios(const std::string& base_text, const std::string& base_source,
                                               const std::string& new_text, const std::string& new_source);

/// The PNGs compared, as relative paths, from the relative paths of a folder's files: for a run
/// CASE/plots/*.png and CASE/stills/*.png (key frames), plus CASE/frames/*.png with frames; for
/// a campaign plots/*.png.
std::vector<std::string> images_to_compare(const std::set<std::string>& files, FolderKind kind, bool frames);

/// Where the page keeps the copies of a changed image: images/NAME with ".base.png",
/// ".new.png", ".diff.png" for ".png".
struct ImageCopies {
  std::string base, now, diff;
};
ImageCopies image_copies(const std::string& name);

/// One image pair with imgdiff's line of figures (render/imgdiff describe(), filled by the
/// caller that compared the pixels).
struct ImageComparison {
  PairResult pair;
  std::string figures;
};

/// One requirement of the run (a mode, or the mission) on both sides, from the metrics
/// run_metrics names requirements.WHAT.*: its verdict, and its shares and review settling.
struct VerdictChange {
  std::string what;                          // "sun", "nadir", "gmo", "mission"
  std::string base, now;                     // "met", "not met", "not exercised"; "(absent)" on one side only
  std::vector<const MetricDelta*> figures;   // its accuracy / stability / in-spec shares, worst settling
  bool changed() const { return base != now; }
  /// The headline: met in base, not met in new.
  bool regressed() const { return base == "met" && now == "not met"; }
};

/// The requirements in the order of the metrics (modes in mode table order, then the mission).
/// The pointers point into metrics. Empty for campaign folders.
std::vector<VerdictChange> verdict_changes(const std::vector<MetricDelta>& metrics);

/// A plot drawn by the caller over both folders' data (pipeline/compare.hpp): the pointing error
/// of one case, base and new curves on one axis.
struct CurveOverlay {
  std::string kase;  // case_name: "sun", "mission"
  std::string file;  // relative to the page: overlay_file(kase)
};
/// "overlays/CASE_pointing_error.png".
std::string overlay_file(const std::string& kase);

/// Everything the comparison page shows.
struct CompareModel {
  FolderKind kind = FolderKind::run;
  std::string base_dir, new_dir;
  Provenance base_provenance, new_provenance;
  std::vector<ScenarioKeyDiff> scenario;  // changed keys only
  std::vector<MetricDelta> metrics;       // every metric compared
  std::vector<ImageComparison> images;    // every image pair (status within = unchanged)
  std::vector<CurveOverlay> overlays;     // drawn by the caller; shown beside the image pairs
  CompareTolerances tolerances;
  std::string image_rule;                 // the image tolerance in words (describe_rule)
  bool frames = false;

  int metrics_exceeded() const;
  int images_changed() const;  // different, missing on one side, or unreadable
  /// Something exceeds a tolerance: a metric, an image, or a metric or image on one side only.
  /// Changed scenario keys alone do not count (they are the cause, shown for the reader).
  bool differs() const { return metrics_exceeded() > 0 || images_changed() > 0; }
};

/// "compare: DIFFERENT: 4 of 120 metrics over tolerance, 7 of 40 images changed, 1 scenario key
/// changed" (or "compare: SAME: ...").
std::string compare_summary(const CompareModel& m);
/// One line per difference (each metric over tolerance, changed image and changed key).
std::vector<std::string> difference_lines(const CompareModel& m);

/// The page (DIR/index.html, with the run report's report.css beside it, write_report_css):
/// a header with the overall verdict and its counts as cards, then the requirements per mode and
/// of the mission (base and new verdict, changed?, shares base / new with their delta; a verdict
/// met -> not met is the headline), the changed metrics (base, new, unit, delta, delta %,
/// tolerance, verdict), the changed scenario keys, the curve overlays, each changed image as
/// base, new and difference side by side with a control that flips between base and new (click
/// or slider), the unchanged
/// metrics and images listed collapsed. Images are linked at image_copies(name); one small
/// inline script drives the flip controls.
std::string compare_html(const CompareModel& m);

}  // namespace marsadcs
