#pragma once
/// Planned slews (README "Planned slews"): the rest-to-rest eigenaxis manoeuvre with a
/// bang-coast-bang rate profile from the craft's attitude at a mode switch onto the new mode's
/// reference frame, which the control law then tracks instead of the reference itself.
///
/// The rotation is carried on the moving reference: with [BR](t0) = C(e, theta) the error at the
/// start (principal axis e, angle theta), the planned frame P is
///   [PR](t) = C(e, theta - phi(t)),   phi: 0 -> theta rest to rest,
/// so [PN] = [BN] at t0 and [PN] = [RN] at t0 + T with omega_P/N = omega_R/N there: the plan ends
/// on the reference with its rate, and the law hands over to tracking the reference itself.
#include <optional>

#include "engine/reference.hpp"
#include "engine/units.hpp"

namespace marsadcs {

/// [guidance]: how a mode switch hands the law its new reference.
struct SlewGuidance {
  enum class Slew { step, eigenaxis };
  Slew slew = Slew::step;           // "step": the paper's reference step (no plan)
  double max_rate = 1.0 * kDeg;     // coast rate limit of the body [rad/s]
  std::optional<double> max_accel;  // [rad/s^2]; unset: default_slew_accel
  bool keep_out = false;            // plan around the tracker's exclusion cones
  double margin = 5.0 * kDeg;       // added to each exclusion half-angle while planning [rad]
};
const char* slew_name(SlewGuidance::Slew s);

/// Rest-to-rest bang-coast-bang profile of one angle theta >= 0: accelerate at alpha for t_accel,
/// coast at the peak rate for t_coast, decelerate at alpha for t_accel. With theta > w^2 / alpha
/// the peak is the coast rate w and the duration theta / w + w / alpha; else a triangle of
/// duration 2 sqrt(theta / alpha) and peak sqrt(theta alpha).
struct SlewProfile {
  double theta = 0.0;      // [rad]
  double alpha = 0.0;      // [rad/s^2]
  double peak_rate = 0.0;  // [rad/s]
  double t_accel = 0.0;    // [s]
  double t_coast = 0.0;    // [s]
  double duration() const { return 2.0 * t_accel + t_coast; }
  /// phi(tau) [rad], phi_dot [rad/s], phi_ddot [rad/s^2] at tau [s] after the start (clamped to
  /// [0, duration]; phi_ddot is the value that holds just after tau).
  struct Point {
    double phi, phi_dot, phi_ddot;
  };
  Point at(double tau) const;
};
SlewProfile slew_profile(double theta, double max_rate, double max_accel);

/// The planned reference at one instant: the frame, its rate and its inertial acceleration.
struct PlannedReference {
  Reference ref;
  Vec3 omega_dot_RN_N = Vec3::Zero();  // [rad/s^2]
};

/// One planned slew onto a moving reference (see the file comment).
struct SlewPlan {
  double t0 = 0.0;            // [s]
  Vec3 e = Vec3::UnitX();     // principal axis of [BR](t0), in B(t0) = R components
  SlewProfile profile;
  double t_end() const { return t0 + profile.duration(); }
  /// P at t from the reference R at t (ref, and omega_dot_RN_N its inertial acceleration). With
  /// h > 0 the profile's acceleration is its mean over [t, t + h] (what a torque held over the
  /// step that follows must give; the profile's switches fall inside steps); h = 0: the value at t.
  PlannedReference at(double t, const Reference& ref, const Vec3& omega_dot_RN_N, double h = 0.0) const;
};

/// The plan from [BN] at t0 onto the reference ref (at t0). The relative coast rate is max_rate
/// less the reference's own rate |omega_R/N|, so that the body's rate |omega_R/N + relative rate|
/// stays within max_rate (at least 1 % of max_rate is left to the plan).
SlewPlan plan_slew(double t0, const Mat3& dcm_BN, const Reference& ref, double max_rate, double max_accel);

/// The largest slew acceleration the actuators give about every body axis, min_i tau_i / I_i
/// [rad/s^2] (tau_i the body torque available about axis i, I_i the principal inertia); nullopt
/// with ideal actuators.
std::optional<double> slew_accel_limit(const std::optional<Vec3>& tau_B, const Vec3& inertia);

/// max_accel when the scenario does not give it: half the actuators' limit (the other half is
/// left to the law's feedback and the gyroscopic torque of a rotation off a principal axis);
/// with ideal actuators the acceleration the PD's rate gain gives at max_rate on the largest
/// inertia, P max_rate / I_max = 2 max_rate / T_max.
double default_slew_accel(const SlewGuidance& g, const std::optional<double>& accel_limit, double P, double I_max);

}  // namespace marsadcs
