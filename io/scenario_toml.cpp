#include "scenario_toml.hpp"

#include "scenario_table.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <toml++/toml.h>
#include <vector>

#include "io/files.hpp"
#include "io/sha256.hpp"
#include "io/ccsds.hpp"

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

// Allowed keys per table, in file order, for "unknown key" messages and suggestions.
const std::map<std::string, std::vector<std::string>> kKeys = {
    {"mars", {"mu", "radius"}},
    {"lmo", {"radius", "altitude", "inclination", "raan", "theta0"}},
    {"gmo", {"radius", "altitude", "inclination", "raan", "theta0"}},
    {"spacecraft", {"inertia", "sigma0", "omega0"}},
    {"control", {"decay_time", "damping", "K", "P", "plugin", "plugin_sha256", "params", "step_timeout"}},
    {"modes", {"comm_angle", "gmo_secondary_axis"}},
    {"simulation", {"dt", "mission_duration", "mode_duration", "epoch"}},
    {"actuators", {"max_torque"}},
    {"environment", {"gravity_gradient", "torque"}},
    {"wheels", {"axes", "inertia", "max_torque", "max_speed", "speed0", "coulomb_friction", "viscous_friction"}},
    {"momentum", {"start", "stop", "thruster_torque", "arm", "isp"}},
    {"sensors", {"seed", "run", "gyro", "star_tracker"}},
    {"sensors.gyro", {"rate", "arw", "rrw", "bias0"}},
    {"sensors.star_tracker", {"rate", "noise", "boresight", "sun_exclusion", "mars_exclusion"}},
    {"estimation", {"filter", "sigma0_deg", "bias_sigma0"}},
};

// Sections that sit inside another ([sensors.gyro] in [sensors]): read by read_sensors.
bool is_sub_section(const std::string& section) { return section.find('.') != std::string::npos; }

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

// [wheels] and [momentum] into the scenario: every count against the axes' at the key's line,
// each non-zero axis normalised, rpm converted to rad/s (here only, and back in the writer).
void read_wheels(const toml::table& root, const Reader& rd, Scenario& s) {
  if (const toml::node* m = root.get("momentum"); m && m->is_table()) {
    const toml::table& t = *m->as_table();
    for (const char* key : {"thruster_torque", "arm", "isp"})
      if (!t.contains(key))
        rd.fail(t.source(), std::string("momentum: missing key '") + key +
                                "' (give start, stop, thruster_torque [N m], arm [m] and isp [s])");
    MomentumUnloading u;
    auto get = [&](const char* key, double& out) {
      if (const toml::node* n = t.get(key)) out = rd.number(*n, std::string("momentum.") + key);
    };
    get("start", u.start);
    get("stop", u.stop);
    get("thruster_torque", u.thruster_torque);
    get("arm", u.arm);
    get("isp", u.isp);
    s.momentum = u;
  }
  const toml::node* node = root.get("wheels");
  if (!node || !node->is_table()) return;
  const toml::table& t = *node->as_table();
  for (const char* key : {"axes", "inertia", "max_torque", "max_speed"})
    if (!t.contains(key))
      rd.fail(t.source(), std::string("wheels: missing key '") + key +
                              "' (give axes, inertia [kg m^2], max_torque [N m] and max_speed [rpm])");
  Wheels w;
  const toml::node& axes = *t.get("axes");
  const toml::array* rows = axes.as_array();
  if (!rows || rows->empty() || !rows->get(0)->is_array())
    rd.fail(axes.source(), "wheels.axes: must be an array of spin axes, one [x, y, z] row a wheel, got " +
                               rd.type_name(axes));
  if (rows->size() < 3 || rows->size() > size_t(kMaxWheels))
    rd.fail(axes.source(), "wheels.axes: give 3 to " + std::to_string(kMaxWheels) + " wheels (one row a wheel), got " +
                               std::to_string(rows->size()));
  const int n = int(rows->size());
  w.G_s.resize(3, n);
  for (int i = 0; i < n; ++i) {
    const std::string key = "wheels.axes[" + std::to_string(i) + "]";
    const toml::node& row = *rows->get(size_t(i));
    const Vec3 g = rd.vec3(row, key);
    const double len = g.stableNorm();
    if (!(len > 1e-9))
      rd.fail(row.source(), key + ": the spin axis of wheel " + std::to_string(i + 1) + " has zero length; give its direction in B");
    w.G_s.col(i) = g / len;
  }
  auto per_wheel = [&](const char* key, WheelVec& out, double scale, double fill) {
    const std::string full = std::string("wheels.") + key;
    const toml::node* v = t.get(key);
    out.setConstant(n, fill);
    if (!v) return;
    const std::vector<double> values = rd.numbers(*v, full);
    if (values.size() != 1 && int(values.size()) != n)
      rd.fail(v->source(), full + ": gives " + std::to_string(values.size()) + " values for " + std::to_string(n) +
                               " wheels (wheels.axes has " + std::to_string(n) + " rows); give one value or " +
                               std::to_string(n));
    for (int i = 0; i < n; ++i) out[i] = values[values.size() == 1 ? 0 : size_t(i)] * scale;
  };
  per_wheel("inertia", w.J_s, 1.0, 0.0);
  per_wheel("speed0", w.speed0, kRadPerSecPerRpm, 0.0);
  auto get = [&](const char* key, double& out, double scale) {
    if (const toml::node* v = t.get(key)) out = rd.number(*v, std::string("wheels.") + key) * scale;
  };
  get("max_torque", w.max_torque, 1.0);
  get("max_speed", w.max_speed, kRadPerSecPerRpm);
  get("coulomb_friction", w.coulomb_friction, 1.0);
  get("viscous_friction", w.viscous_friction, 1.0);
  s.wheels = w;
}

// [sensors] with its sub-tables [sensors.gyro] and [sensors.star_tracker], and [estimation]: the
// files' units (deg/h, arcsec, deg) converted to the engine's here only (and back in the writer).
void read_sensors(const toml::table& root, const Reader& rd, Scenario& s) {
  // Every key of a table known, with its line.
  auto known_keys = [&](const toml::table& t, const std::string& section) {
    const std::vector<std::string>& allowed = kKeys.at(section);
    for (auto&& [k, node] : t) {
      const std::string key(k.str());
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        rd.fail(node.source(), "unknown key '" + key + "' in [" + section + "]" + suggestion(key, allowed) +
                                   "; allowed: " + join(allowed));
    }
  };
  auto table = [&](const toml::table& parent, const char* key, const std::string& section) -> const toml::table* {
    const toml::node* n = parent.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) rd.fail(n->source(), section + ": must be a table written [" + section + "], got " + rd.type_name(*n));
    known_keys(*n->as_table(), section);
    return n->as_table();
  };
  auto number = [&](const toml::table& t, const std::string& section, const char* key, double& out, double unit) {
    if (const toml::node* n = t.get(key)) out = rd.number(*n, section + "." + key) * unit;
  };
  auto vector = [&](const toml::table& t, const std::string& section, const char* key, Vec3& out, double unit) {
    if (const toml::node* n = t.get(key)) out = rd.vec3(*n, section + "." + key) * unit;
  };
  const toml::table* sensors = table(root, "sensors", "sensors");
  const toml::table* estimation = table(root, "estimation", "estimation");
  if (estimation) {
    if (const toml::node* f = estimation->get("filter")) {
      const std::string name = rd.string(*f, "estimation.filter");
      if (name == "mekf") s.estimation.filter = Estimation::Filter::mekf;
      else if (name == "truth") s.estimation.filter = Estimation::Filter::truth;
      else rd.fail(f->source(), "estimation.filter: unknown filter '" + excerpt(name.substr(0, 40)) + "' (allowed: \"mekf\", \"truth\")");
    }
    number(*estimation, "estimation", "sigma0_deg", s.estimation.sigma0, kDeg);
    number(*estimation, "estimation", "bias_sigma0", s.estimation.bias_sigma0, kRadPerSecPerDegPerHour);
    if (!sensors && s.estimation.filter == Estimation::Filter::mekf)
      rd.fail(estimation->source(), "estimation: the \"mekf\" filter needs [sensors] (a gyro and a star tracker); "
                                    "give [sensors], or filter = \"truth\"");
  }
  if (!sensors) return;
  Sensors x;
  for (auto [key, out] : {std::pair<const char*, std::uint64_t*>{"seed", &x.seed}, {"run", &x.run}})
    if (const toml::node* n = sensors->get(key)) {
      const double v = rd.number(*n, std::string("sensors.") + key);
      if (!n->is_integer() || v < 0 || v > 9007199254740992.0)
        rd.fail(n->source(), std::string("sensors.") + key + ": must be a whole number in [0, 2^53]");
      *out = std::uint64_t(v);
    }
  const toml::table* gyro = table(*sensors, "gyro", "sensors.gyro");
  const toml::table* tracker = table(*sensors, "star_tracker", "sensors.star_tracker");
  if (!gyro || !tracker)
    rd.fail(sensors->source(), std::string("sensors: missing table [sensors.") + (gyro ? "star_tracker" : "gyro") +
                                   "] (the estimator needs a gyro and a star tracker)");
  number(*gyro, "sensors.gyro", "rate", x.gyro.rate, 1.0);
  number(*gyro, "sensors.gyro", "arw", x.gyro.arw, kArwUnit);
  number(*gyro, "sensors.gyro", "rrw", x.gyro.rrw, kRrwUnit);
  vector(*gyro, "sensors.gyro", "bias0", x.gyro.bias0, kRadPerSecPerDegPerHour);
  StarTrackerModel& st = x.star_tracker;
  number(*tracker, "sensors.star_tracker", "rate", st.rate, 1.0);
  vector(*tracker, "sensors.star_tracker", "noise", st.noise, kRadPerArcsec);
  vector(*tracker, "sensors.star_tracker", "boresight", st.boresight_B, 1.0);
  number(*tracker, "sensors.star_tracker", "sun_exclusion", st.sun_exclusion, kDeg);
  number(*tracker, "sensors.star_tracker", "mars_exclusion", st.mars_exclusion, kDeg);
  s.sensors = x;
}

// recorded: a finished folder's scenario.toml, read by report/compare: the plug-in is taken as
// written (its path and plugin_sha256, as text) and never read, loaded or run.
Scenario parse(const toml::table& root, const std::string& source, bool require_keys,
               const ControlPlugin* checked_plugin = nullptr, bool recorded = false) {
  Reader rd(source);
  Scenario s = paper_scenario();
  std::string plugin_sha256;  // [control] plugin_sha256, when given
  double lmo_altitude = 0.0, gmo_altitude = 0.0;
  bool lmo_alt = false, gmo_alt = false;

  // A file without a single key is almost surely the wrong file, not "use every default".
  if (require_keys && root.empty())
    throw InputError(source + ": scenario file has no keys; give at least one [section] with a "
                              "key (see assets/scenarios/paper.toml)");
  std::vector<std::string> section_names;
  for (auto& kv : kKeys)
    if (!is_sub_section(kv.first)) section_names.push_back(kv.first);

  for (auto&& [section_key, section_node] : root) {
    const std::string section(section_key.str());
    if (is_campaign_section(section)) continue;  // read by `marsadcs mc` (io/scenario_table.hpp)
    auto it = kKeys.find(section);
    const toml::table* tbl = section_node.as_table();
    // A bare key above every [section] header.
    if (it == kKeys.end() && !tbl && !section_node.is_array_of_tables()) {
      std::string home;
      for (auto& kv : kKeys)
        if (std::find(kv.second.begin(), kv.second.end(), section) != kv.second.end())
          home += (home.empty() ? "" : " or ") + ("[" + kv.first + "]");
      rd.fail(section_node.source(),
              section + ": keys must sit inside a section" +
                  (home.empty() ? "; allowed sections: " + join(section_names)
                                : " (put it under " + home + ")"));
    }
    if (it == kKeys.end())
      rd.fail(section_node.source(), "unknown section [" + section + "]" +
                                         suggestion(section, section_names) +
                                         "; allowed: " + join(section_names));
    if (!tbl)
      rd.fail(section_node.source(),
              section + ": must be a table written [" + section + "], got " + rd.type_name(section_node));
    for (auto&& [k, node] : *tbl) {
      const std::string key(k.str());
      const std::string full = section + "." + key;
      const auto& allowed = it->second;
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        rd.fail(node.source(), "unknown key '" + key + "' in [" + section + "]" +
                                   suggestion(key, allowed) + "; allowed: " + join(allowed));
      const toml::node& value = node;  // clang < 16 cannot capture a structured binding
      auto deg = [&](double& out) { out = rd.number(value, full) * kDeg; };
      if (section == "mars") {
        (key == "mu" ? s.mu : s.mars_radius) = rd.number(node, full);
      } else if (section == "lmo" || section == "gmo") {
        const bool is_lmo = section == "lmo";
        CircularOrbit& o = is_lmo ? s.lmo : s.gmo;
        if (key == "radius") {
          o.radius = rd.number(node, full);
        } else if (key == "altitude") {
          (is_lmo ? lmo_altitude : gmo_altitude) = rd.number(node, full);
          (is_lmo ? lmo_alt : gmo_alt) = true;
        } else if (key == "inclination") deg(o.inclination);
        else if (key == "raan") deg(o.raan);
        else deg(o.theta0);
        if (tbl->contains("radius") && tbl->contains("altitude"))
          rd.fail(node.source(), full + ": give either radius or altitude in [" + section +
                                     "], not both");
      } else if (section == "spacecraft") {
        const Vec3 v = rd.vec3(node, full);
        if (key == "inertia") s.inertia = v;
        else if (key == "sigma0") s.sigma0_BN = v;
        else s.omega0_BN_B = v * kDeg;
      } else if (section == "control" && key == "plugin") {
        // Relative to the scenario file's folder, stored resolved.
        const std::string given = rd.string(node, full);
        if (given.empty()) rd.fail(node.source(), full + ": must name a shared library, got \"\"");
        s.plugin.path = fs::absolute(fs::path(source).parent_path() / given).lexically_normal().string();
      } else if (section == "control" && key == "plugin_sha256") {
        plugin_sha256 = rd.string(node, full);
        // Hex digits in either case name the same digest.
        std::transform(plugin_sha256.begin(), plugin_sha256.end(), plugin_sha256.begin(),
                       [](unsigned char c) { return char(std::tolower(c)); });
      } else if (section == "control" && key == "params") {
        const toml::table* params = node.as_table();
        if (!params)
          rd.fail(node.source(), full + ": must be a table written [control.params], got " + rd.type_name(node));
        s.plugin.params = params_text(*params);
      } else if (section == "control") {
        const double v = rd.number(node, full);
        if (key == "decay_time") s.control.decay_time = v;
        else if (key == "damping") s.control.damping = v;
        else if (key == "K") s.control.K = v;
        else if (key == "step_timeout") s.plugin.step_timeout = v;
        else s.control.P = v;
      } else if (section == "modes") {
        if (key == "comm_angle") deg(s.modes.comm_angle);
        else {
          const std::string a = rd.string(node, full);
          if (a == "n2") s.modes.gmo_secondary_axis = SecondaryAxis::n2;
          else if (a == "n3") s.modes.gmo_secondary_axis = SecondaryAxis::n3;
          else rd.fail(node.source(), full + ": unknown axis '" + a + "' (allowed: \"n2\", \"n3\")");
        }
      } else if (key == "epoch") {
        s.epoch = rd.string(node, full);
        try {
          parse_ccsds_time(*s.epoch);
        } catch (const InputError& e) {
          rd.fail(node.source(), full + ": " + e.what());
        }
      } else if (section == "actuators") {
        s.max_torque = rd.vec3(node, full);
      } else if (section == "environment") {
        if (key == "gravity_gradient") s.gravity_gradient = rd.boolean(node, full);
        else s.disturbance_torque = rd.vec3(node, full);
      } else if (section == "wheels" || section == "momentum" || section == "sensors" || section == "estimation") {
        // Read as a whole below (counts are checked across keys; sub-tables of [sensors]).
      } else {
        const double v = rd.number(node, full);
        if (key == "dt") s.dt = v;
        else if (key == "mission_duration") s.mission_duration = v;
        else s.mode_duration = v;
      }
    }
  }
  read_wheels(root, rd, s);
  read_sensors(root, rd, s);
  // Altitudes are above [mars].radius, whichever order the keys came in.
  if (lmo_alt) s.lmo.radius = s.mars_radius + lmo_altitude;
  if (gmo_alt) s.gmo.radius = s.mars_radius + gmo_altitude;
  // The caller's checked plug-in stands for this one only when it is the same file and params.
  const bool plugin_checked =
      checked_plugin && s.plugin.path == checked_plugin->path && s.plugin.params == checked_plugin->params;
  if (recorded) {
    s.plugin.sha256 = plugin_sha256;
  } else if (plugin_checked) {
    s.plugin.sha256 = checked_plugin->sha256;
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
    if (!plugin_sha256.empty() && plugin_sha256 != s.plugin.sha256)
      rd.fail(root.at_path("control.plugin_sha256").node()->source(),
              "control.plugin_sha256: " + path + " has SHA-256 " + s.plugin.sha256 + ", not " + plugin_sha256 +
                  " (the plug-in changed; rebuild the old one or remove plugin_sha256)");
  } else if (!plugin_sha256.empty()) {
    rd.fail(root.at_path("control.plugin_sha256").node()->source(),
            "control.plugin_sha256: pins the file of control.plugin; give control.plugin too");
  }

  // Physical checks, reported at the line of the offending key when it is in the file.
  try {
    plugin_checked || recorded ? validate_values(s) : validate(s);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    const std::string key = msg.substr(0, msg.find(':'));
    const size_t dot = key.find('.');
    // The first of these paths present in the file locates the message.
    std::vector<std::string> paths = {key};
    if (key == "lmo.radius" || key == "gmo.radius")
      paths = {key, key.substr(0, 4) + "altitude", "mars.radius"};
    else if (key == "gmo")
      paths = {"gmo", "lmo"};
    else if (key == "control")
      paths = {"control.decay_time", "control.damping", "control.K", "control.P",
               "spacecraft.inertia", "control"};
    else if (key == "simulation.dt")
      paths = {key, "simulation.mission_duration", "simulation.mode_duration"};
    else if (key == "wheels.inertia")
      paths = {key, "spacecraft.inertia"};
    if (dot != std::string::npos) paths.push_back(key.substr(0, dot));
    toml::source_region where{};
    for (const auto& p : paths)
      if (auto* node = root.at_path(p).node(); node && node->source().begin.line > 0) {
        where = node->source();
        break;
      }
    rd.fail(where, msg);
  }
  return s;
}

}  // namespace

toml::table parse_scenario_toml(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ":" << e.source().begin.line << ": TOML syntax error: " << e.description();
    throw InputError(os.str());
  }
}

std::string did_you_mean(const std::string& key, const std::vector<std::string>& allowed) {
  return suggestion(key, allowed);
}

std::vector<std::string> scenario_key_paths() {
  std::vector<std::string> paths;
  for (const auto& [section, keys] : kKeys)
    for (const auto& k : keys)
      if (!kKeys.count(section + "." + k)) paths.push_back(section + "." + k);  // not a sub-table's name
  return paths;
}

Scenario scenario_from_table(const toml::table& root, const std::string& source, const ControlPlugin* checked_plugin) {
  return parse(root, source, false, checked_plugin);
}

bool is_campaign_section(const std::string& section) {
  return section == "dispersions" || section == "requirements";
}

bool is_scenario_key(const std::string& section, const std::string& key) {
  const auto it = kKeys.find(section);
  return it != kKeys.end() && std::find(it->second.begin(), it->second.end(), key) != it->second.end() &&
         !kKeys.count(section + "." + key);
}

bool is_scenario_section(const std::string& section) { return kKeys.count(section) > 0; }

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
  auto degrees = [&](double rad) { return in_unit(rad, kDeg); };
  auto rpm = [&](double rad_s) { return in_unit(rad_s, kRadPerSecPerRpm); };
  std::ostringstream os;
  auto v3 = [&](const Vec3& v, auto&& text) {
    os << "[" << text(v[0]) << ", " << text(v[1]) << ", " << text(v[2]) << "]";
  };
  auto orbit = [&](const char* name, const CircularOrbit& o) {
    os << "\n[" << name << "]\nradius = " << zero_sign(o.radius) << "\ninclination = " << degrees(o.inclination)
       << "\nraan = " << degrees(o.raan) << "\ntheta0 = " << degrees(o.theta0) << "\n";
  };
  os << "[mars]\nmu = " << zero_sign(s.mu) << "\nradius = " << zero_sign(s.mars_radius) << "\n";
  orbit("lmo", s.lmo);
  orbit("gmo", s.gmo);
  os << "\n[spacecraft]\ninertia = ";
  v3(s.inertia, zero_sign);
  os << "\nsigma0 = ";
  v3(s.sigma0_BN, zero_sign);
  os << "\nomega0 = ";
  v3(s.omega0_BN_B, degrees);
  os << "\n\n[control]\ndecay_time = " << zero_sign(s.control.decay_time) << "\ndamping = " << zero_sign(s.control.damping)
     << "\n";
  if (s.control.K) os << "K = " << zero_sign(*s.control.K) << "\n";
  if (s.control.P) os << "P = " << zero_sign(*s.control.P) << "\n";
  if (!s.plugin.path.empty()) {
    os << "plugin = " << toml::value<std::string>(s.plugin.path) << "\n";
    if (!s.plugin.sha256.empty()) os << "plugin_sha256 = \"" << s.plugin.sha256 << "\"\n";
    if (s.plugin.step_timeout > 0.0) os << "step_timeout = " << zero_sign(s.plugin.step_timeout) << "\n";
  }
  if (!s.plugin.params.empty()) {
    // Flat params as params_text made them (file order, typed digits); with sub-tables the TOML
    // library's text under [control.params].
    const toml::table params = toml::parse(s.plugin.params);
    bool flat = true;
    for (auto&& [k, v] : params) flat = flat && !v.is_table() && !v.is_array_of_tables();
    if (flat) {
      os << "\n[control.params]\n" << s.plugin.params;
    } else {
      toml::table wrapped{{"control", toml::table{{"params", params}}}};
      os << "\n" << toml_text(wrapped) << "\n";
    }
  }
  os << "\n[modes]\ncomm_angle = " << degrees(s.modes.comm_angle) << "\ngmo_secondary_axis = \""
     << axis_name(s.modes.gmo_secondary_axis) << "\"\n";
  os << "\n[simulation]\ndt = " << zero_sign(s.dt) << "\nmission_duration = " << zero_sign(s.mission_duration)
     << "\nmode_duration = " << zero_sign(s.mode_duration) << "\n";
  if (s.epoch) os << "epoch = \"" << *s.epoch << "\"\n";
  // Beyond the paper: written only when set, so the paper's scenario.toml stays as it was.
  if (s.max_torque) {
    os << "\n[actuators]\nmax_torque = ";
    v3(*s.max_torque, zero_sign);
    os << "\n";
  }
  if (s.has_environment()) os << "\n[environment]\n";
  if (s.gravity_gradient) os << "gravity_gradient = true\n";
  if (s.disturbance_torque) {
    os << "torque = ";
    v3(*s.disturbance_torque, zero_sign);
    os << "\n";
  }
  if (s.wheels) {
    const Wheels& w = *s.wheels;
    // One number when every wheel has the same value (so that `mc` can disperse it).
    auto list = [&](const WheelVec& v, auto&& text) {
      if ((v.array() == v[0]).all()) {
        os << text(v[0]);
        return;
      }
      os << "[";
      for (int i = 0; i < v.size(); ++i) os << (i ? ", " : "") << text(v[i]);
      os << "]";
    };
    os << "\n[wheels]\naxes = [";
    for (int i = 0; i < w.count(); ++i) {
      os << (i ? ", " : "");
      v3(w.G_s.col(i), zero_sign);
    }
    os << "]\ninertia = ";
    list(w.J_s, zero_sign);
    os << "\nmax_torque = " << zero_sign(w.max_torque) << "\nmax_speed = " << rpm(w.max_speed) << "\nspeed0 = ";
    list(w.speed0, rpm);
    os << "\ncoulomb_friction = " << zero_sign(w.coulomb_friction)
       << "\nviscous_friction = " << zero_sign(w.viscous_friction) << "\n";
  }
  if (s.momentum) {
    const MomentumUnloading& m = *s.momentum;
    os << "\n[momentum]\nstart = " << zero_sign(m.start) << "\nstop = " << zero_sign(m.stop)
       << "\nthruster_torque = " << zero_sign(m.thruster_torque) << "\narm = " << zero_sign(m.arm)
       << "\nisp = " << zero_sign(m.isp) << "\n";
  }
  if (s.sensors) {
    const Sensors& x = *s.sensors;
    auto unit = [&](double u) { return [&, u](double v) { return in_unit(v, u); }; };
    os << "\n[sensors]\nseed = " << x.seed << "\n";
    if (x.run) os << "run = " << x.run << "\n";
    os << "\n[sensors.gyro]\nrate = " << zero_sign(x.gyro.rate)
       << "\narw = " << in_unit(x.gyro.arw, kArwUnit) << "\nrrw = " << in_unit(x.gyro.rrw, kRrwUnit) << "\nbias0 = ";
    v3(x.gyro.bias0, unit(kRadPerSecPerDegPerHour));
    const StarTrackerModel& st = x.star_tracker;
    os << "\n\n[sensors.star_tracker]\nrate = " << zero_sign(st.rate) << "\nnoise = ";
    v3(st.noise, unit(kRadPerArcsec));
    os << "\nboresight = ";
    v3(st.boresight_B, zero_sign);
    os << "\nsun_exclusion = " << degrees(st.sun_exclusion) << "\nmars_exclusion = " << degrees(st.mars_exclusion)
       << "\n\n[estimation]\nfilter = \"" << (s.estimation.filter == Estimation::Filter::mekf ? "mekf" : "truth")
       << "\"\nsigma0_deg = " << degrees(s.estimation.sigma0)
       << "\nbias_sigma0 = " << in_unit(s.estimation.bias_sigma0, kRadPerSecPerDegPerHour) << "\n";
  }
  return os.str();
}

}  // namespace marsadcs
