#include "analysis/environment_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "engine/mrp.hpp"
#include "engine/scenario.hpp"

namespace marsadcs {

namespace {

void check_environment_rows(const std::vector<Sample>& samples, const std::vector<EnvironmentSample>& env) {
  if (env.size() != samples.size())
    throw InputError("the trajectory has " + std::to_string(env.size()) + " environment rows for " +
                     std::to_string(samples.size()) + " samples: run it with an [environment] key on");
}

}  // namespace

std::vector<ShadowInterval> shadow_intervals(const std::vector<Sample>& samples, const std::vector<EnvironmentSample>& env) {
  check_environment_rows(samples, env);
  std::vector<ShadowInterval> out;
  // 0 lit, 1 penumbra, 2 umbra
  auto kind = [&](std::size_t k) { return env[k].lit >= 1.0 ? 0 : env[k].lit <= 0.0 ? 2 : 1; };
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const int now = kind(k), before = k > 0 ? kind(k - 1) : 0;
    if (now == before) continue;
    if (before != 0) out.back().t1 = samples[k].t;
    if (now != 0) out.push_back({samples[k].t, samples.back().t, now == 2});
  }
  return out;
}

std::vector<ShadowPass> shadow_passes(const std::vector<Sample>& samples, const std::vector<EnvironmentSample>& env) {
  check_environment_rows(samples, env);
  std::vector<ShadowPass> out;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double nu = env[k].lit;
    const bool shadow = nu < 1.0, was = k > 0 && env[k - 1].lit < 1.0;
    if (shadow && !was) out.push_back({samples[k].t, std::nullopt, 0.0, 0.0});
    if (!shadow && was) out.back().exit = samples[k].t;
    if (shadow && k + 1 < samples.size()) {
      const double h = samples[k + 1].t - samples[k].t;
      (nu <= 0.0 ? out.back().umbra_s : out.back().penumbra_s) += h;
    }
  }
  return out;
}

const char* disturbance_label(DisturbanceSource d) {
  switch (d) {
    case DisturbanceSource::gravity_gradient: return "gravity gradient";
    case DisturbanceSource::solar_pressure: return "solar pressure";
    case DisturbanceSource::drag: return "drag";
  }
  return "";
}

const char* disturbance_column(DisturbanceSource d) {
  switch (d) {
    case DisturbanceSource::gravity_gradient: return "L_gg_B";
    case DisturbanceSource::solar_pressure: return "L_srp_B";
    case DisturbanceSource::drag: return "L_drag_B";
  }
  return "";
}

const Vec3& disturbance_torque(const EnvironmentSample& e, DisturbanceSource d) {
  switch (d) {
    case DisturbanceSource::gravity_gradient: return e.L_gg_B;
    case DisturbanceSource::solar_pressure: return e.L_srp_B;
    case DisturbanceSource::drag: return e.L_drag_B;
  }
  return e.L_gg_B;
}

std::vector<Vec3> disturbance_momentum_N(const std::vector<Sample>& samples, const std::vector<EnvironmentSample>& env,
                                         DisturbanceSource d) {
  check_environment_rows(samples, env);
  std::vector<Vec3> L_N(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k)
    L_N[k] = mrp_to_dcm(samples[k].sigma_BN).transpose() * disturbance_torque(env[k], d);
  return running_integral(samples, L_N);
}

std::vector<Vec3> running_integral(const std::vector<Sample>& samples, const std::vector<Vec3>& L) {
  std::vector<Vec3> H(samples.size(), Vec3::Zero());
  for (std::size_t k = 1; k < samples.size() && k < L.size(); ++k)
    H[k] = H[k - 1] + 0.5 * (samples[k].t - samples[k - 1].t) * (L[k - 1] + L[k]);
  return H;
}

EnvironmentMetrics environment_metrics(const std::vector<Sample>& samples, const std::vector<EnvironmentSample>& env) {
  EnvironmentMetrics m;
  m.passes = shadow_passes(samples, env);
  for (const ShadowPass& p : m.passes) {
    m.umbra_s += p.umbra_s;
    m.penumbra_s += p.penumbra_s;
  }
  m.shadow_s = m.umbra_s + m.penumbra_s;
  Vec3 total = Vec3::Zero();
  for (int i = 0; i < kDisturbanceSources; ++i) {
    const auto d = DisturbanceSource(i);
    DisturbanceSummary& out = m.source[std::size_t(i)];
    for (const EnvironmentSample& e : env) out.peak_Nm = std::max(out.peak_Nm, disturbance_torque(e, d).norm());
    const std::vector<Vec3> H = disturbance_momentum_N(samples, env, d);
    if (H.empty()) continue;
    out.secular_Nms = H.back().norm();
    total += H.back();
  }
  m.total_secular_Nms = total.norm();
  bool first = true;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    const Vec3 h = samples[k].r_LMO_N.cross(samples[k + 1].r_LMO_N);
    if (!(h.norm() > 0.0)) continue;
    const double beta = std::asin(std::clamp(env[k].sun_N.normalized().dot(h.normalized()), -1.0, 1.0));
    m.beta_min = first ? beta : std::min(m.beta_min, beta);
    m.beta_max = first ? beta : std::max(m.beta_max, beta);
    first = false;
  }
  return m;
}

}  // namespace marsadcs
