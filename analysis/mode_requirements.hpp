#pragma once
/// Pointing requirements per mode, as an ADCS review writes them: in each mode window (from each
/// switch into the mode, or the start of the run, to the next switch or the end of the run), the
/// time after the window's first settle_allowance_s is counted; over the counted time, the share
/// within the pointing-error bound (accuracy), the share within the rate-error bound (stability)
/// and the time-weighted p99 of both errors; over every mode's counted time, the share in which
/// both bounds of the current mode hold (in spec).
///
/// Time weighting: each sample holds over the interval to the next sample (its dt), as the
/// controller's torque does; the part of that interval inside the counted time is its weight.
/// The last sample of a run ends the run and weighs nothing.
#include <array>
#include <optional>
#include <span>
#include <vector>

#include "engine/requirements.hpp"
#include "engine/simulate.hpp"

namespace marsadcs {

/// Time-weighted numbers of some counted time. Everything but counted_s is nullopt when no time
/// was counted.
struct PointingStats {
  double counted_s = 0.0;                      // [s]
  std::optional<double> accuracy_p99_deg;      // p99 of the pointing error [deg]
  std::optional<double> accuracy_fraction;     // share with error <= accuracy_deg [-]
  std::optional<double> stability_p99_deg_s;   // p99 of the rate error [deg/s]
  std::optional<double> stability_fraction;    // share with rate error <= stability_deg_s [-]
  std::optional<double> in_spec_fraction;      // share within both bounds [-]
  bool exercised() const { return counted_s > 0.0; }
};

/// One mode window: [t_switch, t_end) in the mode, counted from t_count = t_switch + allowance.
/// settle_s: the review's settling time, from t_switch to the moment after which both errors stay
/// within their bounds up to the window's last sample (0 when they never leave them); nullopt when
/// the window's last sample is out of bounds (not settled by t_end).
struct ModeWindow {
  Mode mode = Mode::none;
  double t_switch = 0.0, t_count = 0.0, t_end = 0.0;  // [s]
  PointingStats stats;
  std::optional<double> settle_s;  // [s]
};

struct ModeRequirementMetrics {
  std::vector<ModeWindow> windows;          // every window of a mode with bounds, in time order
  std::array<PointingStats, kModeCount> modes;       // per mode (by Mode value), over all its windows
  std::optional<double> in_spec_fraction;   // over the counted time of every mode with bounds
};

/// The metrics of a trajectory (samples in increasing time) against the bounds.
ModeRequirementMetrics mode_requirement_metrics(const std::vector<Sample>& samples, const ModeBoundsSet& bounds);

/// The review's settling time of the samples (one stretch of one mode, in time order) from t0 [s]:
/// to the first sample after the last one outside either bound (0 when none is outside); nullopt
/// when the last sample is outside (not settled by its end).
std::optional<double> settle_time(std::span<const Sample> samples, double t0, const ModeBounds& b);

/// Time-weighted quantile: the smallest value v such that the weights of the values <= v sum to
/// at least q of the total (a share within 1e-12 of q counts as reaching it: the weights are
/// sums of sample intervals, rounded). nullopt when the total weight is 0. Weights >= 0.
std::optional<double> weighted_quantile(std::span<const double> values, std::span<const double> weights, double q);

}  // namespace marsadcs
