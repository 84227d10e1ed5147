#pragma once
/// Everything the report says about a run, computed from its trajectories and events (in memory,
/// or from the files of a run folder; never pixels): per-case metrics, the mission's slews and switch
/// comparison, the gains and Eq. 31 per-axis response, and the verification checks.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/control.hpp"
#include "engine/scenario.hpp"
#include "analysis/checks.hpp"
#include "analysis/estimation_metrics.hpp"
#include "analysis/estimation_verdicts.hpp"
#include "analysis/metrics.hpp"
#include "analysis/verdicts.hpp"
#include "analysis/budget_metrics.hpp"
#include "analysis/environment_metrics.hpp"
#include "analysis/momentum_budget.hpp"
#include "analysis/wheel_metrics.hpp"
#include "io/trajectory_csv.hpp"
#include "io/run_folder.hpp"

namespace marsadcs {

/// Conservation tolerance of the torque-free case [-]: RK4 at dt = 1 s drifts ~4e-8 over
/// 600 s (16x less per halving of dt); a wrong dynamics term drifts O(1).
constexpr double kConservationTolerance = 1e-6;

/// One key frame: file name (in CASE/stills/), caption and simulation time [s].
struct KeyFrame {
  std::string file, label;
  double t = 0.0;
};
/// Key frames of a case: start (t = 0), mid-slew and settled. Single-mode cases: the initial
/// acquisition; mission: the slew after the first switch. Settled = the review's settling time
/// against the mode's bounds (settle_time: within accuracy_deg and stability_deg_s and staying
/// there), mid-slew = half of it; the end of the window, captioned "Not settled ...", when the
/// case never settles.
std::vector<KeyFrame> key_frames(Case c, const std::vector<Sample>& samples, const std::vector<SwitchEvent>& events,
                                 const ModeBoundsSet& bounds);

/// End of the first acquisition: the last sample (single-mode cases) or just before the step of
/// the mission's first switch.
double acquisition_end(Case c, const std::vector<Sample>& samples, const std::vector<SwitchEvent>& events);

struct CaseAnalysis {
  Case kase = Case::single(Mode::sun);
  std::vector<Sample> samples;
  CaseMetrics metrics;                 // single-mode: whole run; mission: until the first switch
  std::vector<KeyFrame> key_frames;
  std::vector<EstimateSample> estimates;      // with an estimator ([sensors]): one per sample; else empty
  std::optional<EstimationMetrics> estimation;  // of estimates, when there are any
  std::optional<EstimationVerdicts> verdicts;   // of estimates, per case and mode window, when there are any
  std::vector<WheelSample> wheels;             // with [wheels]: one per sample; else empty
  std::optional<WheelMetrics> wheel;           // of wheels, when there are any
  std::vector<UnloadingPhase> unloading;       // the unloading phases of wheels
  std::vector<EnvironmentSample> environment;  // with [environment] keys: one per sample; else empty
  std::optional<EnvironmentMetrics> environment_metrics;  // of environment, when there are any
  std::vector<BudgetSample> budget;            // with [power], [link] or [science]: one per sample; else empty
  std::optional<BudgetMetrics> budget_metrics; // of budget, when there are any
  /// With [wheels] and environment rows (not the torque-free case): the momentum budget.
  std::optional<MomentumBudget> momentum_budget;
  /// Pointing cases: the mode windows against the run's requirements (Requirements::run_bounds).
  ModeRequirementMetrics windows;
};

struct RunAnalysis {
  std::string dir;
  Scenario scenario;
  PdGains gains;
  AxisResponse axes;
  double T_max = 0.0;                  // largest T_i [s]
  double lmo_period = 0.0, gmo_period = 0.0;  // orbit periods 2 pi sqrt(r^3 / mu) [s]
  bool paper_orbits = false, paper_control = false;
  std::map<Case, CaseAnalysis> cases;
  std::vector<SwitchEvent> events;
  std::vector<SlewMetrics> slews;
  std::vector<SwitchComparison> switches;
  Conservation conservation;
  std::vector<Check> checks;           // the paper-reproduction and physics checks
  PaperValues paper;
  RunVerdicts verdicts;                // the requirements per mode and of the mission
  /// "Does the mission close": the mission case's budget rows (budget_rows), empty without
  /// budgets; other sources (the momentum budget) append their rows.
  std::vector<MissionRow> mission_close;
};

/// Reads DIR/scenario.toml and every CASE/CASE.csv (+ mission events); InputError naming the
/// missing or malformed file.
RunAnalysis analyse_run(const std::string& dir);

/// Analysis of trajectories already in memory (same results as from their files).
/// estimates: the estimator's log of the cases that have one (one per sample).
/// wheels: the wheel rows of the cases of a scenario with [wheels] (one per sample).
/// environment: the environment rows of the cases of a scenario with [environment] keys.
/// budget: the budget rows of the cases of a scenario with [power], [link] or [science].
RunAnalysis analyse(const Scenario& s, std::map<Case, std::vector<Sample>> trajectories,
                    std::vector<SwitchEvent> events, std::map<Case, std::vector<EstimateSample>> estimates = {},
                    std::map<Case, std::vector<WheelSample>> wheels = {},
                    std::map<Case, std::vector<EnvironmentSample>> environment = {},
                    std::map<Case, std::vector<BudgetSample>> budget = {});

}  // namespace marsadcs
