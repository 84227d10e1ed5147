#pragma once
/// Numbers of a run with reaction wheels ([wheels], [momentum]) from its samples and wheel rows
/// (Trajectory::wheels, one per sample): the one home of the report's wheel lines and the
/// campaigns' wheel metrics.
///   peak speed      max over the run and the wheels of |Omega_i|, in % of max_speed,
///   saturation      a sample at which some |Omega_i| >= max_speed (the wheel's momentum store
///                   is full: its motor may not spin it faster); time saturated counts each such
///                   sample's state until the next sample,
///   unloads         the unloading phases begun (0 -> 1 of the `unloading` flag, or 1 at the
///                   first sample),
///   propellant      sum over the samples while unloading or detumbling of the thrusters' mass
///                   flow for the couple held over the step that follows (thruster_B), times that step,
///   detumble        the time the thrusters detumbled the craft before the law took over.
#include <optional>
#include <vector>

#include "engine/actuators/wheels.hpp"
#include "engine/simulate.hpp"

namespace marsadcs {

struct WheelMetrics {
  double peak_speed = 0.0;                   // max |Omega_i| [rad/s]
  double peak_speed_pct = 0.0;               // [%] of max_speed
  std::optional<double> first_saturation_s;  // time of the first saturated sample [s]; none: never
  double saturated_s = 0.0;                  // [s]
  int unloads = 0;                           // with [momentum]; else 0
  double propellant_g = 0.0;                 // with [momentum]; else 0 [g]
  double detumble_s = 0.0;                   // time the thrusters detumbled ([control] detumble_rate) [s]
  // With wheels.null_time_constant: the null-space speed error |P_N (Omega - Omega_target)| at the
  // first and the last sample [rad/s] (engine/flight/null_space.hpp); else absent.
  std::optional<double> null_speed_start, null_speed_end;
};

/// The metrics of one case; wheels one per sample (InputError otherwise); momentum null
/// without [momentum] (no unloads, no propellant).
WheelMetrics wheel_metrics(const std::vector<Sample>& samples, const std::vector<WheelSample>& wheels,
                           const Wheels& w, const MomentumUnloading* momentum);

}  // namespace marsadcs
