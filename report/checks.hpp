#pragma once
/// Verification of a run against the design rule, the paper and physics, each check with the
/// measured value, and the paper comparisons (switch times, per-axis response of Eq. 31).
#include <string>
#include <vector>

#include "engine/simulate.hpp"
#include "report/metrics.hpp"

namespace marsadcs {

/// The paper's published values (section X-XI, docs/paper-errata.md "Expected results").
struct PaperValues {
  std::vector<double> switch_times{1917.0, 3056.0, 4066.0, 5469.0};  // [s]
  std::vector<Mode> switch_to{Mode::nadir, Mode::gmo, Mode::nadir, Mode::sun};
  Vec3 decay_time{120.0, 60.0, 90.0};             // T_i [s]
  Vec3 damping{0.7071, 1.0, 0.8165};              // xi_i [-], as printed (4 decimals)
  double settling = 360.0;                        // 3 T_max [s]
  double slew = 400.0;                            // "~400 s slew following each" switch [s]
};

/// True when the scenario has the paper's orbits and mode rules (the switch times depend on
/// these alone), so the paper's switch times apply.
bool has_paper_orbits(const Scenario& s);
/// True when the scenario has the paper's inertia and design rule (so Eq. 31's values apply).
bool has_paper_control(const Scenario& s);

enum class CheckStatus { pass, fail, not_applicable };
const char* check_status_name(CheckStatus s);  // "pass", "FAIL", "n/a"

struct Check {
  std::string name;         // what is checked
  std::string requirement;  // the criterion, with units
  std::string measured;     // the measured value, with units
  CheckStatus status = CheckStatus::fail;
};

/// Largest per-axis decay time equals T_max and largest damping ratio equals xi_max (the design
/// rule of Eq. 32-33), to 1e-9 relative. n/a when explicit gains override the rule.
Check check_gain_design(const Scenario& s, const PdGains& gains);

/// The 95 % settling time of one single-mode case lies within 25 % of 3 T_max.
Check check_settling(const std::string& case_label, const CaseMetrics& m, double T_max);

/// Every located switch time within 1 s of the paper's, in the paper's order and modes.
Check check_switch_times(const std::vector<SwitchEvent>& events, bool applies,
                         const PaperValues& paper = {});

/// Torque-free case: relative drift of |H_N - H_N(0)| / |H_N(0)| and |T - T(0)| / T(0).
struct Conservation {
  double momentum_drift = 0.0;  // [-]
  double energy_drift = 0.0;    // [-]
};
Conservation conservation_drift(const std::vector<Sample>& free_samples, const Vec3& inertia);
std::vector<Check> check_conservation(const Conservation& c, double tolerance);

/// Every number of every trajectory finite.
Check check_finite(const std::vector<std::pair<std::string, const std::vector<Sample>*>>& cases);

/// One row of the switch comparison: the k-th located switch beside the paper's k-th time.
struct SwitchComparison {
  SwitchEvent event;
  bool has_paper = false;
  double paper_time = 0.0;  // [s]
  double difference = 0.0;  // located - paper [s]
};
std::vector<SwitchComparison> compare_switches(const std::vector<SwitchEvent>& events,
                                               bool applies, const PaperValues& paper = {});

}  // namespace marsadcs
