#pragma once
/// What a campaign measures per run: the metric table (one home for names, units, labels) and
/// the measurement of one trajectory, built on the report's metrics (analysis/metrics.hpp) so a
/// campaign's settling time is the report's.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/simulate.hpp"

namespace marsadcs {

enum class Metric { settle_s, overshoot_pct, peak_u_Nm, max_rate_deg_s, final_error_deg, n_switches, worst_slew_settle_s };
inline constexpr int kMetricCount = 7;

struct MetricInfo {
  Metric metric;
  const char* name;         // runs.csv / summary.csv column, [requirements] key
  const char* label;        // for pages and plot axes (plot markup)
  const char* unit;         // "s", "%", "N m", "deg/s", "deg", "-"
  bool mission_only;
  const char* description;  // one sentence for the page
};
/// The metrics in column order.
const std::vector<MetricInfo>& metric_table();
const MetricInfo& metric_info(Metric m);
/// The metrics of a case (the mission has the two switch metrics too).
std::vector<Metric> case_metrics_list(Case c);
/// Metric by name; nullptr when unknown.
const MetricInfo* find_metric(const std::string& name);

/// How a run ended.
enum class RunStatus { ok, diverged, failed };
const char* status_name(RunStatus s);

struct RunMetrics {
  RunStatus status = RunStatus::ok;
  std::string error;                                        // why, when not ok
  std::array<std::optional<double>, kMetricCount> value{};  // nullopt: not defined (not settled, not ok)
  std::optional<double> get(Metric m) const { return value[static_cast<int>(m)]; }
};

/// The metrics of one trajectory of case c: settle_s and overshoot_pct over the first
/// acquisition (single-mode: the whole run; mission: until the first switch, as the report),
/// peak_u_Nm = max |u_B,i|, max_rate_deg_s = max |omega_BN_B|, final_error_deg at the last
/// sample, and for the mission n_switches and the longest slew settling time (nullopt when a
/// slew does not settle before the next switch).
RunMetrics measure_run(Case c, const std::vector<Sample>& samples, const std::vector<SwitchEvent>& events);

}  // namespace marsadcs
