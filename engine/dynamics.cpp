#include "dynamics.hpp"

#include <algorithm>

#include "mrp.hpp"

namespace marsadcs {

namespace {

// X_dot with the inverse inertia precomputed (one division per axis per step, not per stage).
inline AttitudeState rate(const AttitudeState& x, const Vec3& inertia, const Vec3& inv_inertia,
                          const Vec3& L_B) {
  const Vec3& w = x.omega_BN_B;
  const Vec3 Iw = inertia.cwiseProduct(w);
  return {mrp_rate(x.sigma_BN, w), (L_B - w.cross(Iw)).cwiseProduct(inv_inertia)};
}

}  // namespace

AttitudeState state_rate(const AttitudeState& x, const Vec3& inertia, const Vec3& L_B) {
  return rate(x, inertia, inertia.cwiseInverse(), L_B);
}

namespace {

// Classical RK4 over dt with the torque L(stage, state) at each stage (stage 0: t, 1: t + dt/2,
// 2: t + dt), then the MRP shadow switch.
template <class Torque>
[[gnu::always_inline]] inline AttitudeState rk4(const AttitudeState& x, const Vec3& inertia, double dt, Torque&& L) {
  auto shifted = [](const AttitudeState& a, const AttitudeState& k, double h) {
    return AttitudeState{a.sigma_BN + h * k.sigma_BN, a.omega_BN_B + h * k.omega_BN_B};
  };
  const Vec3 inv_inertia = inertia.cwiseInverse();
  const AttitudeState k1 = rate(x, inertia, inv_inertia, L(0, x));
  const AttitudeState x2 = shifted(x, k1, 0.5 * dt);
  const AttitudeState k2 = rate(x2, inertia, inv_inertia, L(1, x2));
  const AttitudeState x3 = shifted(x, k2, 0.5 * dt);
  const AttitudeState k3 = rate(x3, inertia, inv_inertia, L(1, x3));
  const AttitudeState x4 = shifted(x, k3, dt);
  const AttitudeState k4 = rate(x4, inertia, inv_inertia, L(2, x4));
  const double h6 = dt / 6.0;
  AttitudeState next{
      x.sigma_BN + h6 * (k1.sigma_BN + 2.0 * k2.sigma_BN + 2.0 * k3.sigma_BN + k4.sigma_BN),
      x.omega_BN_B +
          h6 * (k1.omega_BN_B + 2.0 * k2.omega_BN_B + 2.0 * k3.omega_BN_B + k4.omega_BN_B)};
  next.sigma_BN = mrp_short(next.sigma_BN);
  return next;
}

}  // namespace

AttitudeState rk4_step(const AttitudeState& x, const Vec3& inertia, const Vec3& L_B, double dt) {
  return rk4(x, inertia, dt, [&](int, const AttitudeState&) -> const Vec3& { return L_B; });
}

AttitudeState rk4_step(const AttitudeState& x, const Vec3& inertia, const Vec3& u_B,
                       const StepEnvironment& env, double dt) {
  return rk4(x, inertia, dt, [&](int stage, const AttitudeState& xs) -> Vec3 {
    return u_B + env.at(stage, xs.sigma_BN, inertia);
  });
}

bool clip_torque(Vec3& u_B, const Vec3& max_B) {
  bool clipped = false;
  for (int i = 0; i < 3; ++i) {
    const double u = std::clamp(u_B[i], -max_B[i], max_B[i]);
    clipped = clipped || u != u_B[i];
    u_B[i] = u;
  }
  return clipped;
}

Vec3 gravity_gradient_torque(const Vec3& R_B, const Vec3& inertia, double mu) {
  // 3 mu / |R|^5 (R x I R) = 3 mu / |R|^3 (e x I e) with e = R / |R|: no |R|^5 to overflow.
  const double r = R_B.norm();
  const Vec3 e = R_B / r;
  return (3.0 * mu / (r * r * r)) * e.cross(inertia.cwiseProduct(e));
}

Vec3 StepEnvironment::at(int stage, const Vec3& sigma_BN, const Vec3& inertia) const {
  if (!gravity_gradient) return torque_B;
  return torque_B + gravity_gradient_torque(mrp_to_dcm(sigma_BN) * r_N[stage], inertia, mu);
}

Vec3 angular_momentum_N(const AttitudeState& x, const Vec3& inertia) {
  return mrp_to_dcm(x.sigma_BN).transpose() * inertia.cwiseProduct(x.omega_BN_B);
}

double kinetic_energy(const AttitudeState& x, const Vec3& inertia) {
  return 0.5 * x.omega_BN_B.dot(inertia.cwiseProduct(x.omega_BN_B));
}

}  // namespace marsadcs
