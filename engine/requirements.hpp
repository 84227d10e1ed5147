#pragma once
/// The review's requirements a scenario carries ([requirements.MODE], [requirements.mission]):
/// plain numbers the analysis holds a run to (analysis/mode_requirements.hpp computes against
/// them); nothing in the engine's physics reads them. README "Pointing requirements per mode".
#include <array>
#include <limits>
#include <optional>
#include <vector>

#include "modes.hpp"

namespace marsadcs {

/// The requirement of one pointing mode.
struct ModeBounds {
  double settle_allowance_s = 0.0;  // after each switch into the mode, not counted [s]
  double accuracy_deg = 0.0;        // pointing-error bound 4 atan |sigma_BR| [deg]
  double accuracy_fraction = 0.99;  // share of the counted time that must be within each bound [-]
  double stability_deg_s = 0.0;     // rate-error bound |omega_BR| [deg/s]
};

/// The defaults of a mode without its [requirements.MODE] table (and of each key the table does
/// not give): 600 s allowance, 1 deg, 99 %, 0.02 deg/s.
ModeBounds default_mode_bounds(Mode m);

/// Bounds per mode, indexed by the Mode value; a mode without bounds is not judged.
using ModeBoundsSet = std::array<std::optional<ModeBounds>, kModeCount>;

/// The share of the mission's counted time in spec a review asks when the scenario does not say
/// ([requirements.mission] in_spec_fraction).
inline constexpr double kDefaultInSpecFraction = 0.95;

/// The mission's budget requirements ([requirements.mission]; README "Power, the relay link and
/// science time"): each a lower bound on a number of the run's budgets, judged when given.
struct BudgetRequirements {
  std::optional<double> min_soc;                    // lowest state of charge [-]
  std::optional<double> energy_margin;              // energy in over energy out, minus 1 [-]
  std::optional<double> link_minutes_per_sol;       // [min]
  std::optional<double> data_mbit_per_sol;          // [Mbit]
  std::optional<double> science_minutes_per_orbit;  // [min]
};

/// Which budget a requirement is about (the scenario section it needs).
enum class BudgetNeed { power, link, science };

/// One key of BudgetRequirements: its name in [requirements.mission], its field, unit, the
/// section it needs and the values allowed (lo, hi], hi = inf for no upper bound. The one
/// table the reader, the writer, the checks and the report's rows read.
struct BudgetRequirementKey {
  const char* key;
  std::optional<double> BudgetRequirements::*field;
  const char* unit;
  BudgetNeed need;
  double lo, hi;
};
const std::vector<BudgetRequirementKey>& budget_requirement_keys();

/// What the scenario file gives, with the lines its tables start on (0: not given).
struct Requirements {
  ModeBoundsSet given;                           // [requirements.MODE] tables in the file
  std::optional<double> in_spec_fraction;        // [requirements.mission] in_spec_fraction [-]
  std::array<int, kModeCount> lines{};           // of each [requirements.MODE] table
  int mission_line = 0;                          // of in_spec_fraction
  BudgetRequirements budget;                     // [requirements.mission] budget keys
  /// [requirements.mission] momentum_margin: the least margin of |h_B| to the wheels' envelope [-]
  /// and propellant_g_per_year: the most propellant per Mars year (analysis/momentum_budget.hpp).
  std::optional<double> momentum_margin, propellant_g_per_year;
  int momentum_margin_line = 0, propellant_line = 0;  // of those keys
  bool any() const;
  /// What a single run is held to: each mode's table, else the defaults (every pointing mode).
  ModeBoundsSet run_bounds() const;
  /// The mission's in-spec share a run is held to: the file's, else kDefaultInSpecFraction.
  double run_in_spec_fraction() const { return in_spec_fraction.value_or(kDefaultInSpecFraction); }
};

}  // namespace marsadcs
