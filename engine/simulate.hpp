#pragma once
/// The closed-loop simulation (paper sections IX-XI; conventions in docs/paper-errata.md):
/// fixed-step RK4; mode, reference and torque evaluated once at the start of each step and the
/// torque held over the step; MRP shadow switch after each step.
#include <functional>
#include <optional>
#include <vector>

#include "dynamics.hpp"
#include "estimation/navigation.hpp"
#include "run_data.hpp"
#include "modes.hpp"
#include "scenario.hpp"

namespace marsadcs {

/// What to simulate: one pointing mode tracked from t = 0 (a "single-mode" case; mode none is
/// the torque-free case), or the mission, which switches modes by Table 2.
struct Case {
  bool mission = false;
  Mode mode = Mode::none;  // single-mode cases: the tracked mode; none for the mission
  /// Order: single-mode cases in Mode order (torque-free first), then the mission.
  friend constexpr auto operator<=>(const Case&, const Case&) = default;
  static constexpr Case single(Mode m) { return {false, m}; }
  static constexpr Case free() { return {false, Mode::none}; }
  static constexpr Case full_mission() { return {true, Mode::none}; }
  constexpr bool is_free() const { return !mission && mode == Mode::none; }
};
/// The case's name: the mode's CSV spelling for single-mode cases, "free" and "mission".
std::string case_name(Case c);
/// Title of a case: the mode's label, "Full mission", "Torque-free motion".
std::string case_title(Case c);
/// Every case in report order: the pointing modes (mode table order), the mission, torque-free.
const std::vector<Case>& all_cases();
/// Inverse of case_name; throws InputError naming the allowed names.
Case case_from_name(const std::string& name);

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
/// simulate_each with everything a step logs (wheels and the like beside the sample).
void simulate_each_log(const Scenario& s, Case c, std::optional<double> duration,
                       const std::function<void(const StepLog&)>& sink,
                       std::vector<SwitchEvent>* events = nullptr);

/// simulate_each collected into a Trajectory.
Trajectory simulate(const Scenario& s, Case c, std::optional<double> duration = std::nullopt);

/// Default duration of a case [s].
double case_duration(const Scenario& s, Case c);

}  // namespace marsadcs
