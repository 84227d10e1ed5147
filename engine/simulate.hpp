#pragma once
/// The closed-loop simulation (paper sections IX-XI; conventions in docs/paper-errata.md):
/// fixed-step RK4; mode, reference and torque evaluated once at the start of each step and the
/// torque held over the step; MRP shadow switch after each step.
#include <functional>
#include <optional>
#include <vector>

#include "dynamics.hpp"
#include "estimation/navigation.hpp"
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

/// One logged step: everything later stages need, so nothing is recomputed downstream.
/// For the free case (mode none) the reference is N itself: sigma_BR = sigma_BN, u = 0.
struct Sample {
  double t;          // [s]
  Mode mode;
  Vec3 sigma_BN;     // [-]
  Vec3 omega_BN_B;   // [rad/s]
  Vec3 sigma_BR;     // [-], short rotation
  Vec3 omega_BR_B;   // [rad/s]
  Vec3 u_B;          // control torque [N m], held over the step that follows (after the limit)
  Vec3 r_LMO_N;      // [km]
  Vec3 r_GMO_N;      // [km]
  bool saturated = false;  // the actuator limit clipped an axis of u_B (never without a limit)
  // With [wheels] u_B above is the torque the wheels applied to the body at t, -G_s (u_s -
  // friction), and saturated a motor limit (torque or speed); their own states are in WheelSample.
};

/// The wheels at one logged step (with [wheels] only; Trajectory::wheels, one per sample), kept
/// beside Sample so that a run without wheels carries none of it.
struct WheelSample {
  WheelVec Omega;             // wheel speeds relative to B at t [rad/s]
  WheelVec u_s;               // motor torques held over the step that follows [N m]
  Vec3 h_B = Vec3::Zero();    // the wheels' momentum in B, G_s h_s [N m s]
  bool unloading = false;     // the thrusters unload over the step that follows
  bool detumbling = false;    // the thrusters detumble the craft over the step that follows (wheels idle)
  Vec3 thruster_B = Vec3::Zero();  // the thrusters' couple over the step that follows [N m]
};

/// The Mars environment at one logged step (with any key of the README's "The Mars environment"
/// on; Trajectory::environment, one per sample), kept beside Sample like WheelSample.
struct EnvironmentSample {
  double lit = 1.0;                // lit fraction nu of the Sun's disc at the craft [-]
  Vec3 L_gg_B = Vec3::Zero();      // gravity-gradient torque at t [N m] (0 when off)
  Vec3 L_srp_B = Vec3::Zero();     // solar-pressure torque at t [N m] (0 when off)
  Vec3 L_drag_B = Vec3::Zero();    // aerodynamic torque at t [N m] (0 when off)
  double rho = 0.0;                // atmospheric density at the craft [kg/m^3] (with drag)
  double Ls = 0.0;                 // solar longitude [rad] (with sun = "ephemeris")
  Vec3 sun_N = Vec3::UnitY();      // unit vector Mars -> Sun in N
};

/// A run of one mode: [t0, t1) in mode, t1 = the time of the first sample of the next run (of
/// the last sample for the last run).
struct ModeSpan {
  double t0, t1;  // [s]
  Mode mode;
};

/// Run-length mode spans of a sample list (t of sample 0 to t of the last).
std::vector<ModeSpan> mode_spans(const std::vector<Sample>& samples);

/// A mode switch: the crossing located on the continuous orbit geometry (bisection to 1e-7 s)
/// and the step time at which the controller first used the new mode.
struct SwitchEvent {
  double t_located;  // [s]
  double t_step;     // [s]
  Mode from, to;
};

struct Trajectory {
  PdGains gains;
  std::vector<Sample> samples;
  std::vector<SwitchEvent> events;  // mission only
  std::vector<WheelSample> wheels;  // with [wheels]: one per sample; else empty
  std::vector<EstimateSample> estimates;  // with an estimator ([sensors]): one per sample; else empty
  std::vector<EnvironmentSample> environment;  // with the Mars environment's keys: one per sample; else empty
  std::vector<BudgetSample> budget;  // with [power], [link] or [science]: one per sample; else empty
};

/// What the step loop hands its sink for one step: the sample and, when the scenario has them,
/// the wheels' states and the estimator's (else null).
struct StepLog {
  const Sample& sample;
  const WheelSample* wheels = nullptr;
  const EstimateSample* estimate = nullptr;
  const EnvironmentSample* environment = nullptr;
  const BudgetSample* budget = nullptr;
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
/// simulate_each with everything a step logs (wheels and the like beside the sample).
void simulate_each_log(const Scenario& s, Case c, std::optional<double> duration,
                       const std::function<void(const StepLog&)>& sink,
                       std::vector<SwitchEvent>* events = nullptr);

/// simulate_each collected into a Trajectory.
Trajectory simulate(const Scenario& s, Case c, std::optional<double> duration = std::nullopt);

/// Default duration of a case [s].
double case_duration(const Scenario& s, Case c);

}  // namespace marsadcs
