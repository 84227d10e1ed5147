// Null-space management of the wheel speeds (engine/flight/null_space.hpp): its torques put no
// torque on the body, the null-space speed decays as the law's closed form says, the clip keeps
// the body's command, total momentum is kept, and the pyramid with 23 % of max speed in
// the null space.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/actuators/wheels.hpp"
#include "engine/flight/null_space.hpp"
#include "engine/flight/wheel_allocation.hpp"
#include "engine/mrp.hpp"
#include "engine/reference.hpp"
#include "engine/simulate.hpp"
#include "io/scenario_toml.hpp"

using namespace marsadcs;

namespace null_space_test {

// The shipped example's pyramid (no friction) and thrusters; extra: more [wheels] lines.
std::string pyramid_text(const std::string& speed0, const std::string& extra) {
  return "[wheels]\naxes = [[0.57735, 0.57735, 0.57735], [-0.57735, 0.57735, 0.57735], [-0.57735, -0.57735, 0.57735], "
         "[0.57735, -0.57735, 0.57735]]\ninertia = 6e-4\nmax_torque = 0.01\nmax_speed = 6000\nspeed0 = " + speed0 +
         "\n" + extra + "[momentum]\nthruster_torque = 5e-3\narm = 0.15\nisp = 70\n";
}

Scenario parse(const std::string& text) { return parse_scenario(text, "null_space.toml"); }

// At rest on the Sun reference: the law asks (almost) nothing, a torque-free hold.
Scenario at_rest(Scenario s) {
  s.omega0_BN_B.setZero();
  s.sigma0_BN = dcm_to_mrp(sun_reference().dcm_RN);
  return s;
}

// The pyramid's null space, written out independently of P_N: n = (1, -1, 1, -1) / 2 (G_s n = 0
// by the axes' symmetry), so the null-space part of Omega is (n . Omega) n.
double null_coordinate(const WheelVec& Omega) { return 0.5 * (Omega[0] - Omega[1] + Omega[2] - Omega[3]); }

Wheels pyramid_wheels(double tau) {
  Wheels w = parse(pyramid_text("0", "null_time_constant = " + std::to_string(tau) + "\n")).wheels.value();
  return w;
}

constexpr double kRpm = kRadPerSecPerRpm;

}  // namespace null_space_test

using namespace null_space_test;

TEST_CASE("null space: P_N is the projector onto null(G_s) and u_null puts no torque on the body", "[engine]") {
  const Wheels w = pyramid_wheels(100.0);
  const NullSpaceManagement ns(w);
  // The pyramid's P_N in closed form: n n^T with n = (1, -1, 1, -1) / 2. The axes are rounded to
  // 0.57735 and normalised on reading, which keeps their symmetry: 1e-15 is rounding of a 3x3
  // inverse times G_s (entries of order 1).
  WheelVec n(4);
  n << 0.5, -0.5, 0.5, -0.5;
  CHECK((ns.projector() - n * n.transpose()).cwiseAbs().maxCoeff() < 1e-15);
  WheelVec Omega(4);
  Omega << 3000, -1000, 500, 2000;
  Omega *= kRpm;
  const WheelVec u_null = ns.torque(Omega);
  // -(J_s / tau) (n . Omega) n: 6e-4 / 100 x 1250 rpm: about 7.9e-4 N m a wheel.
  CHECK((u_null + 6e-4 / 100.0 * null_coordinate(Omega) * n).norm() < 1e-15);
  // G_s u_null = 0: 1e-14 of |u_null| is rounding (a sum of four products of order 1e-3).
  CHECK((w.G_s * u_null).norm() < 1e-14 * u_null.norm());
  REQUIRE(u_null.norm() > 1e-4);  // the torques are there (the check above can fail)
  // Six wheels: a 3-dimensional null space, P_N symmetric, idempotent, of trace 3.
  Wheels six = w;
  six.G_s.resize(3, 6);
  six.G_s << 1, 0, 0, 0.6, 0, 0.8,  //
      0, 1, 0, 0.8, 0.6, 0,         //
      0, 0, 1, 0, 0.8, 0.6;
  six.J_s.setConstant(6, 6e-4);
  const NullSpaceManagement ns6(six);
  const WheelMat& P = ns6.projector();
  CHECK((P - P.transpose()).cwiseAbs().maxCoeff() < 1e-15);
  CHECK((P * P - P).cwiseAbs().maxCoeff() < 1e-14);
  CHECK(std::abs(P.trace() - 3.0) < 1e-14);
  CHECK((six.G_s * P).cwiseAbs().maxCoeff() < 1e-14);
}

TEST_CASE("null space: the allocation adds it within the headroom, the body's torque unchanged", "[engine]") {
  const Wheels w = pyramid_wheels(10.0);
  Wheels off = w;
  off.null_time_constant.reset();
  const WheelAllocation with(w), without(off);
  WheelVec Omega(4);
  Omega << 4000, -4000, 4000, -4000;  // all in the null space: u_null = -(6e-5) 4000 rpm ~ 2.5e-2 N m
  Omega *= kRpm;
  bool sat_with = false, sat_without = false;
  // A body command that leaves some headroom: -G_s^+ u_B about 3e-3 N m a wheel.
  const Vec3 u_B(0.004, -0.003, 0.005);
  const WheelVec a = with.motor_torques(u_B, Omega, sat_with);
  const WheelVec b = without.motor_torques(u_B, Omega, sat_without);
  CHECK(sat_with == sat_without);
  CHECK_FALSE(sat_with);
  // Scaled into the headroom: one wheel at the limit, none beyond, the body torque as without.
  CHECK(a.cwiseAbs().maxCoeff() <= w.max_torque);
  CHECK(a.cwiseAbs().maxCoeff() == Approx(w.max_torque).epsilon(1e-12));
  CHECK((w.G_s * (a - b)).norm() < 1e-14 * (a - b).norm());
  REQUIRE((a - b).norm() > 1e-3);
  // The difference is along the null space and slows the wheels (n . Omega > 0 here).
  CHECK(null_coordinate(a - b) < 0.0);
  // A wheel at max_speed that the null torque would spin faster: no null torque at all.
  WheelVec at_limit(4);
  at_limit << -4000, -6000, -4000, 4000;  // n . Omega = -3000 rpm: u_null pushes wheel 2 further negative
  at_limit *= kRpm;
  const WheelVec c = with.motor_torques(u_B, at_limit, sat_with);
  const WheelVec d = without.motor_torques(u_B, at_limit, sat_without);
  REQUIRE(NullSpaceManagement(w).torque(at_limit)[1] < 0.0);
  CHECK((c - d).norm() == 0.0);
}

TEST_CASE("null space: the null-space speed decays to the target as the held-torque closed form says", "[engine]") {
  // dz/dt = -z / tau with u_null held over each step h: z_k+1 = (1 - h / tau) z_k exactly (RK4 is
  // exact for a constant rate). The continuous curve exp(-t / tau) lies above it by a relative
  // 1 - exp(-t h / (2 tau (tau - h))) at most (ln(1 - x) >= -x - x^2 / (2 (1 - x)), x = h / tau).
  // 23 % of max speed along n, decaying to a 300 rpm bias, at the paper's dt = 1 s.
  const double tau = 60.0;
  const Scenario s = at_rest(parse(pyramid_text("[1380, -1380, 1380, -1380]",
                                                "null_time_constant = 60\nnull_target = [300, -300, 300, -300]\n")));
  const Trajectory tr = simulate(s, Case::single(Mode::sun), 600.0);
  const double target = null_coordinate(WheelVec(s.wheels->null_target));
  const double z0 = null_coordinate(tr.wheels.front().Omega) - target;
  REQUIRE(std::abs(z0) > 1000 * kRpm);
  double held = 1.0, worst_held = 0.0, worst_exp = 0.0;
  for (std::size_t k = 0; k < tr.samples.size(); ++k) {
    if (k > 0) held *= 1.0 - (tr.samples[k].t - tr.samples[k - 1].t) / tau;
    const double z = null_coordinate(tr.wheels[k].Omega) - target;
    const double t = tr.samples[k].t;
    worst_held = std::max(worst_held, std::abs(z - held * z0) / std::abs(z0));
    // Against the analytic curve, within that distance (and the rounding allowed below).
    const double h = s.dt;
    const double bound = (1.0 - std::exp(-t * h / (2.0 * tau * (tau - h)))) * std::exp(-t / tau);
    worst_exp = std::max(worst_exp, std::abs(z - std::exp(-t / tau) * z0) / std::abs(z0) / (bound + 1e-11));
  }
  std::printf("null space: |z - (1 - h/tau)^k z0| / |z0| <= %.3g; exp(-t/tau) within %.3g of its bound\n",
              worst_held, worst_exp);
  // Rounding: 6000 steps of a few ulps on Omega ~ 1e2 rad/s against z0 ~ 1e2: 1e-11 leaves room.
  CHECK(worst_held < 1e-11);
  CHECK(worst_exp <= 1.0);
  // At 10 tau the null-space speed is at the target (e^-10 of 1080 rpm: 0.05 rpm).
  CHECK(std::abs(null_coordinate(tr.wheels.back().Omega) - target) < 0.1 * kRpm);
  // No thruster fired: the null-space speed is none of theirs.
  for (const WheelSample& x : tr.wheels) REQUIRE_FALSE(x.unloading);
}

TEST_CASE("null space: with and without the key the body moves the same and total momentum is kept", "[engine]") {
  // The paper's initial tumble taken up by the wheels (no detumble, no thrusters' unloading in
  // reach: |h_B| ~ 0.37 N m s), 23 % of max speed in the null space. The null-space speeds do not
  // enter the body's equation (G_s h_s has no null-space part), so omega_BN_B differs by rounding
  // alone; no external torque, so H_N is constant with the motor torques internal.
  const std::string speed0 = "[1380, -1380, 1380, -1380]";
  // At dt = 0.1 s, where the wheel test bounds RK4's drift of H_N by 1e-10.
  const std::string head = "[control]\nlaw = \"pd_gyro\"\n[simulation]\ndt = 0.1\n";
  Scenario with = parse(head + pyramid_text(speed0, "null_time_constant = 60\n"));
  Scenario without = parse(head + pyramid_text(speed0, ""));
  with.momentum.reset();
  without.momentum.reset();
  const Trajectory a = simulate(with, Case::single(Mode::sun), 600.0);
  const Trajectory b = simulate(without, Case::single(Mode::sun), 600.0);
  REQUIRE(a.samples.size() == b.samples.size());
  const WheelPlant plant(*with.wheels, with.inertia);
  const Vec3 H0 = plant.total_momentum_N({a.samples[0].sigma_BN, a.samples[0].omega_BN_B, a.wheels[0].Omega});
  double d_omega = 0.0, d_H = 0.0, d_null_without = 0.0;
  const double n0 = null_coordinate(b.wheels.front().Omega);
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    d_omega = std::max(d_omega, (a.samples[k].omega_BN_B - b.samples[k].omega_BN_B).norm());
    const Vec3 H = plant.total_momentum_N({a.samples[k].sigma_BN, a.samples[k].omega_BN_B, a.wheels[k].Omega});
    d_H = std::max(d_H, (H - H0).norm() / H0.norm());
    d_null_without = std::max(d_null_without, std::abs(null_coordinate(b.wheels[k].Omega) - n0) / std::abs(n0));
  }
  std::printf("null space: max |omega_with - omega_without| %.3g rad/s, H_N drift %.3g, null drift without %.3g\n",
              d_omega, d_H, d_null_without);
  // 3 deg/s = 5e-2 rad/s: 1e-12 rad/s is rounding amplified over 6000 steps of a stable loop.
  CHECK(d_omega < 1e-12);
  // RK4's momentum drift at the paper's dt, as the wheel test without null-space management.
  CHECK(d_H < 1e-10);
  // Without the key nothing manages the null-space speed: it stays where it started.
  CHECK(d_null_without < 1e-12);
  CHECK(std::abs(null_coordinate(a.wheels.back().Omega)) < 1e-3 * std::abs(n0));
}

TEST_CASE("null space: the issue's pyramid with 23 % of max speed in the null space and thrusters", "[engine]") {
  // As the shipped example (detumble on thrusters, pd_gyro) but started with 1380 rpm (23 % of
  // 6000) along the null space. Without the key the speed stays and no unloading starts (it
  // stops on |h_B|, which the null space does not hold); with it the speed reaches the target and
  // still no thruster fires for it: the propellant is the detumble's, the same in both runs.
  const std::string head = "[control]\nlaw = \"pd_gyro\"\ndetumble_rate = 0.1\n";
  const std::string speed0 = "[1380, -1380, 1380, -1380]";
  const Scenario with = parse(head + pyramid_text(speed0, "null_time_constant = 100\n"));
  const Scenario without = parse(head + pyramid_text(speed0, ""));
  const Trajectory a = simulate(with, Case::single(Mode::sun), 1500.0);
  const Trajectory b = simulate(without, Case::single(Mode::sun), 1500.0);
  int unloading_a = 0, unloading_b = 0;
  double thrust_a = 0.0, thrust_b = 0.0;
  for (std::size_t k = 0; k + 1 < a.wheels.size(); ++k) {
    unloading_a += a.wheels[k].unloading;
    unloading_b += b.wheels[k].unloading;
    thrust_a += a.wheels[k].thruster_B.cwiseAbs().sum() * (a.samples[k + 1].t - a.samples[k].t);
    thrust_b += b.wheels[k].thruster_B.cwiseAbs().sum() * (b.samples[k + 1].t - b.samples[k].t);
  }
  std::printf("null space: issue case: unloading steps %d / %d, thruster impulse %.6g / %.6g N m s, final null "
              "%.4g / %.4g rpm\n",
              unloading_a, unloading_b, thrust_a, thrust_b, null_coordinate(a.wheels.back().Omega) / kRpm,
              null_coordinate(b.wheels.back().Omega) / kRpm);
  CHECK(unloading_b == 0);
  CHECK(unloading_a == 0);
  // The detumble fires the same couples (the wheels idle then, the null rule too).
  CHECK(thrust_a == thrust_b);
  REQUIRE(thrust_a > 0.0);
  // Without the key the null-space coordinate stays at 2760 rpm (n . Omega, to rounding); with it,
  // from the end of the detumble (no null torque before), (1 - dt / tau) a step of it.
  const double z0 = null_coordinate(b.wheels.front().Omega);
  CHECK(std::abs(null_coordinate(b.wheels.back().Omega) / kRpm - 1380.0 * 2.0) < 1e-6);
  std::size_t k = 0;
  while (a.wheels[k].detumbling) ++k;
  REQUIRE(a.samples[k].t > 10.0);
  const double steps = (a.samples.back().t - a.samples[k].t) / with.dt;
  const double expected = z0 * std::pow(1.0 - with.dt / 100.0, steps);
  CHECK(std::abs(null_coordinate(a.wheels.back().Omega) - expected) < 1e-9 * std::abs(z0));
  CHECK(std::abs(expected) < 1e-6 * std::abs(z0));
}

TEST_CASE("null space: refused where it cannot work, and round-tripped through scenario.toml", "[io]") {
  // Unequal spin inertias: a null-space speed is then no null-space momentum.
  CHECK_THROWS_WITH(parse("[wheels]\naxes = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.57735, 0.57735, 0.57735]]\n"
                          "inertia = [6e-4, 6e-4, 6e-4, 7e-4]\nmax_torque = 0.01\nmax_speed = 6000\n"
                          "null_time_constant = 100\n"),
                    Catch::Contains("wheels.null_time_constant: needs equal spin inertias"));
  CHECK_THROWS_WITH(parse(pyramid_text("0", "null_time_constant = 0.1\n")),
                    Catch::Contains("wheels.null_time_constant: tau = 0.1 s is below 2 dt"));
  const Scenario s = parse(pyramid_text("0", "null_time_constant = 100\nnull_target = [300, -300, 300, -300]\n"));
  const std::string toml = scenario_to_toml(s);
  CHECK(toml.find("null_time_constant = 100") != std::string::npos);
  const Scenario back = parse_scenario(toml, "back.toml");
  CHECK(*back.wheels->null_time_constant == 100.0);
  CHECK((back.wheels->null_target - s.wheels->null_target).norm() == 0.0);
  // Without the keys scenario.toml names neither (the wheel examples' bytes as before).
  const std::string plain = scenario_to_toml(parse(pyramid_text("0", "")));
  CHECK(plain.find("null_") == std::string::npos);
}
