#pragma once
/// Circular two-body orbits (paper sections III-IV, Eq. 4-8, [ON] of docs/paper-errata.md erratum 2).
#include "types.hpp"

namespace marsadcs {

/// Circular orbit elements. Plain data; angles [rad], radius [km].
struct CircularOrbit {
  double radius = 0.0;       // [km]
  double inclination = 0.0;  // i [rad]
  double raan = 0.0;         // Omega [rad]
  double theta0 = 0.0;       // argument of latitude at t = 0 [rad]
};

/// Orbit frame O = {i_r, i_theta, i_h}, position and velocity at one time.
struct OrbitPoint {
  Mat3 dcm_ON;  // [ON], maps N components to O components (3-1-3 set Omega, i, theta)
  Vec3 r_N;     // position [km]
  Vec3 v_N;     // inertial velocity [km/s]
};

/// A circular orbit about a body of gravitational parameter mu, with the trigonometry of the
/// fixed angles cached. theta(t) = theta_dot t + theta0, theta_dot = sqrt(mu / r^3) (Eq. 8).
class Orbit {
 public:
  Orbit(const CircularOrbit& elements, double mu);
  double theta_dot() const { return theta_dot_; }  // [rad/s]
  double theta(double t) const { return theta_dot_ * t + el_.theta0; }
  double radius() const { return el_.radius; }
  double speed() const { return el_.radius * theta_dot_; }  // sqrt(mu / r) [km/s]
  /// [ON] from the 3-1-3 set (Omega, i, theta(t)).
  Mat3 dcm_ON(double t) const;
  /// [ON] from cos and sin of theta(t).
  Mat3 dcm_ON(double cos_theta, double sin_theta) const;
  /// r_N = [ON]^T (r, 0, 0), v_N = [ON]^T (0, sqrt(mu/r), 0)  (Eq. 5-6).
  OrbitPoint at(double t) const;
  Vec3 r_N(double t) const;

 private:
  CircularOrbit el_;
  double theta_dot_, cO_, sO_, ci_, si_;
};

}  // namespace marsadcs
