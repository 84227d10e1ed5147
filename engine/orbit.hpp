#pragma once
/// Circular two-body orbits (paper sections III-IV, Eq. 4-8, [ON] of docs/paper-errata.md erratum 2),
/// optionally with the secular J2 drift of a circular orbit (README "The Mars environment").
#include <cmath>

#include "types.hpp"

namespace marsadcs {

/// Circular orbit elements. Plain data; angles [rad], radius [km].
struct CircularOrbit {
  double radius = 0.0;       // [km]
  double inclination = 0.0;  // i [rad]
  double raan = 0.0;         // Omega [rad]
  double theta0 = 0.0;       // argument of latitude at t = 0 [rad]
};

/// The two-body period 2 pi sqrt(r^3 / mu) [s], as r sqrt(r / mu) so that r^3 does not overflow first.
inline double circular_period(const CircularOrbit& o, double mu) { return 2 * kPi * o.radius * std::sqrt(o.radius / mu); }

/// Orbit frame O = {i_r, i_theta, i_h}, position and velocity at one time.
struct OrbitPoint {
  Mat3 dcm_ON;  // [ON], maps N components to O components (3-1-3 set Omega, i, theta)
  Vec3 r_N;     // position [km]
  Vec3 v_N;     // inertial velocity [km/s]
};

/// Mars' J2 (NASA GSFC "Mars Fact Sheet", D R Williams: J2 = 1960.45e-6) and the secular J2 terms
/// of a circular orbit: the radius kept, the node regressing and the argument of latitude
/// advancing at (Vallado, "Fundamentals of Astrodynamics and Applications", 4th ed., Eq. 9-41 with
/// e = 0, p = a; n = sqrt(mu / a^3)):
///   Omega_dot = -3/2 n J2 (R/a)^2 cos i,
///   u_dot = omega_dot + M_dot = n [1 + 3/4 J2 (R/a)^2 ((4 - 5 sin^2 i) + (2 - 3 sin^2 i))]
///         = n [1 + 3/2 J2 (R/a)^2 (3 - 4 sin^2 i)].
constexpr double kMarsJ2 = 1.96045e-3;
struct J2Secular {
  double J2 = 0.0;           // [-]; 0: the two-body orbit, bit for bit
  double body_radius = 0.0;  // R [km]
};


/// A circular orbit about a body of gravitational parameter mu, with the trigonometry of the
/// fixed angles cached. theta(t) = theta_dot t + theta0, theta_dot = sqrt(mu / r^3) (Eq. 8).
class Orbit {
 public:
  Orbit(const CircularOrbit& elements, double mu, const J2Secular& j2 = {});
  double theta_dot() const { return theta_dot_; }  // [rad/s] (with J2: u_dot)
  double raan_dot() const { return raan_dot_; }    // [rad/s], 0 without J2
  double raan(double t) const { return el_.raan + raan_dot_ * t; }  // Omega(t) [rad]
  double theta(double t) const { return theta_dot_ * t + el_.theta0; }
  double radius() const { return el_.radius; }
  double speed() const { return el_.radius * theta_dot_; }  // sqrt(mu / r) [km/s]
  /// [ON] from the 3-1-3 set (Omega(t), i, theta(t)).
  Mat3 dcm_ON(double t) const;
  /// [ON] from cos and sin of theta(t), with the node at t = 0 (without J2: at every t).
  Mat3 dcm_ON(double cos_theta, double sin_theta) const;
  /// r_N = [ON]^T (r, 0, 0), v_N = [ON]^T (0, r theta_dot, 0)  (Eq. 5-6), plus
  /// Omega_dot n3 x r_N with J2.
  OrbitPoint at(double t) const;
  Vec3 r_N(double t) const;

 private:
  Mat3 dcm_ON(double cos_theta, double sin_theta, double cos_raan, double sin_raan) const;
  CircularOrbit el_;
  double theta_dot_, cO_, sO_, ci_, si_;
  double raan_dot_ = 0.0;
};

}  // namespace marsadcs
