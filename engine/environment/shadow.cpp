#include "engine/environment/shadow.hpp"
#include "engine/units.hpp"

#include <algorithm>
#include <cmath>

namespace marsadcs {

double lit_fraction_conical(const Vec3& r_sc, const Vec3& r_sun, const Vec3& r_body, double R_body,
                            double R_sun) {
  const Vec3 to_sun = r_sun - r_sc, to_body = r_body - r_sc;
  const double d_sun = to_sun.norm(), d_body = to_body.norm();
  if (!(d_body > R_body)) return 0.0;  // inside the body
  // Apparent radii and separation (M&G Eq. 3.85-3.87).
  const double a = std::asin(std::min(1.0, R_sun / d_sun));
  const double b = std::asin(R_body / d_body);
  const double c = std::acos(std::clamp(to_sun.dot(to_body) / (d_sun * d_body), -1.0, 1.0));
  if (c >= a + b) return 1.0;                   // discs apart
  if (c <= b - a) return 0.0;                   // umbra: the body covers the Sun
  if (c <= a - b) return 1.0 - (b * b) / (a * a);  // annular: the body inside the Sun's disc
  // Partial overlap of the two discs (M&G Eq. 3.92-3.94).
  const double x = (c * c + a * a - b * b) / (2.0 * c);
  const double y = std::sqrt(std::max(0.0, a * a - x * x));
  const double area = a * a * std::acos(std::clamp(x / a, -1.0, 1.0)) +
                      b * b * std::acos(std::clamp((c - x) / b, -1.0, 1.0)) - c * y;
  return std::clamp(1.0 - area / (kPi * a * a), 0.0, 1.0);
}

double lit_fraction_cylindrical(const Vec3& r_sc, const Vec3& r_sun, const Vec3& r_body, double R_body) {
  const Vec3 s = (r_sun - r_body).normalized();
  const Vec3 rel = r_sc - r_body;
  const double along = rel.dot(s);
  if (along >= 0.0) return 1.0;  // on the Sun's side of the body
  return (rel - along * s).norm() < R_body ? 0.0 : 1.0;
}

UmbraCone umbra_cone(double R_body, double sun_distance, double R_sun) {
  const double dR = R_sun - R_body;  // > 0 for Mars and its moons
  return {R_body * sun_distance / dR, std::asin(std::min(1.0, dR / sun_distance))};
}

double lit_fraction_conical(const Vec3& r_sc, const Vec3& r_sun, const std::vector<Occulter>& bodies,
                            double R_sun) {
  std::vector<double> covered;
  covered.reserve(bodies.size());
  for (const Occulter& b : bodies) covered.push_back(1.0 - lit_fraction_conical(r_sc, r_sun, b.r_N, b.radius, R_sun));
  // Sorted: the same sum in the same order, whatever order the bodies came in.
  std::sort(covered.begin(), covered.end());
  double sum = 0.0;
  for (double f : covered) sum += f;
  return std::max(0.0, 1.0 - sum);
}

const std::array<MarsMoon, 2>& mars_moons() {
  // JPL SSD mean elements (node + w + M at J2000; n) and mean radii.
  static const std::array<MarsMoon, 2> moons{{
      {"Phobos", 9376.0, 11.08, 207.784 + 150.057 + 91.059, 1128.8447569},
      {"Deimos", 23458.0, 6.2, 24.525 + 260.729 + 325.329, 285.1618790},
  }};
  return moons;
}

Vec3 moon_position_N(const MarsMoon& moon, double t_j2000) {
  const double u = (moon.longitude0 + moon.rate * t_j2000 / 86400.0) * kDeg;
  return moon.orbit_radius * Vec3(std::cos(u), std::sin(u), 0.0);
}

}  // namespace marsadcs
