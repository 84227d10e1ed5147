#include "scenario_toml.hpp"

#include "scenario_table.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <toml++/toml.h>
#include <vector>

#include "process/files.hpp"
#include "io/toml_fields.hpp"
#include "io/sha256.hpp"
#include "io/requirements_toml.hpp"
#include "io/scenario_keys.hpp"
#include "engine/actuators/wheels.hpp"
#include "engine/estimation/mekf.hpp"

namespace marsadcs {

namespace {

namespace fs = std::filesystem;

// A plug-in larger than this is not a control law (and is not hashed into memory).
constexpr std::uintmax_t kMaxPluginBytes = 256u << 20;

// TOML text of a table, without indentation (sub-tables as [a.b] headers).
std::string toml_text(const toml::table& t) {
  std::ostringstream os;
  os << toml::toml_formatter(t, toml::toml_formatter::default_flags & ~toml::format_flags::indentation);
  return os.str();
}

// A double as TOML in its shortest round-trip digits (".0" added to an integral value).
std::string float_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string t(buf, r.ptr);
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}

// A value's TOML text with floats in their shortest round-trip digits; "" for a table inside.
std::string value_text(const toml::node& v) {
  if (v.is_floating_point()) return float_text(*v.value<double>());
  if (const toml::array* a = v.as_array()) {
    std::string out = "[";
    for (size_t i = 0; i < a->size(); ++i) {
      const std::string e = value_text(*a->get(i));
      if (e.empty()) return "";
      out += (i ? ", " : "") + e;
    }
    return out + "]";
  }
  if (v.is_table()) return "";
  std::ostringstream os;
  v.visit([&](auto&& x) { os << toml::toml_formatter(x); });
  return os.str();
}

// [control.params] as the plug-in gets it and the writer writes it: the keys in the file's order,
// numbers as typed (shortest round-trip digits: 2e-5 stays 2e-05, not 2.0000000000000002e-05).
// A table with sub-tables keeps the TOML library's text (keys sorted, [a.b] headers).
std::string params_text(const toml::table& t) {
  std::vector<std::pair<std::string, const toml::node*>> entries;
  for (auto&& [k, v] : t) {
    // The key as TOML writes it (quoted when needed): from a one-key table.
    std::string line = toml_text(toml::table{{k, 0}});
    const size_t eq = line.rfind(" = ");
    const std::string value = value_text(v);
    if (eq == std::string::npos || value.empty()) return toml_text(t);
    entries.emplace_back(line.substr(0, eq) + " = " + value + "\n", &v);
  }
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    return a.second->source().begin.line < b.second->source().begin.line;
  });
  std::string out;
  for (const auto& e : entries) out += e.first;
  return out;
}

// The keys of [section] in the table's order, then its sub-tables' names ([sensors] gyro).
std::vector<std::string> allowed_keys(const std::string& section) {
  std::vector<std::string> keys;
  for (const ScenarioKey& k : scenario_keys())
    if (k.section == section) keys.emplace_back(k.key);
  for (const ScenarioSection& sub : scenario_sections())
    if (sub.name.size() > section.size() && sub.name.substr(0, section.size() + 1) == section + ".")
      keys.emplace_back(sub.name.substr(section.size() + 1));
  return keys;
}

// Every section name, sorted (the order of the messages' lists); top: only [a], not [a.b].
std::vector<std::string> sections_in_order(bool top = false) {
  std::vector<std::string> names;
  for (const ScenarioSection& sec : scenario_sections())
    if (!top || sec.name.find('.') == std::string_view::npos) names.emplace_back(sec.name);
  std::sort(names.begin(), names.end());
  return names;
}
std::vector<std::string> top_sections() { return sections_in_order(true); }


size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> d(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t prev = d[0];
    d[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

std::string suggestion(const std::string& key, const std::vector<std::string>& allowed) {
  std::string best;
  size_t best_d = 3;
  for (const auto& k : allowed) {
    const size_t dd = edit_distance(key, k);
    if (dd < best_d) best_d = dd, best = k;
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& k : v) s += (s.empty() ? "" : ", ") + k;
  return s;
}

class Reader {
 public:
  Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const toml::source_region& where, const std::string& msg) const {
    std::ostringstream os;
    os << source_;
    if (where.begin.line > 0) os << ":" << where.begin.line;
    os << ": " << msg;
    throw InputError(os.str());
  }

  double number(const toml::node& n, const std::string& key) const {
    // An integer that no double holds exactly (|i| > 2^53, e.g. 9999999999999991) is rounded to
    // the nearest double, as a float literal with the same digits would be.
    if (auto i = n.value_exact<std::int64_t>(); i && n.is_integer()) return static_cast<double>(*i);
    if (auto v = n.value<double>(); v && (n.is_floating_point() || n.is_integer())) {
      if (!std::isfinite(*v)) fail(n.source(), key + ": must be a finite number, got " + text(n));
      return *v;
    }
    fail(n.source(), key + ": must be a number, got " + type_name(n));
  }

  Vec3 vec3(const toml::node& n, const std::string& key) const {
    const toml::array* arr = n.as_array();
    if (!arr) fail(n.source(), key + ": must be an array of 3 numbers, got " + type_name(n));
    if (arr->size() != 3)
      fail(n.source(), key + ": must be an array of 3 numbers, got " +
                           std::to_string(arr->size()) + " element(s)");
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = number(*arr->get(i), key + "[" + std::to_string(i) + "]");
    return v;
  }

  /// One number, or an array of numbers (any length >= 1).
  std::vector<double> numbers(const toml::node& n, const std::string& key) const {
    if (!n.is_array()) return {number(n, key)};
    const toml::array& arr = *n.as_array();
    if (arr.empty()) fail(n.source(), key + ": must be a number or a non-empty array of numbers, got []");
    std::vector<double> v;
    for (size_t i = 0; i < arr.size(); ++i) v.push_back(number(*arr.get(i), key + "[" + std::to_string(i) + "]"));
    return v;
  }

  std::string string(const toml::node& n, const std::string& key) const {
    if (auto v = n.value<std::string>(); v && n.is_string()) return *v;
    fail(n.source(), key + ": must be a string, got " + type_name(n));
  }

  bool boolean(const toml::node& n, const std::string& key) const {
    if (auto v = n.value<bool>(); v && n.is_boolean()) return *v;
    fail(n.source(), key + ": must be true or false, got " + type_name(n));
  }

  static std::string type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::string: return "a string";
      case toml::node_type::integer:
      case toml::node_type::floating_point: return "a number";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::array: return "an array";
      case toml::node_type::table: return "a table";
      default: return "a date/time";
    }
  }

  static std::string text(const toml::node& n) {
    std::ostringstream os;
    n.visit([&](auto&& v) { os << v; });
    return os.str();
  }

 private:
  std::string source_;
};

}  // namespace

namespace {

// The value of a row's key as the file gives it, numbers in engine units (the file's times the
// row's scale); lines gets the line of each row of an axes value.
KeyValue read_value(const ScenarioKey& row, const toml::node& n, const Reader& rd, const std::string& full,
                    std::vector<int>& lines) {
  KeyValue v;
  auto scaled = [&](double x) { return x * row.scale; };
  switch (row.type) {
    case KeyType::number: v.numbers = {scaled(rd.number(n, full))}; break;
    case KeyType::vec3: {
      const Vec3 x = rd.vec3(n, full) * row.scale;
      v.numbers = {x[0], x[1], x[2]};
      break;
    }
    case KeyType::numbers:
      for (double x : rd.numbers(n, full)) v.numbers.push_back(scaled(x));
      break;
    case KeyType::axes: {
      const toml::array* rows = n.as_array();
      if (!rows || rows->empty() || !rows->get(0)->is_array())
        rd.fail(n.source(), full + ": must be an array of spin axes, one [x, y, z] row a wheel, got " + rd.type_name(n));
      if (rows->size() < 3 || rows->size() > size_t(kMaxWheels))
        rd.fail(n.source(), full + ": give 3 to " + std::to_string(kMaxWheels) + " wheels (one row a wheel), got " +
                                std::to_string(rows->size()));
      for (size_t i = 0; i < rows->size(); ++i) {
        const toml::node& r = *rows->get(i);
        const Vec3 g = rd.vec3(r, full + "[" + std::to_string(i) + "]") * row.scale;
        v.numbers.insert(v.numbers.end(), {g[0], g[1], g[2]});
        lines.push_back(int(r.source().begin.line));
      }
      break;
    }
    case KeyType::whole: {
      // Read as the integer itself: through a double, 2^53 + 1 would become 2^53 (another stream).
      const std::optional<std::int64_t> x = n.is_integer() ? n.value_exact<std::int64_t>() : std::nullopt;
      if (!x || *x < 0)
        rd.fail(n.source(), full + ": must be a whole number in [0, 2^63 - 1] written as a TOML integer, got " +
                                (n.is_integer() || n.is_floating_point() ? rd.text(n) : rd.type_name(n)));
      v.whole = std::uint64_t(*x);
      break;
    }
    case KeyType::boolean: v.flag = rd.boolean(n, full); break;
    case KeyType::string:
    case KeyType::path: v.text = rd.string(n, full); break;
    case KeyType::table: {
      const toml::table* t = n.as_table();
      if (!t) rd.fail(n.source(), full + ": must be a table written [" + full + "], got " + rd.type_name(n));
      v.text = params_text(*t);
      break;
    }
  }
  return v;
}

// A scenario being read from a TOML table: each key through its row, with the file's lines.
class TableReader {
 public:
  TableReader(const std::string& source, ScenarioDraft& d) : rd_(source), source_(source), d_(d) {}
  const Reader& rd() const { return rd_; }

  // Every key of t a key of [section] (or a sub-table's name).
  void known_keys(const toml::table& t, const std::string& section) const {
    for (auto&& [k, node] : t) check_key(section, std::string(k.str()), node);
  }
  void check_key(const std::string& section, const std::string& key, const toml::node& node) const {
    const std::vector<std::string> allowed = allowed_keys(section);
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      rd_.fail(node.source(), "unknown key '" + key + "' in [" + section + "]" + suggestion(key, allowed) +
                                  "; allowed: " + join(allowed));
  }
  // The key of row read from n onto the draft.
  void read(const ScenarioKey& row, const toml::node& n) const {
    KeyContext ctx{source_, int(n.source().begin.line), {}, row.path()};
    const KeyValue v = read_value(row, n, rd_, ctx.key, ctx.lines);
    row.set(d_, v, ctx);
  }
  // Every key of [section] given in t, in the table's order, the spin axes and the per-wheel
  // lists (counted against the axes) first.
  void read_section(const toml::table& t, const std::string& section) const {
    for (bool lists : {true, false})
      for (const ScenarioKey& row : scenario_keys())
        if (row.section == section && (row.type == KeyType::axes || row.type == KeyType::numbers) == lists)
          if (const toml::node* n = t.get(row.key)) read(row, *n);
  }
  // [section] as a table, or nullptr when absent.
  const toml::table* table(const toml::table& parent, const std::string& key, const std::string& section) const {
    const toml::node* n = parent.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) rd_.fail(n->source(), section + ": must be a table written [" + section + "], got " + rd_.type_name(*n));
    known_keys(*n->as_table(), section);
    return n->as_table();
  }
  // The section's required keys (ScenarioKey::required) present, else "SECTION: missing key 'K'
  // (give A [unit], B [unit] and C [unit])" with every required key of the section named.
  void require(const toml::table& t, const std::string& section) const {
    std::vector<const ScenarioKey*> keys;
    for (const ScenarioKey& row : scenario_keys())
      if (row.section == section && row.required()) keys.push_back(&row);
    std::string give = "give ";
    for (std::size_t i = 0; i < keys.size(); ++i) {
      give += (i == 0 ? "" : i + 1 == keys.size() ? " and " : ", ") + std::string(keys[i]->key);
      if (keys[i]->unit != "-") give += " [" + std::string(keys[i]->unit) + "]";
    }
    for (const ScenarioKey* row : keys)
      if (!t.contains(row->key)) rd_.fail(t.source(), section + ": missing key '" + std::string(row->key) + "' (" + give + ")");
  }

 private:
  Reader rd_;
  std::string source_;
  ScenarioDraft& d_;
};

// The sections read as a whole after the others (their keys are checked across each other:
// counts against wheels.axes, [sensors] sub-tables), in this order.
bool read_last(const std::string& section) {
  return section == "wheels" || section == "momentum" || section == "sensors" || section == "estimation";
}

void read_wheels_and_sensors(const toml::table& root, const TableReader& tr, ScenarioDraft& d) {
  if (const toml::table* m = root["momentum"].as_table()) {
    d.s.momentum.emplace();
    tr.read_section(*m, "momentum");
  }
  if (const toml::table* w = root["wheels"].as_table()) {
    d.s.wheels.emplace();
    tr.read_section(*w, "wheels");
  }
  const toml::table* sensors = root["sensors"].as_table();
  if (const toml::table* estimation = root["estimation"].as_table()) {
    tr.read_section(*estimation, "estimation");
    if (!sensors && d.s.estimation.filter == Estimation::Filter::mekf)
      tr.rd().fail(estimation->source(), "estimation: the \"mekf\" filter needs [sensors] (a gyro and a star tracker); "
                                         "give [sensors], or filter = \"truth\"");
  }
  if (!sensors) return;
  d.s.sensors.emplace();
  tr.read_section(*sensors, "sensors");
  const toml::table* gyro = tr.table(*sensors, "gyro", "sensors.gyro");
  const toml::table* tracker = tr.table(*sensors, "star_tracker", "sensors.star_tracker");
  if (!gyro || !tracker)
    tr.rd().fail(sensors->source(), std::string("sensors: missing table [sensors.") + (gyro ? "star_tracker" : "gyro") +
                                        "] (the estimator needs a gyro and a star tracker)");
  tr.read_section(*gyro, "sensors.gyro");
  tr.read_section(*tracker, "sensors.star_tracker");
}

// [[spacecraft.surface]]: one table a plate, its keys through the rows of "spacecraft.surface".
void read_surfaces(const toml::node& n, const TableReader& tr, ScenarioDraft& d) {
  const toml::array* plates = n.as_array();
  if (!plates || !n.is_array_of_tables())
    tr.rd().fail(n.source(), "spacecraft.surface: must be tables written [[spacecraft.surface]] (one a plate), got " +
                                 tr.rd().type_name(n));
  for (const toml::node& e : *plates) {
    const toml::table& t = *e.as_table();
    tr.known_keys(t, "spacecraft.surface");
    tr.require(t, "spacecraft.surface");
    d.s.surfaces.emplace_back();
    tr.read_section(t, "spacecraft.surface");
  }
}

// The control-law plug-in: its file read and hashed against plugin_sha256 (recorded: taken as
// written; checked: the caller's, already loaded).
void read_plugin(const toml::table& root, const Reader& rd, ScenarioDraft& d, bool recorded, const ControlPlugin* checked) {
  Scenario& s = d.s;
  if (recorded) {
    s.plugin.sha256 = d.plugin_sha256;
  } else if (checked) {
    s.plugin.sha256 = checked->sha256;
  } else if (!s.plugin.path.empty()) {
    const toml::source_region where = root.at_path("control.plugin").node()->source();
    std::error_code ec;
    const std::string& path = s.plugin.path;
    const fs::file_status st = fs::status(path, ec);
    if (!fs::exists(st))
      rd.fail(where, "control.plugin: " + path + ": no such file (the path is relative to the scenario file's folder)");
    if (!fs::is_regular_file(st))
      rd.fail(where, "control.plugin: " + path + ": is " +
                         (fs::is_directory(st) ? "a folder" : "not a regular file (a device, FIFO or socket)") +
                         ", expected a shared library");
    if (fs::file_size(path, ec) > kMaxPluginBytes)
      rd.fail(where, "control.plugin: " + path + ": larger than 256 MiB; not a control-law plug-in");
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (!in) rd.fail(where, "control.plugin: " + path + ": cannot read the file (is it readable?)");
    s.plugin.sha256 = sha256_hex(bytes.str());
    if (!d.plugin_sha256.empty() && d.plugin_sha256 != s.plugin.sha256)
      rd.fail(root.at_path("control.plugin_sha256").node()->source(),
              "control.plugin_sha256: " + path + " has SHA-256 " + s.plugin.sha256 + ", not " + d.plugin_sha256 +
                  " (the plug-in changed; rebuild the old one or remove plugin_sha256)");
  } else if (!d.plugin_sha256.empty()) {
    rd.fail(root.at_path("control.plugin_sha256").node()->source(),
            "control.plugin_sha256: pins the file of control.plugin; give control.plugin too");
  }
}

// The physical checks of engine/scenario.hpp, a message at the line of the first key of its
// paths that the file gives (line_of: 0 when not in the file).
void check_values(const ScenarioDraft& d, bool plugin_checked, const std::string& source,
                  const std::function<toml::source_region(const std::string&)>& where_of) {
  try {
    plugin_checked ? validate_values(d.s) : validate(d.s);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    const std::string key = msg.substr(0, msg.find(':'));
    const size_t dot = key.find('.');
    // The first of these paths present in the file locates the message.
    std::vector<std::string> paths = {key};
    if (dot != std::string::npos) {
      const size_t last = key.rfind('.');
      if (const ScenarioKey* row = find_scenario_key(key.substr(0, last), key.substr(last + 1)))
        paths.insert(paths.end(), row->located_by.begin(), row->located_by.end());
      paths.push_back(key.substr(0, dot));
    } else if (key == "gmo") {  // the two orbits too close
      paths = {"gmo", "lmo"};
    } else if (key == "control") {  // the gains the design rule gives from the inertia
      paths = {"control.decay_time", "control.damping", "control.K", "control.P", "spacecraft.inertia", "control"};
    }
    toml::source_region where{};
    for (const auto& p : paths)
      if (const toml::source_region r = where_of(p); r.begin.line > 0) {
        where = r;
        break;
      }
    Reader(source).fail(where, msg);
  }
}

// recorded: a finished folder's scenario.toml, read by report/compare: the plug-in is taken as
// written (its path and plugin_sha256, as text) and never read, loaded or run.
Scenario parse(const toml::table& root, const std::string& source, bool require_keys,
               const ControlPlugin* checked_plugin = nullptr, bool recorded = false, ScenarioDraft* draft = nullptr) {
  ScenarioDraft d;
  const TableReader tr(source, d);
  const Reader& rd = tr.rd();

  // A file without a single key is almost surely the wrong file, not "use every default".
  if (require_keys && root.empty())
    throw InputError(source + ": scenario file has no keys; give at least one [section] with a "
                              "key (see assets/scenarios/paper.toml)");
  const std::vector<std::string> section_names = top_sections();

  for (auto&& [section_key, section_node] : root) {
    const std::string section(section_key.str());
    if (is_campaign_section(section)) continue;  // read by `marsadcs mc` (io/scenario_table.hpp)
    const bool known = std::find(section_names.begin(), section_names.end(), section) != section_names.end();
    const toml::table* tbl = section_node.as_table();
    // A bare key above every [section] header.
    if (!known && !tbl && !section_node.is_array_of_tables()) {
      std::string home;
      for (const std::string& sec : sections_in_order())
        if (const std::vector<std::string> keys = allowed_keys(sec); std::find(keys.begin(), keys.end(), section) != keys.end())
          home += (home.empty() ? "" : " or ") + ("[" + sec + "]");
      rd.fail(section_node.source(),
              section + ": keys must sit inside a section" +
                  (home.empty() ? "; allowed sections: " + join(section_names) : " (put it under " + home + ")"));
    }
    if (!known)
      rd.fail(section_node.source(),
              "unknown section [" + section + "]" + suggestion(section, section_names) + "; allowed: " + join(section_names));
    if (!tbl)
      rd.fail(section_node.source(), section + ": must be a table written [" + section + "], got " + rd.type_name(section_node));
    tr.require(*tbl, section);  // the key table's required keys of the section
    for (auto&& [k, node] : *tbl) {
      const std::string key(k.str());
      tr.check_key(section, key, node);
      if (read_last(section)) continue;
      if (section == "spacecraft" && key == "surface") {
        read_surfaces(node, tr, d);
        continue;
      }
      tr.read(*find_scenario_key(section, key), node);
      if ((section == "lmo" || section == "gmo") && tbl->contains("radius") && tbl->contains("altitude"))
        rd.fail(node.source(), section + "." + key + ": give either radius or altitude in [" + section + "], not both");
    }
  }
  read_wheels_and_sensors(root, tr, d);
  resolve_altitudes(d);
  // The caller's checked plug-in stands for this one only when it is the same file and params.
  const bool plugin_checked =
      checked_plugin && d.s.plugin.path == checked_plugin->path && d.s.plugin.params == checked_plugin->params;
  read_plugin(root, rd, d, recorded, plugin_checked ? checked_plugin : nullptr);
  // Read before the physical checks: a budget requirement is checked against the budget it holds,
  // and a requirement can need a model (momentum_margin: [wheels]).
  d.s.requirements = read_requirements(root, source);
  // Physical checks, reported at the line of the offending key when it is in the file.
  check_values(d, plugin_checked || recorded, source, [&](const std::string& p) {
    const toml::node* n = root.at_path(p).node();
    return n ? n->source() : toml::source_region{};
  });
  if (draft) *draft = d;
  return d.s;
}

}  // namespace

toml::table parse_scenario_toml(std::string_view text, const std::string& source) {
  return parse_toml_or_refuse(text, source, "TOML syntax error: ");
}

std::string did_you_mean(const std::string& key, const std::vector<std::string>& allowed) {
  return suggestion(key, allowed);
}

std::vector<std::string> scenario_key_paths() {
  std::vector<std::string> paths;
  for (const std::string& section : sections_in_order())
    for (const ScenarioKey& k : scenario_keys())
      if (k.section == section) paths.push_back(k.path());
  return paths;
}

Scenario scenario_from_table(const toml::table& root, const std::string& source, const ControlPlugin* checked_plugin,
                             ScenarioDraft* draft) {
  return parse(root, source, false, checked_plugin, false, draft);
}

bool is_campaign_section(const std::string& section) {
  return section == "dispersions" || section == "requirements";
}

bool is_scenario_key(const std::string& section, const std::string& key) {
  return find_scenario_key(section, key) != nullptr;
}

bool is_scenario_section(const std::string& section) {
  const std::vector<std::string> names = sections_in_order();
  return std::find(names.begin(), names.end(), section) != names.end();
}

void set_scenario_key(ScenarioDraft& d, const ScenarioKey& row, const std::vector<double>& file_values,
                      const std::string& source) {
  KeyValue v;
  for (double x : file_values) v.numbers.push_back(x * row.scale);
  row.set(d, v, KeyContext{source, 0, {}, row.path()});
}

Scenario scenario_from_draft(ScenarioDraft d, const std::string& source) {
  resolve_altitudes(d);
  check_values(d, true, source, [](const std::string&) { return toml::source_region{}; });
  return d.s;
}


std::string read_scenario_text(const std::string& path) {
  // read_file refuses a folder, FIFO or device before open() could block on it.
  std::string text = read_file(path, "scenario", 1u << 20);
  if (text.find('\0') != std::string::npos)
    throw InputError(path + ": scenario file contains NUL bytes; it is not a TOML text file");
  return text;
}

Scenario parse_scenario(std::string_view text, const std::string& source) {
  return parse(parse_scenario_toml(text, source), source, false);
}

Scenario load_recorded_scenario(const std::string& path) {
  return parse(parse_scenario_toml(read_scenario_text(path), path), path, true, nullptr, true);
}

Scenario load_scenario(const std::string& path) {
  return parse(parse_scenario_toml(read_scenario_text(path), path), path, true);
}

std::string scenario_to_toml(const Scenario& s) {
  // Every number as a TOML float that reads back to the same double: the shortest round-trip
  // digits, with ".0" added when they look like an integer (9999999999999992 would read back as
  // an integer), and +0 for -0.0 (which prints "-0").
  auto zero_sign = [](double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v + 0.0);
    std::string t(buf, r.ptr);
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    return t;
  };
  // Angles are held in radians, read as degrees * kDeg (wheel speeds in rad/s, read as rpm *
  // kRadPerSecPerRpm): write the shortest file value that reads back to the same internal value
  // bit for bit, which is what the user typed ("30.0", where rad / kDeg gives
  // 29.999999999999996). Candidates: value / unit rounded to 1..17 digits, then its neighbouring
  // doubles; value / unit itself when none maps back exactly.
  auto in_unit = [&](double value, double unit) {
    if (unit == 1.0) return zero_sign(value);
    const double typed = value / unit;
    char buf[64];
    for (int digits = 1; digits <= 17; ++digits) {
      const auto r = std::to_chars(buf, buf + sizeof buf, typed, std::chars_format::general, digits);
      double back = 0.0;
      std::from_chars(buf, r.ptr, back);
      if (back * unit == value) return zero_sign(back);
    }
    double up = typed, down = typed;
    for (int k = 0; k < 4; ++k) {
      up = std::nextafter(up, HUGE_VAL);
      down = std::nextafter(down, -HUGE_VAL);
      if (up * unit == value) return zero_sign(up);
      if (down * unit == value) return zero_sign(down);
    }
    return zero_sign(typed);
  };
  auto list = [&](const double* v, size_t n, double unit) {
    std::string out = "[";
    for (size_t i = 0; i < n; ++i) out += (i ? ", " : "") + in_unit(v[i], unit);
    return out + "]";
  };
  auto text = [&](const ScenarioKey& row, const KeyValue& v) -> std::string {
    const std::vector<double>& x = v.numbers;
    switch (row.type) {
      case KeyType::number: return in_unit(x[0], row.scale);
      case KeyType::vec3: return list(x.data(), 3, row.scale);
      case KeyType::numbers:  // one number when every wheel has the same value (so that `mc` can disperse it)
        return std::all_of(x.begin(), x.end(), [&](double e) { return e == x[0]; }) ? in_unit(x[0], row.scale)
                                                                                    : list(x.data(), x.size(), row.scale);
      case KeyType::axes: {
        std::string out = "[";
        for (size_t i = 0; i < x.size(); i += 3) out += (i ? ", " : "") + list(&x[i], 3, row.scale);
        return out + "]";
      }
      case KeyType::whole: return std::to_string(v.whole);
      case KeyType::boolean: return v.flag ? "true" : "false";
      case KeyType::string: return "\"" + v.text + "\"";
      case KeyType::path: {
        std::ostringstream os;
        os << toml::value<std::string>(v.text);
        return os.str();
      }
      case KeyType::table: break;
    }
    return "";
  };
  std::ostringstream os;
  for (const ScenarioSection& section : scenario_sections()) {
    if (!section.present(s)) continue;
    if (section.name == "spacecraft.surface") {
      // An array of tables: each plate written from a scenario holding it alone (its rows read the first).
      for (const Plate& plate : s.surfaces) {
        Scenario one;
        one.surfaces = {plate};
        os << "\n[[" << section.name << "]]\n";
        for (const ScenarioKey& row : scenario_keys())
          if (row.section == section.name)
            if (const std::optional<KeyValue> v = row.get(one)) os << row.key << " = " << text(row, *v) << "\n";
      }
      continue;
    }
    os << (os.tellp() > 0 ? "\n" : "") << "[" << section.name << "]\n";
    std::string sub_table;  // a key written as a table ([control.params]) comes after the others
    for (const ScenarioKey& row : scenario_keys()) {
      if (row.section != section.name) continue;
      const std::optional<KeyValue> v = row.get(s);
      if (!v) continue;
      if (row.type != KeyType::table) {
        os << row.key << " = " << text(row, *v) << "\n";
        continue;
      }
      // Flat params as params_text made them (file order, typed digits); with sub-tables the
      // TOML library's text under [control.params].
      const toml::table params = toml::parse(v->text);
      bool flat = true;
      for (auto&& [k, e] : params) flat = flat && !e.is_table() && !e.is_array_of_tables();
      const std::string name(section.name);
      sub_table += flat ? "\n[" + row.path() + "]\n" + v->text
                        : "\n" + toml_text(toml::table{{name, toml::table{{std::string(row.key), params}}}}) + "\n";
    }
    os << sub_table;
  }
  return os.str() + requirements_to_toml(s.requirements);
}

}  // namespace marsadcs
