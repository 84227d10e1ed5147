#include "render/plots/plot_decimate.hpp"

#include <algorithm>
#include <cmath>

namespace marsadcs {

std::vector<std::size_t> decimate_minmax(const std::vector<double>& px_x,
                                         const std::vector<double>& y) {
  const std::size_t n = std::min(px_x.size(), y.size());
  std::vector<std::size_t> keep;
  keep.reserve(std::min<std::size_t>(n, 4096));
  std::size_t i = 0;
  while (i < n) {
    // Skip points that cannot be drawn.
    if (!std::isfinite(px_x[i]) || !std::isfinite(y[i])) {
      ++i;
      continue;
    }
    // One pixel column: [first, last] with its min and max.
    const double column = std::floor(px_x[i]);
    std::size_t first = i, last = i, lo = i, hi = i;
    for (++i; i < n && std::floor(px_x[i]) == column; ++i) {
      if (!std::isfinite(y[i])) continue;
      last = i;
      if (y[i] < y[lo]) lo = i;
      if (y[i] > y[hi]) hi = i;
    }
    std::size_t pick[4] = {first, lo, hi, last};
    std::sort(pick, pick + 4);
    for (std::size_t k = 0; k < 4; ++k)
      if (keep.empty() || keep.back() != pick[k]) keep.push_back(pick[k]);
  }
  return keep;
}

}  // namespace marsadcs
