#pragma once
/// The statistics part of a campaign: every run drawn, simulated and measured, on `jobs`
/// threads that take runs as they come (dynamic assignment: mission runs differ in cost), each
/// with its own buffers and envelope; rows land at their run's index and the envelopes are
/// integer counts, so the result is the same for any number of jobs. No trajectory is kept.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/simulate.hpp"
#include "mc/campaign.hpp"
#include "mc/metrics.hpp"
#include "mc/stats.hpp"

namespace marsadcs {

/// One row of runs.csv.
struct RunRow {
  long run = 0;
  std::uint64_t key = 0;        // run_key(seed, run)
  std::vector<double> values;   // drawn value per dispersed column
  RunMetrics metrics;
  std::vector<bool> req;        // per requirement of the campaign: exercised and met
  bool pass = false;            // ok, exercised some requirement, and met every one it exercised
};

/// Whether run r exercised requirement k of c: every run does, except an ok run whose metric is
/// measured over mode windows (MODE_accuracy_fraction, MODE_stability_fraction,
/// in_spec_fraction) and undefined because it counted no time there. A run that is not ok
/// exercised every requirement (and failed it).
bool requirement_exercised(const Campaign& c, const RunRow& r, std::size_t k);
/// By how much run r misses requirement k of c, in the metric's unit (> 0, +infinity when the
/// run is not ok or the metric is undefined, e.g. not settled); nullopt when it meets it or did
/// not exercise it.
std::optional<double> requirement_miss(const Campaign& c, const RunRow& r, std::size_t k);
/// Whether run r exercised at least one requirement of c (every run when c has none).
bool run_exercised(const Campaign& c, const RunRow& r);

/// Runs first..last (inclusive) of a campaign.
struct RunBatch {
  const Campaign* campaign = nullptr;
  Case kase = Case::full_mission();
  std::uint64_t seed = 0;
  long first = 1, last = 0;
  int jobs = 1;
  int time_bins = 200;          // of the envelope
};

struct BatchResult {
  std::vector<RunRow> rows;     // runs first..last in order
  Envelopes envelopes;
};

/// Envelope time span of a case of a campaign [s] (the nominal duration).
double campaign_duration(const Campaign& c, Case kase);

/// The empty envelopes of a batch: over time, and per mode for the mission.
Envelopes campaign_envelopes(const RunBatch& b);

/// Draws, simulates and measures one run, adding its errors to env (when not null). Never
/// throws for the run's own failure: a diverged run is a row with status diverged. InputError
/// when the draw itself fails (100 invalid draws in a row).
RunRow run_one(const Campaign& c, Case kase, std::uint64_t seed, long run, Trajectory& buffer,
               Envelopes* env);

/// Progress: runs done, runs total.
using RunsProgress = std::function<void(long done, long total)>;

/// Every run of the batch on jobs threads; progress called from the calling thread about twice
/// a second. Interrupted when the stop flag rises; the first draw error otherwise.
BatchResult run_batch(const RunBatch& b, const RunsProgress& progress);

}  // namespace marsadcs
