#include "mc/runner.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

#include "process/files.hpp"
#include "engine/random.hpp"
#include "analysis/metrics.hpp"

namespace marsadcs {

double campaign_duration(const Campaign& c, Case kase) { return case_duration(c.nominal, kase); }

Envelopes campaign_envelopes(const RunBatch& b) {
  return Envelopes(campaign_duration(*b.campaign, b.kase), b.time_bins, b.kase.mission);
}

bool requirement_exercised(const Campaign& c, const RunRow& r, std::size_t k) {
  if (r.metrics.status != RunStatus::ok) return true;
  const MetricInfo* m = find_metric(c.requirements[k].metric);
  return !(m && m->windowed && !r.metrics.get(m->metric));
}

std::optional<double> requirement_miss(const Campaign& c, const RunRow& r, std::size_t k) {
  if (r.req[k] || !requirement_exercised(c, r, k)) return std::nullopt;
  const Requirement& q = c.requirements[k];
  const auto v = r.metrics.status == RunStatus::ok ? r.metrics.get(find_metric(q.metric)->metric) : std::nullopt;
  if (!v) return std::numeric_limits<double>::infinity();
  return q.at_least ? q.bound - *v : *v - q.bound;
}

bool run_exercised(const Campaign& c, const RunRow& r) {
  for (std::size_t k = 0; k < c.requirements.size(); ++k)
    if (requirement_exercised(c, r, k)) return true;
  return c.requirements.empty();
}

RunRow run_one(const Campaign& c, Case kase, std::uint64_t seed, long run, Trajectory& buffer, Envelopes* env) {
  RunRow row;
  row.run = run;
  row.key = run_key(seed, std::uint64_t(run));
  Draw d = draw_run(c, seed, std::uint64_t(run));
  row.values = std::move(d.values);
  buffer.samples.clear();
  buffer.events.clear();
  buffer.wheels.clear();
  buffer.estimates.clear();
  buffer.environment.clear();
  buffer.budget.clear();
  try {
    simulate_each_log(d.scenario, kase, std::nullopt,
                      [&](const StepLog& x) {
                        buffer.samples.push_back(x.sample);
                        if (x.wheels) buffer.wheels.push_back(*x.wheels);
                        if (x.estimate) buffer.estimates.push_back(*x.estimate);
                        if (x.environment) buffer.environment.push_back(*x.environment);
                        if (x.budget) buffer.budget.push_back(*x.budget);
                      },
                      kase.mission ? &buffer.events : nullptr);
  } catch (const SimulationError& e) {
    row.metrics.status = RunStatus::diverged;
    row.metrics.error = e.what();
  } catch (const InputError& e) {
    row.metrics.status = RunStatus::failed;
    row.metrics.error = e.what();
  }
  if (row.metrics.status == RunStatus::ok) {
    row.metrics = measure_run(kase, buffer, d.scenario, c.mode_bounds);
    if (env) env->add_run(buffer.samples);
  }
  row.pass = row.metrics.status == RunStatus::ok;
  for (std::size_t k = 0; k < c.requirements.size(); ++k) {
    const Requirement& r = c.requirements[k];
    const auto v = row.metrics.get(find_metric(r.metric)->metric);
    const bool ok = row.metrics.status == RunStatus::ok && v && r.meets(*v);
    row.req.push_back(ok);
    // A requirement the run did not exercise neither passes nor fails it.
    if (requirement_exercised(c, row, k)) row.pass = row.pass && ok;
  }
  row.pass = row.pass && run_exercised(c, row);
  return row;
}

BatchResult run_batch(const RunBatch& b, const RunsProgress& progress) {
  const long n = b.last - b.first + 1;
  BatchResult out;
  out.rows.resize(std::size_t(std::max(0L, n)));
  const int jobs = int(std::max(1L, std::min<long>(b.jobs, n)));
  std::vector<Envelopes> envs(std::size_t(jobs), campaign_envelopes(b));
  std::atomic<long> next{0}, done{0};
  std::atomic<bool> failed{false};
  // The error of the lowest failing run, whatever the threads' timing: after a failure at run i
  // the runs below i still run (one of them may fail too), none above it starts. An interrupt
  // (index -1) stops every thread at once.
  std::exception_ptr error;
  long error_at = n;
  std::atomic<long> stop_at{n};
  std::mutex error_mutex;
  constexpr long kChunk = 4;  // runs taken at a time
  auto worker = [&](int w) {
    Trajectory buffer;
    long i = -1;
    try {
      for (;;) {
        const long i0 = next.fetch_add(kChunk);
        if (i0 >= std::min(n, stop_at.load())) break;
        for (i = i0; i < std::min(n, i0 + kChunk) && i < stop_at; ++i) {
          throw_if_stopped();
          out.rows[std::size_t(i)] = run_one(*b.campaign, b.kase, b.seed, b.first + i, buffer, &envs[std::size_t(w)]);
          ++done;
        }
      }
    } catch (const Interrupted&) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (error_at >= 0) error = std::current_exception(), error_at = -1;
      stop_at = -1;
      failed = true;
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (i < error_at) error = std::current_exception(), error_at = i;
      if (i < stop_at) stop_at = i;
      failed = true;
    }
  };
  std::vector<std::thread> threads;
  for (int w = 0; w < jobs; ++w) threads.emplace_back(worker, w);
  auto last = std::chrono::steady_clock::now();
  while (done < n && !failed) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (progress && std::chrono::steady_clock::now() - last > std::chrono::milliseconds(500)) {
      last = std::chrono::steady_clock::now();
      progress(done, n);
    }
  }
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  throw_if_stopped();
  if (progress) progress(n, n);
  out.envelopes = campaign_envelopes(b);
  for (const Envelopes& e : envs) out.envelopes.merge(e);
  return out;
}

}  // namespace marsadcs
