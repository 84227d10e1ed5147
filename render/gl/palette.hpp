#pragma once
/// The one colour palette of marsadcs, shared by frames, HUD and plots so a mode or an axis has
/// the same colour everywhere. Mode colours live in the mode table (engine/modes.hpp: sun warm
/// orange, nadir teal blue, gmo magenta purple, none grey); axis 1/2/3 (b1 b2 b3, r1 r2 r3, vector components 1..3) = red / green / blue.
/// sRGB 8-bit values; rgbf() gives them in [0, 1].
#include <array>
#include <cstdint>

#include "engine/modes.hpp"

namespace marsadcs {

struct Rgb {
  std::uint8_t r, g, b;
  constexpr std::array<float, 3> rgbf() const { return {r / 255.0f, g / 255.0f, b / 255.0f}; }
  /// 0xRRGGBB, e.g. for "#rrggbb" text.
  constexpr std::uint32_t hex() const { return (std::uint32_t(r) << 16) | (std::uint32_t(g) << 8) | b; }
};

namespace palette {
constexpr Rgb axis1{230, 57, 70};    // red:   b1, r1, component 1
constexpr Rgb axis2{60, 190, 90};    // green: b2, r2, component 2
constexpr Rgb axis3{60, 120, 240};   // blue:  b3, r3, component 3
constexpr Rgb lmo_orbit{255, 214, 102};  // LMO orbit curve
constexpr Rgb gmo_orbit{150, 200, 255};  // GMO orbit curve
constexpr Rgb sunlight{255, 236, 160};   // Sun direction arrow
constexpr Rgb star_tracker{120, 235, 225};  // star-tracker boresight and field of view (solution)
constexpr Rgb blinded{255, 25, 25};      // star tracker without a solution (exclusion cones)
constexpr Rgb wheel_ok{70, 200, 110};    // wheel speed bar below the unloading start
constexpr Rgb umbra{77, 87, 128};        // Mars' umbra (frames: translucent cone; HUD: its legend swatch)
/// Reaction wheels w1, w2, ... (cycled beyond eight): their spin axes in the frames and their
/// curves in the plots, one colour per wheel everywhere. Apart from the body-axis colours, and
/// mid-tones that read on the frames' dark sky and on the plots' white alike.
constexpr std::array<Rgb, 8> wheels{{{245, 140, 30},
                                     {210, 70, 210},
                                     {30, 170, 200},
                                     {200, 170, 20},
                                     {140, 100, 230},
                                     {110, 180, 40},
                                     {230, 90, 130},
                                     {150, 120, 90}}};
}  // namespace palette

/// Colour of a pointing mode, from the mode table.
inline Rgb mode_color(Mode m) {
  const auto& c = mode_info(m).rgb;
  return {c[0], c[1], c[2]};
}

/// Colour of axis / component i = 0, 1, 2.
constexpr Rgb axis_color(int i) {
  return i == 0 ? palette::axis1 : i == 1 ? palette::axis2 : palette::axis3;
}

}  // namespace marsadcs
