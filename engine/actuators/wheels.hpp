#pragma once
/// Reaction wheels and momentum unloading (README "Reaction wheels and momentum unloading").
///
/// Equations of motion (Schaub & Junkins, reaction-wheel form), with [I] the whole craft's
/// inertia (wheels included, `spacecraft.inertia`) and g_i the unit spin axis of wheel i in B:
///   [I_RW] = [I] - sum_i J_s,i g_i g_i^T
///   h_s,i  = J_s,i (g_i . omega + Omega_i)                       (wheel i's axial momentum)
///   [I_RW] omega_dot = -omega x ([I_RW] omega + G_s h_s) - G_s u_net + L
///   J_s,i (Omega_dot_i + g_i . omega_dot) = u_net,i,   u_net = u_s - friction(Omega)
/// Omega_i is wheel i's speed relative to the body; u_s the motor torques (held over a step),
/// friction the Coulomb + viscous axial torque (evaluated at every RK4 stage, like physics).
/// The total angular momentum H = [I_RW] omega + G_s h_s changes only by L.
#include <optional>

#include <Eigen/Dense>

#include "engine/step/step_state.hpp"
#include "engine/types.hpp"
#include "engine/units.hpp"

namespace marsadcs {


using WheelAxes = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxWheels>;
using WheelPinv = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxWheels, 3>;

/// A wheel set ([wheels]); engine units.
struct Wheels {
  WheelAxes G_s;                  // spin axes in B, one column a wheel, unit length
  WheelVec J_s;                   // spin inertia of each wheel [kg m^2]
  double max_torque = 0.0;        // motor torque limit [N m]
  double max_speed = 0.0;         // speed limit relative to the body [rad/s]
  WheelVec speed0;                // Omega at t = 0 [rad/s]
  double coulomb_friction = 0.0;  // [N m]
  double viscous_friction = 0.0;  // [N m s/rad]
  bool friction_compensation = false;  // the motor commands add the friction model's torque
  // Null-space management (flight software: engine/flight/null_space.hpp), off when absent.
  std::optional<double> null_time_constant;  // tau of the null-space speeds' decay [s]
  WheelVec null_target;                       // speeds whose null-space part is the target [rad/s]; empty: 0
  int count() const { return static_cast<int>(G_s.cols()); }
};

/// Momentum unloading with thrusters ([momentum]).
struct MomentumUnloading {
  double start = 0.8;            // start when any |Omega_i| >= start max_speed [-]
  double stop = 0.2;             // stop when every |Omega_i| < stop max_speed [-]
  double thruster_torque = 0.0;  // pure couple per body axis [N m]
  double arm = 0.0;              // thruster moment arm [m]
  double isp = 0.0;              // specific impulse [s]
};

/// [I_RW] = diag(inertia) - sum_i J_s,i g_i g_i^T [kg m^2].
Mat3 inertia_without_wheels(const Vec3& inertia, const Wheels& w);

/// Every physical check of a wheel set on a craft of principal inertia `inertia`; InputError
/// "wheels.KEY: ..." (zero or parallel axes, fewer than three independent axes, J_s <= 0,
/// limits <= 0, |speed0| > max_speed, negative friction, [I_RW] not positive definite).
void check_wheels(const Wheels& w, const Vec3& inertia);
/// The wheel set against the integration step dt [s]: InputError "wheels.KEY: ..." when a wheel's
/// dynamics are faster than one RK4 step resolves: the motor's full torque changes its speed by
/// more than 10 % of max_speed in one step (max_torque dt / J_s), the viscous time constant
/// J_s / viscous is below 2 dt (explicit RK4 loses it), or the Coulomb friction reaches the motor
/// limit (the motors could never overcome it).
void check_wheel_step(const Wheels& w, double dt);
/// InputError "momentum.KEY: ..." (fractions outside (0, 1], stop >= start, values <= 0).
void check_momentum(const MomentumUnloading& m);

/// A wheel's axial friction torque at the speed Omega: Coulomb sign(Omega) + viscous Omega [N m].
inline double axial_friction(const Wheels& w, double Omega) {
  const double sign = Omega > 0.0 ? 1.0 : (Omega < 0.0 ? -1.0 : 0.0);
  return w.coulomb_friction * sign + w.viscous_friction * Omega;
}

/// The wheels as a plant: what they do to the body and hold, at a state (their terms in the
/// equations of motion: engine/actuators/wheel_terms.hpp).
class WheelPlant {
 public:
  WheelPlant(const Wheels& w, const Vec3& inertia);
  const Wheels& wheels() const { return w_; }
  const Mat3& I_RW() const { return I_RW_; }

  /// The torque the wheels apply to the body at the speeds Omega with the motor torques u_s:
  /// -G_s (u_s - friction) [N m].
  Vec3 body_torque(const WheelVec& u_s, const WheelVec& Omega) const;

  /// h_s,i = J_s,i (g_i . omega + Omega_i) [N m s].
  WheelVec axial_momentum(const StepState& x) const;
  /// The wheels' momentum in B: h_B = G_s h_s [N m s].
  Vec3 momentum_B(const StepState& x) const;
  /// Total angular momentum in N: [NB] ([I_RW] omega + G_s h_s) [N m s].
  Vec3 total_momentum_N(const StepState& x) const;
  /// Kinetic energy: 1/2 omega . [I_RW] omega + 1/2 sum J_s,i (g_i . omega + Omega_i)^2 [J].
  double kinetic_energy(const StepState& x) const;

 private:
  Wheels w_;
  Mat3 I_RW_;
  WheelVec J_inv_;
};

/// Propellant mass flow for a couple: sum_i |couple_i| / (arm isp g0) [kg/s].
double propellant_rate(const MomentumUnloading& m, const Vec3& couple);

}  // namespace marsadcs
