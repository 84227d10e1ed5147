#include "engine/run_data.hpp"

#include <algorithm>

namespace marsadcs {

std::vector<ModeSpan> mode_spans(const std::vector<Sample>& samples) {
  std::vector<ModeSpan> spans;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double t_next = k + 1 < samples.size() ? samples[k + 1].t : samples[k].t;
    if (spans.empty() || spans.back().mode != samples[k].mode)
      spans.push_back({samples[k].t, t_next, samples[k].mode});
    else
      spans.back().t1 = t_next;
  }
  return spans;
}

std::vector<UnloadingPhase> unloading_phases(const std::vector<Sample>& samples, const std::vector<WheelSample>& wheels) {
  std::vector<UnloadingPhase> out;
  const size_t n = std::min(samples.size(), wheels.size());
  for (size_t k = 0; k < n; ++k) {
    const bool was = k > 0 && wheels[k - 1].unloading;
    if (wheels[k].unloading && !was) out.push_back({samples[k].t, std::nullopt});
    if (!wheels[k].unloading && was) out.back().t_stop = samples[k].t;
  }
  return out;
}

}  // namespace marsadcs
