#include "analysis/wheel_metrics.hpp"

#include <algorithm>
#include <string>

#include "engine/flight/null_space.hpp"

namespace marsadcs {

WheelMetrics wheel_metrics(const std::vector<Sample>& samples, const std::vector<WheelSample>& wheels,
                           const Wheels& w, const MomentumUnloading* momentum) {
  if (wheels.size() != samples.size())
    throw InputError(std::to_string(wheels.size()) + " wheel rows for " + std::to_string(samples.size()) +
                     " samples: the simulation logs one per sample");
  WheelMetrics m;
  double peak = 0.0, propellant = 0.0;
  for (std::size_t k = 0; k < wheels.size(); ++k) {
    const WheelSample& x = wheels[k];
    const double fastest = x.Omega.size() ? x.Omega.cwiseAbs().maxCoeff() : 0.0;
    peak = std::max(peak, fastest);
    const double step = k + 1 < samples.size() ? samples[k + 1].t - samples[k].t : 0.0;  // held until the next sample
    if (fastest >= w.max_speed) {
      if (!m.first_saturation_s) m.first_saturation_s = samples[k].t;
      m.saturated_s += step;
    }
    if (momentum && x.unloading) m.unloads += k == 0 || !wheels[k - 1].unloading;
    if (momentum && x.detumbling) m.detumble_s += step;
    // Unloading and detumbling: the couple the step held (zero otherwise).
    if (momentum) propellant += propellant_rate(*momentum, x.thruster_B) * step;
  }
  m.peak_speed = peak;
  m.peak_speed_pct = 100.0 * peak / w.max_speed;
  m.propellant_g = 1000.0 * propellant;
  if (w.null_time_constant && !wheels.empty()) {
    const NullSpaceManagement null_space(w);
    m.null_speed_start = null_space.speed_error(wheels.front().Omega).norm();
    m.null_speed_end = null_space.speed_error(wheels.back().Omega).norm();
  }
  return m;
}

}  // namespace marsadcs
