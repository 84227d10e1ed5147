#pragma once
/// The momentum budget of a run with reaction wheels (README "Momentum budget"): what each
/// disturbance source puts into the craft, how long the wheels hold it, what the thrusters spend
/// to take it out, and how much the wheel array can hold at all. From the run's samples, its
/// environment rows (the torques the step loop logged, never recomputed) and its wheel rows.
///   source momentum  per source, the running integral of its torque, in B (int L_B dt) and in N
///                    (int [NB] L_B dt), trapezoids between samples (analysis/environment_metrics),
///   secular rate     the mean rate over the whole orbits of the run: (H(t0 + k T) - H(t0)) / (k T),
///                    k = floor(run / T) >= 1, T the LMO's period, H interpolated linearly at
///                    t0 + k T; a run shorter than one orbit: its mean rate (whole_orbits = 0),
///   cyclic amplitude per axis, half the peak-to-peak of what is left, H(t) - rate (t - t0), over
///                    the same window,
///   first unload     from the wheel speeds at the start of the wheels' control (the first sample
///                    that does not detumble) and the secular rate r_B of all the sources in B:
///                    the minimum-norm allocation puts G_s^+ r_B t on the wheels, so Omega_i(t) =
///                    Omega_i + (G_s^+ r_B)_i t / J_s,i; the first time some |Omega_i| reaches
///                    start max_speed (valid while B turns slowly in N: inertial pointing),
///   unload cycle     from the threshold along r_B (the wheels' momentum starting from none) the
///                    thrusters' model of engine/flight/momentum_management unloads, step by
///                    step at the run's dt with the secular rate still acting, until it stops; the
///                    cycle is that unload plus the time back from where it stopped to the
///                    threshold; unloads and propellant per sol and per Mars year = sol / cycle,
///   envelope         the zonotope Z = sum_i [-h_i, h_i] g_i, h_i = J_s,i max_speed: its radial
///                    extent along a unit d is min over its facet normals n (g_i x g_j of every
///                    non-parallel pair, normalised) of sum_k h_k |n . g_k| / |n . d| (Z is the
///                    intersection of its facet slabs),
///   margin           min over the samples of 1 - |h_B| / extent(h_B / |h_B|) [-].
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "analysis/environment_metrics.hpp"
#include "engine/scenario.hpp"
#include "engine/simulate.hpp"

namespace marsadcs {

/// Radial extent of the wheel array's momentum envelope along d (any nonzero vector) [N m s].
double momentum_envelope(const Wheels& w, const Vec3& d);

struct SourceBudget {
  std::string label;             // "gravity gradient", "solar pressure", "drag", "body-fixed"
  Vec3 secular_B = Vec3::Zero(), secular_N = Vec3::Zero();  // mean rate [N m]
  Vec3 cyclic_B = Vec3::Zero(), cyclic_N = Vec3::Zero();    // amplitude per axis [N m s]
  std::vector<Vec3> H_B, H_N;    // running momentum at every sample [N m s]
};

/// One row of the mission-closing table: (quantity, value, unit, requirement, pass).
struct BudgetRow {
  std::string quantity;
  double value = 0.0;
  std::string unit;
  std::optional<double> requirement;  // none: not held to one
  bool at_least = true;               // the requirement is a lower bound (else an upper bound)
  std::string key = {};               // its [requirements.mission] key ("" none)
  bool pass() const { return !requirement || (at_least ? value >= *requirement : value <= *requirement); }
};

struct MomentumBudget {
  double window_s = 0.0;         // the secular window k T (or the run) [s]
  int whole_orbits = 0;          // k
  std::vector<SourceBudget> sources;  // the sources that act, in the CSV's order, body-fixed last
  Vec3 secular_B = Vec3::Zero(), secular_N = Vec3::Zero();  // all the sources [N m]
  std::optional<double> predicted_first_unload_s;  // none: the secular rate never fills a wheel
  std::optional<double> simulated_first_unload_s;  // with [momentum]: the first unloading sample
  std::optional<double> cycle_s;                   // with [momentum] and a rate: one unload cycle [s]
  double propellant_per_unload_g = 0.0;            // with [momentum] [g]
  double unloads_per_sol = 0.0, unloads_per_year = 0.0;
  double propellant_g_per_sol = 0.0, propellant_g_per_year = 0.0;
  std::array<double, 3> envelope_axes{};  // the envelope's extent along b1, b2, b3 [N m s]
  double peak_h_Nms = 0.0;                // max |h_B| [N m s]
  Vec3 peak_h_B = Vec3::Zero();           // h_B at the smallest margin [N m s]
  double envelope_at_peak = 0.0;          // the envelope's extent along it [N m s]
  double margin = 1.0;                    // min 1 - |h_B| / extent [-]
};

/// The budget of one case; needs [wheels], one wheel and one environment row per sample
/// (InputError otherwise; a scenario with only the body-fixed torque logs environment rows too).
MomentumBudget momentum_budget(const Scenario& s, const Trajectory& tr);
/// The same from the separate logs (the analysis keeps them apart).
MomentumBudget momentum_budget(const Scenario& s, const std::vector<Sample>& samples,
                               const std::vector<WheelSample>& wheels, const std::vector<EnvironmentSample>& env);

/// The budget's rows for the mission-closing table, with [requirements.mission] momentum_margin
/// and propellant_g_per_year where the scenario gives them.
std::vector<BudgetRow> momentum_budget_rows(const MomentumBudget& b, const Requirements& r);

}  // namespace marsadcs
