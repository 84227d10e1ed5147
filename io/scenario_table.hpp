#pragma once
/// Scenario files as TOML tables, for readers that look into a file's table (a campaign's
/// [dispersions], mc/campaign.hpp) or change one before it is read (the Python module's keys).
/// The text -> table -> Scenario path is the one load_scenario takes, so a changed table gets
/// the same checks and messages. A campaign's draws change the scenario through the key table
/// instead (set_scenario_key, scenario_from_draft).
#include <string>
#include <string_view>
#include <vector>
#include <toml++/toml.h>

#include "engine/scenario.hpp"
#include "io/scenario_keys.hpp"

namespace marsadcs {

/// TOML text to a table; InputError "SOURCE:LINE: TOML syntax error: ..." when it is not TOML.
toml::table parse_scenario_toml(std::string_view text, const std::string& source);

/// The scenario a table gives: every check of parse_scenario, messages at the table's lines.
/// The campaign sections ([dispersions], [requirements]) are skipped. With checked_plugin, the
/// table's [control] plug-in is that one, read and loaded already (a campaign's draws change
/// numbers only): it is not read, hashed or loaded again.
/// With draft, also the draft it came from (for scenario_from_draft).
Scenario scenario_from_table(const toml::table& root, const std::string& source,
                             const ControlPlugin* checked_plugin = nullptr, ScenarioDraft* draft = nullptr);

/// Sets the key of row on the draft to values in the file's units (the numbers of a number,
/// [x, y, z] or per-wheel list; an axes value 3 a row), with the row's own checks: what a
/// campaign's draw changes. A message has no line (the value is not in a file).
void set_scenario_key(ScenarioDraft& d, const ScenarioKey& row, const std::vector<double>& file_values,
                      const std::string& source);

/// The scenario of a draft from scenario_from_table whose values changed through
/// set_scenario_key: the values derived across keys, then every physical check of the reader
/// (the plug-in taken as checked already); InputError "SOURCE: key: ...".
Scenario scenario_from_draft(ScenarioDraft d, const std::string& source);

/// True for the sections only `marsadcs mc` reads.
bool is_campaign_section(const std::string& section);

/// True when [section] key is a scenario key.
bool is_scenario_key(const std::string& section, const std::string& key);

/// True for a scenario section, also one inside another ("sensors.gyro").
bool is_scenario_section(const std::string& section);

/// Every scenario key as "section.key" (a key of a sub-table as "sensors.gyro.rate").
std::vector<std::string> scenario_key_paths();

/// A scenario file's bytes (InputError when missing, a folder, over 1 MiB or binary).
std::string read_scenario_text(const std::string& path);

}  // namespace marsadcs
