// The power budget (engine/budget/budget.hpp) against closed forms: the orbit-average array power
// of a Sun-pointing craft at beta = 0 behind Mars' cylindrical shadow, eta A S (1 - f_ecl) with
// f_ecl = asin(R / r) / pi; and the battery's energy closure, integral (P_in - P_load) dt =
// delta E + spilled - missing, with the battery driven into both of its limits.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/modes.hpp"
#include "engine/mrp.hpp"
#include "engine/orbit.hpp"
#include "engine/scenario.hpp"
#include "engine/simulate.hpp"

using namespace marsadcs;

namespace budget_power_test {

// The paper's craft with arrays on b3 (0.12 m^2, eta 0.28), no loads, a 40 Wh battery.
Power test_power() {
  Power p;
  p.array_normal_B = Vec3::UnitZ();
  p.array_area = 0.12;
  p.array_efficiency = 0.28;
  p.battery_capacity = 40.0 * 3600.0;
  p.soc0 = 0.8;
  return p;
}

// The attitude of the mode's reference frame at t = 0 (the craft starts on its reference).
void start_on_reference(Scenario& s, Mode m) {
  const Orbit lmo = scenario_orbit(s, s.lmo), gmo = scenario_orbit(s, s.gmo);
  const Reference ref = mode_info(m).reference(ReferenceContext{s, lmo, gmo}, lmo.at(0.0), 0.0);
  s.sigma0_BN = dcm_to_mrp(ref.dcm_RN);
  s.omega0_BN_B = ref.omega_RN_N.isZero() ? Vec3::Zero() : Vec3(ref.dcm_RN * ref.omega_RN_N);
}

}  // namespace budget_power_test

TEST_CASE("Orbit-average array power of a Sun-pointing craft at beta 0 is eta A S (1 - f_ecl)", "[budget][power]") {
  using namespace budget_power_test;
  Scenario s = paper_scenario();
  // An equatorial LMO: its plane holds the fixed Sun (n2), beta = 0.
  s.lmo.inclination = 0.0;
  s.lmo.raan = 0.0;
  s.environment.shadow = ShadowModel::cylindrical;
  s.power = test_power();
  // Closed forms, computed here: behind the cylinder while theta is within alpha = asin(R / r) of
  // 270 deg (the anti-Sun direction -n2), for D = 2 alpha / n of the period T = 2 pi / n.
  const double r = s.lmo.radius, R = s.mars_radius, n = std::sqrt(s.mu / (r * r * r));
  const double alpha = std::asin(R / r), T = 2.0 * M_PI / n, D = 2.0 * alpha / n;
  const double f_ecl = std::asin(R / r) / M_PI;
  REQUIRE(std::abs(D / T - f_ecl) < 1e-15);
  // The step makes the sampled shadow exact: dt = D / m and the shadow entry half a step after
  // sample j, so that exactly the m samples j+1 .. j+m lie in the shadow and the held power
  // integrates the lit time T - D exactly (a sampled edge otherwise errs by up to dt, dt / T =
  // 1.4e-4 at dt = 1 s: far above the 1e-6 asked). What is left is round-off (~1e-13).
  const int m = 2000, j = 100;
  s.dt = D / m;
  s.lmo.theta0 = 1.5 * M_PI - alpha - n * (j + 0.5) * s.dt;
  s.mode_duration = T;
  start_on_reference(s, Mode::sun);
  validate(s);
  const Trajectory tr = simulate(s, Case::single(Mode::sun));
  REQUIRE(tr.budget.size() == tr.samples.size());
  double E_in = 0.0;
  int dark = 0;
  for (std::size_t k = 0; k + 1 < tr.samples.size(); ++k) {
    E_in += tr.budget[k].P_in * (tr.samples[k + 1].t - tr.samples[k].t);
    dark += tr.budget[k].P_in == 0.0;
  }
  CHECK(dark == m);
  // S at the paper's fixed Sun, 1361 W/m^2 at 1 AU over 1.52368^2.
  const double S = 1361.0 / (1.52368 * 1.52368);
  const double expected = 0.28 * 0.12 * S * (1.0 - f_ecl);
  CHECK(std::abs(E_in / T - expected) / expected < 1e-6);
  // Without the shadow the same craft sees the Sun the whole orbit: the average is eta A S.
  s.environment.shadow = ShadowModel::none;
  const Trajectory lit = simulate(s, Case::single(Mode::sun));
  CHECK(std::abs(lit.budget[500].P_in - 0.28 * 0.12 * S) / (0.28 * 0.12 * S) < 1e-12);
}

TEST_CASE("The battery's energy closes: integral of P_in - P_load is delta E + spilled - missing", "[budget][power]") {
  using namespace budget_power_test;
  Scenario s = paper_scenario();
  s.environment.shadow = ShadowModel::conical;
  Power p = test_power();
  // A 1 Wh battery: the Sun-pointing surplus (~11 W) fills it in minutes, the 15 W of the GMO and
  // nadir modes empty it: both limits are met in the paper's mission.
  p.battery_capacity = 3600.0;
  p.soc0 = 0.5;
  p.load = {};
  for (const ModeInfo& row : mode_table()) p.load[std::size_t(row.mode)] = row.mode == Mode::sun ? 8.0 : 15.0;
  s.power = p;
  validate(s);
  const Trajectory tr = simulate(s, Case::full_mission());
  REQUIRE(tr.budget.size() == tr.samples.size());
  double net = 0.0, scale = 0.0;
  for (std::size_t k = 0; k + 1 < tr.samples.size(); ++k) {
    const double h = tr.samples[k + 1].t - tr.samples[k].t;
    net += (tr.budget[k].P_in - tr.budget[k].P_load) * h;
    scale += (tr.budget[k].P_in + tr.budget[k].P_load) * h;
    CHECK(tr.budget[k].soc >= 0.0);
    CHECK(tr.budget[k].soc <= 1.0);
  }
  const BudgetSample& first = tr.budget.front();
  const BudgetSample& last = tr.budget.back();
  CHECK(last.spilled > 1000.0);
  CHECK(last.missing > 1000.0);
  const double closure = (last.soc - first.soc) * p.battery_capacity + last.spilled - last.missing;
  // Round-off: one addition per step of numbers of size <= scale, ~6500 steps x 1e-16.
  CHECK(std::abs(net - closure) <= 1e-12 * scale);
  // The load is the mode's: sun 8 W, the others 15 W.
  for (std::size_t k = 0; k < tr.samples.size(); ++k)
    REQUIRE(tr.budget[k].P_load == (tr.samples[k].mode == Mode::sun ? 8.0 : 15.0));
}

TEST_CASE("With wheels the load adds wheel_power per wheel and |u_s Omega| / motor_efficiency", "[budget][power]") {
  Scenario s = paper_scenario();
  Wheels w;
  w.G_s = WheelAxes::Identity(3, 3);
  w.J_s = WheelVec::Constant(3, 0.01);
  w.speed0 = WheelVec::Constant(3, 100.0);
  w.max_torque = 0.2;
  w.max_speed = 700.0;
  s.wheels = w;
  Power p = budget_power_test::test_power();
  p.load = {};
  p.load[std::size_t(Mode::sun)] = 3.0;
  p.wheel_power = 0.5;
  p.motor_efficiency = 0.6;
  s.power = p;
  s.mode_duration = 200.0;
  validate(s);
  const Trajectory tr = simulate(s, Case::single(Mode::sun));
  REQUIRE(tr.wheels.size() == tr.samples.size());
  double peak = 0.0;
  for (std::size_t k = 0; k < tr.samples.size(); ++k) {
    double expected = 3.0;
    for (int i = 0; i < 3; ++i) expected += 0.5 + std::abs(tr.wheels[k].u_s[i] * tr.wheels[k].Omega[i]) / 0.6;
    CHECK(std::abs(tr.budget[k].P_load - expected) <= 1e-12 * expected);
    peak = std::max(peak, tr.budget[k].P_load - 4.5);
  }
  CHECK(peak > 1.0);  // the wheels' mechanical power counts (the detumble drives them hard)
}
