#pragma once
/// The campaign's files: runs.csv (one row per run, in run order) and summary.csv (statistics
/// per metric, pass fractions per requirement), both functions of the rows alone.
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "mc/runner.hpp"

namespace marsadcs {

/// A pass fraction with its one-sided 95 % Clopper-Pearson lower bound.
struct PassStat {
  std::string name;        // "req_settle_s", or "pass" for all requirements together
  std::string metric;      // the metric ("" for pass)
  double bound = 0.0;      // the requirement [metric's unit]
  bool at_least = false;   // metric >= bound (else <=)
  std::size_t passed = 0;
  std::size_t n = 0;              // runs that exercised it (pass: that exercised some requirement)
  std::size_t not_exercised = 0;  // the other runs: ok runs that counted no time in its modes
  double fraction = 0.0, lower95 = 0.0;  // passed / n and its bound over the n runs (0 when n = 0)
};

/// Runs that never counted time in a mode with bounds.
struct NotExercised {
  Mode mode = Mode::none;
  std::size_t runs = 0;  // ok runs with MODE_counted_s = 0
};

/// With an estimator: the runs' time-averaged NEES against chi-square bounds.
struct FilterConsistency {
  double mean = 0.0;       // mean over the ok runs of nees_mean
  double lo = 0.0, hi = 0.0;  // the two-sided 95 % interval of chi2(6 N) / N
  std::size_t runs = 0;    // N: ok runs
  bool consistent = false;
};

struct CampaignSummary {
  std::vector<std::pair<Metric, SummaryStats>> metrics;  // the case's metrics, in table order
  std::vector<NotExercised> not_exercised;               // per mode with bounds, in mode order
  std::vector<PassStat> requirements;                   // per requirement, then "pass"
  std::size_t runs = 0, ok = 0;                          // runs, runs that did not diverge or fail
  std::optional<FilterConsistency> filter;              // with an estimator only
};

/// Reduced in run order from the rows.
CampaignSummary summarize_campaign(const Campaign& c, Case kase, const std::vector<RunRow>& rows);

/// One column of runs.csv, the one list of them (the CSV writer and the Python module's runs
/// dictionary both walk it): its name and what of a row it holds.
struct RunsColumn {
  enum class Kind { run, seed, value, metric, requirement, pass, status } kind;
  std::string name;
  std::size_t index = 0;  // value: the dispersed column; requirement: the requirement
  Metric metric{};        // metric
};
/// run, seed, the dispersed columns, the case's metrics, req_<name>..., pass, status.
std::vector<RunsColumn> runs_columns(const Campaign& c, Case kase);

/// runs.csv: the columns of runs_columns. Shortest round-trip numbers; an undefined metric (not
/// settled, run not ok) is an empty cell, and so is a requirement (or pass) not exercised.
void write_runs_csv(std::ostream& o, const Campaign& c, Case kase, const std::vector<RunRow>& rows);

/// summary.csv: metric,mean,std,min,p01,p05,p50,p95,p99,max,n,pass_fraction,pass_lower95. Metric
/// rows leave the pass cells empty; not_exercised_MODE rows (per mode with bounds) fill only n,
/// the runs that counted no time in it; requirement rows (req_NAME, pass) fill only n (the runs
/// that exercised it; the others did not) and the pass cells over those n runs; with an estimator a last row filter_consistency: mean = the mean NEES, min and
/// max = the 95 % interval, n = the runs, pass_fraction = 1 when inside, else 0.
void write_summary_csv(std::ostream& o, const CampaignSummary& s);

}  // namespace marsadcs
