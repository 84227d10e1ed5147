#pragma once
/// The closed-loop simulation (paper sections IX-XI, NOTES.md "Numerical conventions"):
/// fixed-step RK4; mode, reference and torque evaluated once at the start of each step and the
/// torque held over the step; MRP shadow switch after each step.
#include <functional>
#include <optional>
#include <vector>

#include "dynamics.hpp"
#include "scenario.hpp"

namespace marsadcs {

/// free: torque-free; sun / nadir / gmo: track that reference from t = 0; mission: Table 2.
enum class Case { free, sun, nadir, gmo, mission };
const char* case_name(Case c);
Case case_from_name(const std::string& name);  // throws InputError

/// One logged step: everything later stages need, so nothing is recomputed downstream.
/// For the free case (mode none) the reference is N itself: sigma_BR = sigma_BN, u = 0.
struct Sample {
  double t;          // [s]
  Mode mode;
  Vec3 sigma_BN;     // [-]
  Vec3 omega_BN_B;   // [rad/s]
  Vec3 sigma_BR;     // [-], short rotation
  Vec3 omega_BR_B;   // [rad/s]
  Vec3 u_B;          // control torque [N m], held over the step that follows
  Vec3 r_LMO_N;      // [km]
  Vec3 r_GMO_N;      // [km]
};

/// A mode switch: the crossing located on the continuous orbit geometry (bisection to 1e-7 s)
/// and the step time at which the controller first used the new mode.
struct SwitchEvent {
  double t_located;  // [s]
  double t_step;     // [s]
  Mode from, to;
};

struct Trajectory {
  Case kase = Case::mission;
  double dt = 0.0;                  // [s]
  PdGains gains;
  std::vector<Sample> samples;
  std::vector<SwitchEvent> events;  // mission only
};

/// Mode of Table 2 at time t from the two orbits alone.
Mode mission_mode_at(const Scenario& s, double t);

/// Locates mode changes of Table 2 over [t0, t1] by sampling every dt and bisecting each change.
std::vector<SwitchEvent> locate_switches(const Scenario& s, double t0, double t1, double dt);

/// Accuracy guard of the integrator: no step may turn the body by more than this angle,
/// |omega_BN_B| h <= 0.5 rad at the start of every step h. (See the test of the torque-free
/// spin: at 0.5 rad per step RK4's attitude error is ~1e-4 rad per revolution; past one radian
/// it grows as the fourth power of the step and the attitude soon means nothing.)
inline constexpr double kMaxRotationPerStep = 0.5;  // [rad]

/// "|RATE| dt = ... rad (...) exceeds 0.5 rad per step, ...; use DT_NAME <= ... s".
std::string coarse_step_text(const char* rate, double omega, double dt, const char* dt_name);

/// InputError (without a key: the caller adds it) when |omega| dt > kMaxRotationPerStep.
void check_step_for_rate(double omega, double dt);

/// Runs one case and calls sink for every sample, t = 0 first (no allocation per step).
/// duration defaults to mission_duration (mission) or mode_duration (other cases).
/// Throws SimulationError on a non-finite state or a step too coarse for the rate it meets
/// (|omega_BN_B| dt > kMaxRotationPerStep) and InputError on a degenerate GMO frame.
void simulate_each(const Scenario& s, Case c, std::optional<double> duration,
                   const std::function<void(const Sample&)>& sink,
                   std::vector<SwitchEvent>* events = nullptr);

/// simulate_each collected into a Trajectory.
Trajectory simulate(const Scenario& s, Case c, std::optional<double> duration = std::nullopt);

/// Default duration of a case [s].
double case_duration(const Scenario& s, Case c);

}  // namespace marsadcs
