#pragma once
/// The review's verdicts of a run: per pointing mode, is its requirement ([requirements.MODE],
/// else the defaults) met, with what margin, and if not, why; and the mission's share of time in
/// spec ([requirements.mission] in_spec_fraction, else 95 %). One computation for the run page,
/// `run --strict`, `report`, `compare` and Python's analyse().
///
/// A mode is judged over its mode windows (analysis/mode_requirements.hpp) in the mission, where
/// the modes are flown as designed, with a slew allowance after each switch:
/// - pointing: over the mission's counted time of the mode, the share within accuracy_deg and
///   the share within stability_deg_s must each reach accuracy_fraction;
/// - settling: every mission window at least settle_allowance_s long settles (enters and stays
///   within both bounds to the window's end) within the allowance.
/// Not exercised: no mission window of the mode at least as long as the allowance.
/// The single-mode cases are acquisitions from the initial tumble, not switches: their review
/// settling time is reported beside the verdict (acquisition_*) and does not decide it.
#include <optional>
#include <string>
#include <vector>

#include "analysis/mode_requirements.hpp"

namespace marsadcs {

enum class Verdict { met, not_met, not_exercised };
const char* verdict_name(Verdict v);  // "met", "not met", "not exercised"

struct ModeVerdict {
  Mode mode = Mode::none;
  ModeBounds bounds;
  bool from_file = false;                  // [requirements.MODE] given (else the defaults)
  Verdict verdict = Verdict::not_exercised;
  PointingStats mission;                   // the mission's counted time of the mode
  int windows = 0;                         // mission windows judged for settling
  std::optional<double> worst_settle_s;    // the longest review settling time of those [s]
  int not_settled = 0;                     // of those, windows not settled within the allowance
  std::string reason;                      // why not met (plain text), "" when met
  // The single-mode case: the acquisition from the initial state (when the case was run).
  bool acquisition_run = false;
  std::optional<double> acquisition_settle_s;  // review settling time from t = 0; nullopt: not settled [s]
  double acquisition_end_s = 0.0;              // the case's length [s]
  /// Margins: share minus the required fraction [-], allowance minus the worst settling [s].
  std::optional<double> accuracy_margin() const;
  std::optional<double> stability_margin() const;
  std::optional<double> settle_margin_s() const;
};

struct MissionVerdict {
  Verdict verdict = Verdict::not_exercised;
  std::optional<double> in_spec_fraction;  // over the counted time of every mode [-]
  double bound = 0.0;                      // required share [-]
  bool from_file = false;
};

struct RunVerdicts {
  std::vector<ModeVerdict> modes;  // in mode table order
  MissionVerdict mission;
  /// Whether any requirement is not met (what `run --strict` exits 1 on).
  bool any_missed() const;
};

/// One line: "requirements: 3 of 3 modes met, mission in spec 99.2 % (>= 95 %)", naming each mode
/// not met ("nadir not met: ...").
std::string verdicts_text(const RunVerdicts& v);

/// mission, singles: the windows of the mission case and of each mode's single-mode case, each
/// computed against requirements.run_bounds() (null: the case was not run).
RunVerdicts run_verdicts(const Requirements& requirements, const ModeRequirementMetrics* mission,
                         const std::array<const ModeRequirementMetrics*, kModeCount>& singles);

}  // namespace marsadcs
