#include "analysis/mode_requirements.hpp"

#include <algorithm>

#include "analysis/metrics.hpp"

namespace marsadcs {

std::optional<double> weighted_quantile(std::span<const double> values, std::span<const double> weights, double q) {
  std::vector<std::pair<double, double>> vw;  // (value, weight > 0)
  vw.reserve(values.size());
  double total = 0.0;
  for (std::size_t i = 0; i < values.size(); ++i)
    if (weights[i] > 0.0) vw.emplace_back(values[i], weights[i]), total += weights[i];
  if (vw.empty()) return std::nullopt;
  const double need = q * total * (1.0 - 1e-12);
  // Weighted selection (quickselect, O(n)): the answer's sorted position stays in [lo, hi);
  // below = the weight of everything sorted before lo.
  const auto by_value = [](const auto& a, const auto& b) { return a.first < b.first; };
  std::size_t lo = 0, hi = vw.size();
  double below = 0.0;
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo - 1) / 2;  // in [lo, hi - 2]: either branch shrinks the range
    std::nth_element(vw.begin() + std::ptrdiff_t(lo), vw.begin() + std::ptrdiff_t(mid), vw.begin() + std::ptrdiff_t(hi), by_value);
    double w = 0.0;  // of the smallest mid - lo + 1 of the range
    for (std::size_t i = lo; i <= mid; ++i) w += vw[i].second;
    if (below + w >= need) {
      hi = mid + 1;
    } else {
      below += w;
      lo = mid + 1;
    }
  }
  return vw[lo < hi ? lo : hi - 1].first;  // lo == hi only when rounding left the sum short of need
}

namespace {

// Counted samples of some stretch of time: error, rate error, weight, and whether in spec.
struct Counted {
  std::vector<double> error, rate, weight;
  double within_accuracy = 0.0, within_stability = 0.0, in_spec = 0.0;  // [s]
  double total = 0.0;                                                  // [s]

  void add(double e, double r, double w, const ModeBounds& b) {
    error.push_back(e);
    rate.push_back(r);
    weight.push_back(w);
    total += w;
    within_accuracy += e <= b.accuracy_deg ? w : 0.0;
    within_stability += r <= b.stability_deg_s ? w : 0.0;
    in_spec += e <= b.accuracy_deg && r <= b.stability_deg_s ? w : 0.0;
  }

  PointingStats stats() const {
    PointingStats s;
    s.counted_s = total;
    if (!(total > 0.0)) return s;
    s.accuracy_p99_deg = weighted_quantile(error, weight, 0.99);
    s.stability_p99_deg_s = weighted_quantile(rate, weight, 0.99);
    s.accuracy_fraction = within_accuracy / total;
    s.stability_fraction = within_stability / total;
    s.in_spec_fraction = in_spec / total;
    return s;
  }
};

}  // namespace

std::optional<double> settle_time(std::span<const Sample> samples, double t0, const ModeBounds& b) {
  for (std::size_t i = samples.size(); i-- > 0;) {
    if (pointing_error_deg(samples[i]) <= b.accuracy_deg && rate_error_deg_s(samples[i]) <= b.stability_deg_s) continue;
    return i + 1 < samples.size() ? std::optional<double>(samples[i + 1].t - t0) : std::nullopt;
  }
  return 0.0;
}

ModeRequirementMetrics mode_requirement_metrics(const std::vector<Sample>& samples, const ModeBoundsSet& bounds) {
  ModeRequirementMetrics out;
  std::array<Counted, kModeCount> per_mode;
  double in_spec = 0.0, total = 0.0;
  std::size_t k = 0;  // the first sample of the span
  for (const ModeSpan& span : mode_spans(samples)) {
    const auto& b = bounds[std::size_t(span.mode)];
    const std::size_t first = k;
    while (k < samples.size() && samples[k].t < span.t1) ++k;
    if (!b) continue;
    ModeWindow w{span.mode, span.t0, span.t0 + b->settle_allowance_s, span.t1, {}};
    Counted window;
    // Each sample holds over [t_i, t_i+1); its part after t_count is its weight.
    for (std::size_t i = first; i < k && i + 1 < samples.size(); ++i) {
      const double weight = samples[i + 1].t - std::max(samples[i].t, w.t_count);
      if (!(weight > 0.0)) continue;
      const double e = pointing_error_deg(samples[i]), r = rate_error_deg_s(samples[i]);
      window.add(e, r, weight, *b);
      per_mode[std::size_t(span.mode)].add(e, r, weight, *b);
    }
    w.stats = window.stats();
    w.settle_s = settle_time(std::span<const Sample>(samples).subspan(first, k - first), span.t0, *b);
    in_spec += window.in_spec;
    total += window.total;
    out.windows.push_back(std::move(w));
  }
  for (std::size_t m = 0; m < per_mode.size(); ++m) out.modes[m] = per_mode[m].stats();
  if (total > 0.0) out.in_spec_fraction = in_spec / total;
  return out;
}

}  // namespace marsadcs
