#pragma once
/// The slew guidance of one run ([guidance] slew = "eigenaxis"): at each mode switch (and at the
/// start of a case) a plan from the attitude the craft knows onto the new reference, made once the
/// body rate is below max_rate (a craft still tumbling is left to the law on the reference step);
/// the law tracks the plan until it ends, then the reference itself.
#include <optional>

#include "engine/guidance/slew_plan.hpp"
#include "engine/scenario.hpp"

namespace marsadcs {

/// The limits a run's plans use [rad/s, rad/s^2], and the actuators' limit on the acceleration
/// (nullopt with ideal actuators).
struct SlewLimits {
  double max_rate = 0.0;
  double max_accel = 0.0;
  std::optional<double> accel_limit;
};
/// From [guidance] and the actuators: the body torque about each axis that the wheels' allocation
/// gives without clipping a motor, or [actuators] max_torque.
SlewLimits slew_limits(const Scenario& s);

/// InputError "guidance.KEY: ..." for a rate or acceleration <= 0, an acceleration beyond the
/// actuators' limit (the limit named), keep_out without a star tracker's exclusion cone, a margin
/// outside [0, 45] deg.
void check_guidance(const Scenario& s);

class SlewGuide {
 public:
  explicit SlewGuide(const Scenario& s) : limits_(slew_limits(s)) {}

  /// What the law tracks at t in mode (never Mode::none): the plan while one runs, else ref.
  /// dcm_BN and omega_BN_B: what the craft knows; omega_dot_RN_N: ref's inertial acceleration;
  /// h: the step that follows (the plan's feed-forward is its mean acceleration over it, what
  /// a torque held over the step must give; h = 0: the value at t).
  PlannedReference track(double t, double h, Mode mode, const Mat3& dcm_BN, const Vec3& omega_BN_B,
                         const Reference& ref, const Vec3& omega_dot_RN_N);
  /// Whether the last track() returned a plan.
  bool slewing() const { return slewing_; }
  /// The plan last made (nullopt before the first).
  const std::optional<SlewPlan>& plan() const { return plan_; }

 private:
  SlewLimits limits_;
  std::optional<Mode> mode_;
  bool pending_ = false;
  bool slewing_ = false;
  std::optional<SlewPlan> plan_;
};

}  // namespace marsadcs
