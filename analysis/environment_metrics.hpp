#pragma once
/// Numbers of a run with the Mars environment's keys on, from its samples and environment rows
/// (Trajectory::environment, one per sample): the one home of the report's eclipse table and
/// disturbance lines and of the campaigns' eclipse_s and srp_momentum.
///   shadow pass   a maximal run of samples with the lit fraction nu < 1; entry = the time of its
///                 first sample, exit = the time of the first sample lit again (none when the run
///                 ends in shadow); each sample's nu holds until the next sample, so umbra (nu = 0)
///                 and penumbra (0 < nu < 1) durations are sums of steps (one step's resolution),
///   momentum      per source, the running integral of its torque in N, H_N(t) = int [NB] L_B dt
///                 (trapezoids between samples, [NB] = [BN]^T from sigma_BN) [N m s]: the momentum
///                 the source puts into the craft; secular = |H_N| at the end, peak = max |L_B|.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/simulate.hpp"

namespace marsadcs {

struct ShadowPass {
  double entry = 0.0;         // [s]
  std::optional<double> exit; // [s]; none: the run ends in shadow
  double umbra_s = 0.0;       // time with nu = 0 [s]
  double penumbra_s = 0.0;    // time with 0 < nu < 1 [s]
};

/// A maximal run of samples in umbra (nu = 0) or in penumbra (0 < nu < 1): [t0, t1), t1 = the
/// time of the first sample after it (the last sample's time when the run ends in it).
struct ShadowInterval {
  double t0 = 0.0, t1 = 0.0;  // [s]
  bool umbra = false;
};
/// The umbra and penumbra intervals of a run, in time order (the plots' shading); InputError
/// unless one environment row per sample.
std::vector<ShadowInterval> shadow_intervals(const std::vector<Sample>& samples, const std::vector<EnvironmentSample>& env);

/// The shadow passes of a run, in time order; InputError unless one environment row per sample.
std::vector<ShadowPass> shadow_passes(const std::vector<Sample>& samples, const std::vector<EnvironmentSample>& env);

/// The disturbance sources the environment rows log, in the CSV's order.
enum class DisturbanceSource : int { gravity_gradient, solar_pressure, drag };
inline constexpr int kDisturbanceSources = 3;
/// "gravity gradient", "solar pressure", "drag"; the CSV's column stems L_gg_B, L_srp_B, L_drag_B.
const char* disturbance_label(DisturbanceSource d);
const char* disturbance_column(DisturbanceSource d);
/// The torque of source d in row e [N m, B].
const Vec3& disturbance_torque(const EnvironmentSample& e, DisturbanceSource d);

/// The running trapezoid integral of L (one per sample) at the samples' times, H(t_0) = 0 [N m s
/// for N m]: the one home of a torque's momentum (this file's H_N, the momentum budget's H_B).
std::vector<Vec3> running_integral(const std::vector<Sample>& samples, const std::vector<Vec3>& L);

/// The running momentum H_N(t_k) of source d at every sample (H_N(t_0) = 0) [N m s].
std::vector<Vec3> disturbance_momentum_N(const std::vector<Sample>& samples, const std::vector<EnvironmentSample>& env,
                                         DisturbanceSource d);

struct DisturbanceSummary {
  double peak_Nm = 0.0;     // max over the samples of |L_B| [N m]
  double secular_Nms = 0.0; // |H_N| at the last sample [N m s]
};

struct EnvironmentMetrics {
  std::vector<ShadowPass> passes;
  double shadow_s = 0.0;    // total time with nu < 1 [s]
  double umbra_s = 0.0, penumbra_s = 0.0;
  std::array<DisturbanceSummary, kDisturbanceSources> source;  // by DisturbanceSource
  double total_secular_Nms = 0.0;  // |sum of the sources' H_N| at the last sample [N m s]
  /// The LMO's beta angle, asin(sun_N . h_hat) with h_hat the orbit normal from consecutive
  /// r_LMO_N (r_k x r_k+1), over the run [rad]; 0 and 0 with fewer than two samples.
  double beta_min = 0.0, beta_max = 0.0;
};
EnvironmentMetrics environment_metrics(const std::vector<Sample>& samples, const std::vector<EnvironmentSample>& env);

}  // namespace marsadcs
