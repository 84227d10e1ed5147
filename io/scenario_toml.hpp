#pragma once
/// Scenario files (TOML; keys in the README's "Scenario files" section). Every key optional; a missing key keeps the paper's
/// value. Unknown keys, wrong types, wrong array lengths, non-finite and out-of-range values are
/// InputErrors of the form "FILE:LINE: key: what is allowed".
#include <string>
#include <string_view>
#include <vector>

#include "engine/scenario.hpp"

namespace marsadcs {

/// Parses TOML text; source names the file in messages. Empty text gives the paper's scenario.
Scenario parse_scenario(std::string_view text, const std::string& source);

/// Reads and parses a file (InputError when missing, a folder, larger than 1 MiB, not UTF-8
/// text, or without a single key: an empty scenario file is taken for the wrong file).
Scenario load_scenario(const std::string& path);

/// A finished folder's scenario.toml (run, campaign), for the readers (report, compare): the same
/// checks, but a control-law plug-in is taken as recorded (its path and plugin_sha256, as text)
/// and never read, loaded or run: reading a folder runs no user code, and a plug-in rebuilt or
/// deleted since does not block reading it.
Scenario load_recorded_scenario(const std::string& path);

/// The scenario as TOML with every key (user units), for provenance in run folders.
std::string scenario_to_toml(const Scenario& s);

/// " (did you mean 'K'?)" for the allowed word K within 2 edits of key, else "" (also for the
/// keywords of the CCSDS readers).
std::string did_you_mean(const std::string& key, const std::vector<std::string>& allowed);

}  // namespace marsadcs
