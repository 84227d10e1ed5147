#include "analysis/verdicts.hpp"

#include <algorithm>
#include <cstdio>

namespace marsadcs {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::met: return "met";
    case Verdict::not_met: return "not met";
    case Verdict::not_exercised: return "not exercised";
  }
  return "?";
}

namespace {

std::optional<double> minus(const std::optional<double>& a, double b) {
  return a ? std::optional<double>(*a - b) : std::nullopt;
}

std::string percent(double f) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f %%", 100.0 * f);
  return buf;
}

std::string number(double x, const char* fmt) {
  char buf[48];
  std::snprintf(buf, sizeof buf, fmt, x);
  return buf;
}

// The reasons a share misses its fraction, as "pointing within 1 deg 93.2 % of the mission's
// counted time (required 99.0 %)".
void judge_share(const std::optional<double>& share, double required, const std::string& what, const std::string& where,
                 std::vector<std::string>& why) {
  if (share && *share < required)
    why.push_back(what + " " + percent(*share) + " of " + where + " (required " + percent(required) + ")");
}

}  // namespace

std::optional<double> ModeVerdict::accuracy_margin() const { return minus(mission.accuracy_fraction, bounds.accuracy_fraction); }
std::optional<double> ModeVerdict::stability_margin() const { return minus(mission.stability_fraction, bounds.accuracy_fraction); }
std::optional<double> ModeVerdict::settle_margin_s() const {
  if (!windows) return std::nullopt;
  if (not_settled || !worst_settle_s) return std::nullopt;
  return bounds.settle_allowance_s - *worst_settle_s;
}

bool RunVerdicts::any_missed() const {
  return mission.verdict == Verdict::not_met ||
         std::any_of(modes.begin(), modes.end(), [](const ModeVerdict& v) { return v.verdict == Verdict::not_met; });
}

std::string verdicts_text(const RunVerdicts& v) {
  int met = 0, judged = 0;
  std::string missed;
  for (const ModeVerdict& m : v.modes) {
    if (m.verdict == Verdict::not_exercised) continue;
    ++judged;
    if (m.verdict == Verdict::met) ++met;
    else missed += std::string("; ") + mode_name(m.mode) + " not met: " + m.reason;
  }
  std::string out = "requirements: " + std::to_string(met) + " of " + std::to_string(judged) + " exercised modes met";
  if (v.mission.in_spec_fraction)
    out += ", mission in spec " + percent(*v.mission.in_spec_fraction) + " (required " + percent(v.mission.bound) + ")" +
           (v.mission.verdict == Verdict::not_met ? " not met" : "");
  return out + missed;
}

RunVerdicts run_verdicts(const Requirements& requirements, const ModeRequirementMetrics* mission,
                         const std::array<const ModeRequirementMetrics*, kModeCount>& singles) {
  RunVerdicts out;
  const ModeBoundsSet bounds = requirements.run_bounds();
  for (Mode m : pointing_modes()) {
    ModeVerdict v;
    v.mode = m;
    v.bounds = *bounds[std::size_t(m)];
    v.from_file = requirements.given[std::size_t(m)].has_value();
    if (mission) v.mission = mission->modes[std::size_t(m)];
    if (const ModeRequirementMetrics* single = singles[std::size_t(m)]; single && !single->windows.empty()) {
      v.acquisition_run = true;
      v.acquisition_settle_s = single->windows.front().settle_s;
      v.acquisition_end_s = single->windows.front().t_end - single->windows.front().t_switch;
    }
    std::vector<std::string> why;
    // Settling: every window at least the allowance long (shorter ones end before it is due).
    if (mission)
      for (const ModeWindow& w : mission->windows) {
        if (w.mode != m || w.t_end - w.t_switch < v.bounds.settle_allowance_s) continue;
        ++v.windows;
        if (!w.settle_s || *w.settle_s > v.bounds.settle_allowance_s) {
          ++v.not_settled;
          why.push_back((w.settle_s ? "settled only " + number(*w.settle_s, "%.0f") + " s after"
                                    : std::string("not settled by the end of the window after")) +
                        " the switch at " + number(w.t_switch, "%.0f") + " s (allowance " +
                        number(v.bounds.settle_allowance_s, "%.0f") + " s)");
        }
        if (w.settle_s) v.worst_settle_s = std::max(v.worst_settle_s.value_or(0.0), *w.settle_s);
      }
    const std::string acc = "pointing error within " + number(v.bounds.accuracy_deg, "%g") + " deg";
    const std::string stab = "rate error within " + number(v.bounds.stability_deg_s, "%g") + " deg/s";
    judge_share(v.mission.accuracy_fraction, v.bounds.accuracy_fraction, acc, "the mission's counted time", why);
    judge_share(v.mission.stability_fraction, v.bounds.accuracy_fraction, stab, "the mission's counted time", why);
    const bool exercised = v.windows > 0 || v.mission.exercised();
    v.verdict = !exercised ? Verdict::not_exercised : why.empty() ? Verdict::met : Verdict::not_met;
    for (const std::string& w : why) v.reason += (v.reason.empty() ? "" : "; ") + w;
    out.modes.push_back(std::move(v));
  }
  out.mission.bound = requirements.run_in_spec_fraction();
  out.mission.from_file = requirements.in_spec_fraction.has_value();
  if (mission) out.mission.in_spec_fraction = mission->in_spec_fraction;
  out.mission.verdict = !out.mission.in_spec_fraction ? Verdict::not_exercised
                        : *out.mission.in_spec_fraction >= out.mission.bound ? Verdict::met
                                                                              : Verdict::not_met;
  return out;
}

}  // namespace marsadcs
