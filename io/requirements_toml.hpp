#pragma once
/// [requirements.MODE] (settle_allowance_s, accuracy_deg, accuracy_fraction, stability_deg_s) and
/// [requirements.mission] (in_spec_fraction) of a scenario file: read into Scenario::requirements
/// by the scenario reader (so `run`, `report`, `compare`, `mc` and Python read one set of
/// numbers) and written back into scenario.toml. The other keys of [requirements] (whole-run
/// metric maxima) are a campaign's (mc/campaign.hpp) and are skipped here.
#include <string>
#include <toml++/toml.h>

#include "engine/requirements.hpp"

namespace marsadcs {

/// The keys of a [requirements.MODE] table, in the file's order of the README.
inline constexpr const char* kModeRequirementKeys[] = {"settle_allowance_s", "accuracy_deg", "accuracy_fraction",
                                                       "stability_deg_s"};

/// Whether a key of [requirements] is a table this reader owns (a mode name or "mission").
bool is_requirement_table(const std::string& key);

/// "[requirements.sun], [requirements.nadir], [requirements.gmo], [requirements.mission]".
std::string requirement_tables_text();

/// Reads the tables of root["requirements"] (nothing when absent): InputError
/// "SOURCE:LINE: requirements.MODE.KEY: ..." for unknown keys, values that are not finite numbers
/// or out of range (allowance >= 0 s, bounds > 0, fractions in (0, 1]), and an in_spec_fraction
/// without any [requirements.MODE] table.
Requirements read_requirements(const toml::table& root, const std::string& source);

/// The given tables as TOML text ("" when none), every number as it reads back bit for bit.
std::string requirements_to_toml(const Requirements& r);

}  // namespace marsadcs
