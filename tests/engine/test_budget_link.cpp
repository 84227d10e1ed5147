// The relay link and science time (engine/budget/budget.hpp) against the LMO-GMO geometry computed
// here from the two orbits: the link's windows open and close at the crossings of the antenna
// cone (within one step) and never while Mars hides the GMO; science time is the sensor on nadir.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <vector>

#include "engine/modes.hpp"
#include "engine/mrp.hpp"
#include "engine/orbit.hpp"
#include "engine/scenario.hpp"
#include "engine/simulate.hpp"

using namespace marsadcs;

namespace budget_link_test {

// The times in [0, T] where f changes sign, each to 1e-6 s (sampled every 1 s, then bisected).
std::vector<double> sign_changes(const std::function<double(double)>& f, double T) {
  std::vector<double> out;
  double a = 0.0, fa = f(0.0);
  for (double b = 1.0; b <= T; b += 1.0) {
    const double fb = f(b);
    if ((fa < 0) != (fb < 0)) {
      double lo = a, hi = b;
      while (hi - lo > 1e-6) {
        const double mid = 0.5 * (lo + hi);
        ((f(mid) < 0) == (fa < 0) ? lo : hi) = mid;
      }
      out.push_back(0.5 * (lo + hi));
    }
    a = b;
    fa = fb;
  }
  return out;
}

// The times of the samples at which the flag differs from the sample before.
std::vector<double> flag_changes(const Trajectory& tr, bool BudgetSample::*flag) {
  std::vector<double> out;
  for (std::size_t k = 1; k < tr.samples.size(); ++k)
    if (tr.budget[k].*flag != tr.budget[k - 1].*flag) out.push_back(tr.samples[k].t);
  return out;
}

// Each logged change lies within one step after its crossing (the flag is sampled at the steps).
void check_changes(const std::vector<double>& logged, const std::vector<double>& crossings, double dt) {
  REQUIRE(logged.size() == crossings.size());
  for (std::size_t i = 0; i < logged.size(); ++i) {
    CHECK(logged[i] >= crossings[i]);
    CHECK(logged[i] - crossings[i] <= dt);
  }
}

}  // namespace budget_link_test

TEST_CASE("Link windows open and close where the antenna cone crosses the GMO direction", "[budget][link]") {
  using namespace budget_link_test;
  Scenario s = paper_scenario();
  s.lmo.inclination = 0.0;  // coplanar with the GMO: the zenith sweeps through it every synodic period
  Link l;
  l.antenna_B = -Vec3::UnitX();  // -b1: the zenith while nadir pointing (r1 = -i_r)
  l.half_angle = 20.0 * kDeg;
  l.max_range = 1e6;
  l.rate = 256.0;
  s.link = l;
  s.mode_duration = 30000.0;
  // The craft starts on the nadir frame, turning with it: it stays there (a spin about b3).
  const Orbit lmo = scenario_orbit(s, s.lmo), gmo = scenario_orbit(s, s.gmo);
  const Reference ref = mode_info(Mode::nadir).reference(ReferenceContext{s, lmo, gmo}, lmo.at(0.0), 0.0);
  s.sigma0_BN = dcm_to_mrp(ref.dcm_RN);
  s.omega0_BN_B = ref.dcm_RN * ref.omega_RN_N;
  validate(s);
  const Trajectory tr = simulate(s, Case::single(Mode::nadir));
  REQUIRE(tr.budget.size() == tr.samples.size());
  // The angle between the zenith and the line of sight to the GMO, from the orbits alone.
  const auto cone = [&](double t) {
    const Vec3 rL = lmo.r_N(t), d = gmo.r_N(t) - rL;
    return std::acos(std::clamp(rL.normalized().dot(d.normalized()), -1.0, 1.0)) - 20.0 * kDeg;
  };
  const std::vector<double> crossings = sign_changes(cone, s.mode_duration);
  REQUIRE(crossings.size() >= 4);  // two windows at least
  check_changes(flag_changes(tr, &BudgetSample::link_up), crossings, s.dt);
  CHECK(tr.budget.front().link_up == (cone(0.0) < 0));
}

TEST_CASE("No link while Mars hides the GMO: the windows end at the limb crossings", "[budget][link]") {
  using namespace budget_link_test;
  Scenario s = paper_scenario();
  Link l;
  l.half_angle = 180.0 * kDeg;  // any attitude: only the line of sight (and range) decide
  l.max_range = 1e6;
  l.rate = 256.0;
  s.link = l;
  s.mode_duration = 30000.0;
  validate(s);
  const Trajectory tr = simulate(s, Case::free());  // the attitude does not matter here
  const Orbit lmo = scenario_orbit(s, s.lmo), gmo = scenario_orbit(s, s.gmo);
  // Seen from the LMO, Mars is a disc of angular radius asin(R / r) about nadir; the GMO, beyond
  // the tangent points, is hidden while it lies inside that disc (positive: visible).
  const auto visible = [&](double t) {
    const Vec3 rL = lmo.r_N(t), d = gmo.r_N(t) - rL;
    const double from_nadir = std::acos(std::clamp((-rL).normalized().dot(d.normalized()), -1.0, 1.0));
    return from_nadir - std::asin(s.mars_radius / rL.norm());
  };
  const std::vector<double> limb = sign_changes(visible, s.mode_duration);
  REQUIRE(limb.size() >= 2);
  check_changes(flag_changes(tr, &BudgetSample::link_up), limb, s.dt);
  std::size_t hidden = 0;
  for (std::size_t k = 0; k < tr.samples.size(); ++k)
    if (visible(tr.samples[k].t) < 0) {
      ++hidden;
      CHECK_FALSE(tr.budget[k].link_up);
    }
  CHECK(hidden > 100);
  // A range limit below the GMO's nearest distance closes the link altogether.
  s.link->max_range = 1000.0;
  const Trajectory none = simulate(s, Case::free(), 2000.0);
  for (const BudgetSample& b : none.budget) REQUIRE_FALSE(b.link_up);
}

TEST_CASE("Science time is the sensor within its cone of nadir", "[budget][science]") {
  Scenario s = paper_scenario();
  Science sc;
  sc.sensor_B = Vec3::UnitX();  // b1: nadir in the nadir frame
  sc.half_angle = 2.0 * kDeg;
  s.science = sc;
  validate(s);
  const Trajectory tr = simulate(s, Case::single(Mode::nadir));
  // The logged flag is the angle between b1 and -r_LMO, computed here from the logged attitude.
  std::size_t on = 0;
  for (std::size_t k = 0; k < tr.samples.size(); ++k) {
    const Vec3 b1_N = mrp_to_dcm(tr.samples[k].sigma_BN).transpose() * Vec3::UnitX();
    const double angle = std::acos(std::clamp(-b1_N.dot(tr.samples[k].r_LMO_N.normalized()), -1.0, 1.0));
    if (std::abs(angle - 2.0 * kDeg) > 1e-9) REQUIRE(tr.budget[k].science == (angle < 2.0 * kDeg));
    on += tr.budget[k].science;
  }
  // The craft tumbles first (the paper's initial rate), then settles on nadir: both states occur.
  CHECK(on > 100);
  CHECK(on < tr.samples.size());
  CHECK_FALSE(tr.budget.front().science);
}
