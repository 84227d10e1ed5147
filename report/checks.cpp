#include "checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/dynamics.hpp"

namespace marsadcs {

namespace {

std::string fmt(const char* f, double a) {
  char b[96];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

std::string fmt2(const char* f, double a, double c) {
  char b[128];
  std::snprintf(b, sizeof b, f, a, c);
  return b;
}

bool close_rel(double a, double b, double rel) { return std::abs(a - b) <= rel * std::abs(b); }

CheckStatus pass_if(bool ok) { return ok ? CheckStatus::pass : CheckStatus::fail; }

}  // namespace

// Same value up to decimal round-off of a scenario file (1e-12 relative, absolute near 0).
static bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); }

bool has_paper_orbits(const Scenario& s) {
  const Scenario p = paper_scenario();
  auto same_orbit = [](const CircularOrbit& a, const CircularOrbit& b) {
    return same(a.radius, b.radius) && same(a.inclination, b.inclination) &&
           same(a.raan, b.raan) && same(a.theta0, b.theta0);
  };
  return same(s.mu, p.mu) && same_orbit(s.lmo, p.lmo) && same_orbit(s.gmo, p.gmo) &&
         same(s.modes.comm_angle, p.modes.comm_angle);
}

bool has_paper_control(const Scenario& s) {
  const Scenario p = paper_scenario();
  return same(s.inertia[0], p.inertia[0]) && same(s.inertia[1], p.inertia[1]) &&
         same(s.inertia[2], p.inertia[2]) && !s.control.K && !s.control.P &&
         same(s.control.decay_time, p.control.decay_time) &&
         same(s.control.damping, p.control.damping);
}

const char* check_status_name(CheckStatus s) {
  switch (s) {
    case CheckStatus::pass: return "pass";
    case CheckStatus::fail: return "FAIL";
    case CheckStatus::not_applicable: return "n/a";
  }
  return "?";
}

Check check_gain_design(const Scenario& s, const PdGains& gains) {
  const AxisResponse r = axis_response(s.inertia, gains);
  const double T_max = r.decay_time.maxCoeff(), xi_max = r.damping.maxCoeff();
  Check c;
  c.name = "Gains satisfy the design rule (Eq. 32-33)";
  c.measured = fmt2("max T_i = %.4f s, max xi_i = %.4f", T_max, xi_max);
  if (s.control.K || s.control.P) {
    c.requirement = "explicit gains in the scenario: design rule not used";
    c.status = CheckStatus::not_applicable;
    return c;
  }
  c.requirement = fmt2("max T_i = T_max = %.4g s and max xi_i = xi_max = %.4g", s.control.decay_time,
                       s.control.damping);
  // 1e-9 relative: the rule is closed-form, so only rounding (~1e-16) separates the two sides.
  c.status = pass_if(close_rel(T_max, s.control.decay_time, 1e-9) &&
                     close_rel(xi_max, s.control.damping, 1e-9));
  return c;
}

Check check_settling(const std::string& case_label, const CaseMetrics& m, double T_max) {
  Check c;
  const double target = 3.0 * T_max;
  c.name = case_label + " case settles near 3 T_max";
  // 25 %: 3 T is the linear first-order estimate (ln 20 = 3.0) of the slowest axis; the
  // nonlinear response from a large initial error and rate differs from it by tens of percent.
  c.requirement = fmt2("95 %% settling time within 25 %% of 3 T_max = %.1f s (%.1f ..", target,
                       0.75 * target) + fmt(" %.1f s)", 1.25 * target);
  if (!m.settling_time) {
    c.measured = "not settled by the end of the run";
    c.status = CheckStatus::fail;
    return c;
  }
  c.measured = fmt("%.1f s", *m.settling_time);
  c.status = pass_if(std::abs(*m.settling_time - target) <= 0.25 * target);
  return c;
}

Check check_switch_times(const std::vector<SwitchEvent>& events, bool applies,
                         const PaperValues& paper) {
  Check c;
  c.name = "Mission switch times match the paper";
  c.requirement = "located switch times within 1 s of 1917, 3056, 4066, 5469 s, modes "
                  "sun > nadir > gmo > nadir > sun";
  if (!applies) {
    c.requirement = "scenario orbits or mode rules differ from the paper's: no published times";
    c.measured = std::to_string(events.size()) + " switches";
    c.status = CheckStatus::not_applicable;
    return c;
  }
  double worst = 0.0;
  bool ok = events.size() == paper.switch_times.size();
  for (std::size_t k = 0; k < events.size() && k < paper.switch_times.size(); ++k) {
    worst = std::max(worst, std::abs(events[k].t_located - paper.switch_times[k]));
    ok = ok && events[k].to == paper.switch_to[k];
  }
  c.measured = std::to_string(events.size()) + " switches, largest difference " +
               fmt("%.3f s", worst);
  c.status = pass_if(ok && worst <= 1.0);
  return c;
}

Conservation conservation_drift(const std::vector<Sample>& free_samples, const Vec3& inertia) {
  Conservation c;
  if (free_samples.empty()) return c;
  auto state = [](const Sample& x) { return AttitudeState{x.sigma_BN, x.omega_BN_B}; };
  const Vec3 H0 = angular_momentum_N(state(free_samples.front()), inertia);
  const double T0 = kinetic_energy(state(free_samples.front()), inertia);
  for (const Sample& x : free_samples) {
    c.momentum_drift = std::max(
        c.momentum_drift, (angular_momentum_N(state(x), inertia) - H0).norm() / H0.norm());
    c.energy_drift =
        std::max(c.energy_drift, std::abs(kinetic_energy(state(x), inertia) - T0) / T0);
  }
  return c;
}

std::vector<Check> check_conservation(const Conservation& c, double tolerance) {
  const std::string req = fmt("largest relative drift over the run <= %.0e", tolerance);
  return {{"Torque-free angular momentum H_N conserved", req, fmt("%.2e", c.momentum_drift),
           pass_if(c.momentum_drift <= tolerance)},
          {"Torque-free kinetic energy T conserved", req, fmt("%.2e", c.energy_drift),
           pass_if(c.energy_drift <= tolerance)}};
}

Check check_finite(const std::vector<std::pair<std::string, const std::vector<Sample>*>>& cases) {
  Check c{"No non-finite value", "every number of every trajectory is finite", "", CheckStatus::pass};
  std::size_t n = 0;
  std::string bad;
  for (const auto& [name, samples] : cases) {
    n += samples->size();
    if (!all_finite(*samples)) bad += (bad.empty() ? "" : ", ") + name;
  }
  c.measured = bad.empty() ? std::to_string(n) + " samples in " + std::to_string(cases.size()) +
                                 " cases, all finite"
                           : "non-finite values in " + bad;
  c.status = pass_if(bad.empty());
  return c;
}

std::vector<SwitchComparison> compare_switches(const std::vector<SwitchEvent>& events,
                                               bool applies, const PaperValues& paper) {
  std::vector<SwitchComparison> rows;
  for (std::size_t k = 0; k < events.size(); ++k) {
    SwitchComparison r{events[k]};
    if (applies && k < paper.switch_times.size()) {
      r.has_paper = true;
      r.paper_time = paper.switch_times[k];
      r.difference = events[k].t_located - paper.switch_times[k];
    }
    rows.push_back(r);
  }
  return rows;
}

}  // namespace marsadcs
