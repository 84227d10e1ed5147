#include "io/scenario_keys.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <toml++/toml.h>

#include "engine/actuators/wheels.hpp"
#include "engine/estimation/mekf.hpp"
#include "engine/modes.hpp"
#include "engine/reference.hpp"
#include "engine/sensors/sensors.hpp"
#include "engine/step/torques.hpp"
#include "io/ccsds.hpp"
#include "process/files.hpp"

namespace marsadcs {

void KeyContext::fail(const std::string& msg, int row) const {
  const int at = row >= 0 && size_t(row) < lines.size() ? lines[size_t(row)] : line;
  throw InputError(source + (at > 0 ? ":" + std::to_string(at) : "") + ": " + msg);
}

std::string ScenarioKey::path() const { return std::string(section) + "." + std::string(key); }

namespace {

// A member chain from the Scenario to a leaf; a std::optional on the way is looked through
// (reading: absent gives nullptr; writing: made when absent).
template <class T> const T* look(const T& v) { return &v; }
template <class T> const T* look(const std::optional<T>& v) { return v ? &*v : nullptr; }
template <class T> T& make(T& v) { return v; }
template <class T> T& make(std::optional<T>& v) {
  if (!v) v.emplace();
  return *v;
}
template <auto M, auto... Rest, class C>
auto leaf(const C* c) {
  const auto p = c ? look(c->*M) : nullptr;
  if constexpr (sizeof...(Rest) == 0) return p;
  else return leaf<Rest...>(p);
}
template <auto M, auto... Rest, class C>
auto& leaf_mut(C& c) {
  auto& r = make(c.*M);
  if constexpr (sizeof...(Rest) == 0) return r;
  else return leaf_mut<Rest...>(r);
}

KeyValue value_of(double v) { return {{v}, {}, false}; }
KeyValue value_of(const Vec3& v) { return {{v[0], v[1], v[2]}, {}, false}; }
KeyValue value_of(const WheelVec& v) { return {std::vector<double>(v.data(), v.data() + v.size()), {}, false}; }
void assign(double& out, const KeyValue& v) { out = v.numbers[0]; }
void assign(Vec3& out, const KeyValue& v) { out = Vec3(v.numbers[0], v.numbers[1], v.numbers[2]); }

// A number or [x, y, z] at the end of a member chain, written whenever it is set.
template <auto... M>
std::optional<KeyValue> get_leaf(const Scenario& s) {
  if (const auto* p = leaf<M...>(&s)) return value_of(*p);
  return std::nullopt;
}
template <auto... M>
void set_leaf(ScenarioDraft& d, const KeyValue& v, const KeyContext&) {
  assign(leaf_mut<M...>(d.s), v);
}

template <auto... M>
ScenarioKey row(std::string_view section, std::string_view key, KeyType type, double scale, std::string_view unit,
                std::string_view default_text, std::string_view allowed) {
  return {section, key, type, scale, unit, default_text, allowed, get_leaf<M...>, set_leaf<M...>};
}

// A per-wheel list: one number for every wheel, or one per wheel (wheels.axes gives the count).
template <WheelVec Wheels::*F>
void set_per_wheel(ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
  Wheels& w = make(d.s.wheels);
  const int n = w.count();
  if ((w.*F).size() != n) (w.*F).setZero(n);  // a list set_axes does not size (null_target)
  if (v.numbers.size() != 1 && int(v.numbers.size()) != n)
    ctx.fail(ctx.key + ": gives " + std::to_string(v.numbers.size()) + " values for " + std::to_string(n) +
             " wheels (wheels.axes has " + std::to_string(n) + " rows); give one value or " + std::to_string(n));
  for (int i = 0; i < n; ++i) (w.*F)[i] = v.numbers[v.numbers.size() == 1 ? 0 : size_t(i)];
}

// Each spin axis normalised; the per-wheel lists sized to the count when it changes.
void set_axes(ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
  Wheels& w = make(d.s.wheels);
  const int n = int(v.numbers.size() / 3);
  w.G_s.resize(3, n);
  for (int i = 0; i < n; ++i) {
    const Vec3 g(v.numbers[size_t(3 * i)], v.numbers[size_t(3 * i + 1)], v.numbers[size_t(3 * i + 2)]);
    const double len = g.stableNorm();
    if (!(len > 1e-9))
      ctx.fail(ctx.key + "[" + std::to_string(i) + "]: the spin axis of wheel " + std::to_string(i + 1) +
                   " has zero length; give its direction in B",
               i);
    w.G_s.col(i) = g / len;
  }
  if (w.J_s.size() != n) w.J_s.setConstant(n, 0.0);
  if (w.speed0.size() != n) w.speed0.setConstant(n, 0.0);
}

KeyValue text_value(std::string t) { return {{}, std::move(t), false}; }

// [lmo] or [gmo]: radius or altitude (held until [mars] radius is known), and three angles.
template <CircularOrbit Scenario::*O, std::optional<double> ScenarioDraft::*A>
std::vector<ScenarioKey> orbit_rows(std::string_view sec, const std::array<std::string_view, 5>& defaults) {
  using C = CircularOrbit;
  constexpr KeyType num = KeyType::number;
  ScenarioKey radius = row<O, &C::radius>(sec, "radius", num, 1.0, "km", defaults[0], "> Mars radius; give radius or altitude, not both");
  radius.located_by = {sec == "lmo" ? "lmo.altitude" : "gmo.altitude", "mars.radius"};
  return {radius,
          {sec, "altitude", num, 1.0, "km", defaults[1], "radius = Mars radius + altitude",
           [](const Scenario&) -> std::optional<KeyValue> { return std::nullopt; },  // the radius is written
           [](ScenarioDraft& d, const KeyValue& v, const KeyContext&) { d.*A = v.numbers[0]; }},
          row<O, &C::inclination>(sec, "inclination", num, kDeg, "deg", defaults[2], "0..180"),
          row<O, &C::raan>(sec, "raan", num, kDeg, "deg", defaults[3], "-360..360"),
          row<O, &C::theta0>(sec, "theta0", num, kDeg, "deg", defaults[4], "-360..360")};
}

// A true/false of [environment], written only when true.
template <bool Environment::*F>
ScenarioKey environment_flag(std::string_view key, std::string_view allowed) {
  return {"environment", key, KeyType::boolean, 1.0, "-", "false", allowed,
          [](const Scenario& s) -> std::optional<KeyValue> {
            if (!(s.environment.*F)) return std::nullopt;
            return KeyValue{{}, {}, true};
          },
          [](ScenarioDraft& d, const KeyValue& v, const KeyContext&) { d.s.environment.*F = v.flag; }};
}

// A named choice (an enum spelt by Name), written only when not Default; Ref finds it in the scenario.
template <class E, E& (*Ref)(Scenario&), const char* (*Name)(E), E Default, E... Values>
std::optional<KeyValue> get_choice(const Scenario& s) {
  const E e = Ref(const_cast<Scenario&>(s));
  if (e == Default) return std::nullopt;
  return text_value(Name(e));
}
template <class E, E& (*Ref)(Scenario&), const char* (*Name)(E), E Default, E... Values>
void set_choice(ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
  std::string allowed;
  for (E e : {Values...}) {
    if (v.text == Name(e)) {
      Ref(d.s) = e;
      return;
    }
    allowed += std::string(allowed.empty() ? "" : ", ") + "\"" + Name(e) + "\"";
  }
  ctx.fail(ctx.key + ": unknown value '" + excerpt(v.text.substr(0, 40)) + "' (allowed: " + allowed + ")");
}
ShadowModel& shadow_of(Scenario& s) { return s.environment.shadow; }
SunModel& sun_of(Scenario& s) { return s.environment.sun; }
SunRule& sun_rule_of(Scenario& s) { return s.modes.sun_rule; }
SlewGuidance::Slew& slew_of(Scenario& s) { return s.guidance.slew; }

// A key of one [[spacecraft.surface]] table. The reader makes the plate before it reads the
// table's keys (the last plate is the one being read); the writer writes each plate from a
// scenario holding that plate alone (the first). A plate key alone (a campaign's draw) has no plate.
Plate& plate_being_read(ScenarioDraft& d, const KeyContext& ctx) {
  if (d.s.surfaces.empty() || ctx.line == 0)
    ctx.fail(ctx.key + ": is a key of one [[spacecraft.surface]] table (one a plate); it cannot be set on its own "
                       "(e.g. dispersed): give it in the plate's table");
  return d.s.surfaces.back();
}
template <auto F>
std::optional<KeyValue> get_plate(const Scenario& s) {
  if (s.surfaces.empty()) return std::nullopt;
  return value_of(s.surfaces.front().*F);
}
template <auto F>
void set_plate(ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
  assign(plate_being_read(d, ctx).*F, v);
}
template <auto F>
ScenarioKey plate_row(std::string_view key, KeyType type, std::string_view unit, std::string_view default_text,
                      std::string_view allowed) {
  return {"spacecraft.surface", key, type, 1.0, unit, default_text, allowed, get_plate<F>, set_plate<F>};
}
// The outward normal, normalised on reading.
void set_plate_normal(ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
  Plate& p = plate_being_read(d, ctx);
  const Vec3 n(v.numbers[0], v.numbers[1], v.numbers[2]);
  const double len = n.stableNorm();
  if (!(len > 1e-9)) ctx.fail(ctx.key + ": the plate's outward normal has zero length; give its direction in B");
  p.normal_B = n / len;
}

// A direction in B at the end of a member chain, normalised on reading ([power] array_normal,
// [link] antenna, [science] sensor).
template <auto... M>
void set_direction(ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
  const Vec3 n(v.numbers[0], v.numbers[1], v.numbers[2]);
  const double len = n.stableNorm();
  if (!(len > 1e-9)) ctx.fail(ctx.key + ": has zero length; give its direction in B");
  leaf_mut<M...>(d.s) = n / len;
}
template <auto... M>
ScenarioKey direction_row(std::string_view section, std::string_view key, std::string_view default_text,
                          std::string_view allowed) {
  return {section, key, KeyType::vec3, 1.0, "-", default_text, allowed, get_leaf<M...>, set_direction<M...>};
}

// [power] load: a table of the mode table's names, each a load [W] (every mode given).
std::optional<KeyValue> get_load(const Scenario& s) {
  if (!s.power) return std::nullopt;
  std::ostringstream os;
  for (const ModeInfo& m : mode_table()) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, s.power->load[std::size_t(m.mode)]);  // shortest round trip
    std::string t(buf, r.ptr);
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    os << m.name << " = " << t << "\n";
  }
  return text_value(os.str());
}
void set_load(ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
  Power& p = make(d.s.power);
  toml::table t;
  try {
    t = toml::parse(v.text);
  } catch (const toml::parse_error&) {
    ctx.fail(ctx.key + ": must be a table of loads per mode, e.g. { none = 6, sun = 8 }");
  }
  std::string names;
  for (const ModeInfo& m : mode_table()) names += std::string(names.empty() ? "" : ", ") + m.name;
  for (auto&& [k, node] : t) {
    const std::string key(k.str());
    const ModeInfo* row = nullptr;
    for (const ModeInfo& m : mode_table())
      if (key == m.name) row = &m;
    if (!row) ctx.fail(ctx.key + ": unknown mode '" + excerpt(key.substr(0, 40)) + "' (the modes: " + names + ")");
    const std::optional<double> w = node.value<double>();
    if (!w || !std::isfinite(*w) || *w < 0.0)
      ctx.fail(ctx.key + "." + key + ": must be a finite number >= 0 W");
    p.load[std::size_t(row->mode)] = *w;
  }
  for (const ModeInfo& m : mode_table())
    if (!t.contains(m.name))
      ctx.fail(ctx.key + ": gives no load for mode '" + m.name + "'; give one for every mode (" + names + ")");
}

std::vector<ScenarioKey> make_keys() {
  using S = Scenario;
  constexpr KeyType num = KeyType::number, v3 = KeyType::vec3;
  const double deg = kDeg, rpm = kRadPerSecPerRpm, deg_h = kRadPerSecPerDegPerHour;
  std::vector<ScenarioKey> k = {
      row<&S::mu>("mars", "mu", num, 1.0, "km^3/s^2", "42828.3", "> 0"),
      row<&S::mars_radius>("mars", "radius", num, 1.0, "km", "3396.19", "> 0"),
  };
  for (auto&& r : orbit_rows<&S::lmo, &ScenarioDraft::lmo_altitude>(
           "lmo", {"3796.19 (altitude 400)", "400", "30", "20", "60 (argument of latitude at t = 0)"}))
    k.push_back(r);
  for (auto&& r : orbit_rows<&S::gmo, &ScenarioDraft::gmo_altitude>(
           "gmo", {"20424.2", "17028.01 (radius 20424.2)", "0", "0", "250"}))
    k.push_back(r);
  const std::vector<ScenarioKey> rest = {
      row<&S::inertia>("spacecraft", "inertia", v3, 1.0, "kg m^2", "[10, 5, 7.5]", "3 numbers > 0 (principal = body axes)"),
      row<&S::sigma0_BN>("spacecraft", "sigma0", v3, 1.0, "-", "[0.3, -0.4, 0.5]", "MRP sigma_B/N at t = 0"),
      row<&S::omega0_BN_B>("spacecraft", "omega0", v3, deg, "deg/s", "[1.00, 1.75, -2.20]", "omega_B/N in B at t = 0"),
      {"spacecraft.surface", "normal", v3, 1.0, "-", "(required)", "in B, any length > 0, normalised on reading: the plate's outward normal",
       get_plate<&Plate::normal_B>, set_plate_normal},
      plate_row<&Plate::area>("area", num, "m^2", "(required)", "> 0"),
      plate_row<&Plate::center_B>("center", v3, "m", "[0, 0, 0]", "3 finite numbers: centre of pressure from the centre of mass, in B"),
      plate_row<&Plate::specular>("specular", num, "-", "0", "[0, 1]: rho_s; specular + diffuse <= 1"),
      plate_row<&Plate::diffuse>("diffuse", num, "-", "0", "[0, 1]: rho_d (absorbed 1 - rho_s - rho_d)"),
      plate_row<&Plate::drag_coefficient>("drag_coefficient", num, "-", "2.2", "> 0: C_D"),
      row<&S::control, &ControlDesign::decay_time>("control", "decay_time", num, 1.0, "s", "120",
                                                   "T_max > 0: P = 2 I_max / T_max"),
      row<&S::control, &ControlDesign::damping>("control", "damping", num, 1.0, "-", "1.0",
                                                "xi_max > 0: K = P^2 / (xi_max^2 I_min)"),
      row<&S::control, &ControlDesign::K>("control", "K", num, 1.0, "N m", "from the rule", "> 0: overrides the rule"),
      row<&S::control, &ControlDesign::P>("control", "P", num, 1.0, "N m s", "from the rule", "> 0: overrides the rule"),
      {"control", "law", KeyType::string, 1.0, "-", "\"pd\"",
       "\"pd\" (the paper's Eq. 29) or \"pd_gyro\" (with the gyroscopic and feed-forward terms: for wheels)",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (s.control.law == ControlDesign::Law::pd) return std::nullopt;  // the paper's scenario.toml as it was
         return text_value("pd_gyro");
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
         if (v.text == "pd") d.s.control.law = ControlDesign::Law::pd;
         else if (v.text == "pd_gyro") d.s.control.law = ControlDesign::Law::pd_gyro;
         else ctx.fail(ctx.key + ": unknown law '" + excerpt(v.text.substr(0, 40)) + "' (allowed: \"pd\", \"pd_gyro\")");
       }},
      {"control", "detumble_rate", num, deg, "deg/s", "none (no detumble phase)",
       "> 0, with [wheels] and [momentum]: the thrusters null the body rate from t = 0 until it is below this, then the law takes over",
       get_leaf<&S::control, &ControlDesign::detumble_rate>, set_leaf<&S::control, &ControlDesign::detumble_rate>},
      {"control", "plugin", KeyType::path, 1.0, "-", "none (the built-in PD)",
       "a control-law shared library, relative to the scenario file ([Your own control law](#your-own-control-law))",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (s.plugin.path.empty()) return std::nullopt;
         return text_value(s.plugin.path);
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
         // Relative to the scenario file's folder, stored resolved.
         if (v.text.empty()) ctx.fail(ctx.key + ": must name a shared library, got \"\"");
         namespace fs = std::filesystem;
         d.s.plugin.path = fs::absolute(fs::path(ctx.source).parent_path() / v.text).lexically_normal().string();
       }},
      {"control", "plugin_sha256", KeyType::string, 1.0, "-", "none", "64 hex digits: the plug-in file must have this SHA-256",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (s.plugin.path.empty() || s.plugin.sha256.empty()) return std::nullopt;
         return text_value(s.plugin.sha256);
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext&) {
         // Hex digits in either case name the same digest.
         d.plugin_sha256 = v.text;
         std::transform(d.plugin_sha256.begin(), d.plugin_sha256.end(), d.plugin_sha256.begin(),
                        [](unsigned char c) { return char(std::tolower(c)); });
       }},
      {"control", "params", KeyType::table, 1.0, "-", "none",
       "a table [control.params]: any TOML, handed to the plug-in's `init` as TOML text (only with `plugin`)",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (s.plugin.params.empty()) return std::nullopt;
         return text_value(s.plugin.params);
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext&) { d.s.plugin.params = v.text; }},
      {"control", "step_timeout", num, 1.0, "s", "none (unbounded)",
       "0 < S <= 86400, only with `plugin`: a plug-in call that runs longer ends the run (exit 1)",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (s.plugin.path.empty() || !(s.plugin.step_timeout > 0.0)) return std::nullopt;
         return value_of(s.plugin.step_timeout);
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
         // 0 would read as "unbounded" (the internal default): a bound the user gives must bound.
         if (!(v.numbers[0] > 0.0))
           ctx.fail(ctx.key + ": must be > 0 s (a call may take at most this long); for no bound remove the key");
         d.s.plugin.step_timeout = v.numbers[0];
       }},
      row<&S::modes, &ModeRules::comm_angle>("modes", "comm_angle", num, deg, "deg", "35",
                                             "(0, 180]: GMO visible when angle(r_LMO, r_GMO) < comm_angle"),
      {"modes", "sun_rule", KeyType::string, 1.0, "-", "\"half_space\"",
       "\"half_space\" (the paper's r_LMO . n2 > 0) or \"lit\" (Sun pointing while the lit fraction >= 0.5; needs [environment] shadow)",
       get_choice<SunRule, sun_rule_of, sun_rule_name, SunRule::half_space, SunRule::half_space, SunRule::lit>,
       set_choice<SunRule, sun_rule_of, sun_rule_name, SunRule::half_space, SunRule::half_space, SunRule::lit>},
      {"modes", "gmo_secondary_axis", KeyType::string, 1.0, "-", "\"n2\"", "\"n2\" (the paper) or \"n3\" (the course version)",
       [](const Scenario& s) -> std::optional<KeyValue> { return text_value(axis_name(s.modes.gmo_secondary_axis)); },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
         if (v.text == "n2") d.s.modes.gmo_secondary_axis = SecondaryAxis::n2;
         else if (v.text == "n3") d.s.modes.gmo_secondary_axis = SecondaryAxis::n3;
         else ctx.fail(ctx.key + ": unknown axis '" + v.text + "' (allowed: \"n2\", \"n3\")");
       }},
      {"guidance", "slew", KeyType::string, 1.0, "-", "\"step\"",
       "\"step\" (the paper's reference step at a switch) or \"eigenaxis\" (a planned rest-to-rest eigenaxis slew the law tracks)",
       get_choice<SlewGuidance::Slew, slew_of, slew_name, SlewGuidance::Slew::step, SlewGuidance::Slew::step,
                  SlewGuidance::Slew::eigenaxis>,
       set_choice<SlewGuidance::Slew, slew_of, slew_name, SlewGuidance::Slew::step, SlewGuidance::Slew::step,
                  SlewGuidance::Slew::eigenaxis>},
      row<&S::guidance, &SlewGuidance::max_rate>("guidance", "max_rate", num, deg, "deg/s", "1",
                                                 "> 0: the plan's coast rate limit on the body rate"),
      row<&S::guidance, &SlewGuidance::max_accel>(
          "guidance", "max_accel", num, deg, "deg/s^2", "half the actuators' limit; ideal actuators: 2 max_rate / decay_time",
          "> 0, at most min_i tau_i / I_i of the wheels or [actuators] max_torque: the plan's acceleration"),
      {"guidance", "keep_out", KeyType::boolean, 1.0, "-", "false",
       "true or false, with a star tracker's exclusion cone: plan around the Sun and Mars exclusion cones",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (!s.guidance.keep_out) return std::nullopt;
         return KeyValue{{}, {}, true};
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext&) { d.s.guidance.keep_out = v.flag; }},
      row<&S::guidance, &SlewGuidance::margin>("guidance", "margin", num, deg, "deg", "5",
                                               "[0, 45]: added to each exclusion half-angle while planning"),
      row<&S::dt>("simulation", "dt", num, 1.0, "s", "1.0", "> 0, RK4 step"),
      row<&S::mission_duration>("simulation", "mission_duration", num, 1.0, "s", "6500", "> 0"),
      row<&S::mode_duration>("simulation", "mode_duration", num, 1.0, "s", "600", "> 0, single-mode cases"),
      {"simulation", "epoch", KeyType::string, 1.0, "UTC", "\"2000-01-01T12:00:00\"",
       "ISO 8601 string: the time of t = 0 in the CCSDS messages; written to `scenario.toml` only when set",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (!s.epoch) return std::nullopt;
         return text_value(*s.epoch);
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
         d.s.epoch = v.text;
         try {
           const CcsdsTime t = parse_ccsds_time(v.text);
           d.s.environment.epoch_j2000 = double(t.day) * 86400.0 + t.second - 43200.0;  // from 2000-01-01T12:00:00
         } catch (const InputError& e) {
           ctx.fail(ctx.key + ": " + e.what());
         }
       }},
      row<&S::max_torque>("actuators", "max_torque", v3, 1.0, "N m", "absent (ideal actuators)",
                          "3 numbers > 0: u_i clipped to [-max_i, max_i]"),
      {"environment", "gravity_gradient", KeyType::boolean, 1.0, "-", "false",
       "true or false: add the gravity-gradient torque",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (!s.gravity_gradient) return std::nullopt;
         return KeyValue{{}, {}, true};
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext&) { d.s.gravity_gradient = v.flag; }},
      row<&S::disturbance_torque>("environment", "torque", v3, 1.0, "N m", "absent (none)",
                                  "3 finite numbers: a constant body-fixed disturbance"),
      {"environment", "shadow", KeyType::string, 1.0, "-", "\"none\" (the paper's half-space Sun)",
       "\"none\", \"cylindrical\" (nu = 0 or 1) or \"conical\" (umbra and penumbra of Mars): the lit fraction nu",
       get_choice<ShadowModel, shadow_of, shadow_name, ShadowModel::none, ShadowModel::none, ShadowModel::cylindrical,
                  ShadowModel::conical>,
       set_choice<ShadowModel, shadow_of, shadow_name, ShadowModel::none, ShadowModel::none, ShadowModel::cylindrical,
                  ShadowModel::conical>},
      environment_flag<&Environment::moons>("moons", "true or false, with shadow = \"conical\": Phobos and Deimos occult the Sun too"),
      {"environment", "sun", KeyType::string, 1.0, "-", "\"fixed\" (along n2, 1.52368 AU)",
       "\"fixed\" or \"ephemeris\" (Mars' mean orbit from [simulation] epoch; N on Mars' equator and pole)",
       get_choice<SunModel, sun_of, sun_model_name, SunModel::fixed, SunModel::fixed, SunModel::ephemeris>,
       set_choice<SunModel, sun_of, sun_model_name, SunModel::fixed, SunModel::fixed, SunModel::ephemeris>},
      environment_flag<&Environment::solar_pressure>("solar_pressure", "true or false: solar pressure on the [[spacecraft.surface]] plates, times nu"),
      environment_flag<&Environment::drag>("drag", "true or false: aerodynamic drag on the [[spacecraft.surface]] plates (co-rotating air)"),
      {"environment", "density_scale", num, 1.0, "-", "1.0", "> 0: multiplies the Mars density profile (dispersible in mc)",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (s.environment.density_scale == 1.0) return std::nullopt;
         return value_of(s.environment.density_scale);
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext&) { d.s.environment.density_scale = v.numbers[0]; }},
      environment_flag<&Environment::j2>("j2", "true or false: secular J2 of Mars on both orbits (node regression, argument-of-latitude rate)"),
      {"wheels", "axes", KeyType::axes, 1.0, "-", "(required)",
       "3 to 8 rows [x, y, z]: each wheel's spin axis in B, normalised on reading; zero, parallel or coplanar axes refused",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (!s.wheels) return std::nullopt;
         const WheelAxes& G = s.wheels->G_s;
         return KeyValue{std::vector<double>(G.data(), G.data() + G.size()), {}, false};  // column-major: a row a wheel
       },
       set_axes},
      {"wheels", "inertia", KeyType::numbers, 1.0, "kg m^2", "(required)",
       "J_s about the spin axis, > 0: one number for all wheels or one per wheel", get_leaf<&S::wheels, &Wheels::J_s>,
       set_per_wheel<&Wheels::J_s>},
      row<&S::wheels, &Wheels::max_torque>("wheels", "max_torque", num, 1.0, "N m", "(required)",
                                           "motor torque limit, > 0 (exclusive with `[actuators] max_torque`)"),
      row<&S::wheels, &Wheels::max_speed>("wheels", "max_speed", num, rpm, "rpm", "(required)",
                                          "speed limit relative to the body, > 0"),
      {"wheels", "speed0", KeyType::numbers, rpm, "rpm", "0",
       "initial speeds relative to the body, one number or one per wheel, each within +-max_speed",
       get_leaf<&S::wheels, &Wheels::speed0>, set_per_wheel<&Wheels::speed0>},
      row<&S::wheels, &Wheels::coulomb_friction>("wheels", "coulomb_friction", num, 1.0, "N m", "0",
                                                 ">= 0: axial friction coulomb sign(Omega)"),
      row<&S::wheels, &Wheels::viscous_friction>("wheels", "viscous_friction", num, 1.0, "N m s/rad", "0",
                                                 ">= 0: axial friction viscous Omega"),
      {"wheels", "friction_compensation", KeyType::boolean, 1.0, "-", "false",
       "true or false: each motor command adds the friction model's torque at the wheel's speed (then clipped)",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (!s.wheels || !s.wheels->friction_compensation) return std::nullopt;
         return KeyValue{{}, {}, true};
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext&) { make(d.s.wheels).friction_compensation = v.flag; }},
      row<&S::wheels, &Wheels::null_time_constant>(
          "wheels", "null_time_constant", num, 1.0, "s", "absent (off)",
          "> 0 and >= 2 x simulation.dt, 4 or more wheels of equal inertia: the wheel speeds' part in the null space of "
          "G_s decays to null_target's with this time constant, by motor torques that put no torque on the body"),
      {"wheels", "null_target", KeyType::numbers, rpm, "rpm", "0",
       "with null_time_constant: the speeds whose null-space part is the target, one number or one per wheel, each "
       "within +-max_speed and in the null space of G_s (e.g. [1000, -1000, 1000, -1000] for the pyramid)",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (!s.wheels || s.wheels->null_target.size() == 0) return std::nullopt;
         return value_of(s.wheels->null_target);
       },
       set_per_wheel<&Wheels::null_target>},
      row<&S::momentum, &MomentumUnloading::start>(
          "momentum", "start", num, 1.0, "-", "0.8",
          "unloading starts when any wheel reaches this fraction of max_speed, in (0, 1]"),
      row<&S::momentum, &MomentumUnloading::stop>("momentum", "stop", num, 1.0, "-", "0.2",
                                                  "and stops when the wheels' momentum h_B falls below stop x J_s x max_speed of the largest wheel; < start"),
      row<&S::momentum, &MomentumUnloading::thruster_torque>("momentum", "thruster_torque", num, 1.0, "N m",
                                                             "(required)", "> 0: the couple per body axis"),
      row<&S::momentum, &MomentumUnloading::arm>("momentum", "arm", num, 1.0, "m", "(required)",
                                                 "> 0: thruster moment arm"),
      row<&S::momentum, &MomentumUnloading::isp>("momentum", "isp", num, 1.0, "s", "(required)",
                                                 "> 0: specific impulse"),
      {"sensors", "seed", KeyType::whole, 1.0, "-", "1",
       "whole number in [0, 2^63 - 1], read exactly: the noise stream (in `mc` each run's own)",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (!s.sensors) return std::nullopt;
         KeyValue v;
         v.whole = s.sensors->seed;
         return v;
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext&) { make(d.s.sensors).seed = v.whole; }},
      {"sensors", "run", KeyType::whole, 1.0, "-", "0", "whole number in [0, 2^63 - 1], read exactly: the run index of the noise stream",
       [](const Scenario& s) -> std::optional<KeyValue> {
         if (!s.sensors || !s.sensors->run) return std::nullopt;
         KeyValue v;
         v.whole = s.sensors->run;
         return v;
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext&) { make(d.s.sensors).run = v.whole; }},
      row<&S::sensors, &Sensors::gyro, &GyroModel::rate>("sensors.gyro", "rate", num, 1.0, "Hz", "10",
                                                         "> 0; simulation.dt a whole number of periods"),
      row<&S::sensors, &Sensors::gyro, &GyroModel::arw>("sensors.gyro", "arw", num, kArwUnit, "deg/sqrt(h)", "0",
                                                        ">= 0: angle random walk"),
      row<&S::sensors, &Sensors::gyro, &GyroModel::rrw>("sensors.gyro", "rrw", num, kRrwUnit, "deg/h/sqrt(h)", "0",
                                                        ">= 0: rate random walk (bias instability)"),
      row<&S::sensors, &Sensors::gyro, &GyroModel::bias0>("sensors.gyro", "bias0", v3, deg_h, "deg/h", "[0, 0, 0]",
                                                          "3 finite numbers: the bias at t = 0"),
      row<&S::sensors, &Sensors::star_tracker, &StarTrackerModel::rate>(
          "sensors.star_tracker", "rate", num, 1.0, "Hz", "2", "> 0, dividing the gyro rate"),
      row<&S::sensors, &Sensors::star_tracker, &StarTrackerModel::noise>(
          "sensors.star_tracker", "noise", v3, kRadPerArcsec, "arcsec", "[0, 0, 0]",
          "3 numbers >= 0: 1-sigma across the boresight x2, about it"),
      row<&S::sensors, &Sensors::star_tracker, &StarTrackerModel::boresight_B>(
          "sensors.star_tracker", "boresight", v3, 1.0, "-", "[0, -1, 0]", "in B, any length > 0"),
      row<&S::sensors, &Sensors::star_tracker, &StarTrackerModel::sun_exclusion>(
          "sensors.star_tracker", "sun_exclusion", num, deg, "deg", "0", "[0, 90]: half-angle around the Sun"),
      row<&S::sensors, &Sensors::star_tracker, &StarTrackerModel::mars_exclusion>(
          "sensors.star_tracker", "mars_exclusion", num, deg, "deg", "0", "[0, 90]: beyond the Mars limb"),
      {"estimation", "filter", KeyType::string, 1.0, "-", "\"mekf\" (with [sensors])",
       "\"mekf\" (needs [sensors]) or \"truth\" (control on the true attitude)",
       [](const Scenario& s) -> std::optional<KeyValue> {
         return text_value(s.estimation.filter == Estimation::Filter::mekf ? "mekf" : "truth");
       },
       [](ScenarioDraft& d, const KeyValue& v, const KeyContext& ctx) {
         if (v.text == "mekf") d.s.estimation.filter = Estimation::Filter::mekf;
         else if (v.text == "truth") d.s.estimation.filter = Estimation::Filter::truth;
         else ctx.fail(ctx.key + ": unknown filter '" + excerpt(v.text.substr(0, 40)) + "' (allowed: \"mekf\", \"truth\")");
       }},
      row<&S::estimation, &Estimation::sigma0>("estimation", "sigma0_deg", num, deg, "deg", "5",
                                               "(0, 180]: initial attitude uncertainty, 1-sigma per axis"),
      row<&S::estimation, &Estimation::bias_sigma0>("estimation", "bias_sigma0", num, deg_h, "deg/h", "10",
                                                    "> 0: initial bias uncertainty, 1-sigma per axis"),
      direction_row<&S::power, &Power::array_normal_B>("power", "array_normal", "[0, 0, 1] (b3)",
                                                       "in B, any length > 0, normalised on reading: the arrays' outward normal (one-sided)"),
      row<&S::power, &Power::array_area>("power", "array_area", num, 1.0, "m^2", "(required)", "> 0: A, both arrays"),
      row<&S::power, &Power::array_efficiency>("power", "array_efficiency", num, 1.0, "-", "(required)",
                                               "(0, 1]: eta, cell and conversion efficiency"),
      row<&S::power, &Power::battery_capacity>("power", "battery_capacity", num, 3600.0, "Wh", "(required)", "> 0"),
      row<&S::power, &Power::soc0>("power", "soc0", num, 1.0, "-", "1", "(0, 1]: state of charge at t = 0"),
      {"power", "load", KeyType::table, 1.0, "W", "0 in every mode",
       "a table { none = 6, sun = 8, ... }: a load >= 0 for every mode of the mode table",
       get_load, set_load},
      row<&S::power, &Power::wheel_power>("power", "wheel_power", num, 1.0, "W", "0",
                                          ">= 0, with [wheels]: per wheel at rest, plus abs(u_s Omega) / motor_efficiency"),
      row<&S::power, &Power::motor_efficiency>("power", "motor_efficiency", num, 1.0, "-", "1",
                                               "(0, 1]: mechanical over electrical power of a wheel's motor"),
      direction_row<&S::link, &Link::antenna_B>("link", "antenna", "[-1, 0, 0] (-b1)",
                                                "in B, any length > 0, normalised on reading: the antenna's boresight"),
      row<&S::link, &Link::half_angle>("link", "half_angle", num, deg, "deg", "(required)",
                                       "[0, 180]: the GMO within this angle of the boresight"),
      row<&S::link, &Link::max_range>("link", "max_range", num, 1.0, "km", "(required)", "> 0: the longest range the link closes"),
      row<&S::link, &Link::rate>("link", "rate", num, 1.0, "kbit/s", "(required)", "> 0: data rate while the link is up"),
      direction_row<&S::science, &Science::sensor_B>("science", "sensor", "[1, 0, 0] (b1)",
                                                     "in B, any length > 0, normalised on reading: the sensor's boresight"),
      row<&S::science, &Science::half_angle>("science", "half_angle", num, deg, "deg", "(required)",
                                             "[0, 180]: nadir within this angle of the boresight counts as science time"),
  };
  k.insert(k.end(), rest.begin(), rest.end());
  auto located = [&](std::string_view path, std::vector<std::string_view> by) {
    for (ScenarioKey& r : k)
      if (r.path() == path) r.located_by = std::move(by);
  };
  located("simulation.dt", {"simulation.mission_duration", "simulation.mode_duration"});  // steps = duration / dt
  located("wheels.inertia", {"spacecraft.inertia"});                                     // [I_RW] = [I] - J_s g g^T
  return k;
}

}  // namespace

const std::vector<ScenarioKey>& scenario_keys() {
  static const std::vector<ScenarioKey> keys = make_keys();
  return keys;
}

const std::vector<ScenarioSection>& scenario_sections() {
  static const std::vector<ScenarioSection> sections = {
      {"mars", [](const Scenario&) { return true; }},
      {"lmo", [](const Scenario&) { return true; }},
      {"gmo", [](const Scenario&) { return true; }},
      {"spacecraft", [](const Scenario&) { return true; }},
      {"spacecraft.surface", [](const Scenario& s) { return !s.surfaces.empty(); }},  // [[spacecraft.surface]], one a plate
      {"control", [](const Scenario&) { return true; }},
      {"modes", [](const Scenario&) { return true; }},
      {"guidance", [](const Scenario& s) {  // beyond the paper: written only when not the default
         const SlewGuidance d;
         return s.guidance.slew != d.slew || s.guidance.max_rate != d.max_rate || s.guidance.max_accel ||
                s.guidance.keep_out != d.keep_out || s.guidance.margin != d.margin;
       }},
      {"simulation", [](const Scenario&) { return true; }},
      // Beyond the paper: written only when set, so the paper's scenario.toml stays as it was.
      {"actuators", [](const Scenario& s) { return s.max_torque.has_value(); }},
      {"environment", [](const Scenario& s) { return any_environment_torque(s) || s.environment.any(); }},
      {"wheels", [](const Scenario& s) { return s.wheels.has_value(); }},
      {"momentum", [](const Scenario& s) { return s.momentum.has_value(); }},
      {"sensors", [](const Scenario& s) { return s.sensors.has_value(); }},
      {"sensors.gyro", [](const Scenario& s) { return s.sensors.has_value(); }},
      {"sensors.star_tracker", [](const Scenario& s) { return s.sensors.has_value(); }},
      {"estimation", [](const Scenario& s) { return s.sensors.has_value(); }},  // read only with [sensors]
      {"power", [](const Scenario& s) { return s.power.has_value(); }},
      {"link", [](const Scenario& s) { return s.link.has_value(); }},
      {"science", [](const Scenario& s) { return s.science.has_value(); }},
  };
  return sections;
}

const ScenarioKey* find_scenario_key(std::string_view section, std::string_view key) {
  for (const ScenarioKey& k : scenario_keys())
    if (k.section == section && k.key == key) return &k;
  return nullptr;
}

void resolve_altitudes(ScenarioDraft& d) {
  // Altitudes are above [mars].radius, whichever order the keys came in.
  if (d.lmo_altitude) d.s.lmo.radius = d.s.mars_radius + *d.lmo_altitude;
  if (d.gmo_altitude) d.s.gmo.radius = d.s.mars_radius + *d.gmo_altitude;
}

}  // namespace marsadcs
