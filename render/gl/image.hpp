#pragma once
/// An 8-bit RGBA image in memory, row 0 = TOP row (as PNG files and screens store it; OpenGL's
/// bottom-up rows are flipped when read back). Pixel (x, y) starts at rgba[4 * (y * width + x)].
#include <cstddef>
#include <cstdint>
#include <vector>

namespace marsadcs {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4 bytes: R, G, B, A per pixel

  std::uint8_t* pixel(int x, int y) { return rgba.data() + offset(x, y); }
  const std::uint8_t* pixel(int x, int y) const { return rgba.data() + offset(x, y); }

 private:
  std::size_t offset(int x, int y) const {
    return 4 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(x));
  }
};

/// A width x height image filled with one colour (default opaque black).
inline Image make_image(int width, int height, std::uint8_t r = 0, std::uint8_t g = 0,
                        std::uint8_t b = 0, std::uint8_t a = 255) {
  Image img;
  img.width = width;
  img.height = height;
  img.rgba.resize(4 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (std::size_t i = 0; i < img.rgba.size(); i += 4) {
    img.rgba[i] = r;
    img.rgba[i + 1] = g;
    img.rgba[i + 2] = b;
    img.rgba[i + 3] = a;
  }
  return img;
}

}  // namespace marsadcs
