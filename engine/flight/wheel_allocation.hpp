#pragma once
/// Flight software: the wheels' torque allocation (README "Reaction wheels and momentum
/// unloading"). From the law's desired body torque to the motor commands held over the step;
/// the plant (engine/actuators/wheels.hpp) only integrates what it is given.
#include <optional>

#include "engine/actuators/wheels.hpp"
#include "engine/flight/null_space.hpp"

namespace marsadcs {

class WheelAllocation {
 public:
  explicit WheelAllocation(const Wheels& w);
  const Wheels& wheels() const { return w_; }
  /// G_s^+ = G_s^T (G_s G_s^T)^-1: the minimum-norm wheel momenta for a body momentum.
  const WheelPinv& G_pinv() const { return G_pinv_; }

  /// Motor torques for the desired body torque u_B [N m]: u_s = -G_s^+ u_B (minimum norm,
  /// G_s^+ = G_s^T (G_s G_s^T)^-1), plus the friction model's torque at the speeds Omega with
  /// friction_compensation, each clipped to +-max_torque; a wheel at or beyond +-max_speed gets no
  /// torque that would spin it faster (set to 0). saturated: any of the two. With
  /// wheels.null_time_constant, the null-space rule's torques are added within the headroom the
  /// clipped body command leaves (NullSpaceManagement::add_within_headroom): the body's torque is
  /// unchanged, saturated still says whether the body got what the law asked.
  WheelVec motor_torques(const Vec3& u_B, const WheelVec& Omega, bool& saturated) const;

  /// Per body axis j the largest torque along it that motor_torques gives without clipping a
  /// motor: max_torque / max_i |(G_s^+)_ij| [N m].
  Vec3 max_body_torque() const;

 private:
  Wheels w_;
  WheelPinv G_pinv_;
  std::optional<NullSpaceManagement> null_space_;
};

}  // namespace marsadcs
