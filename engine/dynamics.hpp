#pragma once
/// Rigid-body attitude dynamics and RK4 (paper section IX, Eq. 26-28, docs/paper-errata.md erratum 3).
#include "types.hpp"

namespace marsadcs {

/// X = (sigma_B/N, omega_B/N in B).
struct AttitudeState {
  Vec3 sigma_BN;    // [-]
  Vec3 omega_BN_B;  // [rad/s]
};

/// X_dot: sigma_dot = 1/4 [B(sigma)] omega;  omega_dot = I^-1 (-[omega~] I omega + L)
/// with I = diag(inertia) [kg m^2] and L_B the external torque [N m].
AttitudeState state_rate(const AttitudeState& x, const Vec3& inertia, const Vec3& L_B);

/// One classical RK4 step of length dt [s] with L_B held constant over the four stages (zero-
/// order hold), then the MRP shadow switch when |sigma| > 1.
AttitudeState rk4_step(const AttitudeState& x, const Vec3& inertia, const Vec3& L_B, double dt);

/// Actuator limit: clamps each axis of u_B to [-max_B,i, max_B,i] [N m] in place; true when any
/// axis was clipped.
bool clip_torque(Vec3& u_B, const Vec3& max_B);

/// Gravity-gradient torque L_gg = 3 mu / |R|^5 (R_B x [I] R_B) [N m] on a craft of principal
/// inertia `inertia` [kg m^2] at R_B, its position from the planet's centre in B components [m];
/// mu [m^3/s^2]. Zero when a principal axis points at the planet.
Vec3 gravity_gradient_torque(const Vec3& R_B, const Vec3& inertia, double mu);

/// The environment's torques over one step: physics, so evaluated at every RK4 stage from the
/// stage's attitude and time (unlike the control torque, held over the step).
struct StepEnvironment {
  bool gravity_gradient = false;
  double mu = 0.0;                // [m^3/s^2]
  Vec3 r_N[3];                    // position from the planet's centre [m] at t, t + h/2, t + h
  Vec3 torque_B = Vec3::Zero();   // constant body-fixed disturbance [N m]
  /// The torque at stage time 0: t, 1: t + h/2, 2: t + h, for the attitude sigma_BN.
  Vec3 at(int stage, const Vec3& sigma_BN, const Vec3& inertia) const;
};

/// rk4_step with the environment's torque added to the held u_B in Euler's equation at each stage.
AttitudeState rk4_step(const AttitudeState& x, const Vec3& inertia, const Vec3& u_B,
                       const StepEnvironment& env, double dt);

/// Inertial angular momentum H_N = [NB] I omega [kg m^2/s] and kinetic energy 1/2 w.I w [J].
Vec3 angular_momentum_N(const AttitudeState& x, const Vec3& inertia);
double kinetic_energy(const AttitudeState& x, const Vec3& inertia);

}  // namespace marsadcs
