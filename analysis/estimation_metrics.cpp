#include "analysis/estimation_metrics.hpp"

#include <algorithm>

#include "analysis/metrics.hpp"

namespace marsadcs {

std::vector<Outage> tracker_outages(const std::vector<Sample>& samples, const std::vector<EstimateSample>& estimates) {
  std::vector<Outage> out;
  const std::size_t n = std::min(samples.size(), estimates.size());
  bool blind = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!estimates[i].star_tracker && !blind) out.push_back({samples[i].t, samples[i].t});
    if (estimates[i].star_tracker && blind) out.back().t1 = samples[i].t;
    blind = !estimates[i].star_tracker;
  }
  if (blind) out.back().t1 = samples[n - 1].t;
  return out;
}

EstimationMetrics estimation_metrics(const std::vector<Sample>& samples, const std::vector<EstimateSample>& estimates) {
  EstimationMetrics m;
  if (estimates.empty()) return m;
  std::vector<double> angle;
  angle.reserve(estimates.size());
  double sum = 0.0, nees = 0.0;
  std::size_t inside = 0;
  for (const EstimateSample& e : estimates) {
    angle.push_back(e.knowledge_B.norm() / kDeg);
    sum += angle.back();
    nees += e.nees;
    inside += e.nees >= kNeesLo && e.nees <= kNeesHi;
  }
  const double n = double(estimates.size());
  std::sort(angle.begin(), angle.end());
  m.knowledge_mean_deg = sum / n;
  m.knowledge_p99_deg = percentile_sorted(angle, 0.99);
  m.nees_mean = nees / n;
  m.nees_inside = double(inside) / n;
  for (const Outage& o : tracker_outages(samples, estimates)) {
    ++m.outages;
    m.outage_longest_s = std::max(m.outage_longest_s, o.duration());
    m.outage_total_s += o.duration();
  }
  return m;
}

}  // namespace marsadcs
