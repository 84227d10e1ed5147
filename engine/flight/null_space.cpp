#include "engine/flight/null_space.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace marsadcs {

namespace {

WheelMat null_projector(const WheelAxes& G_s) {
  const int n = static_cast<int>(G_s.cols());
  const Mat3 GGt = G_s * G_s.transpose();
  return WheelMat::Identity(n, n) - G_s.transpose() * GGt.inverse() * G_s;
}

WheelVec target_of(const Wheels& w) {
  return w.null_target.size() == w.count() ? w.null_target : WheelVec(WheelVec::Zero(w.count()));
}

[[noreturn]] void refuse(const char* key, const std::string& what) {
  throw InputError(std::string("wheels.") + key + ": " + what);
}

}  // namespace

NullSpaceManagement::NullSpaceManagement(const Wheels& w)
    : P_N_(null_projector(w.G_s)),
      gain_(w.J_s[0] / w.null_time_constant.value()),
      max_torque_(w.max_torque),
      max_speed_(w.max_speed) {
  target_N_ = P_N_ * target_of(w);
}

WheelVec NullSpaceManagement::speed_error(const WheelVec& Omega) const { return P_N_ * Omega - target_N_; }

WheelVec NullSpaceManagement::torque(const WheelVec& Omega) const { return -gain_ * speed_error(Omega); }

double NullSpaceManagement::add_within_headroom(WheelVec& u_s, const WheelVec& Omega) const {
  const WheelVec u_null = torque(Omega);
  double alpha = 1.0;
  for (int i = 0; i < u_s.size(); ++i) {
    if (std::abs(Omega[i]) >= max_speed_ && u_null[i] * Omega[i] > 0.0) return 0.0;
    // The headroom left on wheel i after the body's command, in the direction u_null,i pushes.
    const double room = u_null[i] > 0.0 ? max_torque_ - u_s[i] : max_torque_ + u_s[i];
    if (u_null[i] != 0.0) alpha = std::min(alpha, std::max(0.0, room) / std::abs(u_null[i]));
  }
  u_s += alpha * u_null;
  return alpha;
}

void check_null_space(const Wheels& w, double dt) {
  const bool target_given = w.null_target.size() > 0;
  if (!w.null_time_constant) {
    if (target_given)
      refuse("null_target", "does nothing without wheels.null_time_constant (the null-space rule is off); give "
                            "null_time_constant [s] too, or remove null_target");
    return;
  }
  const double tau = *w.null_time_constant;
  const int n = w.count();
  std::ostringstream os;
  if (!(std::isfinite(tau) && tau > 0.0)) {
    os << "must be > 0 s (the time constant of the null-space speeds' decay), got " << tau;
    refuse("null_time_constant", os.str());
  }
  if (n <= 3)
    refuse("null_time_constant", "three wheels on independent axes have no null space (G_s is invertible): there is "
                                 "nothing to manage; remove null_time_constant, or add a fourth wheel");
  if ((w.J_s.array() != w.J_s[0]).any())
    refuse("null_time_constant", "needs equal spin inertias (wheels.inertia one value for every wheel): only then is "
                                 "a null-space speed a null-space momentum, which motor torques in null(G_s) drive alone");
  if (std::isfinite(dt) && dt > 0.0 && tau < 2.0 * dt) {
    os << "tau = " << tau << " s is below 2 dt (dt = " << dt << " s): a torque held over a step overshoots the "
       << "target; use null_time_constant >= " << 2.0 * dt << " s";
    refuse("null_time_constant", os.str());
  }
  if (!target_given) return;
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(w.null_target[i]) || std::abs(w.null_target[i]) > w.max_speed) {
      os << "wheel " << i + 1 << "'s target " << w.null_target[i] / kRadPerSecPerRpm
         << " rpm is beyond max_speed = " << w.max_speed / kRadPerSecPerRpm << " rpm";
      refuse("null_target", os.str());
    }
  // A target speed with a part outside null(G_s) would put momentum on the body: motor torques
  // in the null space cannot reach it. 0.1 % of its norm leaves room for rounded axes.
  const WheelVec t_N = null_projector(w.G_s) * w.null_target;
  if ((w.null_target - t_N).norm() > 1e-3 * w.null_target.norm()) {
    os << "the target speeds have a part the body would feel (G_s Omega_target != 0); give their null-space part [";
    for (int i = 0; i < n; ++i) os << (i ? ", " : "") << t_N[i] / kRadPerSecPerRpm;
    os << "] rpm, or 0";
    refuse("null_target", os.str());
  }
}

}  // namespace marsadcs
