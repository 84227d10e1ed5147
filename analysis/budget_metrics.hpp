#pragma once
/// Numbers of a run with [power], [link] or [science] (Trajectory::budget, one row per sample):
/// the one home of the report's "Does the mission close" rows, the campaigns' budget metrics and
/// Python's. Each row's powers and flags hold over the step that follows it (as the engine
/// integrates them), so energies and times are sums over the steps: sum_k X_k (t_k+1 - t_k).
/// "Per orbit" scales the run's totals by the LMO period over the run's duration, "per sol" by
/// the Mars solar day (kSolSeconds) over it.
#include <optional>
#include <string>
#include <vector>

#include "engine/scenario.hpp"
#include "engine/simulate.hpp"

namespace marsadcs {

/// The mean Mars solar day [s] (Allison & McEwen 2000: 88775.244 s).
constexpr double kSolSeconds = 88775.244;

struct BudgetMetrics {
  double duration_s = 0.0;
  bool power = false, link = false, science = false;  // which budgets the run has
  double energy_in_Wh = 0.0, energy_out_Wh = 0.0;     // over the run
  double energy_in_per_orbit_Wh = 0.0, energy_out_per_orbit_Wh = 0.0;
  double energy_margin = 0.0;  // energy in over energy out, minus 1 [-] (inf without loads)
  double min_soc = 0.0;        // lowest state of charge over the run [-]
  double spilled_Wh = 0.0, missing_Wh = 0.0;  // at the end of the run
  double link_minutes = 0.0, link_minutes_per_orbit = 0.0, link_minutes_per_sol = 0.0;
  double data_mbit_per_orbit = 0.0, data_mbit_per_sol = 0.0;  // rate x time up
  double science_minutes = 0.0, science_minutes_per_orbit = 0.0;
};

/// The budgets of one run; InputError unless one budget row per sample (and two samples or more).
BudgetMetrics budget_metrics(const Scenario& s, const std::vector<Sample>& samples, const std::vector<BudgetSample>& budget,
                             double lmo_period);

/// One row of the "Does the mission close" table: a number of the run, its requirement (when
/// the scenario gives one) and whether it is met. The budgets fill rows; another source (the
/// momentum budget) appends its own to the same list.
struct MissionRow {
  std::string quantity;              // "Energy in per orbit"
  double value = 0.0;
  std::string unit;                  // "Wh"
  int digits = 1;                    // decimals shown
  std::string key;                   // the [requirements.mission] key it is held to ("" none)
  std::optional<double> requirement; // the bound, when given
  std::optional<bool> pass;          // value within the bound, when a requirement is given
  bool at_least = true;              // the bound is a lower bound (else an upper bound)
};

/// The budgets' rows in the table's order: energy in and out per orbit, energy margin, minimum
/// state of charge ([power]); link minutes and Mbit per orbit and per sol ([link]); science
/// minutes per orbit ([science]); each with its [requirements.mission] bound.
std::vector<MissionRow> budget_rows(const BudgetMetrics& m, const BudgetRequirements& r);

/// Whether any row with a requirement misses it.
bool any_row_missed(const std::vector<MissionRow>& rows);

/// One line: "budgets: 5 of 5 requirements met", naming each one missed ("min_soc 0.25 < 0.3");
/// "" when no row has a requirement.
std::string mission_close_text(const std::vector<MissionRow>& rows);

}  // namespace marsadcs
