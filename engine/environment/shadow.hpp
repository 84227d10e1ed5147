#pragma once
/// The lit fraction nu in [0, 1] of the Sun's disc seen from the craft (Montenbruck & Gill,
/// "Satellite Orbits", 2000, section 3.4.2): the conical model compares the apparent radii of the
/// Sun (a) and of an occulting body (b) with their separation (c) and takes the overlap area of two
/// discs; the cylindrical model is nu = 0 behind the body's shadow cylinder, else 1. Positions in
/// km, any one inertial frame (N).
#include <array>
#include <vector>

#include "engine/types.hpp"

namespace marsadcs {

/// Radius of the Sun [km] (IAU 2015 Resolution B3 nominal solar radius).
constexpr double kSunRadius = 695700.0;

/// Conical shadow of one body: 1 in sunlight, 0 in umbra, 1 - b^2/a^2 in an annular eclipse,
/// 1 - (overlap area) / (pi a^2) in penumbra, with a = asin(R_sun / |r_sun - r_sc|),
/// b = asin(R_body / |r_body - r_sc|), c = the angle between the two directions. 0 when the craft
/// is inside the body.
double lit_fraction_conical(const Vec3& r_sc, const Vec3& r_sun, const Vec3& r_body, double R_body,
                            double R_sun = kSunRadius);

/// Cylindrical shadow of one body: 0 when the craft is on the far side of the body from the Sun
/// and within R_body of the body-Sun line, else 1 (the Sun's radius is not used).
double lit_fraction_cylindrical(const Vec3& r_sc, const Vec3& r_sun, const Vec3& r_body, double R_body);

/// The umbra of a sphere of radius R_body lit by the Sun (radius R_sun) at distance sun_distance
/// (centre to centre, all in km): a cone behind the body, on its anti-Sun axis, whose surface
/// touches both spheres. Similar triangles give the apex distance from the body's centre,
/// length = R_body d / (R_sun - R_body), and the half-angle, sin(half_angle) = (R_sun - R_body) / d
/// (Mars at 1.52368 AU: 1.118e6 km and 0.174 deg). The frames draw it (render/frames/scene.hpp).
struct UmbraCone {
  double length;      // apex distance from the body's centre [km]
  double half_angle;  // [rad]
};
UmbraCone umbra_cone(double R_body, double sun_distance, double R_sun = kSunRadius);

/// One occulting body at one instant.
struct Occulter {
  Vec3 r_N;       // centre [km]
  double radius;  // [km]
};

/// The conical lit fraction behind several occulters: nu = max(0, 1 - sum_i (1 - nu_i)), the
/// covered fractions added (exact while the occulting discs do not overlap each other, which for
/// Mars, Phobos and Deimos at once is rare; where they overlap it counts the overlap twice and errs
/// dark). The covered fractions are sorted before they are added, so the result is the same bits
/// whatever order the bodies are listed in.
double lit_fraction_conical(const Vec3& r_sc, const Vec3& r_sun, const std::vector<Occulter>& bodies,
                            double R_sun = kSunRadius);

/// A moon of Mars on its mean circular orbit in Mars' equatorial plane (the n1-n2 plane of N),
/// from the JPL Solar System Dynamics "Planetary Satellite Mean Elements" (Mars: Jacobson 2014,
/// MAR097; epoch 2000-01-01.5 TDB, Laplace plane): the mean longitude node + w + M at the epoch and
/// the mean motion n; radius from JPL "Planetary Satellite Physical Parameters" (mean radius).
struct MarsMoon {
  const char* name;
  double orbit_radius;   // a [km]
  double body_radius;    // mean radius [km]
  double longitude0;     // node + w + M at J2000 [deg], from n1 in the equator plane
  double rate;           // mean motion n [deg/day]
};

/// Phobos and Deimos.
const std::array<MarsMoon, 2>& mars_moons();

/// The moon's centre in N [km] at t_j2000 seconds after 2000-01-01T12:00:00.
Vec3 moon_position_N(const MarsMoon& moon, double t_j2000);

}  // namespace marsadcs
