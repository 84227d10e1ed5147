#include "engine/flight/wheel_allocation.hpp"

#include <algorithm>
#include <cmath>

#include "engine/demand.hpp"

namespace marsadcs {

WheelAllocation::WheelAllocation(const Wheels& w) : w_(w) {
  const Mat3 GGt = w.G_s * w.G_s.transpose();
  G_pinv_ = w.G_s.transpose() * GGt.inverse();
  if (w.null_time_constant) null_space_.emplace(w);
}

namespace {

// With the wheel count N fixed at compile time (or Eigen::Dynamic): the map views G_s^+ (n x 3,
// stored column-major with n rows).
template <int N>
WheelVec allocate(const Wheels& w, const WheelPinv& pinv, const Vec3& u_B, const WheelVec& Omega_dyn, bool& saturated) {
  using VecN = Eigen::Matrix<double, N, 1, 0, N == Eigen::Dynamic ? kMaxWheels : N, 1>;
  const Eigen::Map<const Eigen::Matrix<double, N, 3>> G_pinv(pinv.data(), w.count(), 3);
  const VecN Omega = Omega_dyn;
  VecN u_s = -(G_pinv * u_B);
  // Flight software that knows the friction model adds it to each motor command, so that the
  // body gets the law's torque (clipped with the rest below).
  if (w.friction_compensation)
    for (int i = 0; i < u_s.size(); ++i) u_s[i] += axial_friction(w, Omega[i]);
  saturated = false;
  for (int i = 0; i < u_s.size(); ++i) {
    const double u = std::clamp(u_s[i], -w.max_torque, w.max_torque);
    saturated = saturated || u != u_s[i];
    u_s[i] = u;
    if (std::abs(Omega[i]) >= w.max_speed && u * Omega[i] > 0.0) {
      u_s[i] = 0.0;
      saturated = true;
    }
  }
  return u_s;
}

}  // namespace

WheelVec WheelAllocation::motor_torques(const Vec3& u_B, const WheelVec& Omega, bool& saturated) const {
  MARSADCS_DEMAND(Omega.size() == w_.count() && w_.count() >= 1 && w_.count() <= kMaxWheels,
                  "one wheel speed per wheel, 1 to kMaxWheels wheels");
  WheelVec u_s;
  switch (w_.count()) {
    case 3: u_s = allocate<3>(w_, G_pinv_, u_B, Omega, saturated); break;
    case 4: u_s = allocate<4>(w_, G_pinv_, u_B, Omega, saturated); break;
    case 5: u_s = allocate<5>(w_, G_pinv_, u_B, Omega, saturated); break;
    case 6: u_s = allocate<6>(w_, G_pinv_, u_B, Omega, saturated); break;
    default: u_s = allocate<Eigen::Dynamic>(w_, G_pinv_, u_B, Omega, saturated); break;
  }
  if (null_space_) null_space_->add_within_headroom(u_s, Omega);
  return u_s;
}

Vec3 WheelAllocation::max_body_torque() const {
  Vec3 tau;
  for (int j = 0; j < 3; ++j) tau[j] = w_.max_torque / G_pinv_.col(j).cwiseAbs().maxCoeff();
  return tau;
}

}  // namespace marsadcs
