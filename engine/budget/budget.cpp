#include "engine/budget/budget.hpp"

#include <algorithm>
#include <cmath>

#include "engine/mrp.hpp"
#include "engine/scenario.hpp"
#include "engine/simulate.hpp"

namespace marsadcs {

double array_power(const Power& p, const Environment& env, const SunState& sun, const Mat3& dcm_BN, const Vec3& r_N,
                   double mars_radius, double t) {
  const double cos_incidence = (dcm_BN.transpose() * p.array_normal_B).dot(sun.s_N);
  if (!(cos_incidence > 0.0)) return 0.0;
  const double nu = lit_fraction(env, r_N, sun, mars_radius, t);
  return p.array_efficiency * p.array_area * sun.flux * nu * cos_incidence;
}

bool line_of_sight_clear(const Vec3& a, const Vec3& b, double R) {
  // The point of the segment a + tau (b - a), tau in [0, 1], nearest the origin.
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  const double tau = dd > 0.0 ? std::clamp(-a.dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + tau * d).squaredNorm() > R * R;
}

bool link_up(const Link& l, const Mat3& dcm_BN, const Vec3& r_LMO_N, const Vec3& r_GMO_N, double mars_radius) {
  const Vec3 d = r_GMO_N - r_LMO_N;
  const double range = d.norm();
  if (!(range <= l.max_range) || !(range > 0.0)) return false;
  const Vec3 antenna_N = dcm_BN.transpose() * l.antenna_B;
  if (!(antenna_N.dot(d) >= std::cos(l.half_angle) * range)) return false;
  return line_of_sight_clear(r_LMO_N, r_GMO_N, mars_radius);
}

bool science_on(const Science& sc, const Mat3& dcm_BN, const Vec3& r_LMO_N) {
  const Vec3 sensor_N = dcm_BN.transpose() * sc.sensor_B;
  return -sensor_N.dot(r_LMO_N) >= std::cos(sc.half_angle) * r_LMO_N.norm();
}

BudgetModel::BudgetModel(const Scenario& s) : s_(s) {
  if (s.power) E_ = s.power->soc0 * s.power->battery_capacity;
}

BudgetSample BudgetModel::step(const Sample& at, const WheelSample* wheels, double h) {
  BudgetSample out;
  const Mat3 dcm_BN = mrp_to_dcm(at.sigma_BN);
  if (s_.link) out.link_up = link_up(*s_.link, dcm_BN, at.r_LMO_N, at.r_GMO_N, s_.mars_radius);
  if (s_.science) out.science = science_on(*s_.science, dcm_BN, at.r_LMO_N);
  if (!s_.power) return out;
  const Power& p = *s_.power;
  out.P_in = array_power(p, s_.environment, environment_sun(s_.environment, at.t), dcm_BN, at.r_LMO_N, s_.mars_radius, at.t);
  out.P_load = p.load[std::size_t(at.mode)];
  if (wheels)
    for (Eigen::Index i = 0; i < wheels->Omega.size(); ++i)
      out.P_load += p.wheel_power + std::abs(wheels->u_s[i] * wheels->Omega[i]) / p.motor_efficiency;
  out.soc = E_ / p.battery_capacity;
  out.spilled = spilled_;
  out.missing = missing_;
  // The battery over the step, the powers held.
  const double E = E_ + (out.P_in - out.P_load) * h;
  if (E > p.battery_capacity) {
    spilled_ += E - p.battery_capacity;
    E_ = p.battery_capacity;
  } else if (E < 0.0) {
    missing_ += -E;
    E_ = 0.0;
  } else {
    E_ = E;
  }
  return out;
}

}  // namespace marsadcs
