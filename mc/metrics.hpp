#pragma once
/// What a campaign measures per run: the metric table (one home for names, units, labels) and
/// the measurement of one trajectory, built on the report's metrics (analysis/metrics.hpp) so a
/// campaign's settling time is the report's, and its per-mode accuracy and stability the
/// report's (analysis/mode_requirements.hpp).
#include <optional>
#include <string>
#include <vector>

#include "analysis/mode_requirements.hpp"
#include "engine/simulate.hpp"

namespace marsadcs {

/// The whole-run metrics, then in_spec_fraction; the per-mode metrics follow (mode_metric).
enum class Metric : int { settle_s, overshoot_pct, peak_u_Nm, max_rate_deg_s, final_error_deg, n_switches, worst_slew_settle_s, in_spec_fraction };
/// The metrics of each pointing mode with [requirements.MODE], "MODE_<name>" in the table.
enum class ModeMetric : int { counted_s, accuracy_p99_deg, accuracy_fraction, stability_p99_deg_s, stability_fraction };
inline constexpr int kModeMetricCount = 5;
/// The metric of kind k of pointing mode m.
Metric mode_metric(Mode m, ModeMetric k);

struct MetricInfo {
  Metric metric;
  std::string name;         // runs.csv / summary.csv column, [requirements] key (whole-run metrics)
  std::string label;        // for pages and plot axes (plot markup)
  const char* unit;         // "s", "%", "N m", "deg/s", "deg", "-"
  bool mission_only;
  std::string description;  // one sentence for the page
  Mode mode = Mode::none;   // a per-mode metric's mode
  bool windowed = false;    // measured over mode windows: defined only when they counted time
  /// What the scenario must have for the metric to be defined.
  enum class Needs { nothing, estimator, wheels, momentum, environment, power, link, science, planned, budget } needs = Needs::nothing;
};

/// The optional models of a campaign's scenario that add metrics.
struct MetricScope {
  bool estimator = false;  // [sensors] with the MEKF
  bool wheels = false;     // [wheels]
  bool momentum = false;   // [momentum]
  bool environment = false;  // any [environment] key (the environment rows)
  bool power = false, link = false, science = false;  // [power], [link], [science] (the budget rows)
  bool planned = false;      // [guidance] slew = "eigenaxis"
  /// [wheels], the environment rows and [requirements.mission] momentum_margin or
  /// propellant_g_per_year (the momentum budget's metrics: only when a campaign asks for them).
  bool budget = false;
};
MetricScope metric_scope(const Scenario& s);
/// The metrics in column order (index = Metric value).
const std::vector<MetricInfo>& metric_table();
const MetricInfo& metric_info(Metric m);
/// Number of metrics in the table.
inline int metric_count() { return int(metric_table().size()); }
/// The optional models' metrics, after the per-mode ones in the table: the estimator's
/// knowledge_p99_deg and nees_mean; the wheels' peak_wheel_speed_pct; the unloading's unloads
/// and propellant_g; the Mars environment's eclipse_s and srp_momentum; the star tracker's
/// blinded_s (with an estimator); the planned slews' slew_time_s; the budgets' min_soc and
/// energy_margin ([power]), link_minutes_per_sol and data_mbit_per_sol ([link]) and
/// science_minutes_per_orbit ([science]), named as their [requirements.mission] keys; the momentum
/// budget's momentum_margin and propellant_g_per_year (analysis/momentum_budget.hpp).
enum class ModelMetric : int {
  knowledge_p99_deg, nees_mean, peak_wheel_speed_pct, unloads, propellant_g, eclipse_s, srp_momentum,
  blinded_s, slew_time_s, min_soc, energy_margin, link_minutes_per_sol, data_mbit_per_sol, science_minutes_per_orbit,
  momentum_margin, propellant_g_per_year
};
Metric model_metric(ModelMetric k);

/// The metrics of a case (the mission has the two switch metrics too) and, when some mode has
/// bounds, in_spec_fraction and the per-mode metrics of every mode with bounds; then those of
/// the optional models in scope.
std::vector<Metric> case_metrics_list(Case c, const ModeBoundsSet& bounds = {}, const MetricScope& scope = {});
/// Metric by name; nullptr when unknown.
const MetricInfo* find_metric(const std::string& name);

/// How a run ended.
enum class RunStatus { ok, diverged, failed };
const char* status_name(RunStatus s);

struct RunMetrics {
  RunStatus status = RunStatus::ok;
  std::string error;                                        // why, when not ok
  /// Per metric of the table; nullopt: not defined (not settled, not exercised, not ok).
  std::vector<std::optional<double>> value = std::vector<std::optional<double>>(std::size_t(metric_count()));
  std::optional<double> get(Metric m) const { return value[static_cast<int>(m)]; }
};

/// The metrics of one trajectory of case c: settle_s and overshoot_pct over the first
/// acquisition (single-mode: the whole run; mission: until the first switch, as the report),
/// peak_u_Nm = max |u_B,i|, max_rate_deg_s = max |omega_BN_B|, final_error_deg at the last
/// sample, and for the mission n_switches and the longest slew settling time (nullopt when a
/// slew does not settle before the next switch); with bounds, the per-mode metrics of the modes
/// with bounds (MODE_counted_s 0 and the others nullopt when a mode counted no time) and
/// in_spec_fraction.
/// With estimates (an estimator): knowledge_p99_deg, the 99th percentile over the samples of the
/// knowledge error angle |dtheta|, and nees_mean, the mean NEES over the samples. With wheels:
/// peak_wheel_speed_pct = 100 max |Omega_i| / max_speed; with unloading (s.momentum): unloads,
/// the unloading phases begun, and propellant_g = 1000 sum over the unloading steps of
/// propellant_rate(couple) h [g]. With the environment's keys (analysis/environment_metrics.hpp):
/// eclipse_s, the time with the lit fraction below 1, and srp_momentum, |int [NB] L_srp_B dt| at
/// the end [N m s]. With an estimator blinded_s, the star tracker's outages over the run [s]; with
/// planned slews slew_time_s, the longest run of samples with the slew flag [s]. With budget rows
/// (analysis/budget_metrics.hpp): the budgets' metrics.
/// With the momentum budget's scope: momentum_margin, the least margin of |h_B| to the
/// wheels' envelope [-], and (with [momentum]) propellant_g_per_year, extrapolated from the
/// secular rate [g per Mars year].
RunMetrics measure_run(Case c, const Trajectory& tr, const Scenario& s, const ModeBoundsSet& bounds = {});

}  // namespace marsadcs
