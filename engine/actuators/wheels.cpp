#include "engine/actuators/wheels.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/mrp.hpp"

namespace marsadcs {

namespace {

[[noreturn]] void fail(const std::string& key, const std::string& what) { throw InputError(key + ": " + what); }

void positive(const std::string& key, double v, const char* unit) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    std::ostringstream os;
    os << "must be a finite number > 0 " << unit << ", got " << v;
    fail(key, os.str());
  }
}

void non_negative(const std::string& key, double v, const char* unit) {
  if (!std::isfinite(v) || v < 0.0) {
    std::ostringstream os;
    os << "must be a finite number >= 0 " << unit << ", got " << v;
    fail(key, os.str());
  }
}

double sign(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

// A wheel's axial friction torque at the speed Omega [N m].
double axial_friction(const Wheels& w, double Omega) {
  return w.coulomb_friction * sign(Omega) + w.viscous_friction * Omega;
}

}  // namespace

Mat3 inertia_without_wheels(const Vec3& inertia, const Wheels& w) {
  Mat3 I = inertia.asDiagonal();
  for (int i = 0; i < w.count(); ++i) I -= w.J_s[i] * w.G_s.col(i) * w.G_s.col(i).transpose();
  return I;
}

void check_wheels(const Wheels& w, const Vec3& inertia) {
  const int n = w.count();
  if (n < 3 || n > kMaxWheels)
    fail("wheels.axes", "give 3 to " + std::to_string(kMaxWheels) + " wheels (one row a wheel), got " +
                            std::to_string(n));
  if (w.J_s.size() != n || w.speed0.size() != n)
    fail("wheels", "inertia and speed0 must give one value per wheel (" + std::to_string(n) + ")");
  for (int i = 0; i < n; ++i) {
    const double len = w.G_s.col(i).norm();
    if (!std::isfinite(len) || std::abs(len - 1.0) > 1e-12)
      fail("wheels.axes", "axis " + std::to_string(i + 1) + " must be a unit vector (the reader normalises a "
                          "non-zero one); got length " + std::to_string(len));
    // Parallel (or opposite) spin axes: |g_i x g_j| = sin of their angle; 1e-6 rad is no mounting.
    for (int j = 0; j < i; ++j)
      if (w.G_s.col(i).cross(w.G_s.col(j)).norm() < 1e-6)
        fail("wheels.axes", "axes " + std::to_string(j + 1) + " and " + std::to_string(i + 1) +
                                " are parallel; each wheel needs its own spin direction");
  }
  // Rank 3: the smallest singular value of G_s against the largest (unit columns: largest >= 1),
  // from the eigenvalues of the 3x3 G_s G_s^T (the squared singular values; this file already
  // solves 3x3 symmetric eigenproblems, and an SVD of the 3xN G_s doubled its compile time).
  const Vec3 sv2 = Eigen::SelfAdjointEigenSolver<Mat3>(w.G_s * w.G_s.transpose(), Eigen::EigenvaluesOnly).eigenvalues();
  if (!(sv2.minCoeff() > 1e-12 * sv2.maxCoeff()))
    fail("wheels.axes", "the spin axes span fewer than three directions (coplanar); the wheels cannot "
                        "make a torque about every body axis: tilt an axis out of their plane");
  for (int i = 0; i < n; ++i) positive("wheels.inertia", w.J_s[i], "kg m^2");
  positive("wheels.max_torque", w.max_torque, "N m");
  positive("wheels.max_speed", w.max_speed / kRadPerSecPerRpm, "rpm");
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(w.speed0[i]) || std::abs(w.speed0[i]) > w.max_speed) {
      std::ostringstream os;
      os << "wheel " << i + 1 << " starts at " << w.speed0[i] / kRadPerSecPerRpm
         << " rpm, beyond max_speed = " << w.max_speed / kRadPerSecPerRpm << " rpm";
      fail("wheels.speed0", os.str());
    }
  non_negative("wheels.coulomb_friction", w.coulomb_friction, "N m");
  non_negative("wheels.viscous_friction", w.viscous_friction, "N m s/rad");
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia_without_wheels(inertia, w));
  if (!(eig.eigenvalues().minCoeff() > 0.0)) {
    std::ostringstream os;
    os << "spacecraft.inertia minus the wheels' J_s g g^T is not positive definite (smallest eigenvalue "
       << eig.eigenvalues().minCoeff()
       << " kg m^2); spacecraft.inertia is the whole craft's, wheels included: the wheels' spin inertias "
          "must be far smaller";
    fail("wheels.inertia", os.str());
  }
}

void check_wheel_step(const Wheels& w, double dt) {
  if (!(w.coulomb_friction < w.max_torque)) {
    std::ostringstream os;
    os << "the Coulomb friction " << w.coulomb_friction << " N m reaches the motor limit wheels.max_torque = "
       << w.max_torque << " N m: the motors could never turn the wheels against it";
    fail("wheels.coulomb_friction", os.str());
  }
  for (int i = 0; i < w.count(); ++i) {
    const double dOmega = w.max_torque * dt / w.J_s[i];
    if (dOmega > 0.1 * w.max_speed) {
      std::ostringstream os;
      os << "wheel " << i + 1 << ": full motor torque changes its speed by " << dOmega / kRadPerSecPerRpm
         << " rpm in one step of " << dt << " s, over 10 % of max_speed (" << 0.1 * w.max_speed / kRadPerSecPerRpm
         << " rpm): one RK4 step cannot follow it; use simulation.dt <= " << 0.1 * w.max_speed * w.J_s[i] / w.max_torque
         << " s, a larger J_s or a smaller wheels.max_torque";
      fail("wheels.inertia", os.str());
    }
    if (w.viscous_friction > 0.0 && w.J_s[i] / w.viscous_friction < 2.0 * dt) {
      std::ostringstream os;
      os << "wheel " << i + 1 << ": the viscous time constant J_s / viscous_friction = " << w.J_s[i] / w.viscous_friction
         << " s is below 2 steps of " << dt << " s: explicit RK4 cannot integrate it; use simulation.dt <= "
         << 0.5 * w.J_s[i] / w.viscous_friction << " s or a smaller wheels.viscous_friction";
      fail("wheels.viscous_friction", os.str());
    }
  }
}

void check_momentum(const MomentumUnloading& m) {
  auto fraction = [](const char* key, double v) {
    if (!std::isfinite(v) || !(v > 0.0) || v > 1.0) {
      std::ostringstream os;
      os << "must be a fraction of max_speed in (0, 1], got " << v;
      fail(key, os.str());
    }
  };
  fraction("momentum.start", m.start);
  fraction("momentum.stop", m.stop);
  if (!(m.stop < m.start)) {
    std::ostringstream os;
    os << "must be below momentum.start (hysteresis), got stop = " << m.stop << ", start = " << m.start;
    fail("momentum.stop", os.str());
  }
  positive("momentum.thruster_torque", m.thruster_torque, "N m");
  positive("momentum.arm", m.arm, "m");
  positive("momentum.isp", m.isp, "s");
}

WheelPlant::WheelPlant(const Wheels& w, const Vec3& inertia)
    : w_(w), inertia_(inertia), I_RW_(inertia_without_wheels(inertia, w)) {
  I_RW_inv_ = I_RW_.inverse();
  const Mat3 GGt = w.G_s * w.G_s.transpose();
  G_pinv_ = w.G_s.transpose() * GGt.inverse();
  J_inv_ = w.J_s.cwiseInverse();
}

namespace {

// The drive's arithmetic with the wheel count N fixed at compile time (or Eigen::Dynamic): the
// maps view the plant's G_s (3 x n) and G_s^+ (n x 3), stored column-major with n rows.
template <int N>
struct DriveMath {
  using VecN = Eigen::Matrix<double, N, 1, 0, N == Eigen::Dynamic ? kMaxWheels : N, 1>;
  Eigen::Map<const Eigen::Matrix<double, 3, N>> G;
  Eigen::Map<const Eigen::Matrix<double, N, 3>> G_pinv;
  const Wheels& w;

  DriveMath(const Wheels& wheels, const WheelPinv& pinv)
      : G(wheels.G_s.data(), 3, wheels.count()), G_pinv(pinv.data(), wheels.count(), 3), w(wheels) {}

  VecN motor_torques(const Vec3& u_B, const VecN& Omega, bool& saturated) const {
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

  Vec3 body_torque(const VecN& u_s, const VecN& Omega) const {
    VecN net = u_s;
    if (w.coulomb_friction != 0.0 || w.viscous_friction != 0.0)
      for (int i = 0; i < net.size(); ++i) net[i] -= axial_friction(w, Omega[i]);
    return -(G * net);
  }

  WheelDrive drive(const WheelState& x, const Vec3& u_B, bool idle) const {
    const VecN Omega = x.Omega;
    const VecN J = w.J_s;
    WheelDrive d;
    d.h_B = G * J.cwiseProduct(G.transpose() * x.omega_BN_B + Omega);
    const VecN u_s = idle ? VecN(VecN::Zero(Omega.size())) : motor_torques(u_B, Omega, d.saturated);
    d.u_B = body_torque(u_s, Omega);
    d.u_s = u_s;
    return d;
  }
};

}  // namespace

WheelVec WheelPlant::motor_torques(const Vec3& u_B, const WheelVec& Omega, bool& saturated) const {
  return DriveMath<Eigen::Dynamic>(w_, G_pinv_).motor_torques(u_B, Omega, saturated);
}

Vec3 WheelPlant::body_torque(const WheelVec& u_s, const WheelVec& Omega) const {
  return DriveMath<Eigen::Dynamic>(w_, G_pinv_).body_torque(u_s, Omega);
}

WheelDrive WheelPlant::drive(const WheelState& x, const Vec3& u_B, bool idle) const {
  switch (w_.count()) {
    case 3: return DriveMath<3>(w_, G_pinv_).drive(x, u_B, idle);
    case 4: return DriveMath<4>(w_, G_pinv_).drive(x, u_B, idle);
    case 5: return DriveMath<5>(w_, G_pinv_).drive(x, u_B, idle);
    case 6: return DriveMath<6>(w_, G_pinv_).drive(x, u_B, idle);
    default: return DriveMath<Eigen::Dynamic>(w_, G_pinv_).drive(x, u_B, idle);
  }
}

namespace {

// The step's arithmetic with the wheel count N fixed at compile time (unrolled 3 x N products),
// or Eigen::Dynamic (any count up to kMaxWheels, no allocation).
template <int N>
struct FixedWheels {
  using VecN = Eigen::Matrix<double, N, 1, 0, N == Eigen::Dynamic ? kMaxWheels : N, 1>;
  struct State {
    Vec3 sigma, omega;
    VecN Omega;
  };
  Eigen::Matrix<double, 3, N, 0, 3, N == Eigen::Dynamic ? kMaxWheels : N> G;
  VecN J, J_inv;
  const Wheels& w;
  bool has_friction;
  Vec3 inertia;
  Mat3 I_RW_inv;

  // X_dot: [I_RW] omega_dot = L - omega x H_B - G u_net, H_B = [I] omega + G (J Omega) (the same
  // as [I_RW] omega + G h_s, since [I] = [I_RW] + G J G^T), Omega_dot = u_net / J - G^T omega_dot.
  // The 3 x N products are written out per wheel: as Eigen expressions GCC kept some of them
  // (G^T omega_dot, [I_RW]^-1 v) as out-of-line calls per coefficient, a third of the step.
  [[gnu::always_inline]] State rate(const State& x, const VecN& u_s, const Vec3& L_B) const {
    const int n = int(u_s.size());
    VecN u_net = u_s;
    if (has_friction)
      for (int i = 0; i < n; ++i) u_net[i] -= axial_friction(w, x.Omega[i]);
    Vec3 H_B = inertia.cwiseProduct(x.omega), G_u = Vec3::Zero();
    for (int i = 0; i < n; ++i) {
      H_B += (J[i] * x.Omega[i]) * G.col(i);
      G_u += u_net[i] * G.col(i);
    }
    const Vec3 v = L_B - x.omega.cross(H_B) - G_u;
    const Vec3 omega_dot = I_RW_inv.col(0) * v[0] + I_RW_inv.col(1) * v[1] + I_RW_inv.col(2) * v[2];
    State d{mrp_rate(x.sigma, x.omega), omega_dot, VecN(n)};
    for (int i = 0; i < n; ++i)
      d.Omega[i] = u_net[i] * J_inv[i] - (G(0, i) * omega_dot[0] + G(1, i) * omega_dot[1] + G(2, i) * omega_dot[2]);
    return d;
  }

  [[gnu::always_inline]] static State shifted(const State& a, const State& k, double h) {
    return State{a.sigma + h * k.sigma, a.omega + h * k.omega, a.Omega + h * k.Omega};
  }

  template <class Torque>
  WheelState rk4(const WheelState& x0, const WheelVec& u_s_dyn, double dt, Torque&& L) const {
    const State x{x0.sigma_BN, x0.omega_BN_B, x0.Omega};
    const VecN u_s = u_s_dyn;
    const State k1 = rate(x, u_s, L(0, x.sigma));
    const State x2 = shifted(x, k1, 0.5 * dt);
    const State k2 = rate(x2, u_s, L(1, x2.sigma));
    const State x3 = shifted(x, k2, 0.5 * dt);
    const State k3 = rate(x3, u_s, L(1, x3.sigma));
    const State x4 = shifted(x, k3, dt);
    const State k4 = rate(x4, u_s, L(2, x4.sigma));
    const double h6 = dt / 6.0;
    WheelState next{x.sigma + h6 * (k1.sigma + 2.0 * k2.sigma + 2.0 * k3.sigma + k4.sigma),
                    x.omega + h6 * (k1.omega + 2.0 * k2.omega + 2.0 * k3.omega + k4.omega),
                    x.Omega + h6 * (k1.Omega + 2.0 * k2.Omega + 2.0 * k3.Omega + k4.Omega)};
    next.sigma_BN = mrp_short(next.sigma_BN);
    return next;
  }
};

template <int N>
FixedWheels<N> fixed(const Wheels& w, const WheelVec& J_inv, const Vec3& inertia, const Mat3& I_RW_inv) {
  return {Eigen::Map<const Eigen::Matrix<double, 3, N>>(w.G_s.data(), 3, w.count()),
          w.J_s,
          J_inv,
          w,
          w.coulomb_friction != 0.0 || w.viscous_friction != 0.0,
          inertia,
          I_RW_inv};
}

template <int N>
WheelState fixed_step(const Wheels& w, const WheelVec& J_inv, const Vec3& inertia, const Mat3& I_RW_inv,
                      const WheelState& x, const WheelVec& u_s, const Vec3& L_B, const StepEnvironment* env,
                      double dt) {
  const FixedWheels<N> f = fixed<N>(w, J_inv, inertia, I_RW_inv);
  if (!env) return f.rk4(x, u_s, dt, [&](int, const Vec3&) -> const Vec3& { return L_B; });
  return f.rk4(x, u_s, dt, [&](int stage, const Vec3& sigma) -> Vec3 { return L_B + env->at(stage, sigma, inertia); });
}

}  // namespace

WheelState WheelPlant::rate(const WheelState& x, const WheelVec& u_s, const Vec3& L_B) const {
  const auto f = fixed<Eigen::Dynamic>(w_, J_inv_, inertia_, I_RW_inv_);
  const auto d = f.rate({x.sigma_BN, x.omega_BN_B, x.Omega}, u_s, L_B);
  return {d.sigma, d.omega, d.Omega};
}

WheelState WheelPlant::rk4_step(const WheelState& x, const WheelVec& u_s, const Vec3& L_B,
                                const StepEnvironment* env, double dt) const {
  switch (w_.count()) {
    case 3: return fixed_step<3>(w_, J_inv_, inertia_, I_RW_inv_, x, u_s, L_B, env, dt);
    case 4: return fixed_step<4>(w_, J_inv_, inertia_, I_RW_inv_, x, u_s, L_B, env, dt);
    case 5: return fixed_step<5>(w_, J_inv_, inertia_, I_RW_inv_, x, u_s, L_B, env, dt);
    case 6: return fixed_step<6>(w_, J_inv_, inertia_, I_RW_inv_, x, u_s, L_B, env, dt);
    default: return fixed_step<Eigen::Dynamic>(w_, J_inv_, inertia_, I_RW_inv_, x, u_s, L_B, env, dt);
  }
}

WheelVec WheelPlant::axial_momentum(const WheelState& x) const {
  return w_.J_s.cwiseProduct(w_.G_s.transpose() * x.omega_BN_B + x.Omega);
}

Vec3 WheelPlant::momentum_B(const WheelState& x) const { return w_.G_s * axial_momentum(x); }

Vec3 WheelPlant::total_momentum_N(const WheelState& x) const {
  return mrp_to_dcm(x.sigma_BN).transpose() * (I_RW_ * x.omega_BN_B + momentum_B(x));
}

double WheelPlant::kinetic_energy(const WheelState& x) const {
  const WheelVec rel = w_.G_s.transpose() * x.omega_BN_B + x.Omega;
  return 0.5 * x.omega_BN_B.dot(I_RW_ * x.omega_BN_B) + 0.5 * rel.dot(w_.J_s.cwiseProduct(rel));
}

bool unloading_active(const MomentumUnloading& m, const Wheels& w, const WheelVec& Omega, const Vec3& h_B,
                      bool was_active) {
  // What the thrusters can remove is h_B; a speed in the null space of [G_s] is not.
  const bool removable = !(h_B.norm() < m.stop * w.J_s.maxCoeff() * w.max_speed);
  if (was_active) return removable;
  return removable && Omega.cwiseAbs().maxCoeff() >= m.start * w.max_speed;
}

Vec3 unloading_couple(const MomentumUnloading& m, const Vec3& h_B) {
  return Vec3(-m.thruster_torque * sign(h_B[0]), -m.thruster_torque * sign(h_B[1]),
              -m.thruster_torque * sign(h_B[2]));
}

Vec3 detumble_couple(const MomentumUnloading& m, const Vec3& inertia, const Vec3& omega_BN_B, double h) {
  return (-inertia.cwiseProduct(omega_BN_B) / h).cwiseMax(-m.thruster_torque).cwiseMin(m.thruster_torque);
}

double propellant_rate(const MomentumUnloading& m, const Vec3& couple) {
  return couple.cwiseAbs().sum() / (m.arm * m.isp * kG0);
}

}  // namespace marsadcs
