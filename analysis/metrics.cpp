#include "analysis/metrics.hpp"

#include <algorithm>
#include <cmath>

#include "engine/dynamics.hpp"
#include "engine/mrp.hpp"
#include "engine/step/torques.hpp"

namespace marsadcs {

double percentile_sorted(std::span<const double> sorted, double p) {
  if (sorted.empty()) return 0.0;
  const double h = (double(sorted.size()) - 1.0) * p;
  const std::size_t lo = std::size_t(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - double(lo)) * (sorted[hi] - sorted[lo]);
}

double pointing_error_deg(const Sample& x) { return mrp_angle(x.sigma_BR) / kDeg; }

double rate_error_deg_s(const Sample& x) { return x.omega_BR_B.norm() / kDeg; }

std::optional<double> settling_time(std::span<const double> t, std::span<const double> y,
                                    double fraction) {
  if (t.empty() || t.size() != y.size()) return std::nullopt;
  // Band relative to the largest excursion in the window.
  double peak = 0.0;
  for (double v : y) peak = std::max(peak, std::abs(v));
  const double band = fraction * peak;
  // Last sample outside the band.
  std::size_t k = y.size();
  for (std::size_t i = y.size(); i-- > 0;)
    if (std::abs(y[i]) > band) {
      k = i;
      break;
    }
  if (k == y.size()) return 0.0;
  if (k + 1 == y.size()) return std::nullopt;
  // Linear interpolation of the band crossing between samples k and k + 1.
  const double a = std::abs(y[k]), b = std::abs(y[k + 1]);
  const double s = a > b ? (a - band) / (a - b) : 0.0;
  return t[k] + s * (t[k + 1] - t[k]) - t.front();
}

double overshoot(std::span<const double> y, std::optional<double> reference) {
  // Largest excursion A and where it happens.
  std::size_t ia = 0;
  for (std::size_t i = 1; i < y.size(); ++i)
    if (std::abs(y[i]) > std::abs(y[ia])) ia = i;
  if (y.empty() || y[ia] == 0.0) return 0.0;
  // Largest opposite-sign excursion after it.
  const double sign = y[ia] > 0.0 ? 1.0 : -1.0;
  double opposite = 0.0;
  for (std::size_t i = ia + 1; i < y.size(); ++i) opposite = std::max(opposite, -sign * y[i]);
  return opposite / reference.value_or(std::abs(y[ia]));
}

CaseMetrics window_metrics(const std::vector<Sample>& samples, double t_begin, double t_end,
                           const DisturbanceModel& disturbance) {
  std::optional<TorqueSet> environment;
  if (disturbance.scenario && any_environment_torque(*disturbance.scenario)) environment.emplace(*disturbance.scenario, false);
  CaseMetrics m;
  m.t_begin = t_begin;
  m.t_end = t_end;
  // Samples are in increasing time (every trajectory source guarantees it): the window is one run.
  const auto first = std::partition_point(samples.begin(), samples.end(), [&](const Sample& x) { return x.t < t_begin; });
  const auto end = std::partition_point(first, samples.end(), [&](const Sample& x) { return x.t <= t_end; });
  const auto n = static_cast<std::size_t>(end - first);
  std::vector<double> t, e, s[3];
  t.reserve(n);
  e.reserve(n);
  for (auto& v : s) v.reserve(n);
  double sigma_peak = 0.0, saturated_time = 0.0;
  bool saturated = false;  // the previous sample's flag, held until this one
  for (auto it = first; it != end; ++it) {
    const Sample& x = *it;
    if (saturated) saturated_time += x.t - t.back();
    saturated = x.saturated;
    t.push_back(x.t);
    sigma_peak = std::max(sigma_peak, x.sigma_BR.norm());
    e.push_back(pointing_error_deg(x));
    for (int i = 0; i < 3; ++i) {
      s[i].push_back(x.sigma_BR[i]);
      m.peak_torque[i] = std::max(m.peak_torque[i], std::abs(x.u_B[i]));
    }
    if (environment)
      m.peak_disturbance = m.peak_disturbance.cwiseMax(environment_torque_B(*environment, x).cwiseAbs());
  }
  if (t.empty()) throw InputError("no trajectory sample in the window t = " +
                                  std::to_string(t_begin) + " .. " + std::to_string(t_end) + " s");
  m.samples = t.size();
  if (t.back() > t.front()) m.saturated_share = saturated_time / (t.back() - t.front());
  m.settling_time = settling_time(t, e);
  m.initial_error_deg = e.front();
  m.peak_error_deg = *std::max_element(e.begin(), e.end());
  if (environment) {
    double steady = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= t.back() - disturbance.T_max) steady = std::max(steady, e[k]);
    m.steady_error_deg = steady;
  }
  // Every axis against the largest attitude error, so a small axis does not look huge.
  if (sigma_peak > 0.0)
    for (int i = 0; i < 3; ++i) m.overshoot[i] = overshoot(s[i], sigma_peak);
  m.peak_overshoot = m.overshoot.maxCoeff();
  // Final state: the last sample in the window.
  const Sample* last = &*(end - 1);
  m.final_error_deg = pointing_error_deg(*last);
  m.final_rate_error_deg_s = rate_error_deg_s(*last);
  return m;
}

Vec3 environment_torque_B(TorqueSet& torques, const Sample& x) {
  torques.begin_step(x.t, 0.0);
  return torques.at(0, x.sigma_BN);
}

CaseMetrics case_metrics(const std::vector<Sample>& samples) {
  if (samples.empty()) throw InputError("empty trajectory");
  return window_metrics(samples, samples.front().t, samples.back().t);
}

std::vector<SlewMetrics> slew_metrics(const std::vector<Sample>& samples,
                                      const std::vector<SwitchEvent>& events,
                                      const DisturbanceModel& disturbance) {
  std::vector<SlewMetrics> out;
  if (samples.empty()) return out;
  for (std::size_t k = 0; k < events.size(); ++k) {
    const double end = k + 1 < events.size() ? events[k + 1].t_step : samples.back().t;
    // The next switch's step belongs to the next slew.
    const double last = k + 1 < events.size() ? std::nextafter(end, -1e300) : end;
    if (events[k].t_step > samples.back().t) break;
    out.push_back({events[k], window_metrics(samples, events[k].t_step, last, disturbance)});
    out.back().metrics.t_end = end;
  }
  return out;
}

bool all_finite(const std::vector<Sample>& samples) {
  for (const Sample& x : samples) {
    if (!std::isfinite(x.t)) return false;
    for (const Vec3* v : {&x.sigma_BN, &x.omega_BN_B, &x.sigma_BR, &x.omega_BR_B, &x.u_B,
                          &x.r_LMO_N, &x.r_GMO_N})
      if (!v->allFinite()) return false;
  }
  return true;
}

}  // namespace marsadcs
