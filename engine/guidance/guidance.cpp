#include "engine/guidance/guidance.hpp"

#include <cmath>
#include <cstdio>

#include "engine/flight/wheel_allocation.hpp"

namespace marsadcs {

SlewLimits slew_limits(const Scenario& s) {
  std::optional<Vec3> tau_B = s.max_torque;
  if (s.wheels) tau_B = WheelAllocation(*s.wheels).max_body_torque();
  SlewLimits l;
  l.max_rate = s.guidance.max_rate;
  l.accel_limit = slew_accel_limit(tau_B, s.inertia);
  l.max_accel = default_slew_accel(s.guidance, l.accel_limit, scenario_gains(s).P, s.inertia.maxCoeff());
  return l;
}

void check_guidance(const Scenario& s) {
  const SlewGuidance& g = s.guidance;
  auto fail = [](const char* key, const std::string& what) { throw InputError(std::string("guidance.") + key + ": " + what); };
  char msg[320];
  if (!std::isfinite(g.max_rate) || !(g.max_rate > 0.0)) {
    std::snprintf(msg, sizeof msg, "must be a finite number > 0 deg/s, got %g", g.max_rate / kDeg);
    fail("max_rate", msg);
  }
  if (g.max_accel && (!std::isfinite(*g.max_accel) || !(*g.max_accel > 0.0))) {
    std::snprintf(msg, sizeof msg, "must be a finite number > 0 deg/s^2, got %g", *g.max_accel / kDeg);
    fail("max_accel", msg);
  }
  if (!std::isfinite(g.margin) || g.margin < 0.0 || g.margin > 45.0 * kDeg) {
    std::snprintf(msg, sizeof msg, "must lie in [0, 45] deg, got %g deg", g.margin / kDeg);
    fail("margin", msg);
  }
  if (g.slew == SlewGuidance::Slew::step) return;
  const SlewLimits l = slew_limits(s);
  if (g.max_accel && l.accel_limit && *g.max_accel > *l.accel_limit) {
    std::snprintf(msg, sizeof msg,
                  "%.6g deg/s^2 is beyond what the %s give about every body axis, min_i tau_i / I_i = %.6g deg/s^2; "
                  "give at most that (half of it leaves room for the law's feedback), or remove the key",
                  *g.max_accel / kDeg, s.wheels ? "wheels ([wheels] max_torque through the allocation)" : "actuators ([actuators] max_torque)",
                  *l.accel_limit / kDeg);
    fail("max_accel", msg);
  }
  if (g.keep_out && !(s.sensors && (s.sensors->star_tracker.sun_exclusion > 0.0 || s.sensors->star_tracker.mars_exclusion > 0.0)))
    fail("keep_out", "plans around the star tracker's exclusion cones; give [sensors.star_tracker] sun_exclusion or "
                     "mars_exclusion, or remove the key");
  if (g.keep_out)
    fail("keep_out", "planning around the exclusion cones is not available in this version (the eigenaxis path is "
                     "flown as it is); remove the key");
}

PlannedReference SlewGuide::track(double t, double h, Mode mode, const Mat3& dcm_BN, const Vec3& omega_BN_B,
                                  const Reference& ref, const Vec3& omega_dot_RN_N) {
  if (mode_ != mode) {
    mode_ = mode;
    pending_ = true;
  }
  if (pending_ && omega_BN_B.norm() < limits_.max_rate) {
    plan_ = plan_slew(t, dcm_BN, ref, limits_.max_rate, limits_.max_accel);
    pending_ = false;
  }
  slewing_ = !pending_ && plan_ && t < plan_->t_end();
  if (!slewing_) return {ref, omega_dot_RN_N};
  return plan_->at(t, ref, omega_dot_RN_N, h);
}

}  // namespace marsadcs
