// The momentum budget (analysis/momentum_budget.*): the gravity gradient's secular and cyclic
// momentum in inertial Sun pointing against the closed form of the orbit and inertia, a constant
// body torque's secular rate, the predicted first unload against the simulated one, and the
// wheel array's envelope against the pyramid's closed form.
#include <catch2/catch.hpp>

#include <cmath>

#include "analysis/momentum_budget.hpp"
#include "engine/mrp.hpp"
#include "engine/orbit.hpp"
#include "engine/reference.hpp"
#include "engine/simulate.hpp"
#include "engine/units.hpp"

using namespace marsadcs;

namespace momentum_budget_test {

// Four wheels at azimuths 45, 135, 225, 315 deg and elevation beta, each holding h at max_speed.
Wheels pyramid(double beta, double h) {
  Wheels w;
  w.G_s = WheelAxes(3, 4);
  for (int i = 0; i < 4; ++i) {
    const double a = (45.0 + 90.0 * i) * kDeg;
    w.G_s.col(i) = Vec3(std::cos(beta) * std::cos(a), std::cos(beta) * std::sin(a), std::sin(beta));
  }
  w.max_speed = 6000 * kRadPerSecPerRpm;
  w.J_s = WheelVec::Constant(4, h / w.max_speed);
  w.max_torque = 0.01;
  w.speed0 = WheelVec::Zero(4);
  return w;
}

// The paper's craft with the example's wheel pyramid (54.7 deg: J_s 6e-4 kg m^2, 6000 rpm, no
// friction), starting at rest on the Sun frame R_s (inertially fixed), so that the run holds it.
Scenario inertial_scenario() {
  Scenario s = paper_scenario();
  s.control.law = ControlDesign::Law::pd_gyro;
  s.wheels = pyramid(std::asin(1.0 / std::sqrt(3.0)), 6e-4 * 6000 * kRadPerSecPerRpm);
  s.sigma0_BN = dcm_to_mrp(sun_reference().dcm_RN);
  s.omega0_BN_B = Vec3::Zero();
  s.environment.shadow = ShadowModel::cylindrical;  // an environment key: the torques are logged
  return s;
}

}  // namespace momentum_budget_test

TEST_CASE("momentum budget: the gravity gradient in inertial Sun pointing against its closed form", "[analysis][momentum]") {
  using namespace momentum_budget_test;
  Scenario s = inertial_scenario();
  s.gravity_gradient = true;
  const double T = circular_period(s.lmo, s.mu), n = 2.0 * kPi / T;
  const Trajectory tr = simulate(s, Case::single(Mode::sun), 2.0 * T + 10.0);
  const MomentumBudget b = momentum_budget(s, tr);
  REQUIRE(b.whole_orbits == 2);
  REQUIRE(b.sources.size() == 1);
  const SourceBudget& gg = b.sources.front();
  CHECK(gg.label == "gravity gradient");
  // Closed form. B = R_s = [RN] fixed; r_hat_N = cos th e + sin th p (3-1-3 Omega, i, th), so in B
  // r = cos th a + sin th c, a = [RN] e, c = [RN] p, and L_B = 3 n^2 (r x [I] r): component j is
  // 3 n^2 dI_j r_p r_q ((p, q) = (2, 3), (3, 1), (1, 2); dI = I3 - I2, I1 - I3, I2 - I1), with
  // r_p r_q = M + cos(2 th) X / 2 + sin(2 th) Y / 2, M = (a_p a_q + c_p c_q) / 2,
  // X = a_p a_q - c_p c_q, Y = a_p c_q + a_q c_p. The mean over an orbit is 3 n^2 dI M; the rest
  // integrates (th = th0 + n t) to (3 n dI / 4) (sin(2 th) X - cos(2 th) Y): its amplitude per
  // axis is 3 n dI sqrt(X^2 + Y^2) / 4, in N ([NB] = [RN]^T) sqrt((NB P)_j^2 + (NB Q)_j^2).
  const Mat3 RN = sun_reference().dcm_RN;
  const double O = s.lmo.raan, i = s.lmo.inclination;
  const Vec3 a = RN * Vec3(std::cos(O), std::sin(O), 0.0);
  const Vec3 c = RN * Vec3(-std::sin(O) * std::cos(i), std::cos(O) * std::cos(i), std::sin(i));
  const Vec3 I = s.inertia;
  const Vec3 dI(I[2] - I[1], I[0] - I[2], I[1] - I[0]);
  const int p_of[3] = {1, 2, 0}, q_of[3] = {2, 0, 1};
  Vec3 rate, P, Q;
  for (int j = 0; j < 3; ++j) {
    const int p = p_of[j], q = q_of[j];
    rate[j] = 3.0 * n * n * dI[j] * 0.5 * (a[p] * a[q] + c[p] * c[q]);
    P[j] = 0.75 * n * dI[j] * (a[p] * a[q] - c[p] * c[q]);
    Q[j] = -0.75 * n * dI[j] * (a[p] * c[q] + a[q] * c[p]);
  }
  const Vec3 amp_B = (P.cwiseAbs2() + Q.cwiseAbs2()).cwiseSqrt();
  const Vec3 amp_N = ((RN.transpose() * P).cwiseAbs2() + (RN.transpose() * Q).cwiseAbs2()).cwiseSqrt();
  REQUIRE(amp_B.maxCoeff() > 1e-3);  // ~ 3 n dI / 4 ~ 3e-3 N m s: the test has something to see
  // 1 %, of each axis and at least of the largest (an axis whose closed form is ~0): the run holds
  // R_s to the law's steady error under ~1e-5 N m (~1e-3 deg), the samples (1 s) resolve the
  // 2 n harmonic to (2 n dt)^2 / 8 ~ 1e-6.
  auto near = [](const Vec3& got, const Vec3& want, double scale) {
    for (int j = 0; j < 3; ++j) CHECK(std::abs(got[j] - want[j]) <= 0.01 * std::max(std::abs(want[j]), scale));
  };
  near(gg.cyclic_B, amp_B, amp_B.maxCoeff());
  near(gg.cyclic_N, amp_N, amp_N.maxCoeff());
  near(gg.secular_B, rate, rate.cwiseAbs().maxCoeff());
  near(gg.secular_N, RN.transpose() * rate, rate.cwiseAbs().maxCoeff());
  REQUIRE(rate.cwiseAbs().maxCoeff() > 1e-7);
  CHECK(b.secular_B == gg.secular_B);
}

TEST_CASE("momentum budget: a constant body torque in inertial pointing has the secular rate L, and the first unload comes when predicted", "[analysis][momentum]") {
  using namespace momentum_budget_test;
  Scenario s = inertial_scenario();
  const Vec3 L(4e-5, -2.5e-5, 1.5e-5);  // [N m]
  s.disturbance_torque = L;
  s.momentum = MomentumUnloading{0.8, 0.2, 5e-3, 0.15, 70.0};
  const Trajectory tr = simulate(s, Case::single(Mode::sun), 9000.0);
  const MomentumBudget b = momentum_budget(s, tr);
  REQUIRE(b.sources.size() == 1);
  CHECK(b.sources.front().label == "body-fixed");
  // Trapezoids of a constant are exact: H_B(t_k) = L t_k to round-off, and so the mean rate.
  CHECK((b.secular_B - L).norm() <= 1e-12 * L.norm());
  CHECK(b.sources.front().cyclic_B.norm() <= 1e-12 * L.norm() * b.window_s);
  // In N: [RN]^T L while the craft holds R_s (to the law's steady error, ~1e-4 rad here, and for
  // the last ~100 s after the first unload, which turns it: together under 1e-3 of |L|).
  CHECK((b.secular_N - sun_reference().dcm_RN.transpose() * L).norm() <= 1e-3 * L.norm());
  // The wheels take L from rest; the first unload (some |Omega_i| >= 0.8 max_speed) at the first
  // sample at or after the predicted crossing: within one step.
  REQUIRE(b.simulated_first_unload_s);
  REQUIRE(b.predicted_first_unload_s);
  CHECK(*b.simulated_first_unload_s > 1000.0);
  CHECK(std::abs(*b.predicted_first_unload_s - *b.simulated_first_unload_s) <= s.dt);
  // The cycle model: unloads per sol times the cycle is a sol; per year the sols of a Mars year.
  REQUIRE(b.cycle_s);
  CHECK(b.unloads_per_sol * *b.cycle_s == Approx(kSecondsPerSol).epsilon(1e-12));
  CHECK(b.propellant_g_per_year == Approx(b.propellant_g_per_sol * kSolsPerMarsYear).epsilon(1e-12));
  CHECK(b.propellant_per_unload_g > 0.0);
  // The run's h_B stays inside the envelope (the wheels unload at 80 % of a wheel's speed).
  CHECK(b.margin > 0.0);
  CHECK(b.margin < 1.0);
}

TEST_CASE("momentum envelope of a 4-wheel pyramid: 4 h sin beta along its axis, 2 sqrt(2) h cos beta across", "[analysis][momentum]") {
  using namespace momentum_budget_test;
  // Along b3 every wheel adds h sin beta; along b1 (between two azimuths) the support
  // sum h |g_k . b1| = 4 h cos beta cos 45 deg is reached with zero b2 and b3 components.
  for (double beta_deg : {20.0, 35.26438968, 54.7356103, 70.0}) {
    const double beta = beta_deg * kDeg, h = 0.377;
    const Wheels w = pyramid(beta, h);
    CHECK(std::abs(momentum_envelope(w, Vec3::UnitZ()) - 4.0 * h * std::sin(beta)) <= 1e-12);
    CHECK(std::abs(momentum_envelope(w, -Vec3::UnitZ()) - 4.0 * h * std::sin(beta)) <= 1e-12);
    CHECK(std::abs(momentum_envelope(w, Vec3::UnitX()) - 2.0 * std::sqrt(2.0) * h * std::cos(beta)) <= 1e-12);
    CHECK(std::abs(momentum_envelope(w, Vec3::UnitY() * 3.0) - 2.0 * std::sqrt(2.0) * h * std::cos(beta)) <= 1e-12);
  }
  // Three orthogonal wheels: the cube [-h, h]^3, whose corner lies sqrt(3) h out.
  Wheels cube = pyramid(0.5, 1.0);
  cube.G_s = WheelAxes::Identity(3, 3);
  cube.J_s = WheelVec::Constant(3, 0.2 / cube.max_speed);
  CHECK(std::abs(momentum_envelope(cube, Vec3(1.0, 1.0, 1.0)) - std::sqrt(3.0) * 0.2) <= 1e-12);
  CHECK(std::abs(momentum_envelope(cube, Vec3(1.0, 0.5, 0.0)) - std::sqrt(1.25) * 0.2) <= 1e-12);
}

TEST_CASE("momentum budget refuses a run without wheels or without environment rows", "[analysis][momentum]") {
  using namespace momentum_budget_test;
  Scenario s = inertial_scenario();
  std::vector<Sample> samples(3);
  for (int k = 0; k < 3; ++k) samples[std::size_t(k)].t = k;
  std::vector<WheelSample> wheels(3);
  CHECK_THROWS_AS(momentum_budget(s, samples, wheels, {}), InputError);
  s.wheels.reset();
  CHECK_THROWS_AS(momentum_budget(s, samples, wheels, std::vector<EnvironmentSample>(3)), InputError);
}
