#include "requirements.hpp"

#include <algorithm>

namespace marsadcs {

ModeBounds default_mode_bounds(Mode) { return {600.0, 1.0, 0.99, 0.02}; }

bool Requirements::any() const {
  return in_spec_fraction || std::any_of(given.begin(), given.end(), [](const auto& b) { return b.has_value(); });
}

ModeBoundsSet Requirements::run_bounds() const {
  ModeBoundsSet out;
  for (Mode m : pointing_modes()) out[std::size_t(m)] = given[std::size_t(m)].value_or(default_mode_bounds(m));
  return out;
}

}  // namespace marsadcs
