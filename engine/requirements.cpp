#include "requirements.hpp"

#include <algorithm>

namespace marsadcs {

ModeBounds default_mode_bounds(Mode) { return {600.0, 1.0, 0.99, 0.02}; }

const std::vector<BudgetRequirementKey>& budget_requirement_keys() {
  using B = BudgetRequirements;
  constexpr double inf = std::numeric_limits<double>::infinity();
  static const std::vector<BudgetRequirementKey> keys = {
      {"min_soc", &B::min_soc, "-", BudgetNeed::power, -1e-300, 1.0},
      {"energy_margin", &B::energy_margin, "-", BudgetNeed::power, -1.0, inf},
      {"link_minutes_per_sol", &B::link_minutes_per_sol, "min", BudgetNeed::link, -1e-300, inf},
      {"data_mbit_per_sol", &B::data_mbit_per_sol, "Mbit", BudgetNeed::link, -1e-300, inf},
      {"science_minutes_per_orbit", &B::science_minutes_per_orbit, "min", BudgetNeed::science, -1e-300, inf},
  };
  return keys;
}

bool Requirements::any() const {
  for (const BudgetRequirementKey& k : budget_requirement_keys())
    if (budget.*k.field) return true;
  return in_spec_fraction || std::any_of(given.begin(), given.end(), [](const auto& b) { return b.has_value(); });
}

ModeBoundsSet Requirements::run_bounds() const {
  ModeBoundsSet out;
  for (Mode m : pointing_modes()) out[std::size_t(m)] = given[std::size_t(m)].value_or(default_mode_bounds(m));
  return out;
}

}  // namespace marsadcs
