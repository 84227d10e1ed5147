#pragma once
/// The random numbers of campaigns and simulated sensors, made from raw generator bits by marsadcs's own algorithm so a
/// run's draws are the same on every machine, library and number of jobs (the standard
/// library's distributions differ between implementations). The algorithm (README, "Monte
/// Carlo campaigns"):
///   stream key   k = mix(mix(mix(seed + G) ^ run) ^ fnv1a64(key path))
///   bits         b_j = mix(k + j G)  for j = 1, 2, ...      (SplitMix64, G = 0x9E3779B97F4A7C15)
///   uniform      u = (b >> 11) 2^-53  in [0, 1)
///   normal       z = sqrt(-2 ln(1 - u1)) cos(2 pi u2)   (Box-Muller, one variate per pair)
/// mix is SplitMix64's finaliser. Each dispersed key has its own stream, so adding a dispersion
/// never changes the draws of the others.
#include <cstdint>
#include <string_view>

namespace marsadcs {

/// SplitMix64's output function (Steele, Lea & Flood 2014).
constexpr std::uint64_t splitmix64_mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/// FNV-1a, 64 bit.
constexpr std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ULL;
  return h;
}

inline constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;

/// The generator key of one run (the `seed` column of runs.csv).
constexpr std::uint64_t run_key(std::uint64_t seed, std::uint64_t run) {
  return splitmix64_mix(splitmix64_mix(seed + kGolden) ^ run);
}

/// One stream of one run: a counter-based SplitMix64 sequence.
class RunStream {
 public:
  RunStream(std::uint64_t seed, std::uint64_t run, std::string_view key)
      : state_(splitmix64_mix(run_key(seed, run) ^ fnv1a64(key))) {}
  std::uint64_t bits() { return splitmix64_mix(state_ += kGolden); }
  /// [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(bits() >> 11) * 0x1p-53; }
  /// Standard normal (Box-Muller; 1 - u1 is in (0, 1], so the log is finite).
  double normal();

 private:
  std::uint64_t state_;
};

}  // namespace marsadcs
