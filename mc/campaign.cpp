#include "mc/campaign.hpp"

#include <cmath>
#include <limits>
#include <span>
#include <sstream>

#include "engine/modes.hpp"
#include "engine/mrp.hpp"
#include "io/scenario_table.hpp"
#include "io/scenario_toml.hpp"
#include "io/requirements_toml.hpp"
#include "mc/metrics.hpp"
#include "engine/random.hpp"

namespace marsadcs {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxRedraws = 100;

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

std::string values_text(const std::array<double, 3>& v, int n) {
  if (n == 1 || (v[0] == v[1] && v[1] == v[2])) return number_text(v[0]);
  return "[" + number_text(v[0]) + ", " + number_text(v[1]) + ", " + number_text(v[2]) + "]";
}

class CampaignReader {
 public:
  explicit CampaignReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const toml::node& n, const std::string& msg) const {
    std::ostringstream os;
    os << source_;
    if (n.source().begin.line > 0) os << ":" << n.source().begin.line;
    os << ": " << msg;
    throw InputError(os.str());
  }

  double number(const toml::node& n, const std::string& key) const {
    if (n.is_integer()) return static_cast<double>(*n.value<std::int64_t>());
    if (n.is_floating_point() && std::isfinite(*n.value<double>())) return *n.value<double>();
    fail(n, key + ": must be a finite number");
  }

  /// A number for every component: one number (all components) or an array of n.
  std::array<double, 3> per_component(const toml::node& n, const std::string& key, int comps) const {
    std::array<double, 3> v{};
    if (const toml::array* a = n.as_array()) {
      if (int(a->size()) != comps)
        fail(n, key + ": must be one number or an array of " + std::to_string(comps) + " numbers");
      for (int i = 0; i < comps; ++i) v[i] = number(*a->get(i), key + "[" + std::to_string(i) + "]");
    } else {
      v.fill(number(n, key));
    }
    return v;
  }

  std::int64_t integer(const toml::node& n, const std::string& key, std::int64_t lo, std::int64_t hi) const {
    if (!n.is_integer()) fail(n, key + ": must be an integer");
    const std::int64_t v = *n.value<std::int64_t>();
    if (v < lo || v > hi) fail(n, key + ": must be in " + std::to_string(lo) + " .. " + std::to_string(hi));
    return v;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

// The nominal value of a scenario key in file units: the file's, else the value the scenario
// writer gives for the nominal scenario, else (altitude, K, P) derived from the nominal.
std::vector<double> nominal_value(const Campaign& c, const toml::table& full, const Dispersion& d,
                                  const CampaignReader& rd, const toml::node& where) {
  // By the key's type first: a string, boolean or table key has no number to disperse, given or
  // not (simulation.epoch is a time).
  const std::string not_numeric = "dispersions." + d.path + ": " + d.path + " is not numeric; only numbers and arrays of numbers can be dispersed";
  if (const ScenarioKey* row = find_scenario_key(d.section, d.key);
      row && row->type != KeyType::number && row->type != KeyType::vec3 && row->type != KeyType::numbers &&
      row->type != KeyType::axes)
    rd.fail(where, not_numeric + " (" + d.path + " is " +
                       (row->type == KeyType::boolean ? "true or false" : row->type == KeyType::table ? "a table" : "a string") +
                       ": set it in the scenario, the same for every run)");
  const toml::node* n = c.base.at_path(d.path).node();
  if (!n) n = full.at_path(d.path).node();
  std::vector<double> v;
  if (n) {
    if (const toml::array* a = n->as_array()) {
      for (const auto& e : *a) {
        if (!e.is_number()) rd.fail(where, not_numeric);
        v.push_back(*e.value<double>());
      }
    } else if (n->is_number()) {
      v.push_back(*n->value<double>());
    } else {
      rd.fail(where, not_numeric);
    }
    return v;
  }
  const Scenario& s = c.nominal;
  if (d.key == "altitude") return {(d.section == "lmo" ? s.lmo.radius : s.gmo.radius) - s.mars_radius};
  if (d.path == "control.K") return {scenario_gains(s).K};
  if (d.path == "control.P") return {scenario_gains(s).P};
  rd.fail(where, "dispersions." + d.path + ": " + d.path + " has no nominal value; set it in the scenario to disperse it");
}

// [dispersions.wheels.axes]: a normal of sigma on every component of each unit spin axis, then
// re-normalised (an axis is a direction: only its misalignment is drawn, never its length).
void read_axes_dispersion(const Campaign& c, const CampaignReader& rd, const toml::table& tbl, const std::string& kind,
                          Dispersion& d) {
  const std::string name = "dispersions." + d.path;
  if (!c.nominal.wheels) rd.fail(tbl, name + ": the scenario has no [wheels]; give them to disperse their spin axes");
  if (kind != "normal")
    rd.fail(*tbl.get("distribution"), name + ": the spin axes take distribution = \"normal\" with sigma (on each "
                                             "component of the unit axis, then re-normalised)");
  for (auto&& [k, node] : tbl) {
    const std::string key(k.str());
    if (key != "distribution" && key != "sigma")
      rd.fail(node, name + ": unknown key '" + key + "' for the spin axes; allowed: distribution, sigma");
  }
  const toml::node* sigma = tbl.get("sigma");
  if (!sigma) rd.fail(tbl, name + ": needs sigma, the 1-sigma of each component of a unit axis (0.01: about 0.6 deg)");
  const double v = rd.number(*sigma, name + ".sigma");
  if (!(v >= 0.0 && v <= 0.5)) rd.fail(*sigma, name + ".sigma: must be in [0, 0.5] (a misalignment, not a new axis)");
  d.distribution = Distribution::misaligned_axes;
  d.sigma.fill(v);
  const Wheels& w = *c.nominal.wheels;
  d.components = w.count();
  for (int i = 0; i < w.count(); ++i) d.axes.push_back(w.G_s.col(i));
  d.requested = "normal, sigma " + number_text(v) + " on each component of every unit spin axis, re-normalised "
                "(columns: the angle from the nominal axis, deg)";
}

// A uniform dispersion's bounds within what its key allows: each component at min and at max
// (the others at the nominal) must give a valid scenario, else the draws beyond would be re-drawn
// without a word and the distribution would not be the one asked for (theta0 over 0..720).
void check_uniform_bounds(const Campaign& c, const CampaignReader& rd, const toml::table& tbl, const Dispersion& d,
                          bool relative) {
  const ScenarioKey& row = *find_scenario_key(d.section, d.key);
  for (int i = 0; i < d.components; ++i)
    for (bool upper : {false, true}) {
      std::vector<double> v(d.nominal.begin(), d.nominal.begin() + d.components);
      // Just inside the bounds (a uniform draw reaches min, not max; an open bound such as > 0
      // at min = 0 is met by every draw but the measure-zero one).
      const double inset = 1e-9 * (d.hi[i] - d.lo[i]);
      v[std::size_t(i)] = upper ? d.hi[i] - inset : d.lo[i] + inset;
      try {
        ScenarioDraft draft = c.draft;
        set_scenario_key(draft, row, v, c.source);
        scenario_from_draft(std::move(draft), c.source);
      } catch (const InputError& e) {
        std::string why = e.what();
        if (why.rfind(c.source + ": ", 0) == 0) why = why.substr(c.source.size() + 2);
        const char* bound = relative ? "relative_half_width" : upper ? "max" : "min";
        rd.fail(*tbl.get(bound), "dispersions." + d.path + "." + bound + ": the draws " + (upper ? "up to " : "down to ") +
                                     number_text(upper ? d.hi[i] : d.lo[i]) + (d.components > 1 ? " (component " + std::to_string(i + 1) + ")" : "") +
                                     " leave what " + d.path + " allows (" + why +
                                     "); they would be re-drawn without a word: keep [min, max] within its range");
      }
    }
}

void read_dispersion(Campaign& c, const toml::table& full, const CampaignReader& rd, const toml::table& tbl,
                     Dispersion& d) {
  const std::string name = "dispersions." + d.path;
  const toml::node* dist = tbl.get("distribution");
  if (!dist || !dist->is_string())
    rd.fail(tbl, name + ": needs distribution = \"normal\", \"uniform\" or \"uniform_attitude\"");
  const std::string kind = *dist->value<std::string>();
  if (d.path == "wheels.axes") return read_axes_dispersion(c, rd, tbl, kind, d);
  std::vector<std::string> allowed;
  if (kind == "normal") {
    d.distribution = Distribution::normal;
    allowed = {"distribution", "sigma", "relative_sigma", "mean", "min", "max"};
  } else if (kind == "uniform") {
    d.distribution = Distribution::uniform;
    allowed = {"distribution", "min", "max", "relative_half_width"};
  } else if (kind == "uniform_attitude") {
    d.distribution = Distribution::uniform_attitude;
    allowed = {"distribution", "max_angle"};
    if (d.path != "spacecraft.sigma0")
      rd.fail(*dist, name + ": uniform_attitude is for spacecraft.sigma0 only; use normal or uniform");
  } else {
    rd.fail(*dist, name + ".distribution: unknown distribution '" + kind +
                       "'" + did_you_mean(kind, {"normal", "uniform", "uniform_attitude"}) +
                       "; allowed: normal, uniform, uniform_attitude");
  }
  for (auto&& [k, node] : tbl) {
    const std::string key(k.str());
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      rd.fail(node, name + ": unknown key '" + key + "' for a " + kind + " distribution" +
                        did_you_mean(key, allowed) + "; allowed: " + list);
    }
  }
  const std::vector<double> nominal = nominal_value(c, full, d, rd, tbl);
  // A dispersion has at most 3 components (a per-wheel array of more wheels: give one number).
  if (nominal.size() > 3)
    rd.fail(tbl, name + ": " + d.path + " has " + std::to_string(nominal.size()) +
                     " values; a dispersion takes a number or 3 (give " + d.path + " as one number to disperse it)");
  d.components = int(nominal.size());
  for (int i = 0; i < d.components; ++i) d.nominal[i] = nominal[i];
  auto get = [&](const char* key) -> std::optional<std::array<double, 3>> {
    if (const toml::node* n = tbl.get(key)) return rd.per_component(*n, name + "." + key, d.components);
    return std::nullopt;
  };
  auto at = [&](const char* key) -> const toml::node& { return *tbl.get(key); };
  const std::string nom = values_text(d.nominal, d.components);
  if (d.distribution == Distribution::uniform_attitude) {
    if (const toml::node* n = tbl.get("max_angle")) {
      d.max_angle_deg = rd.number(*n, name + ".max_angle");
      if (!(d.max_angle_deg > 0.0 && d.max_angle_deg <= 180.0))
        rd.fail(*n, name + ".max_angle: must be in (0, 180] deg");
      d.requested = "uniform rotation within " + number_text(d.max_angle_deg) + " deg of " + nom;
    } else {
      d.requested = "uniform over all rotations (Shoemake)";
    }
    return;
  }
  d.lo.fill(-kInf);
  d.hi.fill(kInf);
  const auto min = get("min"), max = get("max");
  if (min) d.lo = *min;
  if (max) d.hi = *max;
  if (d.distribution == Distribution::uniform) {
    const auto rel = get("relative_half_width");
    if (rel && (min || max)) rd.fail(at("relative_half_width"), name + ": give min and max, or relative_half_width, not both");
    if (rel) {
      for (int i = 0; i < d.components; ++i) {
        if ((*rel)[i] < 0) rd.fail(at("relative_half_width"), name + ".relative_half_width: must be >= 0");
        d.lo[i] = d.nominal[i] - (*rel)[i] * std::abs(d.nominal[i]);
        d.hi[i] = d.nominal[i] + (*rel)[i] * std::abs(d.nominal[i]);
      }
      d.requested = "uniform, relative half-width " + values_text(*rel, d.components) + " about " + nom;
    } else {
      if (!min || !max) rd.fail(tbl, name + ": a uniform distribution needs min and max (or relative_half_width)");
      for (int i = 0; i < d.components; ++i)
        if (!(d.lo[i] <= d.hi[i])) rd.fail(at("min"), name + ": min must not exceed max");
      d.requested = "uniform in [" + values_text(d.lo, d.components) + ", " + values_text(d.hi, d.components) + "]";
    }
    check_uniform_bounds(c, rd, tbl, d, bool(rel));
    return;
  }
  // normal
  const auto sigma = get("sigma"), rel = get("relative_sigma"), mean = get("mean");
  if (sigma && rel) rd.fail(at("sigma"), name + ": give sigma or relative_sigma, not both");
  if (!sigma && !rel) rd.fail(tbl, name + ": a normal distribution needs sigma or relative_sigma");
  d.mean = mean ? *mean : d.nominal;
  for (int i = 0; i < d.components; ++i) {
    d.sigma[i] = sigma ? (*sigma)[i] : (*rel)[i] * std::abs(d.mean[i]);
    if (d.sigma[i] < 0) rd.fail(at(sigma ? "sigma" : "relative_sigma"), name + ": sigma must be >= 0");
    if (!(d.lo[i] < d.hi[i]) && !(d.lo[i] == d.hi[i] && d.sigma[i] == 0))
      rd.fail(at(min ? "min" : "max"), name + ": min must be below max");
    if (d.mean[i] < d.lo[i] - 10 * d.sigma[i] || d.mean[i] > d.hi[i] + 10 * d.sigma[i])
      rd.fail(at(min ? "min" : "max"), name + ": [min, max] lies more than 10 sigma from the mean; no draw would meet it");
  }
  d.requested = "normal, " + (sigma ? "sigma " + values_text(*sigma, d.components)
                                    : "relative sigma " + values_text(*rel, d.components)) +
                " about " + values_text(d.mean, d.components) +
                (min ? ", re-drawn below " + values_text(d.lo, d.components) : "") +
                (max ? ", re-drawn above " + values_text(d.hi, d.components) : "");
}

// A uniformly distributed rotation (Shoemake, "Uniform random rotations", Graphics Gems III).
Vec3 shoemake_mrp(RunStream& r) {
  const double u1 = r.uniform(), u2 = r.uniform(), u3 = r.uniform();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  double q0 = b * std::cos(2 * kPi * u3);
  Vec3 qv(a * std::sin(2 * kPi * u2), a * std::cos(2 * kPi * u2), b * std::sin(2 * kPi * u3));
  if (q0 < 0) q0 = -q0, qv = -qv;  // the short rotation: |sigma| <= 1
  return qv / (1.0 + q0);
}

// A rotation uniform on SO(3) restricted to principal angles <= max: the angle by inverting
// its CDF (theta - sin theta) / (max - sin max) (bisection), the axis uniform on the sphere.
Vec3 cone_mrp(RunStream& r, double max_rad) {
  const double target = r.uniform() * (max_rad - std::sin(max_rad));
  double lo = 0.0, hi = max_rad;
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (mid - std::sin(mid) < target ? lo : hi) = mid;
  }
  const double theta = 0.5 * (lo + hi);
  const double z = 2.0 * r.uniform() - 1.0, phi = 2.0 * kPi * r.uniform();
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
  return std::tan(theta / 4.0) * Vec3(rho * std::cos(phi), rho * std::sin(phi), z);
}

// The two requirements of every mode with bounds, in mode table order: the shares within the
// accuracy and the stability bound, each at least accuracy_fraction.
void add_mode_requirements(Campaign& c, const std::array<int, kModeCount>& lines) {
  for (Mode m : pointing_modes())
    if (const auto& b = c.mode_bounds[std::size_t(m)])
      for (ModeMetric k : {ModeMetric::accuracy_fraction, ModeMetric::stability_fraction})
        c.requirements.push_back({metric_info(mode_metric(m, k)).name, b->accuracy_fraction, true, lines[std::size_t(m)]});
}

}  // namespace

std::string Dispersion::column(int i) const {
  return components == 1 ? path : path + "_" + std::to_string(i + 1);
}

std::vector<std::string> Campaign::columns() const {
  std::vector<std::string> out;
  for (const Dispersion& d : dispersions)
    for (int i = 0; i < d.components; ++i) out.push_back(d.column(i));
  return out;
}

// [requirements]'s whole-run maxima (the per-mode tables are read with the scenario), each on a
// metric of the table that this scenario produces.
std::vector<Requirement> read_whole_run_requirements(const toml::table& root, const Scenario& nominal,
                                                     const CampaignReader& rd, bool mission) {
  std::vector<Requirement> out;
  if (const toml::node* req = root.get("requirements")) {
    const toml::table* t = req->as_table();
    if (!t) rd.fail(*req, "requirements: must be a table [requirements]");
    using N = MetricInfo::Needs;
    // The budgets' metrics are minima, held in [requirements.mission]: not maxima here.
    const auto budget = [](const MetricInfo& m) { return m.needs == N::power || m.needs == N::link || m.needs == N::science; };
    std::vector<std::string> names;
    for (const MetricInfo& m : metric_table())
      if ((mission || !m.mission_only) && m.mode == Mode::none && !m.windowed && !budget(m)) names.push_back(m.name);
    for (auto&& [k, node] : *t) {
      const std::string key(k.str());
      if (is_requirement_table(key)) continue;  // read with the scenario (Scenario::requirements)
      const MetricInfo* m = find_metric(key);
      if (m && budget(*m))
        rd.fail(node, "requirements." + key + ": a budget's requirement is a minimum, not a maximum; give it in "
                      "[requirements.mission] (" + key + " = the least the run must reach)");
      if (!m || (m->mission_only && !mission) || m->mode != Mode::none || m->windowed) {
        std::string list;
        for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
        rd.fail(node, "requirements." + key + ": unknown metric" +
                          (m && m->mission_only && !mission ? " for a single-mode case (it is a mission metric)"
                           : m ? " for [requirements] (per-mode requirements go in [requirements.MODE], the time in spec in [requirements.mission])"
                               : did_you_mean(key, names)) +
                          "; allowed: " + list + ", and the tables " + requirement_tables_text());
      }
      // A metric of a model the set-up lacks is never defined: every run would fail it.
      const MetricScope scope = metric_scope(nominal);
      const char* missing = m->needs == N::estimator && !scope.estimator ? "an attitude estimator ([sensors] with "
                                                                           "[estimation] filter = \"mekf\")"
                            : m->needs == N::wheels && !scope.wheels     ? "reaction wheels ([wheels])"
                            : m->needs == N::momentum && !scope.momentum ? "momentum-unloading thrusters ([momentum])"
                            : m->needs == N::planned && !scope.planned   ? "planned slews ([guidance] slew = \"eigenaxis\")"
                                                                         : nullptr;
      if (missing)
        rd.fail(node, "requirements." + key + ": the scenario cannot produce this metric: it needs " + missing +
                          ", which the scenario does not have; add it, or remove the requirement");
      const double v = rd.number(node, "requirements." + key);
      if (v < 0) rd.fail(node, "requirements." + key + ": a requirement is a maximum and must be >= 0");
      out.push_back({key, v, false, int(node.source().begin.line)});
    }
  }
  return out;
}

Campaign parse_campaign(const std::string& text, const std::string& source, bool mission) {
  Campaign c;
  c.source = source;
  c.text = text;
  const CampaignReader rd(source);
  toml::table root = parse_scenario_toml(text, source);
  c.nominal = scenario_from_table(root, source, nullptr, &c.draft);  // every scenario check first
  for (auto&& [k, node] : root)
    if (!is_campaign_section(std::string(k.str()))) c.base.insert(k, node);
  const toml::table full = parse_scenario_toml(scenario_to_toml(c.nominal), "nominal");
  const std::vector<std::string> paths = scenario_key_paths();

  if (const toml::node* disp = root.get("dispersions")) {
    const toml::table* t = disp->as_table();
    if (!t) rd.fail(*disp, "dispersions: must be a table [dispersions]");
    for (auto&& [k, node] : *t) {
      const std::string key(k.str());
      if (key == "runs") {
        c.runs = rd.integer(node, "dispersions.runs", 1, kMaxRuns);
        c.has_runs = true;
      } else if (key == "bias0_from_prior") {
        if (!node.is_boolean()) rd.fail(node, "dispersions.bias0_from_prior: must be true or false");
        c.bias0_from_prior = *node.value<bool>();
        if (c.bias0_from_prior && !c.nominal.has_estimator())
          rd.fail(node, "dispersions.bias0_from_prior: draws the true gyro bias from the MEKF's prior; the scenario "
                        "needs [sensors] and [estimation] filter = \"mekf\"");
        if (c.bias0_from_prior && t->at_path("sensors.gyro.bias0").node())
          rd.fail(node, "dispersions.bias0_from_prior: sensors.gyro.bias0 is dispersed too; keep one of the two");
      } else if (key == "seed") {
        c.seed = std::uint64_t(rd.integer(node, "dispersions.seed", 0, std::numeric_limits<std::int64_t>::max()));
        c.has_seed = true;
      } else if (const toml::table* section = node.as_table()) {
        // One dispersed key: [dispersions.SECTION.KEY], or [dispersions.SECTION.SUB.KEY] for a
        // key of a sub-table such as [sensors.gyro].
        auto add = [&](const std::string& sec, const std::string& kk, const toml::node& sub) {
          const std::string path = sec + "." + kk;
          const toml::table* params = sub.as_table();
          if (!is_scenario_key(sec, kk))
            rd.fail(sub, "dispersions." + path + ": no scenario key " + path + did_you_mean(path, paths));
          if (!params) rd.fail(sub, "dispersions." + path + ": must be a table [dispersions." + path + "]");
          if (path == "sensors.seed" || path == "sensors.run")
            rd.fail(sub, "dispersions." + path + ": each run draws its sensor noise from its own stream (the "
                         "campaign's seed and the run index) already; remove this dispersion");
          // The runs share one time axis (the envelope's bins, the plots): a dispersed length
          // would pile every later sample into the last bin.
          if (path == "simulation.mission_duration" || path == "simulation.mode_duration")
            rd.fail(sub, "dispersions." + path + ": the length of the runs is not dispersed (every run shares the "
                         "campaign's time axis); set " + path + " to the longest time you need");
          Dispersion d;
          d.path = path;
          d.section = sec;
          d.key = kk;
          d.line = int(sub.source().begin.line);
          if (d.key == "altitude" && c.base.at_path(sec + ".radius").node())
            rd.fail(sub, "dispersions." + path + ": the scenario gives " + sec + ".radius; disperse " + sec + ".radius instead");
          if (d.key == "radius" && (d.section == "lmo" || d.section == "gmo") && c.base.at_path(sec + ".altitude").node())
            rd.fail(sub, "dispersions." + path + ": the scenario gives " + sec + ".altitude; disperse " + sec + ".altitude instead");
          read_dispersion(c, full, rd, *params, d);
          c.dispersions.push_back(std::move(d));
        };
        for (auto&& [kk, sub] : *section) {
          const std::string inner = key + "." + std::string(kk.str());
          if (is_scenario_section(inner) && sub.is_table()) {
            for (auto&& [kkk, subsub] : *sub.as_table()) add(inner, std::string(kkk.str()), subsub);
          } else {
            add(key, std::string(kk.str()), sub);
          }
        }
      } else {
        rd.fail(node, "dispersions." + key + ": unknown key; [dispersions] takes runs, seed, bias0_from_prior and one table per "
                      "dispersed key, e.g. [dispersions.spacecraft.inertia]");
      }
    }
  }
  c.requirements = read_whole_run_requirements(root, c.nominal, rd, mission);
  const Requirements& given = c.nominal.requirements;
  c.mode_bounds = given.given;
  add_mode_requirements(c, given.lines);
  if (given.in_spec_fraction) c.requirements.push_back({"in_spec_fraction", *given.in_spec_fraction, true, given.mission_line});
  // The budgets' lower bounds, each on the metric of its name.
  for (const BudgetRequirementKey& k : budget_requirement_keys())
    if (const std::optional<double>& b = given.budget.*k.field) c.requirements.push_back({k.key, *b, true, given.mission_line});
  if (given.momentum_margin) c.requirements.push_back({"momentum_margin", *given.momentum_margin, true, given.momentum_margin_line});
  if (given.propellant_g_per_year)
    c.requirements.push_back({"propellant_g_per_year", *given.propellant_g_per_year, false, given.propellant_line});
  return c;
}

void check_whole_run_requirements(const std::string& text, const std::string& source, const Scenario& s) {
  read_whole_run_requirements(parse_scenario_toml(text, source), s, CampaignReader(source), true);
}

void check_campaign_seed(const Campaign& c, std::uint64_t seed) {
  if (c.nominal.sensors && seed > std::uint64_t(std::numeric_limits<std::int64_t>::max()))
    throw InputError("--seed: " + std::to_string(seed) + " is above 2^63 - 1 = 9223372036854775807; with [sensors] "
                     "each run's noise stream is the campaign seed, written by --draw as [sensors] seed (a TOML "
                     "integer); give a seed of at most 9223372036854775807");
}

Campaign load_campaign(const std::string& path, bool mission) {
  return parse_campaign(read_scenario_text(path), path, mission);
}

namespace {

// A run's sensor noise is its own stream: (the campaign's seed, the run index); with
// bias0_from_prior (runs >= 1) its true initial bias is a draw of the filter's prior.
void use_run_noise(const Campaign& c, Scenario& s, std::uint64_t seed, std::uint64_t run) {
  if (!s.sensors) return;
  s.sensors->seed = seed;
  s.sensors->run = run;
  if (c.bias0_from_prior && run > 0) {
    RunStream r(seed, run, kBias0PriorStream);
    for (int i = 0; i < 3; ++i) s.sensors->gyro.bias0[i] = s.estimation.bias_sigma0 * r.normal();  // b^0 = 0
  }
}

}  // namespace

Draw draw_run(const Campaign& c, std::uint64_t seed, std::uint64_t run) {
  Draw out;
  if (run == 0) {
    out.scenario = c.nominal;
    use_run_noise(c, out.scenario, seed, run);
    for (const Dispersion& d : c.dispersions)
      for (int i = 0; i < d.components; ++i)
        out.values.push_back(d.distribution == Distribution::misaligned_axes ? 0.0 : d.nominal[i]);
    return out;
  }
  std::vector<RunStream> streams;
  for (const Dispersion& d : c.dispersions) streams.emplace_back(seed, run, d.path);
  std::string last_error;
  for (int attempt = 0; attempt < kMaxRedraws; ++attempt) {
    out.values.clear();
    std::vector<std::vector<double>> drawn;  // per dispersion, in the file's units
    for (std::size_t k = 0; k < c.dispersions.size(); ++k) {
      const Dispersion& d = c.dispersions[k];
      RunStream& r = streams[k];
      std::vector<double>& values = drawn.emplace_back();
      if (d.distribution == Distribution::misaligned_axes) {
        for (const Vec3& g0 : d.axes) {
          const Vec3 z(r.normal(), r.normal(), r.normal());
          const Vec3 g = (g0 + d.sigma[0] * z).normalized();  // a zero sum is refused by the key's row: redrawn
          out.values.push_back(std::acos(std::clamp(g.dot(g0), -1.0, 1.0)) / kDeg);
          values.insert(values.end(), {g[0], g[1], g[2]});
        }
        continue;
      }
      std::array<double, 3> v{};
      if (d.distribution == Distribution::uniform_attitude) {
        Vec3 sigma;
        if (d.max_angle_deg >= 180.0) {
          sigma = shoemake_mrp(r);
        } else {
          const Vec3 nominal(d.nominal[0], d.nominal[1], d.nominal[2]);
          sigma = dcm_to_mrp(mrp_to_dcm(cone_mrp(r, d.max_angle_deg * kDeg)) * mrp_to_dcm(nominal));
        }
        v = {sigma[0], sigma[1], sigma[2]};
      } else {
        for (int i = 0; i < d.components; ++i) {
          if (d.distribution == Distribution::uniform) {
            v[i] = d.lo[i] + (d.hi[i] - d.lo[i]) * r.uniform();
            continue;
          }
          int tries = 0;
          do {
            if (++tries > kMaxRedraws)
              throw InputError(c.source + ":" + std::to_string(d.line) + ": dispersions." + d.path + ": run " +
                               std::to_string(run) + ": " + std::to_string(kMaxRedraws) +
                               " draws in a row fell outside [min, max]; widen them or reduce sigma");
            v[i] = d.mean[i] + d.sigma[i] * r.normal();
          } while (v[i] < d.lo[i] || v[i] > d.hi[i]);
        }
      }
      values.assign(v.begin(), v.begin() + d.components);
      out.values.insert(out.values.end(), values.begin(), values.end());
    }
    // The drawn values set on the nominal through the key table, then the reader's checks (the
    // plug-in was loaded with the nominal).
    try {
      ScenarioDraft draft = c.draft;
      for (std::size_t k = 0; k < c.dispersions.size(); ++k)
        set_scenario_key(draft, *find_scenario_key(c.dispersions[k].section, c.dispersions[k].key), drawn[k], c.source);
      out.scenario = scenario_from_draft(std::move(draft), c.source);
      use_run_noise(c, out.scenario, seed, run);
      return out;
    } catch (const InputError& e) {
      last_error = e.what();
    }
  }
  throw InputError(c.source + ": run " + std::to_string(run) + ": " + std::to_string(kMaxRedraws) +
                   " draws in a row gave an invalid scenario; the last: " + last_error);
}

}  // namespace marsadcs
