#include "analysis/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/number_format.hpp"
#include "io/scenario_toml.hpp"
#include "io/trajectory_csv.hpp"

namespace marsadcs {

namespace {

// Every value the report derives from the scenario and the trajectories, by name, for the
// "no non-finite value" check (an extreme but valid scenario can overflow one of them).
std::vector<std::pair<std::string, double>> derived_values(const RunAnalysis& a) {
  std::vector<std::pair<std::string, double>> v = {
      {"P", a.gains.P}, {"K", a.gains.K}, {"LMO period", a.lmo_period}, {"GMO period", a.gmo_period},
      {"torque-free momentum drift", a.conservation.momentum_drift},
      {"torque-free energy drift", a.conservation.energy_drift}};
  for (int i = 0; i < 3; ++i) {
    const std::string axis = std::to_string(i + 1);
    v.insert(v.end(), {{"T_" + axis, a.axes.decay_time[i]},
                       {"xi_" + axis, a.axes.damping[i]},
                       {"omega_n," + axis, a.axes.natural_frequency[i]}});
  }
  auto add_metrics = [&](const std::string& what, const CaseMetrics& m) {
    v.insert(v.end(), {{what + " settling time", m.settling_time.value_or(0.0)},
                       {what + " initial error", m.initial_error_deg},
                       {what + " peak error", m.peak_error_deg},
                       {what + " overshoot", m.peak_overshoot},
                       {what + " peak torque", m.peak_torque.maxCoeff()},
                       {what + " final error", m.final_error_deg},
                       {what + " final rate error", m.final_rate_error_deg_s},
                       {what + " peak disturbance torque", m.peak_disturbance.maxCoeff()},
                       {what + " steady-state error", m.steady_error_deg.value_or(0.0)}});
  };
  for (const auto& [c, ca] : a.cases) {
    add_metrics(case_name(c), ca.metrics);
    if (ca.wheel)
      v.insert(v.end(), {{std::string(case_name(c)) + " peak wheel speed", ca.wheel->peak_speed_pct},
                         {std::string(case_name(c)) + " time saturated", ca.wheel->saturated_s},
                         {std::string(case_name(c)) + " propellant", ca.wheel->propellant_g}});
  }
  for (std::size_t k = 0; k < a.slews.size(); ++k) add_metrics("slew " + std::to_string(k + 1), a.slews[k].metrics);
  return v;
}

}  // namespace

std::vector<KeyFrame> key_frames(Case c, const std::vector<Sample>& samples, const std::vector<SwitchEvent>& events,
                                 const ModeBoundsSet& bounds) {
  if (samples.empty()) return {};
  // The slew shown: the initial acquisition, or the mission's first switch.
  // The mission's window ends before the second switch's step (as in the report's slew table):
  // that step already has the next slew's large error.
  double t0 = samples.front().t;
  double t1 = samples.back().t;
  const std::vector<SlewMetrics> slews =
      c.mission ? slew_metrics(samples, events) : std::vector<SlewMetrics>{};
  if (!slews.empty()) {
    t0 = slews[0].event.t_step;
    t1 = slews[0].metrics.t_end;
  }
  const auto first = std::lower_bound(samples.begin(), samples.end(), t0, [](const Sample& x, double t) { return x.t < t; });
  // The mission's slew ends at the next switch's step (excluded: it has the next slew's error).
  const auto last = slews.empty() ? samples.end()
                                  : std::lower_bound(first, samples.end(), t1, [](const Sample& x, double t) { return x.t < t; });
  const Mode mode = first == samples.end() ? Mode::none : first->mode;
  const std::optional<ModeBounds>& b = bounds[std::size_t(mode)];
  const std::optional<double> settle =
      b ? settle_time(std::span<const Sample>(&*first, std::size_t(last - first)), t0, *b) : std::nullopt;
  const double settled = settle ? t0 + *settle : t1;
  const double mid = 0.5 * (t0 + settled);
  const bool initial = !c.mission || events.empty();
  std::string label;
  if (!b) {
    label = "End of the window";
  } else {
    char within_text[96];
    std::snprintf(within_text, sizeof within_text, "%g deg and %g deg/s", b->accuracy_deg, b->stability_deg_s);
    const std::string within = within_text;
    label = settle ? std::string(initial ? "Settled" : "Settled after the first switch") + " (within " + within + ")"
                   : "Not settled within " + within + " by " + reader_number(t1 - t0, 0) + " s" +
                         (initial ? "" : " after the first switch");
  }
  return {{"start.png", "Start", samples.front().t},
          {"mid_slew.png", initial ? "Mid-slew" : "Mid-slew after the first switch", mid},
          {"settled.png", label, settled}};
}

RunAnalysis analyse(const Scenario& s, std::map<Case, std::vector<Sample>> trajectories,
                    std::vector<SwitchEvent> events, std::map<Case, std::vector<EstimateSample>> estimates,
                    std::map<Case, std::vector<WheelSample>> wheels,
                    std::map<Case, std::vector<EnvironmentSample>> environment,
                    std::map<Case, std::vector<BudgetSample>> budget) {
  RunAnalysis a;
  a.scenario = s;
  a.gains = scenario_gains(s);
  a.axes = axis_response(s.inertia, a.gains);
  a.T_max = a.axes.decay_time.maxCoeff();
  a.lmo_period = circular_period(s.lmo, s.mu);
  a.gmo_period = circular_period(s.gmo, s.mu);
  a.paper_orbits = has_paper_orbits(s);
  a.paper_control = has_paper_control(s);
  a.events = std::move(events);
  const DisturbanceModel disturbance{&a.scenario, a.T_max};
  for (auto& [c, samples] : trajectories) {
    CaseAnalysis ca;
    ca.kase = c;
    ca.samples = std::move(samples);
    if (ca.samples.empty()) throw InputError(std::string(case_name(c)) + ": empty trajectory");
    // Mission: the initial acquisition, up to the first switch.
    // The torque-free case stays torque-free: no environment in it.
    ca.metrics = window_metrics(ca.samples, ca.samples.front().t, acquisition_end(c, ca.samples, a.events),
                                c.is_free() ? DisturbanceModel{} : disturbance);
    ca.key_frames = key_frames(c, ca.samples, c.mission ? a.events : std::vector<SwitchEvent>{},
                               s.requirements.run_bounds());
    if (auto e = estimates.find(c); e != estimates.end() && !e->second.empty()) {
      if (e->second.size() != ca.samples.size())
        throw InputError(std::string(case_name(c)) + ": " + std::to_string(e->second.size()) + " estimates for " +
                         std::to_string(ca.samples.size()) + " samples");
      ca.estimates = std::move(e->second);
      ca.estimation = estimation_metrics(ca.samples, ca.estimates);
    }
    if (auto w = wheels.find(c); s.wheels && w != wheels.end() && !w->second.empty()) {
      // The torque-free case never unloads (its couple would be external).
      ca.wheel = wheel_metrics(ca.samples, w->second, *s.wheels, s.momentum && !c.is_free() ? &*s.momentum : nullptr);
      ca.wheels = std::move(w->second);
      ca.unloading = unloading_phases(ca.samples, ca.wheels);
    }
    if (auto e = environment.find(c); e != environment.end() && !e->second.empty()) {
      ca.environment_metrics = environment_metrics(ca.samples, e->second);  // checks one row per sample
      ca.environment = std::move(e->second);
    }
    if (auto b = budget.find(c); s.has_budgets() && b != budget.end() && !b->second.empty()) {
      ca.budget_metrics = budget_metrics(s, ca.samples, b->second, a.lmo_period);  // checks one row per sample
      ca.budget = std::move(b->second);
    }
    if (s.wheels && !c.is_free() && !ca.wheels.empty() && !ca.environment.empty() && ca.samples.size() >= 2)
      ca.momentum_budget = momentum_budget(s, ca.samples, ca.wheels, ca.environment);
    if (!c.is_free()) ca.windows = mode_requirement_metrics(ca.samples, s.requirements.run_bounds());
    if (!ca.estimates.empty() && s.sensors)
      ca.verdicts = estimation_verdicts(ca.samples, ca.estimates, ca.windows.windows, *s.sensors);
    a.cases.emplace(c, std::move(ca));
  }
  {
    const auto found = [&](Case c) { auto it = a.cases.find(c); return it == a.cases.end() ? nullptr : &it->second.windows; };
    std::array<const ModeRequirementMetrics*, kModeCount> singles{};
    for (Mode m : pointing_modes()) singles[std::size_t(m)] = found(Case::single(m));
    a.verdicts = run_verdicts(s.requirements, found(Case::full_mission()), singles);
  }
  // The mission's budgets, else (a single case analysed alone, as from Python) that case's.
  const auto closing = a.cases.count(Case::full_mission()) ? a.cases.find(Case::full_mission())
                       : a.cases.size() == 1                ? a.cases.begin()
                                                            : a.cases.end();
  if (closing != a.cases.end() && closing->second.budget_metrics)
    a.mission_close = budget_rows(*closing->second.budget_metrics, s.requirements.budget);
  // The momentum budget's rows join the same table ("Does the mission close").
  if (closing != a.cases.end() && closing->second.momentum_budget)
    for (const BudgetRow& r : momentum_budget_rows(*closing->second.momentum_budget, s.requirements))
      a.mission_close.push_back({r.quantity, r.value, r.unit, r.unit == "s" ? 0 : 3, r.key, r.requirement,
                                 r.requirement ? std::optional<bool>(r.pass()) : std::nullopt, r.at_least});
  if (a.cases.count(Case::full_mission())) a.slews = slew_metrics(a.cases[Case::full_mission()].samples, a.events, disturbance);
  a.switches = compare_switches(a.events, a.paper_orbits, a.paper);

  // Verification checks, in the order the report lists them.
  a.checks.push_back(check_gain_design(s, a.gains));
  for (Mode m : pointing_modes())
    if (auto it = a.cases.find(Case::single(m)); it != a.cases.end())
      a.checks.push_back(check_settling(mode_info(m).short_label, it->second.metrics, a.T_max));
  if (auto it = a.cases.find(Case::full_mission()); it != a.cases.end())
    a.checks.push_back(check_switch_times(a.events, a.paper_orbits, a.paper, it->second.samples.back().t));
  if (a.cases.count(Case::free())) {
    const CaseAnalysis& free = a.cases[Case::free()];
    a.conservation = free.wheel ? conservation_drift(free.samples, free.wheels, *s.wheels, s.inertia)
                                : conservation_drift(free.samples, s.inertia);
    for (Check& c : check_conservation(a.conservation, kConservationTolerance)) a.checks.push_back(c);
  }
  std::vector<std::pair<std::string, const std::vector<Sample>*>> all;
  for (auto& [c, ca] : a.cases) all.emplace_back(case_name(c), &ca.samples);
  a.checks.push_back(check_finite(all, derived_values(a)));
  return a;
}

double acquisition_end(Case c, const std::vector<Sample>& samples, const std::vector<SwitchEvent>& events) {
  return c.mission && !events.empty() ? std::nextafter(events.front().t_step, -1e300) : samples.back().t;
}

RunAnalysis analyse_run(const std::string& dir) {
  const RunLayout L{dir};
  const Scenario s = load_recorded_scenario(L.path(RunLayout::scenario()));  // runs no plug-in
  std::map<Case, std::vector<Sample>> trajectories;
  std::map<Case, std::vector<EstimateSample>> estimates;
  std::map<Case, std::vector<WheelSample>> wheels;
  std::map<Case, std::vector<EnvironmentSample>> environment;
  std::map<Case, std::vector<BudgetSample>> budget;
  for (Case c : all_cases()) {
    Trajectory tr = read_trajectory(L.path(RunLayout::csv(c)));
    trajectories[c] = std::move(tr.samples);
    estimates[c] = std::move(tr.estimates);
    wheels[c] = std::move(tr.wheels);
    environment[c] = std::move(tr.environment);
    budget[c] = std::move(tr.budget);
  }
  RunAnalysis a = analyse(s, std::move(trajectories), read_events_csv(L.path(RunLayout::events())), std::move(estimates),
                          std::move(wheels), std::move(environment), std::move(budget));
  a.dir = dir;
  return a;
}

}  // namespace marsadcs
