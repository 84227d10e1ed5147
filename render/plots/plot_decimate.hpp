#pragma once
/// Decimation of long series for drawing without losing peaks (min/max per pixel column, the
/// "M4" rule): of the points falling in one pixel column, only the first, the last, the minimum
/// and the maximum are kept, in their original order. The polyline through the kept points
/// covers the same pixels as the full one, so every peak and every step survives.
#include <cstddef>
#include <vector>

namespace marsadcs {

/// Indices (ascending) of the points to draw. px_x: pixel x of each point, ascending; y: the
/// values (any monotone mapping of them gives the same choice). Points with a non-finite px_x
/// or y are dropped. A series with at most 4 points per column is returned whole.
std::vector<std::size_t> decimate_minmax(const std::vector<double>& px_x,
                                         const std::vector<double>& y);

}  // namespace marsadcs
