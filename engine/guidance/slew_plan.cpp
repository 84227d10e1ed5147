#include "engine/guidance/slew_plan.hpp"

#include <algorithm>
#include <cmath>

#include "engine/mrp.hpp"

namespace marsadcs {

const char* slew_name(SlewGuidance::Slew s) { return s == SlewGuidance::Slew::eigenaxis ? "eigenaxis" : "step"; }

SlewProfile slew_profile(double theta, double max_rate, double max_accel) {
  SlewProfile p;
  p.theta = std::max(theta, 0.0);
  p.alpha = max_accel;
  if (p.theta > max_rate * max_rate / max_accel) {
    p.peak_rate = max_rate;
    p.t_accel = max_rate / max_accel;
    p.t_coast = p.theta / max_rate - p.t_accel;
  } else {
    p.t_accel = std::sqrt(p.theta / max_accel);
    p.peak_rate = max_accel * p.t_accel;
  }
  return p;
}

SlewProfile::Point SlewProfile::at(double tau) const {
  const double T = duration();
  if (!(tau > 0.0)) return {0.0, 0.0, T > 0.0 ? alpha : 0.0};
  if (tau >= T) return {theta, 0.0, 0.0};
  if (tau < t_accel) return {0.5 * alpha * tau * tau, alpha * tau, alpha};
  if (tau < t_accel + t_coast) return {0.5 * alpha * t_accel * t_accel + peak_rate * (tau - t_accel), peak_rate, 0.0};
  const double left = T - tau;  // time to the end: the mirror image of the acceleration
  return {theta - 0.5 * alpha * left * left, alpha * left, -alpha};
}

PlannedReference SlewPlan::at(double t, const Reference& ref, const Vec3& omega_dot_RN_N, double h) const {
  const SlewProfile::Point p = profile.at(t - t0);
  const double phi_ddot = h > 0.0 ? (profile.at(t + h - t0).phi_dot - p.phi_dot) / h : p.phi_ddot;
  // [PR] = C(e, theta - phi): its MRP is tan((theta - phi) / 4) e; omega_P/R = -phi_dot e.
  const Mat3 dcm_PR = mrp_to_dcm(std::tan(0.25 * (profile.theta - p.phi)) * e);
  PlannedReference out;
  out.ref.dcm_RN = dcm_PR * ref.dcm_RN;
  const Vec3 e_N = out.ref.dcm_RN.transpose() * e;
  const Vec3 w_N = -p.phi_dot * e_N;  // omega_P/R in N
  out.ref.omega_RN_N = ref.omega_RN_N + w_N;
  // d/dt of omega_R/N + w in N: e is fixed in P, so d/dt e_N = omega_P/N x e_N, and
  // omega_P/N x w = omega_R/N x w.
  out.omega_dot_RN_N = omega_dot_RN_N - phi_ddot * e_N + ref.omega_RN_N.cross(w_N);
  return out;
}

SlewPlan plan_slew(double t0, const Mat3& dcm_BN, const Reference& ref, double max_rate, double max_accel) {
  SlewPlan plan;
  plan.t0 = t0;
  const Vec3 sigma_BR = dcm_to_mrp(dcm_BN * ref.dcm_RN.transpose());  // short rotation: theta <= pi
  const double s = sigma_BR.norm();
  if (s > 0.0) plan.e = sigma_BR / s;
  const double coast = std::max(max_rate - ref.omega_RN_N.norm(), 0.01 * max_rate);
  plan.profile = slew_profile(mrp_angle(sigma_BR), coast, max_accel);
  return plan;
}

std::optional<double> slew_accel_limit(const std::optional<Vec3>& tau_B, const Vec3& inertia) {
  if (!tau_B) return std::nullopt;
  return tau_B->cwiseQuotient(inertia).minCoeff();
}

double default_slew_accel(const SlewGuidance& g, const std::optional<double>& accel_limit, double P, double I_max) {
  if (g.max_accel) return *g.max_accel;
  return accel_limit ? 0.5 * *accel_limit : P * g.max_rate / I_max;
}

}  // namespace marsadcs
