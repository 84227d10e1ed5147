#pragma once
/// Modified Rodrigues Parameters (Schaub & Junkins ch. 3; paper Eq. 22, 24, 27).
#include "types.hpp"

namespace marsadcs {

/// Skew-symmetric cross-product matrix: tilde(a) * b = a x b.
Mat3 tilde(const Vec3& a);

/// Paper Eq. 22: [BN] from sigma_BN,
/// [BN] = I + (8 [s~]^2 - 4 (1 - s^2) [s~]) / (1 + s^2)^2.
Mat3 mrp_to_dcm(const Vec3& sigma);

/// DCM -> MRP through the quaternion (Sheppard's method), robust at every attitude including
/// 180 degrees (where Eq. 24 divides by zero). Returns the short rotation, |sigma| <= 1.
Vec3 dcm_to_mrp(const Mat3& dcm);

/// Shadow set: -sigma / |sigma|^2 (same attitude, the other rotation sense).
Vec3 mrp_shadow(const Vec3& sigma);

/// Shadow switch used after every step: the shadow set when |sigma| > 1, else sigma itself.
Vec3 mrp_short(const Vec3& sigma);

/// [B(sigma)] = (1 - s^2) I + 2 [s~] + 2 s s^T (paper Eq. 27, Schaub & Junkins Eq. 3.163).
Mat3 mrp_B(const Vec3& sigma);

/// MRP kinematics: sigma_dot = 1/4 [B(sigma)] omega_BN_B (expanded, no 3x3 product).
inline Vec3 mrp_rate(const Vec3& sigma_BN, const Vec3& omega_BN_B) {
  const double s2 = sigma_BN.squaredNorm();
  return 0.25 * ((1.0 - s2) * omega_BN_B + 2.0 * sigma_BN.cross(omega_BN_B) +
                 2.0 * sigma_BN.dot(omega_BN_B) * sigma_BN);
}

/// Principal rotation angle [rad] of an MRP: 4 atan(|sigma|), in [0, pi] for |sigma| <= 1.
double mrp_angle(const Vec3& sigma);

/// exp(-[phi x]): the DCM of a rotation by the vector phi (Rodrigues), the frame turned by phi.
Mat3 rotation_dcm(const Vec3& phi);
/// The inverse: phi with exp(-[phi x]) = C (through the MRP, 4 atan|sigma| sigma/|sigma|).
Vec3 rotation_vector(const Mat3& C);

}  // namespace marsadcs
