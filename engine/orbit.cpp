#include "orbit.hpp"

#include <cmath>

namespace marsadcs {

Orbit::Orbit(const CircularOrbit& elements, double mu)
    : el_(elements),
      theta_dot_(std::sqrt(mu / (elements.radius * elements.radius * elements.radius))),
      cO_(std::cos(elements.raan)),
      sO_(std::sin(elements.raan)),
      ci_(std::cos(elements.inclination)),
      si_(std::sin(elements.inclination)) {}

Mat3 Orbit::dcm_ON(double t) const {
  const double th = theta(t);
  return dcm_ON(std::cos(th), std::sin(th));
}

Mat3 Orbit::dcm_ON(double cT, double sT) const {
  Mat3 m;
  m << cT * cO_ - sT * ci_ * sO_, cT * sO_ + sT * ci_ * cO_, sT * si_,
      -sT * cO_ - cT * ci_ * sO_, -sT * sO_ + cT * ci_ * cO_, cT * si_,
      si_ * sO_, -si_ * cO_, ci_;
  return m;
}

OrbitPoint Orbit::at(double t) const {
  OrbitPoint p;
  p.dcm_ON = dcm_ON(t);
  // Rows of [ON] are i_r, i_theta, i_h in N components.
  p.r_N = el_.radius * p.dcm_ON.row(0).transpose();
  p.v_N = speed() * p.dcm_ON.row(1).transpose();
  return p;
}

Vec3 Orbit::r_N(double t) const {
  const double th = theta(t);
  const double cT = std::cos(th), sT = std::sin(th);
  return el_.radius * Vec3(cT * cO_ - sT * ci_ * sO_, cT * sO_ + sT * ci_ * cO_, sT * si_);
}

}  // namespace marsadcs
