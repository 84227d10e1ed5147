#include "analysis/budget_metrics.hpp"

#include <algorithm>
#include <limits>

#include "analysis/number_format.hpp"
#include "engine/types.hpp"

namespace marsadcs {

BudgetMetrics budget_metrics(const Scenario& s, const std::vector<Sample>& samples, const std::vector<BudgetSample>& budget,
                             double lmo_period) {
  if (budget.size() != samples.size())
    throw InputError("the trajectory has " + std::to_string(budget.size()) + " budget rows for " +
                     std::to_string(samples.size()) + " samples");
  if (samples.size() < 2) throw InputError("the budgets need a run of two samples or more");
  BudgetMetrics m;
  m.power = s.power.has_value();
  m.link = s.link.has_value();
  m.science = s.science.has_value();
  m.duration_s = samples.back().t - samples.front().t;
  double E_in = 0.0, E_out = 0.0, t_link = 0.0, t_science = 0.0;
  m.min_soc = budget.front().soc;
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    const double h = samples[k + 1].t - samples[k].t;
    E_in += budget[k].P_in * h;
    E_out += budget[k].P_load * h;
    t_link += budget[k].link_up ? h : 0.0;
    t_science += budget[k].science ? h : 0.0;
  }
  for (const BudgetSample& b : budget) m.min_soc = std::min(m.min_soc, b.soc);
  const double per_orbit = lmo_period / m.duration_s, per_sol = kSolSeconds / m.duration_s;
  m.energy_in_Wh = E_in / 3600.0;
  m.energy_out_Wh = E_out / 3600.0;
  m.energy_in_per_orbit_Wh = m.energy_in_Wh * per_orbit;
  m.energy_out_per_orbit_Wh = m.energy_out_Wh * per_orbit;
  m.energy_margin = E_out > 0.0 ? E_in / E_out - 1.0 : std::numeric_limits<double>::infinity();
  m.spilled_Wh = budget.back().spilled / 3600.0;
  m.missing_Wh = budget.back().missing / 3600.0;
  m.link_minutes = t_link / 60.0;
  m.link_minutes_per_orbit = m.link_minutes * per_orbit;
  m.link_minutes_per_sol = m.link_minutes * per_sol;
  const double mbit = s.link ? s.link->rate * t_link / 1000.0 : 0.0;  // kbit/s x s / 1000
  m.data_mbit_per_orbit = mbit * per_orbit;
  m.data_mbit_per_sol = mbit * per_sol;
  m.science_minutes = t_science / 60.0;
  m.science_minutes_per_orbit = m.science_minutes * per_orbit;
  return m;
}

std::vector<MissionRow> budget_rows(const BudgetMetrics& m, const BudgetRequirements& r) {
  std::vector<MissionRow> rows;
  auto add = [&](const char* quantity, double value, const char* unit, int digits, const char* key,
                 const std::optional<double>* bound) {
    MissionRow row{quantity, value, unit, digits, key, bound ? *bound : std::nullopt, std::nullopt};
    if (row.requirement) row.pass = value >= *row.requirement;
    rows.push_back(std::move(row));
  };
  if (m.power) {
    add("Energy in per orbit", m.energy_in_per_orbit_Wh, "Wh", 2, "", nullptr);
    add("Energy out per orbit", m.energy_out_per_orbit_Wh, "Wh", 2, "", nullptr);
    add("Energy margin (in / out - 1)", m.energy_margin, "-", 3, "energy_margin", &r.energy_margin);
    add("Minimum state of charge", m.min_soc, "-", 3, "min_soc", &r.min_soc);
  }
  if (m.link) {
    add("Link time per orbit", m.link_minutes_per_orbit, "min", 1, "", nullptr);
    add("Link time per sol", m.link_minutes_per_sol, "min", 1, "link_minutes_per_sol", &r.link_minutes_per_sol);
    add("Data per orbit", m.data_mbit_per_orbit, "Mbit", 1, "", nullptr);
    add("Data per sol", m.data_mbit_per_sol, "Mbit", 1, "data_mbit_per_sol", &r.data_mbit_per_sol);
  }
  if (m.science)
    add("Science time per orbit", m.science_minutes_per_orbit, "min", 1, "science_minutes_per_orbit",
        &r.science_minutes_per_orbit);
  return rows;
}

bool any_row_missed(const std::vector<MissionRow>& rows) {
  return std::any_of(rows.begin(), rows.end(), [](const MissionRow& r) { return r.pass && !*r.pass; });
}

std::string mission_close_text(const std::vector<MissionRow>& rows) {
  int judged = 0, met = 0;
  std::string missed;
  for (const MissionRow& r : rows) {
    if (!r.pass) continue;
    ++judged;
    if (*r.pass) {
      ++met;
      continue;
    }
    missed += (missed.empty() ? "" : ", ") + r.key + " " + reader_number(r.value, r.digits) + " < " +
              reader_number(*r.requirement, r.digits);
  }
  if (judged == 0) return "";
  return "budgets: " + std::to_string(met) + " of " + std::to_string(judged) + " requirements met" +
         (missed.empty() ? "" : " (not met: " + missed + ")");
}

}  // namespace marsadcs
