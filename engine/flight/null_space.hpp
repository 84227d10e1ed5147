#pragma once
/// Flight software: null-space management of the wheel speeds (README "Reaction wheels and
/// momentum unloading"). With more than three wheels, speeds in the null space of [G_s] put no
/// momentum on the body and no thruster can remove them; this rule drives them to a target by
/// motor torques that lie in null([G_s]) and so put no torque on the body.
///   P_N    = I - G_s^+ G_s                       (orthogonal projector onto null([G_s]))
///   z      = P_N (Omega - Omega_target)          (the null-space speed error)
///   u_null = -(J_s / tau) z                      (G_s u_null = 0)
/// With equal spin inertias J_s (required), no friction or friction compensated, and no limit
/// binding, the plant gives dz/dt = P_N u_s / J_s = -z / tau: the error decays as exp(-t / tau)
/// (with the torque held over a step of length h: z_k+1 = (1 - h / tau) z_k exactly).
#include "engine/actuators/wheels.hpp"

namespace marsadcs {

using WheelMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxWheels, kMaxWheels>;

class NullSpaceManagement {
 public:
  /// w.null_time_constant must be set (check_null_space accepted w).
  explicit NullSpaceManagement(const Wheels& w);

  /// P_N = I - G_s^+ G_s (n x n).
  const WheelMat& projector() const { return P_N_; }
  /// z = P_N (Omega - Omega_target) [rad/s].
  WheelVec speed_error(const WheelVec& Omega) const;
  /// u_null = -(J_s / tau) z [N m], in null([G_s]).
  WheelVec torque(const WheelVec& Omega) const;
  /// Adds alpha u_null to the body's motor commands u_s (already clipped), alpha in [0, 1] the
  /// largest that keeps every |u_s,i| <= max_torque; alpha = 0 when a wheel at or beyond
  /// max_speed would be spun faster. The body's torque -G_s u_s is unchanged by construction.
  /// Returns alpha.
  double add_within_headroom(WheelVec& u_s, const WheelVec& Omega) const;

 private:
  WheelMat P_N_;
  WheelVec target_N_;  // P_N Omega_target
  double gain_;        // J_s / tau [N m s / rad]
  double max_torque_, max_speed_;
};

/// The null-space keys against the wheel set and the step dt [s]; InputError "wheels.KEY: ..."
/// (null_target without null_time_constant, tau <= 0 or below 2 dt, three wheels (no null space),
/// unequal spin inertias, a target speed beyond max_speed or with a part the body would feel).
void check_null_space(const Wheels& w, double dt);

}  // namespace marsadcs
