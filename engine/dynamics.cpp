#include "dynamics.hpp"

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

AttitudeState rk4_step(const AttitudeState& x, const Vec3& inertia, const Vec3& L_B, double dt) {
  auto shifted = [](const AttitudeState& a, const AttitudeState& k, double h) {
    return AttitudeState{a.sigma_BN + h * k.sigma_BN, a.omega_BN_B + h * k.omega_BN_B};
  };
  const Vec3 inv_inertia = inertia.cwiseInverse();
  const AttitudeState k1 = rate(x, inertia, inv_inertia, L_B);
  const AttitudeState k2 = rate(shifted(x, k1, 0.5 * dt), inertia, inv_inertia, L_B);
  const AttitudeState k3 = rate(shifted(x, k2, 0.5 * dt), inertia, inv_inertia, L_B);
  const AttitudeState k4 = rate(shifted(x, k3, dt), inertia, inv_inertia, L_B);
  const double h6 = dt / 6.0;
  AttitudeState next{
      x.sigma_BN + h6 * (k1.sigma_BN + 2.0 * k2.sigma_BN + 2.0 * k3.sigma_BN + k4.sigma_BN),
      x.omega_BN_B +
          h6 * (k1.omega_BN_B + 2.0 * k2.omega_BN_B + 2.0 * k3.omega_BN_B + k4.omega_BN_B)};
  next.sigma_BN = mrp_short(next.sigma_BN);
  return next;
}

Vec3 angular_momentum_N(const AttitudeState& x, const Vec3& inertia) {
  return mrp_to_dcm(x.sigma_BN).transpose() * inertia.cwiseProduct(x.omega_BN_B);
}

double kinetic_energy(const AttitudeState& x, const Vec3& inertia) {
  return 0.5 * x.omega_BN_B.dot(inertia.cwiseProduct(x.omega_BN_B));
}

}  // namespace marsadcs
