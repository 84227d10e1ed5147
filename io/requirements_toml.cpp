#include "io/requirements_toml.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "engine/types.hpp"
#include "io/scenario_toml.hpp"

namespace marsadcs {

namespace {

[[noreturn]] void fail(const std::string& source, const toml::node& n, const std::string& msg) {
  std::ostringstream os;
  os << source;
  if (n.source().begin.line > 0) os << ":" << n.source().begin.line;
  os << ": " << msg;
  throw InputError(os.str());
}

double number(const std::string& source, const toml::node& n, const std::string& key) {
  if (n.is_integer()) return static_cast<double>(*n.value<std::int64_t>());
  if (n.is_floating_point() && std::isfinite(*n.value<double>())) return *n.value<double>();
  fail(source, n, key + ": must be a finite number");
}

std::string list_text() {
  std::string list;
  for (const char* k : kModeRequirementKeys) list += std::string(list.empty() ? "" : ", ") + k;
  return list;
}

ModeBounds read_mode(const std::string& source, Mode mode, const toml::node& node) {
  const std::string name = "requirements." + std::string(mode_name(mode));
  const toml::table* t = node.as_table();
  if (!t) fail(source, node, name + ": must be a table [" + name + "] (keys " + list_text() + ")");
  ModeBounds b = default_mode_bounds(mode);
  for (auto&& [k, v] : *t) {
    const std::string kk(k.str());
    const std::string full = name + "." + kk;
    double* field = kk == "settle_allowance_s"  ? &b.settle_allowance_s
                    : kk == "accuracy_deg"      ? &b.accuracy_deg
                    : kk == "accuracy_fraction" ? &b.accuracy_fraction
                    : kk == "stability_deg_s"   ? &b.stability_deg_s
                                                : nullptr;
    if (!field)
      fail(source, v,
           name + ": unknown key '" + kk + "'" +
               did_you_mean(kk, std::vector<std::string>(std::begin(kModeRequirementKeys), std::end(kModeRequirementKeys))) +
               "; allowed: " + list_text());
    *field = number(source, v, full);
    if (kk == "settle_allowance_s" && *field < 0) fail(source, v, full + ": must be >= 0 s");
    if ((kk == "accuracy_deg" || kk == "stability_deg_s") && !(*field > 0)) fail(source, v, full + ": must be > 0");
    if (kk == "accuracy_fraction" && !(*field > 0 && *field <= 1)) fail(source, v, full + ": must be in (0, 1]");
  }
  return b;
}

// The shortest text that reads back to the same double (a TOML float).
std::string float_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v + 0.0);
  std::string t(buf, r.ptr);
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}

}  // namespace

bool is_requirement_table(const std::string& key) {
  if (key == "mission") return true;
  for (Mode m : pointing_modes())
    if (key == mode_name(m)) return true;
  return false;
}

std::string requirement_tables_text() {
  std::string list;
  for (Mode m : pointing_modes()) list += std::string(list.empty() ? "" : ", ") + "[requirements." + mode_name(m) + "]";
  return list + ", [requirements.mission]";
}

Requirements read_requirements(const toml::table& root, const std::string& source) {
  Requirements r;
  const toml::node* req = root.get("requirements");
  if (!req) return r;
  const toml::table* t = req->as_table();
  if (!t) fail(source, *req, "requirements: must be a table [requirements]");
  const toml::node* mission = nullptr;
  for (auto&& [k, node] : *t) {
    const std::string key(k.str());
    if (key == "mission") {
      mission = &node;
    } else if (is_requirement_table(key)) {
      const Mode m = mode_from_name(key);
      r.given[std::size_t(m)] = read_mode(source, m, node);
      r.lines[std::size_t(m)] = int(node.source().begin.line);
    }
  }
  if (mission) {
    const toml::table* mt = mission->as_table();
    if (!mt) fail(source, *mission, "requirements.mission: must be a table [requirements.mission] (key in_spec_fraction)");
    std::vector<std::string> allowed{"in_spec_fraction", "momentum_margin", "propellant_g_per_year"};
    std::string allowed_text = "in_spec_fraction, momentum_margin, propellant_g_per_year";
    for (const BudgetRequirementKey& b : budget_requirement_keys()) {
      allowed.emplace_back(b.key);
      allowed_text += std::string(", ") + b.key;
    }
    for (auto&& [k, v] : *mt) {
      const std::string kk(k.str());
      if (kk == "momentum_margin") {
        const double f = number(source, v, "requirements.mission.momentum_margin");
        if (!(f >= 0 && f < 1))
          fail(source, v, "requirements.mission.momentum_margin: must be in [0, 1) (the least share of the wheels' envelope left free)");
        r.momentum_margin = f;
        r.momentum_margin_line = int(v.source().begin.line);
        continue;
      }
      if (kk == "propellant_g_per_year") {
        const double g = number(source, v, "requirements.mission.propellant_g_per_year");
        if (!(g > 0 && std::isfinite(g)))
          fail(source, v, "requirements.mission.propellant_g_per_year: must be a positive number of grams per Mars year");
        r.propellant_g_per_year = g;
        r.propellant_line = int(v.source().begin.line);
        continue;
      }
      const BudgetRequirementKey* budget = nullptr;
      for (const BudgetRequirementKey& b : budget_requirement_keys())
        if (kk == b.key) budget = &b;
      if (budget) {
        const std::string name = "requirements.mission." + kk;
        const double x = number(source, v, name.c_str());
        if (!(x > budget->lo && x <= budget->hi))
          fail(source, v, name + ": must be " + (budget->lo < -0.5 ? "> -1" : ">= 0") +
                              (budget->hi == 1.0 ? " and <= 1" : "") + ", got " + float_text(x));
        r.budget.*budget->field = x;
        continue;
      }
      if (kk != "in_spec_fraction")
        fail(source, v, "requirements.mission: unknown key '" + kk + "'" + did_you_mean(kk, allowed) +
                            "; allowed: " + allowed_text);
      if (std::none_of(r.given.begin(), r.given.end(), [](const auto& b) { return b.has_value(); }))
        fail(source, v, "requirements.mission.in_spec_fraction: in spec means within the bounds of a mode; add at least one "
                        "[requirements.MODE] table (" + requirement_tables_text() + ")");
      const double f = number(source, v, "requirements.mission.in_spec_fraction");
      if (!(f > 0 && f <= 1)) fail(source, v, "requirements.mission.in_spec_fraction: must be in (0, 1]");
      r.in_spec_fraction = f;
      r.mission_line = int(v.source().begin.line);
    }
  }
  return r;
}

std::string requirements_to_toml(const Requirements& r) {
  std::ostringstream os;
  for (Mode m : pointing_modes())
    if (const auto& b = r.given[std::size_t(m)])
      os << "\n[requirements." << mode_name(m) << "]\nsettle_allowance_s = " << float_text(b->settle_allowance_s)
         << "\naccuracy_deg = " << float_text(b->accuracy_deg) << "\naccuracy_fraction = " << float_text(b->accuracy_fraction)
         << "\nstability_deg_s = " << float_text(b->stability_deg_s) << "\n";
  bool budget = r.momentum_margin || r.propellant_g_per_year;
  for (const BudgetRequirementKey& b : budget_requirement_keys()) budget = budget || (r.budget.*b.field).has_value();
  if (r.in_spec_fraction || budget) os << "\n[requirements.mission]\n";
  if (r.in_spec_fraction) os << "in_spec_fraction = " << float_text(*r.in_spec_fraction) << "\n";
  for (const BudgetRequirementKey& b : budget_requirement_keys())
    if (const std::optional<double>& x = r.budget.*b.field) os << b.key << " = " << float_text(*x) << "\n";
  if (r.momentum_margin) os << "momentum_margin = " << float_text(*r.momentum_margin) << "\n";
  if (r.propellant_g_per_year) os << "propellant_g_per_year = " << float_text(*r.propellant_g_per_year) << "\n";
  return os.str();
}

}  // namespace marsadcs
