#pragma once
/// PD attitude control (paper section X, Eq. 29-33, docs/paper-errata.md erratum 5).
#include <functional>
#include <optional>
#include <string>

#include <marsadcs/controller.h>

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
  /// The built-in law ([control] law): the paper's PD (Eq. 29) or the reaction-wheel tracking
  /// law with the gyroscopic and feed-forward terms (pd_gyro_control).
  enum class Law { pd, pd_gyro };
  Law law = Law::pd;
  double decay_time = 120.0;  // T_max [s]
  double damping = 1.0;       // xi_max [-]
  std::optional<double> K;    // explicit K [N m] overrides the rule
  std::optional<double> P;    // explicit P [N m s] overrides the rule
  /// [control] detumble_rate: with [wheels] and [momentum], the thrusters null the body rate
  /// from t = 0 until |omega_BN_B| < detumble_rate, then the law takes over on the wheels [rad/s].
  std::optional<double> detumble_rate;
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

/// What the reaction-wheel tracking law needs beyond the errors (all in B components).
struct GyroTerms {
  Vec3 omega_BN_B;        // the body rate the law acts on [rad/s]
  Vec3 H_B;               // the craft's whole angular momentum [I_RW] omega + G_s h_s ([I] omega without wheels) [N m s]
  Vec3 omega_RN_B;        // the reference rate [rad/s]
  Vec3 omega_dot_RN_B;    // its inertial derivative, in B components [rad/s^2]
  const Mat3* I_law;      // the inertia the feed-forward uses ([I_RW] with wheels, [I] without)
};

/// The reaction-wheel tracking law (Schaub & Junkins, "Analytical Mechanics of Space Systems",
/// reaction-wheel feedback control; Lyapunov-stable for any K, P > 0):
///   u = -K sigma_BR - P omega_BR + [I](omega_dot_RN - omega x omega_RN) + omega x H_B
/// with H_B = [I_RW] omega + [G_s] h_s the momentum on board; the last term cancels the
/// gyroscopic coupling that makes a craft with stored wheel momentum precess under the PD.
inline Vec3 pd_gyro_control(const PdGains& g, const Vec3& sigma_BR, const Vec3& omega_BR_B, const GyroTerms& x) {
  return pd_control(g, sigma_BR, omega_BR_B) +
         *x.I_law * (x.omega_dot_RN_B - x.omega_BN_B.cross(x.omega_RN_B)) + x.omega_BN_B.cross(x.H_B);
}

/// A control law of the user's own in a shared library (include/marsadcs/controller.h, ABI 1),
/// named by `[control] plugin`. An empty path means the built-in PD law.
struct ControlPlugin {
  std::string path;    // the shared library; a path with a '/' (io resolves it beside the scenario)
  std::string params;  // the [control.params] table as TOML text, handed to marsadcs_control_init
  std::string sha256;  // of the file as loaded (for the report; "" when not computed)
  double step_timeout = 0.0;  // [s] bound on one call ([control] step_timeout); 0: unbounded
  /// A law in this process instead of a file (the Python bindings' control=callable): called
  /// like marsadcs_control (0 = ok, u_B [N m]); path then only names it in messages. Unset: none.
  std::function<int(const marsadcs_control_in& in, double u_B[3])> function;
};

/// The control law of one simulation: the built-in PD (Eq. 29, bit for bit pd_control) or a
/// loaded plug-in with its own init state. One object per simulated case, never shared between
/// threads: the loader keeps no state of its own beyond dlopen's reference count, so campaign
/// workers each get their own init. The destructor calls marsadcs_control_free and dlclose on
/// every exit path, exceptions included.
class ControlLaw {
 public:
  /// Loads the plug-in when plugin.path is set: InputError "control.plugin: PATH: ..." when the
  /// file cannot be loaded, a required symbol is missing, the ABI version differs or a defined
  /// marsadcs_control_init returns NULL.
  ControlLaw(const PdGains& gains, const ControlPlugin& plugin);
  ~ControlLaw();
  ControlLaw(const ControlLaw&) = delete;
  ControlLaw& operator=(const ControlLaw&) = delete;

  bool is_plugin() const { return handle_ != nullptr || function_ != nullptr; }
  const PdGains& gains() const { return gains_; }

  /// The plug-in's torque for one step [N m]; SimulationError naming the plug-in, the time and
  /// the value when it returns non-zero or a non-finite torque.
  Vec3 plugin_torque(const marsadcs_control_in& in);

 private:
  using ControlFn = int (*)(const marsadcs_control_in*, double*, void*);
  using FreeFn = void (*)(void*);
  PdGains gains_;
  std::string path_;
  double step_timeout_ = 0.0;
  void* handle_ = nullptr;
  void* state_ = nullptr;
  ControlFn control_ = nullptr;
  FreeFn free_ = nullptr;
  std::function<int(const marsadcs_control_in&, double*)> function_;  // ControlPlugin::function
};

/// Loads, checks and releases the plug-in (init and free included) so that a bad one is an
/// InputError before any work; nothing when plugin.path is empty.
void check_control_plugin(const ControlPlugin& plugin);

}  // namespace marsadcs
