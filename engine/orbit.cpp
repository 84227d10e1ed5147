#include "orbit.hpp"

#include <cmath>

namespace marsadcs {


Orbit::Orbit(const CircularOrbit& elements, double mu, const J2Secular& j2)
    : el_(elements),
      theta_dot_(std::sqrt(mu / (elements.radius * elements.radius * elements.radius))),
      cO_(std::cos(elements.raan)),
      sO_(std::sin(elements.raan)),
      ci_(std::cos(elements.inclination)),
      si_(std::sin(elements.inclination)) {
  if (j2.J2 != 0.0) {
    // Secular J2 rates of a circular orbit (orbit.hpp).
    const double n = theta_dot_, k = j2.J2 * (j2.body_radius / elements.radius) * (j2.body_radius / elements.radius);
    raan_dot_ = -1.5 * n * k * ci_;
    theta_dot_ = n * (1.0 + 1.5 * k * (3.0 - 4.0 * si_ * si_));
  }
}

Mat3 Orbit::dcm_ON(double t) const {
  const double th = theta(t);
  if (raan_dot_ == 0.0) return dcm_ON(std::cos(th), std::sin(th));
  const double Om = raan(t);
  return dcm_ON(std::cos(th), std::sin(th), std::cos(Om), std::sin(Om));
}

Mat3 Orbit::dcm_ON(double cT, double sT) const { return dcm_ON(cT, sT, cO_, sO_); }

Mat3 Orbit::dcm_ON(double cT, double sT, double cO, double sO) const {
  Mat3 m;
  m << cT * cO - sT * ci_ * sO, cT * sO + sT * ci_ * cO, sT * si_,
      -sT * cO - cT * ci_ * sO, -sT * sO + cT * ci_ * cO, cT * si_,
      si_ * sO, -si_ * cO, ci_;
  return m;
}

OrbitPoint Orbit::at(double t) const {
  OrbitPoint p;
  p.dcm_ON = dcm_ON(t);
  // Rows of [ON] are i_r, i_theta, i_h in N components.
  p.r_N = el_.radius * p.dcm_ON.row(0).transpose();
  p.v_N = speed() * p.dcm_ON.row(1).transpose();
  if (raan_dot_ != 0.0) p.v_N += Vec3(0.0, 0.0, raan_dot_).cross(p.r_N);  // the node's regression
  return p;
}

Vec3 Orbit::r_N(double t) const {
  if (raan_dot_ != 0.0) return el_.radius * dcm_ON(t).row(0).transpose();
  const double th = theta(t);
  const double cT = std::cos(th), sT = std::sin(th);
  return el_.radius * Vec3(cT * cO_ - sT * ci_ * sO_, cT * sO_ + sT * ci_ * cO_, sT * si_);
}

}  // namespace marsadcs
