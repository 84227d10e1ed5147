#pragma once
/// Verification of a run against the design rule, the paper and physics, each check with the
/// measured value, and the paper comparisons (switch times, per-axis response of Eq. 31).
#include <cmath>
#include <string>
#include <vector>

#include "engine/simulate.hpp"
#include "analysis/metrics.hpp"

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

/// The 95 % settling time of one single-mode case is at most 1.25 x 3 T_max (an upper bound:
/// faster is fine). Not settled: a failure when the run lasted longer than the bound, n/a when
/// it ended before it. n/a when the torque limit clipped u_B at any time (the bound is linear).
Check check_settling(const std::string& case_label, const CaseMetrics& m, double T_max);

/// Every located switch time within 1 s of the paper's, in the paper's order and modes. n/a
/// when the orbits differ from the paper's (applies false) or the mission ends (mission_end [s])
/// less than 1 s after the paper's last switch.
Check check_switch_times(const std::vector<SwitchEvent>& events, bool applies,
                         const PaperValues& paper = {}, double mission_end = HUGE_VAL);

/// Torque-free case: relative drift of |H_N - H_N(0)| / |H_N(0)| and |T - T(0)| / T(0).
struct Conservation {
  double momentum_drift = 0.0;  // [-]
  double energy_drift = 0.0;    // [-]
  bool with_wheels = false;     // H_N and T of body and wheels
  bool friction = false;        // with wheel friction (T is not conserved: no energy check)
};
Conservation conservation_drift(const std::vector<Sample>& free_samples, const Vec3& inertia);
/// With wheels (one row per sample): H_N = [NB] ([I_RW] omega + [G_s] h_s) and the kinetic
/// energy of body and wheels (WheelPlant::total_momentum_N, kinetic_energy).
Conservation conservation_drift(const std::vector<Sample>& free_samples, const std::vector<WheelSample>& wheels,
                                const Wheels& w, const Vec3& inertia);
/// Both checks; with wheels and friction the energy check is n/a.
std::vector<Check> check_conservation(const Conservation& c, double tolerance);

/// Every number of every trajectory, and every derived value shown in the report (name, value),
/// finite; the measured text names those that are not.
Check check_finite(const std::vector<std::pair<std::string, const std::vector<Sample>*>>& cases,
                   const std::vector<std::pair<std::string, double>>& derived = {});

/// How many checks pass, fail and do not apply (n/a counts as neither).
struct CheckTally {
  int pass = 0, fail = 0, not_applicable = 0;
};
CheckTally tally(const std::vector<Check>& checks);
/// "7 of 7 applicable checks pass (1 n/a)", "6 of 7 applicable checks pass, 1 fail".
std::string tally_text(const CheckTally& t);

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
