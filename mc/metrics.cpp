#include "mc/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/analysis.hpp"
#include "analysis/metrics.hpp"

namespace marsadcs {

const std::vector<MetricInfo>& metric_table() {
  static const std::vector<MetricInfo> table = {
      {Metric::settle_s, "settle_s", "95 % settling time", "s", false,
       "time after which the pointing error stays within 5 % of its largest value, first acquisition"},
      {Metric::overshoot_pct, "overshoot_pct", "overshoot", "%", false,
       "largest opposite-sign excursion of a \u03c3_{B/R} axis, in % of the largest |\u03c3_{B/R}|, first acquisition"},
      {Metric::peak_u_Nm, "peak_u_Nm", "peak torque", "N m", false, "largest |u_{B,i}| over the run"},
      {Metric::max_rate_deg_s, "max_rate_deg_s", "largest body rate", "deg/s", false, "largest |\u03c9_{B/N}| over the run"},
      {Metric::final_error_deg, "final_error_deg", "final pointing error", "deg", false,
       "4 atan |\u03c3_{B/R}| at the last step"},
      {Metric::n_switches, "n_switches", "mode switches", "-", true, "number of mode switches in the mission"},
      {Metric::worst_slew_settle_s, "worst_slew_settle_s", "longest slew settling time", "s", true,
       "largest 95 % settling time of the slews after the mission's switches"},
  };
  return table;
}

const MetricInfo& metric_info(Metric m) { return metric_table()[static_cast<int>(m)]; }

std::vector<Metric> case_metrics_list(Case c) {
  std::vector<Metric> out;
  for (const MetricInfo& m : metric_table())
    if (c.mission || !m.mission_only) out.push_back(m.metric);
  return out;
}

const MetricInfo* find_metric(const std::string& name) {
  for (const MetricInfo& m : metric_table())
    if (name == m.name) return &m;
  return nullptr;
}

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::ok: return "ok";
    case RunStatus::diverged: return "diverged";
    case RunStatus::failed: return "failed";
  }
  return "";
}

RunMetrics measure_run(Case c, const std::vector<Sample>& samples, const std::vector<SwitchEvent>& events) {
  RunMetrics r;
  auto set = [&](Metric m, std::optional<double> v) { r.value[static_cast<int>(m)] = v; };
  const CaseMetrics acq = window_metrics(samples, samples.front().t, acquisition_end(c, samples, events));
  set(Metric::settle_s, acq.settling_time);
  set(Metric::overshoot_pct, 100.0 * acq.peak_overshoot);
  double peak_u = 0.0, rate2 = 0.0;
  for (const Sample& x : samples) {
    peak_u = std::max(peak_u, x.u_B.cwiseAbs().maxCoeff());
    rate2 = std::max(rate2, x.omega_BN_B.squaredNorm());
  }
  set(Metric::peak_u_Nm, peak_u);
  set(Metric::max_rate_deg_s, std::sqrt(rate2) / kDeg);
  set(Metric::final_error_deg, pointing_error_deg(samples.back()));
  if (c.mission) {
    set(Metric::n_switches, double(events.size()));
    std::optional<double> worst;
    const auto slews = slew_metrics(samples, events);
    for (const SlewMetrics& s : slews) {
      if (!s.metrics.settling_time) {
        worst.reset();
        break;
      }
      worst = std::max(worst.value_or(0.0), *s.metrics.settling_time);
    }
    set(Metric::worst_slew_settle_s, worst);
  }
  return r;
}

}  // namespace marsadcs
