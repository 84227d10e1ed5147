#pragma once
/// The statistics part of a campaign: every run drawn, simulated and measured, on `jobs`
/// threads that take runs as they come (dynamic assignment: mission runs differ in cost), each
/// with its own buffers and envelope; rows land at their run's index and the envelopes are
/// integer counts, so the result is the same for any number of jobs. No trajectory is kept.
#include <cstdint>
#include <functional>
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
  std::vector<bool> req;        // per requirement of the campaign
  bool pass = false;            // every requirement met (and the run ok)
};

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
