#pragma once
/// The data of a case's time control in the run report: a script CASE/CASE_timeline.js that
/// assigns window.marsadcsTimeline[CASE] (a script, not a JSON file, because a page opened from
/// disk may not fetch() files beside it), read by assets/report.js. It holds the trajectory rows
/// the readout shows (t, mode, sigma_B/R, omega_B/N, omega_B/R, u_B, and with an estimator
/// knowledge_deg and star_tracker; each number as the CSV writes it), every kept row being a CSV
/// sample, decimated by time (every k-th sample) until the file fits the budget; the mode switches; the video or PNG frames and the key frames; and the axes
/// geometry of each plot of the case (render/plots/plots.hpp).
#include <cstddef>
#include <string>

#include "report/model.hpp"

namespace marsadcs {

/// Largest timeline script of one case [bytes].
inline constexpr std::size_t kTimelineBudget = 2'000'000;

/// "CASE/CASE_timeline.js".
std::string timeline_script_path(Case c);

/// The script's text for case c (which the model must hold), at most budget bytes: rows every
/// k-th sample, k = 1, 2, ... the first that fits (InputError when even the rows' frame does not).
std::string timeline_script(const ReportModel& m, Case c, std::size_t budget = kTimelineBudget);

}  // namespace marsadcs
