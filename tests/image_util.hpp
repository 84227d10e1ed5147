#pragma once
// Synthetic test images shared by the PNG, comparator and golden tests.
#include <cstdint>

#include "render/gl/image.hpp"

namespace marsadcs::test {

/// A deterministic image where every byte, alpha included, varies (32-bit LCG from seed).
inline Image noise_image(int width, int height, std::uint32_t seed) {
  Image img = make_image(width, height);
  for (auto& v : img.rgba) {
    seed = seed * 1664525u + 1013904223u;
    v = static_cast<std::uint8_t>(seed >> 24);
  }
  return img;
}

/// Opaque black left of column edge_x, white from it on.
inline Image edge_image(int width, int height, int edge_x) {
  Image img = make_image(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = edge_x; x < width; ++x)
      for (int c = 0; c < 3; ++c) img.pixel(x, y)[c] = 255;
  return img;
}

}  // namespace marsadcs::test
