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
#include <Eigen/Dense>

#include "engine/dynamics.hpp"
#include "engine/types.hpp"

namespace marsadcs {

/// Most wheels a craft may have (fixed storage: no allocation per step).
inline constexpr int kMaxWheels = 8;
/// rad/s per rpm: the one conversion between the files' rpm and the engine's rad/s.
inline constexpr double kRadPerSecPerRpm = 2.0 * kPi / 60.0;
/// Standard gravity for the propellant mass [m/s^2].
inline constexpr double kG0 = 9.80665;

using WheelVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxWheels, 1>;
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

/// The state with wheels: the attitude and the wheel speeds, integrated by one RK4 step.
struct WheelState {
  Vec3 sigma_BN;    // [-]
  Vec3 omega_BN_B;  // [rad/s]
  WheelVec Omega;   // wheel speeds relative to the body [rad/s]
};

/// The wheels at the start of a step: what they do with the law's torque.
struct WheelDrive {
  WheelVec u_s;                // motor torques [N m]
  Vec3 h_B = Vec3::Zero();     // the wheels' momentum in B [N m s]
  Vec3 u_B = Vec3::Zero();     // the torque they apply to the body, -G_s (u_s - friction) [N m]
  bool saturated = false;      // a motor limit (torque or speed) clipped u_s
};

/// What a step needs of the wheels, computed once per run.
class WheelPlant {
 public:
  WheelPlant(const Wheels& w, const Vec3& inertia);
  const Wheels& wheels() const { return w_; }
  const Mat3& I_RW() const { return I_RW_; }

  /// Motor torques for the desired body torque u_B [N m]: u_s = -G_s^+ u_B (minimum norm,
  /// G_s^+ = G_s^T (G_s G_s^T)^-1), each clipped to +-max_torque; a wheel at or beyond
  /// +-max_speed gets no torque that would spin it faster (set to 0). saturated: any of the two.
  WheelVec motor_torques(const Vec3& u_B, const WheelVec& Omega, bool& saturated) const;

  /// The torque the wheels apply to the body at the speeds Omega: -G_s (u_s - friction) [N m].
  Vec3 body_torque(const WheelVec& u_s, const WheelVec& Omega) const;

  /// One step's drive at the state x: h_B, and the motor torques for the law's torque u_B (zero
  /// with idle, as in the torque-free case) with the body torque they make; the same arithmetic
  /// as momentum_B, motor_torques and body_torque, with the wheel count fixed at compile time.
  WheelDrive drive(const WheelState& x, const Vec3& u_B, bool idle) const;

  /// X_dot with the motor torques u_s and the external torque L_B.
  WheelState rate(const WheelState& x, const WheelVec& u_s, const Vec3& L_B) const;
  /// One classical RK4 step of length dt: u_s and L_B held; env (may be null) adds its torque
  /// at each stage (inertia: the whole craft's principal inertia); then the MRP shadow switch.
  WheelState rk4_step(const WheelState& x, const WheelVec& u_s, const Vec3& L_B,
                      const StepEnvironment* env, double dt) const;

  /// h_s,i = J_s,i (g_i . omega + Omega_i) [N m s].
  WheelVec axial_momentum(const WheelState& x) const;
  /// The wheels' momentum in B: h_B = G_s h_s [N m s].
  Vec3 momentum_B(const WheelState& x) const;
  /// Total angular momentum in N: [NB] ([I_RW] omega + G_s h_s) [N m s].
  Vec3 total_momentum_N(const WheelState& x) const;
  /// Kinetic energy: 1/2 omega . [I_RW] omega + 1/2 sum J_s,i (g_i . omega + Omega_i)^2 [J].
  double kinetic_energy(const WheelState& x) const;

 private:
  Wheels w_;
  Vec3 inertia_;
  Mat3 I_RW_, I_RW_inv_;
  WheelPinv G_pinv_;
  WheelVec J_inv_;
};

/// Hysteresis of unloading: starts when any |Omega_i| >= start max_speed, then runs until
/// |h_B| < stop J_s,max max_speed (the momentum of the largest wheel at stop x max_speed). It
/// stops on h_B, the only part of the wheels' momentum the thrusters can remove (a speed in the
/// null space of [G_s] puts no momentum on the body), so it always ends; and it does not start
/// while |h_B| is already below that level. Returns the new state from the previous one.
bool unloading_active(const MomentumUnloading& m, const Wheels& w, const WheelVec& Omega, const Vec3& h_B,
                      bool was_active);

/// The thrusters' couple while unloading: -thruster_torque sign(h_B,i) per body axis [N m].
Vec3 unloading_couple(const MomentumUnloading& m, const Vec3& h_B);

/// The thrusters' couple while detumbling ([control] detumble_rate): per body axis the couple
/// that nulls I_i omega_i over the step h, within +-thruster_torque [N m].
Vec3 detumble_couple(const MomentumUnloading& m, const Vec3& inertia, const Vec3& omega_BN_B, double h);

/// Propellant mass flow for a couple: sum_i |couple_i| / (arm isp g0) [kg/s].
double propellant_rate(const MomentumUnloading& m, const Vec3& couple);

}  // namespace marsadcs
