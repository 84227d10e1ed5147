// Mars surface maps: stb_image loading (no STB_*_IMPLEMENTATION: libstb has it) and the
// procedural fallback built from stb_perlin noise.
#include "render/frames/mars_map.hpp"

#include <stb_image.h>
#include <stb_image_resize.h>
#include <stb_perlin.h>

#include <algorithm>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "engine/types.hpp"

namespace marsadcs {

namespace {


// Largest side of the map handed to GL: llvmpipe and every desktop GL driver take 4096.
constexpr int kMarsTextureSide = 4096;
// Largest side of a texture file read at all: llvmpipe's GL_MAX_TEXTURE_SIZE (16384).
constexpr int kMaxMarsTextureSide = 16384;

struct Crater {
  double x, y, z;   // unit centre
  double radius;    // angular radius [rad]
};

// Fixed pseudo-random craters (64-bit LCG, seeded): the same map on every machine.
std::vector<Crater> craters(int n) {
  std::uint64_t state = 0x6d61727361646373ull;  // "marsadcs"
  const auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return double(state >> 11) / double(1ull << 53);
  };
  std::vector<Crater> out;
  for (int k = 0; k < n; ++k) {
    const double z = 2 * next() - 1, lon = 2 * kPi * next(), s = std::sqrt(1 - z * z);
    const double r = 0.012 + 0.07 * std::pow(next(), 3.0);
    out.push_back({s * std::cos(lon), s * std::sin(lon), z, r});
  }
  return out;
}

float mix(float a, float b, float t) { return a + (b - a) * t; }
float smooth(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

}  // namespace

MarsMap procedural_mars_map(int width) {
  const int height = width / 2;
  Image img;
  img.width = width;
  img.height = height;
  img.rgba.resize(std::size_t(width) * height * 4);
  const std::vector<Crater> cs = craters(90);
  for (int y = 0; y < height; ++y) {
    const double lat = kPi / 2 - kPi * (y + 0.5) / height;
    for (int x = 0; x < width; ++x) {
      const double lon = -kPi + 2 * kPi * (x + 0.5) / width;
      const float px = float(std::cos(lat) * std::cos(lon)), py = float(std::cos(lat) * std::sin(lon)),
                  pz = float(std::sin(lat));
      // Regional albedo (two scales of fBm) and fine texture.
      const float region = stb_perlin_fbm_noise3(1.3f * px + 11, 1.3f * py, 1.3f * pz, 2.0f, 0.5f, 4);
      const float detail = stb_perlin_fbm_noise3(6.0f * px, 6.0f * py + 5, 6.0f * pz, 2.1f, 0.5f, 5);
      const float dark = smooth(0.05f, 0.30f, region + 0.25f * detail);
      float r = mix(0.80f, 0.36f, dark), g = mix(0.47f, 0.22f, dark), b = mix(0.27f, 0.14f, dark);
      const float shade = 1.0f + 0.18f * detail;
      r *= shade, g *= shade, b *= shade;
      // Craters: darker floor, bright rim.
      for (const Crater& c : cs) {
        const double d = std::acos(std::clamp(px * c.x + py * c.y + pz * c.z, -1.0, 1.0)) / c.radius;
        if (d >= 1.25) continue;
        const float k = d < 1.0 ? 0.82f + 0.1f * float(d * d) : 1.0f + 0.12f * float(1.25 - d) / 0.25f;
        r *= k, g *= k, b *= k;
      }
      // Polar caps with a ragged edge.
      const float cap = smooth(1.30f, 1.38f, float(std::abs(lat)) + 0.05f * detail);
      r = mix(r, 0.93f, cap), g = mix(g, 0.92f, cap), b = mix(b, 0.90f, cap);
      std::uint8_t* p = img.pixel(x, y);
      p[0] = std::uint8_t(std::clamp(r, 0.0f, 1.0f) * 255 + 0.5f);
      p[1] = std::uint8_t(std::clamp(g, 0.0f, 1.0f) * 255 + 0.5f);
      p[2] = std::uint8_t(std::clamp(b, 0.0f, 1.0f) * 255 + 0.5f);
      p[3] = 255;
    }
  }
  return {std::move(img), "procedural"};
}

MarsMap load_mars_map(const std::string& path) {
  if (!std::ifstream(path, std::ios::binary).good())
    throw InputError(path + ": cannot read the Mars texture (no such file or not readable)");
  int w = 0, h = 0, n = 0;
  // The size first, from the header: a map larger than the renderer takes is refused before it
  // is decoded (decoding is bounded by a 16384x8192 map, 512 MiB of RGBA).
  const std::int64_t max_side = kMaxMarsTextureSide;
  auto too_large = [&](const std::string& size) {
    return InputError(path + ": Mars texture " + size + "exceeds the renderer's maximum " + std::to_string(max_side) +
                      "x" + std::to_string(max_side / 2) + "; scale it down (an equirectangular map is twice as "
                      "wide as tall, e.g. 4096x2048)");
  };
  if (stbi_info(path.c_str(), &w, &h, &n) &&
      (w > max_side || h > max_side || std::int64_t(w) * h > max_side * max_side / 2))
    throw too_large(std::to_string(w) + "x" + std::to_string(h) + " ");
  std::unique_ptr<stbi_uc, void (*)(void*)> data(stbi_load(path.c_str(), &w, &h, &n, 4), stbi_image_free);
  // stb_image refuses sizes beyond its own limits (1 GiB decoded) without telling them.
  if (!data && std::string(stbi_failure_reason()) == "too large") throw too_large("");
  if (!data)
    throw InputError(path + ": cannot read the Mars texture (" + stbi_failure_reason() +
                     "; expected an equirectangular JPEG or PNG)");
  if (w < 8 || h < 4)
    throw InputError(path + ": Mars texture too small (" + std::to_string(w) + "x" + std::to_string(h) + ")");
  Image img;
  // Shrink large maps so that both sides fit every GL implementation (kMarsTextureSide), keeping
  // the aspect ratio.
  const double shrink = std::min(1.0, double(kMarsTextureSide) / std::max(w, h));
  const int out_w = std::max(1, int(std::lround(w * shrink))), out_h = std::max(1, int(std::lround(h * shrink)));
  img.width = out_w;
  img.height = out_h;
  img.rgba.resize(std::size_t(out_w) * out_h * 4);
  if (out_w == w && out_h == h)
    std::copy(data.get(), data.get() + img.rgba.size(), img.rgba.begin());
  else
    stbir_resize_uint8(data.get(), w, h, 0, img.rgba.data(), out_w, out_h, 0, 4);
  return {std::move(img), path};
}

MarsMap choose_mars_map(const std::string& texture_path, bool force_procedural) {
  if (force_procedural) return procedural_mars_map();
  if (!texture_path.empty()) return load_mars_map(texture_path);
  if (std::filesystem::exists(kOpenUniverseMarsJpg)) return load_mars_map(kOpenUniverseMarsJpg);
  return procedural_mars_map();
}

}  // namespace marsadcs
