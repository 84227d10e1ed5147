#include "analysis/momentum_budget.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/flight/momentum_management.hpp"
#include "engine/flight/wheel_allocation.hpp"
#include "engine/mrp.hpp"
#include "engine/orbit.hpp"
#include "engine/units.hpp"

namespace marsadcs {

namespace {

// Most unloading steps the cycle model runs before it says the thrusters cannot keep up.
constexpr long kMaxUnloadSteps = 10000000;

// The mean rate and the per-axis amplitude of what is left over the window [t0, t0 + window].
void secular_and_cyclic(const std::vector<Sample>& samples, const std::vector<Vec3>& H, double window, Vec3& rate,
                        Vec3& amplitude) {
  const double t0 = samples.front().t, t1 = t0 + window;
  // H at t1, linear between the samples around it.
  std::size_t k = 1;
  while (k + 1 < samples.size() && samples[k].t < t1) ++k;
  const double f = (t1 - samples[k - 1].t) / (samples[k].t - samples[k - 1].t);
  const Vec3 H1 = H[k - 1] + f * (H[k] - H[k - 1]);
  rate = (H1 - H.front()) / window;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (std::size_t j = 0; j < samples.size() && samples[j].t <= t1; ++j) {
    const Vec3 left = H[j] - H.front() - rate * (samples[j].t - t0);
    lo = lo.cwiseMin(left);
    hi = hi.cwiseMax(left);
  }
  amplitude = 0.5 * (hi - lo);
}

// The first time t >= 0 at which some |Omega_i + b_i t| reaches c (none: never).
std::optional<double> first_reach(const WheelVec& Omega, const WheelVec& b, double c) {
  std::optional<double> first;
  for (int i = 0; i < Omega.size(); ++i) {
    double t;
    if (std::abs(Omega[i]) >= c) t = 0.0;
    else if (b[i] > 0.0) t = (c - Omega[i]) / b[i];
    else if (b[i] < 0.0) t = (-c - Omega[i]) / b[i];
    else continue;
    first = first ? std::min(*first, t) : t;
  }
  return first;
}

}  // namespace

double momentum_envelope(const Wheels& w, const Vec3& d) {
  const Vec3 u = d.normalized();
  double extent = std::numeric_limits<double>::infinity();
  for (int i = 0; i < w.count(); ++i)
    for (int j = i + 1; j < w.count(); ++j) {
      const Vec3 c = w.G_s.col(i).cross(w.G_s.col(j));
      if (!(c.norm() > 1e-9)) continue;  // parallel axes make no facet
      const Vec3 n = c.normalized();
      const double along = std::abs(n.dot(u));
      if (!(along > 1e-15)) continue;  // the facet's slab does not bound this direction
      double support = 0.0;
      for (int k = 0; k < w.count(); ++k) support += w.J_s[k] * w.max_speed * std::abs(n.dot(w.G_s.col(k)));
      extent = std::min(extent, support / along);
    }
  return extent;
}

MomentumBudget momentum_budget(const Scenario& s, const Trajectory& tr) {
  return momentum_budget(s, tr.samples, tr.wheels, tr.environment);
}

MomentumBudget momentum_budget(const Scenario& s, const std::vector<Sample>& samples,
                               const std::vector<WheelSample>& wheels, const std::vector<EnvironmentSample>& env) {
  if (!s.wheels) throw InputError("the momentum budget needs [wheels]");
  if (samples.size() < 2) throw InputError("the momentum budget needs at least two samples");
  if (wheels.size() != samples.size())
    throw InputError(std::to_string(wheels.size()) + " wheel rows for " + std::to_string(samples.size()) +
                     " samples: the simulation logs one per sample");
  if (env.size() != samples.size())
    throw InputError("the momentum budget needs the environment's rows (one per sample; " + std::to_string(env.size()) +
                     " for " + std::to_string(samples.size()) + "): run it with an [environment] key of the Mars "
                     "environment on (e.g. shadow = \"cylindrical\") so that each torque is logged");
  const Wheels& w = *s.wheels;
  MomentumBudget b;
  const double run = samples.back().t - samples.front().t, T = circular_period(s.lmo, s.mu);
  b.whole_orbits = int(std::floor(run / T));
  b.window_s = b.whole_orbits >= 1 ? b.whole_orbits * T : run;

  std::vector<Mat3> dcm_NB(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) dcm_NB[k] = mrp_to_dcm(samples[k].sigma_BN).transpose();
  auto add_source = [&](const std::string& label, const std::vector<Vec3>& L_B) {
    SourceBudget src;
    src.label = label;
    std::vector<Vec3> L_N(L_B.size());
    for (std::size_t k = 0; k < L_B.size(); ++k) L_N[k] = dcm_NB[k] * L_B[k];
    src.H_B = running_integral(samples, L_B);
    src.H_N = running_integral(samples, L_N);
    secular_and_cyclic(samples, src.H_B, b.window_s, src.secular_B, src.cyclic_B);
    secular_and_cyclic(samples, src.H_N, b.window_s, src.secular_N, src.cyclic_N);
    b.secular_B += src.secular_B;
    b.secular_N += src.secular_N;
    b.sources.push_back(std::move(src));
  };
  for (int i = 0; i < kDisturbanceSources; ++i) {
    const auto d = DisturbanceSource(i);
    std::vector<Vec3> L_B(samples.size());
    bool acts = false;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      L_B[k] = disturbance_torque(env[k], d);
      acts = acts || L_B[k] != Vec3::Zero();
    }
    if (acts) add_source(disturbance_label(d), L_B);
  }
  if (s.disturbance_torque) add_source("body-fixed", std::vector<Vec3>(samples.size(), *s.disturbance_torque));

  // The time to the first unload: from where the wheels' control starts.
  const WheelAllocation allocation(w);
  const auto& G_pinv = allocation.G_pinv();
  std::size_t k0 = 0;
  while (k0 + 1 < wheels.size() && wheels[k0].detumbling) ++k0;
  const double start = s.momentum ? s.momentum->start : 1.0;
  const WheelVec per_wheel_rate = (G_pinv * b.secular_B).cwiseQuotient(w.J_s);
  if (auto t = first_reach(wheels[k0].Omega, per_wheel_rate, start * w.max_speed))
    b.predicted_first_unload_s = samples[k0].t + *t;
  if (s.momentum)
    for (std::size_t k = 0; k < wheels.size(); ++k)
      if (wheels[k].unloading) {
        b.simulated_first_unload_s = samples[k].t;
        break;
      }

  // One unload cycle, from the threshold along the secular rate.
  if (s.momentum && b.secular_B.norm() > 0.0) {
    const MomentumUnloading& m = *s.momentum;
    const auto Omega_of = [&](const Vec3& h_B) { return WheelVec((G_pinv * h_B).cwiseQuotient(w.J_s)); };
    const Vec3 r_hat = b.secular_B.normalized();
    const WheelVec unit = Omega_of(r_hat);
    double tau = std::numeric_limits<double>::infinity();
    for (int i = 0; i < unit.size(); ++i)
      if (unit[i] != 0.0) tau = std::min(tau, m.start * w.max_speed / std::abs(unit[i]));
    Vec3 h = tau * r_hat;
    double t_unload = 0.0, fuel = 0.0;
    long steps = 0;
    for (bool active = true; active && steps < kMaxUnloadSteps; ++steps) {
      const Vec3 couple = unloading_couple(m, h);
      fuel += propellant_rate(m, couple) * s.dt;
      h += (couple + b.secular_B) * s.dt;
      t_unload += s.dt;
      active = unloading_active(m, w, Omega_of(h), h, true);
    }
    const std::optional<double> back = first_reach(Omega_of(h), per_wheel_rate, m.start * w.max_speed);
    if (steps < kMaxUnloadSteps && back) {
      b.cycle_s = t_unload + *back;
      b.propellant_per_unload_g = 1000.0 * fuel;
      b.unloads_per_sol = kSecondsPerSol / *b.cycle_s;
      b.unloads_per_year = b.unloads_per_sol * kSolsPerMarsYear;
      b.propellant_g_per_sol = b.unloads_per_sol * b.propellant_per_unload_g;
      b.propellant_g_per_year = b.unloads_per_year * b.propellant_per_unload_g;
    }
  }

  // The envelope and the run's margin to it.
  for (int a = 0; a < 3; ++a) b.envelope_axes[std::size_t(a)] = momentum_envelope(w, Vec3::Unit(a));
  double worst = 0.0;
  for (const WheelSample& x : wheels) {
    const double h = x.h_B.norm();
    b.peak_h_Nms = std::max(b.peak_h_Nms, h);
    if (!(h > 0.0)) continue;
    const double extent = momentum_envelope(w, x.h_B), ratio = h / extent;
    if (ratio > worst) {
      worst = ratio;
      b.peak_h_B = x.h_B;
      b.envelope_at_peak = extent;
    }
  }
  b.margin = 1.0 - worst;
  return b;
}

std::vector<BudgetRow> momentum_budget_rows(const MomentumBudget& b, const Requirements& r) {
  std::vector<BudgetRow> rows;
  rows.push_back({"momentum margin to the wheels' envelope", b.margin, "-", r.momentum_margin, true, "momentum_margin"});
  if (b.predicted_first_unload_s) rows.push_back({"time to first unload (predicted)", *b.predicted_first_unload_s, "s", {}, true});
  // 0 without an unload cycle (no [momentum] or no secular rate).
  rows.push_back({"unloads per sol", b.unloads_per_sol, "1/sol", {}, true});
  rows.push_back({"unloads per Mars year", b.unloads_per_year, "1/year", {}, true});
  rows.push_back({"propellant per sol", b.propellant_g_per_sol, "g/sol", {}, true});
  rows.push_back({"propellant per Mars year", b.propellant_g_per_year, "g/year", r.propellant_g_per_year, false,
                  "propellant_g_per_year"});
  return rows;
}

}  // namespace marsadcs
