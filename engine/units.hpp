#pragma once
/// The one home of unit conversions: the files' and pages' units in the engine's (km, s, rad,
/// rad/s, kg m^2, N m). Multiply a value in the named unit by its constant to get engine units;
/// divide to print it.
#include "engine/types.hpp"

namespace marsadcs {

inline constexpr double kDeg = kPi / 180.0;                               // deg -> rad
inline constexpr double kRadToDeg = 180.0 / kPi;                          // rad -> deg
inline constexpr double kRadPerSecPerRpm = 2.0 * kPi / 60.0;              // rpm -> rad/s
inline constexpr double kRadPerArcsec = kPi / 180.0 / 3600.0;             // arcsec -> rad
inline constexpr double kRadPerSecPerDegPerHour = kPi / 180.0 / 3600.0;   // deg/h -> rad/s
inline constexpr double kArwUnit = kPi / 180.0 / 60.0;                    // ARW: deg/sqrt(h) -> rad/sqrt(s)
inline constexpr double kRrwUnit = kPi / 180.0 / 216000.0;                // RRW: deg/h/sqrt(h) -> rad/s/sqrt(s)
inline constexpr double kG0 = 9.80665;                                    // standard gravity [m/s^2]
inline constexpr double kSecondsPerHour = 3600.0;                         // h -> s
inline constexpr double kSecondsPerSol = 88775.244;                       // Mars' mean solar day, 24 h 39 min 35.244 s
inline constexpr double kSolsPerMarsYear = 668.5991;                      // 686.9799 Earth days

}  // namespace marsadcs
