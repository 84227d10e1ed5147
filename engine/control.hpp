#pragma once
/// PD attitude control (paper section X, Eq. 29-33, docs/paper-errata.md erratum 5).
#include <optional>

#include "types.hpp"

namespace marsadcs {

/// u_B = -K sigma_B/R - P omega_B/R_B (Eq. 29). K [N m], P [N m s].
struct PdGains {
  double K = 0.0;
  double P = 0.0;
};

/// How the gains are chosen: the design rule (largest decay time T_max, largest damping ratio
/// xi_max), unless explicit values are given.
struct ControlDesign {
  double decay_time = 120.0;  // T_max [s]
  double damping = 1.0;       // xi_max [-]
  std::optional<double> K;    // explicit K [N m] overrides the rule
  std::optional<double> P;    // explicit P [N m s] overrides the rule
};

/// Design rule: P = 2 I_max / T_max (the largest decay time is on the largest inertia), then
/// K = P^2 / (xi_max^2 I_min) (the largest damping ratio is on the smallest inertia).
PdGains design_gains(const Vec3& inertia, const ControlDesign& design);

/// Per-axis linearised closed loop (Eq. 30-31): sigma'' + (P/I) sigma' + (K/(4 I)) sigma = 0.
struct AxisResponse {
  Vec3 decay_time;         // T_i = 2 I_i / P [s]
  Vec3 damping;            // xi_i = P / sqrt(K I_i) [-]
  Vec3 natural_frequency;  // omega_n,i = sqrt(K I_i) / (2 I_i) [rad/s]
};
AxisResponse axis_response(const Vec3& inertia, const PdGains& gains);

/// Eq. 29.
inline Vec3 pd_control(const PdGains& g, const Vec3& sigma_BR, const Vec3& omega_BR_B) {
  return -g.K * sigma_BR - g.P * omega_BR_B;
}

}  // namespace marsadcs
