#include "mrp.hpp"

#include <cmath>

namespace marsadcs {

Mat3 tilde(const Vec3& a) {
  Mat3 m;
  m << 0.0, -a.z(), a.y(),
       a.z(), 0.0, -a.x(),
      -a.y(), a.x(), 0.0;
  return m;
}

Mat3 mrp_to_dcm(const Vec3& sigma) {
  // [C] = I + (8 [s~]^2 - 4 (1 - s^2) [s~]) / (1 + s^2)^2 with [s~]^2 = s s^T - s^2 I, written out
  // (no 3x3 product).
  const double s2 = sigma.squaredNorm();
  const double d = 1.0 + s2, k8 = 8.0 / (d * d), k4 = 4.0 * (1.0 - s2) / (d * d);
  const double diag = 1.0 - k8 * s2;
  const double x = sigma.x(), y = sigma.y(), z = sigma.z();
  Mat3 C;
  C << diag + k8 * x * x, k8 * x * y + k4 * z, k8 * x * z - k4 * y,
      k8 * x * y - k4 * z, diag + k8 * y * y, k8 * y * z + k4 * x,
      k8 * x * z + k4 * y, k8 * y * z - k4 * x, diag + k8 * z * z;
  return C;
}

Vec3 dcm_to_mrp(const Mat3& C) {
  // Sheppard: pick the largest of the four squared quaternion components for the square root.
  const double tr = C.trace();
  const double b2[4] = {(1.0 + tr) / 4.0, (1.0 + 2.0 * C(0, 0) - tr) / 4.0,
                        (1.0 + 2.0 * C(1, 1) - tr) / 4.0, (1.0 + 2.0 * C(2, 2) - tr) / 4.0};
  int k = 0;
  for (int i = 1; i < 4; ++i)
    if (b2[i] > b2[k]) k = i;
  double b[4];
  const double bk = std::sqrt(b2[k]);
  switch (k) {
    case 0:
      b[0] = bk;
      b[1] = (C(1, 2) - C(2, 1)) / (4.0 * bk);
      b[2] = (C(2, 0) - C(0, 2)) / (4.0 * bk);
      b[3] = (C(0, 1) - C(1, 0)) / (4.0 * bk);
      break;
    case 1:
      b[1] = bk;
      b[0] = (C(1, 2) - C(2, 1)) / (4.0 * bk);
      b[2] = (C(0, 1) + C(1, 0)) / (4.0 * bk);
      b[3] = (C(2, 0) + C(0, 2)) / (4.0 * bk);
      break;
    case 2:
      b[2] = bk;
      b[0] = (C(2, 0) - C(0, 2)) / (4.0 * bk);
      b[1] = (C(0, 1) + C(1, 0)) / (4.0 * bk);
      b[3] = (C(1, 2) + C(2, 1)) / (4.0 * bk);
      break;
    default:
      b[3] = bk;
      b[0] = (C(0, 1) - C(1, 0)) / (4.0 * bk);
      b[1] = (C(2, 0) + C(0, 2)) / (4.0 * bk);
      b[2] = (C(1, 2) + C(2, 1)) / (4.0 * bk);
      break;
  }
  // Short rotation: beta0 >= 0 gives |sigma| <= 1.
  if (b[0] < 0.0)
    for (double& x : b) x = -x;
  const double d = 1.0 + b[0];
  return Vec3(b[1] / d, b[2] / d, b[3] / d);
}

Vec3 mrp_shadow(const Vec3& sigma) { return -sigma / sigma.squaredNorm(); }

Vec3 mrp_short(const Vec3& sigma) {
  return sigma.squaredNorm() > 1.0 ? mrp_shadow(sigma) : sigma;
}

Mat3 mrp_B(const Vec3& sigma) {
  const double s2 = sigma.squaredNorm();
  return (1.0 - s2) * Mat3::Identity() + 2.0 * tilde(sigma) + 2.0 * sigma * sigma.transpose();
}

double mrp_angle(const Vec3& sigma) { return 4.0 * std::atan(sigma.norm()); }

Mat3 rotation_dcm(const Vec3& phi) {
  const double a = phi.norm();
  const Mat3 K = tilde(phi);
  if (a < 1e-8) return Mat3::Identity() - K + 0.5 * K * K;
  return Mat3::Identity() - std::sin(a) / a * K + (1.0 - std::cos(a)) / (a * a) * K * K;
}

Vec3 rotation_vector(const Mat3& C) {
  const Vec3 sigma = dcm_to_mrp(C);
  const double s = sigma.norm();
  if (s < 1e-12) return 4.0 * sigma;
  return 4.0 * std::atan(s) / s * sigma;
}

}  // namespace marsadcs
