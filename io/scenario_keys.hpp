#pragma once
/// The scenario keys, one row each: path, type, unit, default, what is allowed, and how the key
/// reads and writes a Scenario. The TOML reader and writer (io/scenario_toml.cpp), the allowed
/// keys and their messages, a campaign's dispersions and the README's key table all come from it.
/// A new key is a row here (and its line in the README's table; a test compares the two).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/scenario.hpp"

namespace marsadcs {

/// A scenario while it is read: the values given so far, before the values derived across keys.
struct ScenarioDraft {
  Scenario s = paper_scenario();
  std::optional<double> lmo_altitude, gmo_altitude;  // [km] above [mars] radius, set at the end
  std::string plugin_sha256;                         // [control] plugin_sha256 as given (lower case)
};

/// How a key is written in the file (and what its KeyValue holds).
enum class KeyType {
  number,   // one number
  vec3,     // [x, y, z]
  numbers,  // one number, or one per wheel
  axes,     // [[x, y, z], ...]: one row per wheel (numbers: 3 per row)
  whole,    // a whole number in [0, 2^63 - 1] (a TOML integer, read exactly)
  boolean,  // true or false
  string,   // "text", written as given
  path,     // "text" naming a file, written TOML-escaped
  table,    // a sub-table handed on as TOML text ([control.params])
};

/// A key's value, numbers in the engine's units (the file's times the row's scale).
struct KeyValue {
  std::vector<double> numbers;
  std::string text;
  bool flag = false;
  std::uint64_t whole = 0;
};

/// Where a value came from, for the messages of a row's checks.
struct KeyContext {
  std::string source;       // the scenario file (relative plug-in paths start at its folder)
  int line = 0;             // of the key (0: not from a file, e.g. a campaign's draw)
  std::vector<int> lines;   // of each row of an axes value (empty: line)
  std::string key;          // its path, for messages
  /// InputError "SOURCE:LINE: msg" (the line of row i when known).
  [[noreturn]] void fail(const std::string& msg, int row = -1) const;
};

struct ScenarioKey {
  std::string_view section;  // "lmo", "sensors.gyro"
  std::string_view key;      // "altitude"
  KeyType type;
  double scale;              // engine units per file unit (kDeg for deg, 1 when the same)
  std::string_view unit;     // as the README writes it ("-" for none)
  std::string_view default_text, allowed;  // the README's columns
  /// The value written to scenario.toml; nullopt: the key is not written (not set).
  std::optional<KeyValue> (*get)(const Scenario& s);
  /// Sets the value (engine units) on the draft; refuses what the key alone cannot hold
  /// (a wrong count of wheels, an unknown name) with ctx.fail.
  void (*set)(ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx);
  /// Keys that also make this one (a check of lmo.radius is about lmo.altitude and mars.radius
  /// too): a message about it is placed at the first of itself and these that the file gives.
  std::vector<std::string_view> located_by = {};
  std::string path() const;  // "lmo.altitude"
  /// A key its section cannot go without (its default column reads "(required)"): the reader
  /// refuses the section when it is missing, naming every required key of the section.
  bool required() const { return default_text == kRequiredText; }
  static constexpr std::string_view kRequiredText = "(required)";
};

struct ScenarioSection {
  std::string_view name;                // "sensors.gyro" sits in [sensors]
  bool (*present)(const Scenario& s);   // written to scenario.toml only when true
};

/// Every key, in the order of the file scenario.toml (section by section).
const std::vector<ScenarioKey>& scenario_keys();
/// Every section, in the order of the file scenario.toml.
const std::vector<ScenarioSection>& scenario_sections();
/// The row of [section] key, or nullptr.
const ScenarioKey* find_scenario_key(std::string_view section, std::string_view key);

/// The values derived across keys, once every key is set: an altitude over [mars] radius.
void resolve_altitudes(ScenarioDraft& d);

}  // namespace marsadcs
