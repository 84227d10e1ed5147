#include "mc/metrics.hpp"

#include "engine/demand.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/analysis.hpp"
#include "analysis/budget_metrics.hpp"
#include "analysis/environment_metrics.hpp"
#include "analysis/estimation_metrics.hpp"
#include "analysis/metrics.hpp"
#include "analysis/momentum_budget.hpp"
#include "analysis/wheel_metrics.hpp"
#include "engine/modes.hpp"
#include "mc/stats.hpp"

namespace marsadcs {

const std::vector<MetricInfo>& metric_table() {
  static const std::vector<MetricInfo> table = {
      {Metric::settle_s, "settle_s", "95 % settling time", "s", false,
       "time after which the pointing error stays within 5 % of its largest value, first acquisition"},
      {Metric::overshoot_pct, "overshoot_pct", "overshoot", "%", false,
       "largest opposite-sign excursion of a \u03c3_{B/R} axis, in % of the largest |\u03c3_{B/R}|, first acquisition"},
      {Metric::peak_u_Nm, "peak_u_Nm", "peak torque", "N m", false, "largest |u_{B,i}| over the run"},
      {Metric::max_rate_deg_s, "max_rate_deg_s", "largest body rate", "deg/s", false, "largest |\u03c9_{B/N}| over the run"},
      {Metric::final_error_deg, "final_error_deg", "final pointing error", "deg", false,
       "4 atan |\u03c3_{B/R}| at the last step"},
      {Metric::n_switches, "n_switches", "mode switches", "-", true, "number of mode switches in the mission"},
      {Metric::worst_slew_settle_s, "worst_slew_settle_s", "longest slew settling time", "s", true,
       "largest 95 % settling time of the slews after the mission's switches"},
      {Metric::in_spec_fraction, "in_spec_fraction", "time in spec", "-", false,
       "share of the counted time of every mode with [requirements.MODE] in which both bounds of the mode hold",
       Mode::none, true},
  };
  static const std::vector<MetricInfo> full = [] {
    std::vector<MetricInfo> t = table;
    for (Mode m : pointing_modes()) {
      const std::string mode = mode_name(m), label = mode_info(m).short_label;
      auto add = [&](ModeMetric k, const char* name, const std::string& l, const char* unit, const std::string& what) {
        t.push_back({mode_metric(m, k), mode + "_" + name, label + " " + l, unit, false, what + " in " + mode_info(m).label + ", after each switch's settle allowance", m, k != ModeMetric::counted_s});
      };
      add(ModeMetric::counted_s, "counted_s", "counted time", "s", "time counted");
      add(ModeMetric::accuracy_p99_deg, "accuracy_p99_deg", "pointing error p99", "deg", "time-weighted p99 of 4 atan |\u03c3_{B/R}|");
      add(ModeMetric::accuracy_fraction, "accuracy_fraction", "share within accuracy", "-", "share of the counted time with the pointing error within accuracy_deg");
      add(ModeMetric::stability_p99_deg_s, "stability_p99_deg_s", "rate error p99", "deg/s", "time-weighted p99 of |\u03c9_{B/R}|");
      add(ModeMetric::stability_fraction, "stability_fraction", "share within stability", "-", "share of the counted time with the rate error within stability_deg_s");
    }
    using N = MetricInfo::Needs;
    t.push_back({model_metric(ModelMetric::knowledge_p99_deg), "knowledge_p99_deg", "knowledge error p99", "deg",
                 false, "99th percentile over the samples of the attitude knowledge error |\u03b4\u03b8| (estimate against truth)",
                 Mode::none, false, N::estimator});
    t.push_back({model_metric(ModelMetric::nees_mean), "nees_mean", "mean NEES", "-", false,
                 "mean over the samples of the filter's normalised estimation error squared (6 when consistent)",
                 Mode::none, false, N::estimator});
    t.push_back({model_metric(ModelMetric::peak_wheel_speed_pct), "peak_wheel_speed_pct", "peak wheel speed", "%", false,
                 "largest |\u03a9_i| over the run, in % of wheels.max_speed", Mode::none, false, N::wheels});
    t.push_back({model_metric(ModelMetric::unloads), "unloads", "unloading phases", "-", false,
                 "number of momentum-unloading phases begun", Mode::none, false, N::momentum});
    t.push_back({model_metric(ModelMetric::propellant_g), "propellant_g", "propellant", "g", false,
                 "propellant the unloading thrusters used over the run", Mode::none, false, N::momentum});
    t.push_back({model_metric(ModelMetric::eclipse_s), "eclipse_s", "time in Mars' shadow", "s", false,
                 "time with the lit fraction below 1 (umbra and penumbra) over the run", Mode::none, false, N::environment});
    t.push_back({model_metric(ModelMetric::srp_momentum), "srp_momentum", "solar-pressure momentum", "N m s", false,
                 "|\u222b L_{srp} dt| in N over the run: the momentum solar pressure puts into the craft", Mode::none, false,
                 N::environment});
    t.push_back({model_metric(ModelMetric::blinded_s), "blinded_s", "star tracker blinded", "s", false,
                 "time without a star-tracker solution (Sun or Mars in an exclusion cone) over the run", Mode::none, false,
                 N::estimator});
    t.push_back({model_metric(ModelMetric::slew_time_s), "slew_time_s", "longest planned slew", "s", false,
                 "the longest planned slew flown ([guidance] slew = \"eigenaxis\"): a run of samples with the slew flag",
                 Mode::none, false, N::planned});
    // The budgets: each named as its [requirements.mission] key, a lower bound.
    t.push_back({model_metric(ModelMetric::min_soc), "min_soc", "minimum state of charge", "-", false,
                 "lowest state of charge of the battery over the run", Mode::none, false, N::power});
    t.push_back({model_metric(ModelMetric::energy_margin), "energy_margin", "energy margin", "-", false,
                 "array energy over load energy over the run, minus 1", Mode::none, false, N::power});
    t.push_back({model_metric(ModelMetric::link_minutes_per_sol), "link_minutes_per_sol", "link time per sol", "min", false,
                 "time the relay link is up, scaled to one sol", Mode::none, false, N::link});
    t.push_back({model_metric(ModelMetric::data_mbit_per_sol), "data_mbit_per_sol", "data per sol", "Mbit", false,
                 "link rate times the time up, scaled to one sol", Mode::none, false, N::link});
    t.push_back({model_metric(ModelMetric::science_minutes_per_orbit), "science_minutes_per_orbit",
                 "science time per orbit", "min", false, "time the sensor is on nadir, scaled to one LMO orbit",
                 Mode::none, false, N::science});
    t.push_back({model_metric(ModelMetric::momentum_margin), "momentum_margin", "momentum margin", "-", false,
                 "least margin over the run of |h_B| to the wheel array's envelope along h_B, 1 - |h_B| / extent",
                 Mode::none, false, N::budget});
    t.push_back({model_metric(ModelMetric::propellant_g_per_year), "propellant_g_per_year", "propellant per Mars year", "g",
                 false, "unloading propellant per Mars year extrapolated from the disturbances' secular rate",
                 Mode::none, false, N::budget});
    // The table is indexed by Metric (metric_info): row i must be Metric i.
    for (std::size_t i = 0; i < t.size(); ++i) MARSADCS_DEMAND(int(t[i].metric) == int(i), "metric table row i is Metric i");
    return t;
  }();
  return full;
}

Metric mode_metric(Mode m, ModeMetric k) {
  const auto& modes = pointing_modes();
  const auto pos = std::find(modes.begin(), modes.end(), m) - modes.begin();
  return Metric(int(Metric::in_spec_fraction) + 1 + int(pos) * kModeMetricCount + int(k));
}

MetricScope metric_scope(const Scenario& s) {
  const bool asked = s.requirements.momentum_margin || s.requirements.propellant_g_per_year;
  return {s.has_estimator(), s.wheels.has_value(), s.momentum.has_value(), s.environment.any(),
          s.power.has_value(), s.link.has_value(), s.science.has_value(), s.guidance.slew != SlewGuidance::Slew::step,
          s.wheels && s.environment.any() && asked};
}

Metric model_metric(ModelMetric k) {
  return Metric(int(Metric::in_spec_fraction) + 1 + int(pointing_modes().size()) * kModeMetricCount + int(k));
}

const MetricInfo& metric_info(Metric m) { return metric_table()[static_cast<int>(m)]; }

std::vector<Metric> case_metrics_list(Case c, const ModeBoundsSet& bounds, const MetricScope& scope) {
  const bool any = std::any_of(bounds.begin(), bounds.end(), [](const auto& b) { return b.has_value(); });
  std::vector<Metric> out;
  for (const MetricInfo& m : metric_table()) {
    if (m.mission_only && !c.mission) continue;
    if (m.metric == Metric::in_spec_fraction && !any) continue;
    if (m.mode != Mode::none && !bounds[std::size_t(m.mode)]) continue;
    using N = MetricInfo::Needs;
    if ((m.needs == N::estimator && !scope.estimator) || (m.needs == N::wheels && !scope.wheels) ||
        (m.needs == N::momentum && !scope.momentum) || (m.needs == N::environment && !scope.environment) ||
        (m.needs == N::power && !scope.power) || (m.needs == N::link && !scope.link) ||
        (m.needs == N::science && !scope.science) || (m.needs == N::planned && !scope.planned) ||
        (m.needs == N::budget && !scope.budget))
      continue;
    out.push_back(m.metric);
  }
  return out;
}

const MetricInfo* find_metric(const std::string& name) {
  for (const MetricInfo& m : metric_table())
    if (name == m.name) return &m;
  return nullptr;
}

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::ok: return "ok";
    case RunStatus::diverged: return "diverged";
    case RunStatus::failed: return "failed";
  }
  return "";
}

RunMetrics measure_run(Case c, const Trajectory& tr, const Scenario& s, const ModeBoundsSet& bounds) {
  const std::vector<Sample>& samples = tr.samples;
  const std::vector<SwitchEvent>& events = tr.events;
  RunMetrics r;
  auto set = [&](Metric m, std::optional<double> v) { r.value[static_cast<int>(m)] = v; };
  const CaseMetrics acq = window_metrics(samples, samples.front().t, acquisition_end(c, samples, events));
  set(Metric::settle_s, acq.settling_time);
  set(Metric::overshoot_pct, 100.0 * acq.peak_overshoot);
  double peak_u = 0.0, rate2 = 0.0;
  for (const Sample& x : samples) {
    peak_u = std::max(peak_u, x.u_B.cwiseAbs().maxCoeff());
    rate2 = std::max(rate2, x.omega_BN_B.squaredNorm());
  }
  set(Metric::peak_u_Nm, peak_u);
  set(Metric::max_rate_deg_s, std::sqrt(rate2) / kDeg);
  set(Metric::final_error_deg, pointing_error_deg(samples.back()));
  if (!tr.estimates.empty()) {
    const EstimationMetrics em = estimation_metrics(samples, tr.estimates);
    set(model_metric(ModelMetric::knowledge_p99_deg), em.knowledge_p99_deg);
    set(model_metric(ModelMetric::nees_mean), em.nees_mean);
    set(model_metric(ModelMetric::blinded_s), em.outage_total_s);
  }
  if (tr.planned) {
    // Each sample's flag holds until the next sample.
    double longest = 0.0, start = 0.0;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const bool on = samples[k].slew, was = k > 0 && samples[k - 1].slew;
      if (on && !was) start = samples[k].t;
      if (!on && was) longest = std::max(longest, samples[k].t - start);
    }
    if (!samples.empty() && samples.back().slew) longest = std::max(longest, samples.back().t - start);
    set(model_metric(ModelMetric::slew_time_s), longest);
  }
  if (s.wheels && tr.wheels.size() == samples.size()) {
    const WheelMetrics wm = wheel_metrics(samples, tr.wheels, *s.wheels, s.momentum ? &*s.momentum : nullptr);
    set(model_metric(ModelMetric::peak_wheel_speed_pct), wm.peak_speed_pct);
    if (s.momentum) {
      set(model_metric(ModelMetric::unloads), double(wm.unloads));
      set(model_metric(ModelMetric::propellant_g), wm.propellant_g);
    }
  }
  if (!tr.environment.empty()) {
    const EnvironmentMetrics envm = environment_metrics(samples, tr.environment);
    set(model_metric(ModelMetric::eclipse_s), envm.shadow_s);
    set(model_metric(ModelMetric::srp_momentum), envm.source[std::size_t(DisturbanceSource::solar_pressure)].secular_Nms);
  }
  if (!tr.budget.empty()) {
    const BudgetMetrics bm = budget_metrics(s, samples, tr.budget, circular_period(s.lmo, s.mu));
    if (bm.power) {
      set(model_metric(ModelMetric::min_soc), bm.min_soc);
      // No loads: no margin to speak of (infinite), not a number runs.csv can hold.
      if (std::isfinite(bm.energy_margin)) set(model_metric(ModelMetric::energy_margin), bm.energy_margin);
    }
    if (bm.link) {
      set(model_metric(ModelMetric::link_minutes_per_sol), bm.link_minutes_per_sol);
      set(model_metric(ModelMetric::data_mbit_per_sol), bm.data_mbit_per_sol);
    }
    if (bm.science) set(model_metric(ModelMetric::science_minutes_per_orbit), bm.science_minutes_per_orbit);
  }
  if (metric_scope(s).budget && !c.is_free() && tr.wheels.size() == samples.size() &&
      tr.environment.size() == samples.size() && samples.size() >= 2) {
    const MomentumBudget b = momentum_budget(s, tr);
    set(model_metric(ModelMetric::momentum_margin), b.margin);
    if (s.momentum) set(model_metric(ModelMetric::propellant_g_per_year), b.propellant_g_per_year);
  }
  if (c.mission) {
    set(Metric::n_switches, double(events.size()));
    std::optional<double> worst;
    const auto slews = slew_metrics(samples, events);
    for (const SlewMetrics& s : slews) {
      if (!s.metrics.settling_time) {
        worst.reset();
        break;
      }
      worst = std::max(worst.value_or(0.0), *s.metrics.settling_time);
    }
    set(Metric::worst_slew_settle_s, worst);
  }
  if (std::any_of(bounds.begin(), bounds.end(), [](const auto& b) { return b.has_value(); })) {
    const ModeRequirementMetrics mr = mode_requirement_metrics(samples, bounds);
    set(Metric::in_spec_fraction, mr.in_spec_fraction);
    for (Mode m : pointing_modes()) {
      if (!bounds[std::size_t(m)]) continue;
      const PointingStats& st = mr.modes[std::size_t(m)];
      set(mode_metric(m, ModeMetric::counted_s), st.counted_s);
      set(mode_metric(m, ModeMetric::accuracy_p99_deg), st.accuracy_p99_deg);
      set(mode_metric(m, ModeMetric::accuracy_fraction), st.accuracy_fraction);
      set(mode_metric(m, ModeMetric::stability_p99_deg_s), st.stability_p99_deg_s);
      set(mode_metric(m, ModeMetric::stability_fraction), st.stability_fraction);
    }
  }
  return r;
}

}  // namespace marsadcs
