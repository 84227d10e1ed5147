#pragma once
/// The run's data in memory, one home: what the step loop logs per step (Sample and, beside it
/// when the scenario has the models, WheelSample, EstimateSample, EnvironmentSample, BudgetSample), the mode
/// switches and unloading phases, and the Trajectory that holds them. Every later stage (analysis,
/// plots, frames, report, the CSV writer) reads these; none needs the filter's or the CSV's header.
#include <optional>
#include <vector>

#include "engine/control.hpp"
#include "engine/sensors/sensors.hpp"
#include "engine/step/step_state.hpp"
#include "engine/types.hpp"

namespace marsadcs {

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
  // With [guidance] slew = "eigenaxis": whether a planned slew runs over the step that follows,
  // and the frame the law tracks (the plan while it runs, else the reference itself).
  bool slew = false;
  Vec3 sigma_PN = Vec3::Zero();    // [-]
  Vec3 omega_PN_N = Vec3::Zero();  // [rad/s]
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

/// What the estimator logs at one step (Trajectory::estimates, one per sample).
struct EstimateSample {
  Vec3 sigma_BN_hat = Vec3::Zero();     // estimated attitude [-]
  Vec3 omega_meas_B = Vec3::Zero();     // gyro reading at t [rad/s]
  Vec3 bias_hat = Vec3::Zero();         // estimated gyro bias [rad/s]
  Vec3 bias = Vec3::Zero();             // true gyro bias [rad/s]
  Vec3 sigma3 = Vec3::Zero();           // 3-sigma of the attitude error per body axis, 3 sqrt(P_ii) [rad]
  Vec3 knowledge_B = Vec3::Zero();      // attitude knowledge error dtheta, [BN] = exp(-[dtheta x]) [B^N] [rad]
  double nees = 0.0;                    // e^T P^-1 e of (dtheta, b - b^) [-]
  double nees_att = 0.0;                // dtheta^T P_att^-1 dtheta, P_att the attitude block of P [-]
  double nees_bias = 0.0;               // (b - b^)^T P_bias^-1 (b - b^), P_bias the bias block of P [-]
  bool star_tracker = false;            // the tracker has a solution at t (not blinded)
  Blinding blinding = Blinding::none;   // why not (none when it has one)
};

/// The budgets at one logged step (Trajectory::budget, one per sample, with any of the keys).
/// Powers are held over the step that follows; soc, spilled and missing are at t.
struct BudgetSample {
  double P_in = 0.0;     // array power eta A S nu max(0, n . s) [W] (0 without [power])
  double P_load = 0.0;   // the mode's load plus the wheels' [W]
  double soc = 0.0;      // battery energy over capacity at t [-]
  double spilled = 0.0;  // energy the full battery could not take, from 0 to t [J]
  double missing = 0.0;  // energy the empty battery could not give, from 0 to t [J]
  bool link_up = false;  // the link's three conditions hold at t
  bool science = false;  // the sensor is within its cone of nadir at t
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

/// One momentum-unloading phase: from the first sample whose `unloading` flag is 1 to the next
/// sample whose flag is 0 (none when the run ends unloading) [s].
struct UnloadingPhase {
  double t_start = 0.0;
  std::optional<double> t_stop;
  double end(double t_last) const { return t_stop.value_or(t_last); }
};

/// The unloading phases of a trajectory with wheels (Trajectory::wheels, one per sample), in
/// time order; empty without wheels.
std::vector<UnloadingPhase> unloading_phases(const std::vector<Sample>& samples, const std::vector<WheelSample>& wheels);

struct Trajectory {
  PdGains gains;
  std::vector<Sample> samples;
  std::vector<SwitchEvent> events;  // mission only
  std::vector<WheelSample> wheels;  // with [wheels]: one per sample; else empty
  std::vector<EstimateSample> estimates;  // with an estimator ([sensors]): one per sample; else empty
  std::vector<EnvironmentSample> environment;  // with the Mars environment's keys: one per sample; else empty
  std::vector<BudgetSample> budget;  // with [power], [link] or [science]: one per sample; else empty
  bool planned = false;  // [guidance] slew = "eigenaxis": the samples' slew, sigma_PN and omega_PN_N mean something
};

/// unloading_phases of a whole trajectory.
inline std::vector<UnloadingPhase> unloading_phases(const Trajectory& tr) { return unloading_phases(tr.samples, tr.wheels); }

/// What the step loop hands its sink for one step: the sample and, when the scenario has them,
/// the wheels' states and the estimator's (else null).
struct StepLog {
  const Sample& sample;
  const WheelSample* wheels = nullptr;
  const EstimateSample* estimate = nullptr;
  const EnvironmentSample* environment = nullptr;
  const BudgetSample* budget = nullptr;
};

}  // namespace marsadcs
