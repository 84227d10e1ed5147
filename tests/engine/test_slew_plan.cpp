// Planned slews ([guidance] slew = "eigenaxis", engine/guidance/): the bang-coast-bang profile
// against its closed form and an independent integration, the planned frame's kinematics against
// finite differences, the flown slew against the closed-form time, and the "step" default
// against the paper's run bit for bit.
#include <catch2/catch.hpp>

#include <cmath>

#include "engine/flight/wheel_allocation.hpp"
#include "engine/guidance/guidance.hpp"
#include "engine/mrp.hpp"
#include "engine/simulate.hpp"

using namespace marsadcs;

namespace slew_plan_test {

// The closed form of the issue: theta / w + w / alpha above theta = w^2 / alpha, else 2 sqrt(theta / alpha).
double closed_form_time(double theta, double w, double alpha) {
  return theta > w * w / alpha ? theta / w + w / alpha : 2.0 * std::sqrt(theta / alpha);
}

// The paper's craft at rest, the Sun frame (inertially fixed) as the target: a rest-to-rest slew.
Scenario resting_paper_craft(double max_rate_deg, double max_accel_deg) {
  Scenario s = paper_scenario();
  s.omega0_BN_B.setZero();
  s.control.law = ControlDesign::Law::pd_gyro;
  s.guidance.slew = SlewGuidance::Slew::eigenaxis;
  s.guidance.max_rate = max_rate_deg * kDeg;
  s.guidance.max_accel = max_accel_deg * kDeg;
  return s;
}

// A 4-wheel pyramid (the shipped wheels example's geometry).
Wheels pyramid_wheels() {
  Wheels w;
  const double c = 1.0 / std::sqrt(3.0);
  w.G_s.resize(3, 4);
  w.G_s << c, -c, -c, c,  //
      c, c, -c, -c,       //
      c, c, c, c;
  w.J_s.setConstant(4, 6e-4);
  w.speed0.setZero(4);
  w.max_torque = 0.01;
  w.max_speed = 600.0;
  return w;
}

}  // namespace slew_plan_test

using namespace slew_plan_test;

TEST_CASE("slew profile: closed-form duration, and an independent integration of its acceleration ends at theta at rest",
          "[engine][guidance]") {
  const double w = 1.0 * kDeg, alpha = 0.02 * kDeg;  // w^2 / alpha = 50 deg
  for (double theta_deg : {5.0, 49.0, 50.0, 51.0, 120.0, 180.0}) {
    const double theta = theta_deg * kDeg;
    const SlewProfile p = slew_profile(theta, w, alpha);
    CHECK(p.duration() == Approx(closed_form_time(theta, w, alpha)).epsilon(1e-12));
    CHECK(p.peak_rate <= w * (1.0 + 1e-12));
    // Integrate phi_ddot (as the profile reports it) with the midpoint rule at 1 ms: exact for a
    // piecewise-constant acceleration except in the steps holding a switch, where the error is
    // below alpha * 1 ms = 3.5e-7 rad/s in rate and 3.5e-7 rad/s x T ~ 1e-4 rad in angle.
    const double h = 1e-3;
    double phi = 0.0, phi_dot = 0.0;
    for (double tau = 0.0; tau < p.duration(); tau += h) {
      const double a = p.at(tau + 0.5 * h).phi_ddot;
      phi += phi_dot * h + 0.5 * a * h * h;
      phi_dot += a * h;
      CHECK(std::abs(phi_dot) <= w * (1.0 + 1e-9) + alpha * h);
    }
    CHECK(std::abs(phi - theta) < 2e-4);
    CHECK(std::abs(phi_dot) < 1e-6);
    // The profile's own angle and rate at the end.
    CHECK(p.at(p.duration()).phi == theta);
    CHECK(p.at(p.duration()).phi_dot == 0.0);
  }
}

TEST_CASE("slew plan on a moving reference: starts on the body, ends on the reference with its rate; rate and "
          "acceleration match finite differences",
          "[engine][guidance]") {
  // A reference turning at the LMO's orbital rate about a fixed axis (a nadir-like frame).
  const Vec3 axis_N = Vec3(0.2, -0.3, 0.93).normalized();
  const double n = 1.0e-3;  // [rad/s]
  auto reference_at = [&](double t) {
    Reference r;
    r.dcm_RN = mrp_to_dcm(std::tan(0.25 * n * t) * axis_N);  // C(axis, n t): omega_R/N = n axis
    r.omega_RN_N = n * axis_N;
    return r;
  };
  const Mat3 dcm_BN = mrp_to_dcm(Vec3(0.3, -0.4, 0.5));
  const double t0 = 100.0, w = 1.0 * kDeg, alpha = 0.02 * kDeg;
  const SlewPlan plan = plan_slew(t0, dcm_BN, reference_at(t0), w, alpha);
  const Vec3 none = Vec3::Zero();  // the reference's own acceleration: zero for a constant rate
  // At t0 the plan is the body's attitude.
  CHECK((plan.at(t0, reference_at(t0), none).ref.dcm_RN - dcm_BN).norm() < 1e-14);
  // At the end: the reference, with its rate (the bound is 1e-6 rad/s; the construction
  // gives it to rounding).
  const double T = plan.t_end();
  const PlannedReference end = plan.at(T, reference_at(T), none);
  CHECK((end.ref.dcm_RN - reference_at(T).dcm_RN).norm() < 1e-14);
  CHECK((end.ref.omega_RN_N - reference_at(T).omega_RN_N).norm() < 1e-6);
  // The coast rate leaves the reference's rate room within max_rate: |omega_P/N| <= max_rate.
  // The closed-form time is that of the angle theta of [BR](t0) at the reduced coast rate.
  const double theta = mrp_angle(dcm_to_mrp(dcm_BN * reference_at(t0).dcm_RN.transpose()));
  CHECK(plan.profile.duration() == Approx(closed_form_time(theta, w - n, alpha)).epsilon(1e-12));
  // Kinematics against central differences of the planned [PN] and omega (step d = 1e-3 s:
  // truncation ~ d^2 |omega|^3 ~ 1e-12, round-off ~ 1e-16 / d = 1e-13 rad/s).
  const double d = 1e-3;
  for (double t : {t0 + 0.3 * (T - t0) * 0.1, t0 + 0.5 * (T - t0), t0 + 0.97 * (T - t0)}) {
    const Mat3 a = plan.at(t - d, reference_at(t - d), none).ref.dcm_RN;
    const Mat3 b = plan.at(t + d, reference_at(t + d), none).ref.dcm_RN;
    const PlannedReference p = plan.at(t, reference_at(t), none);
    // [PN]' = -[omega_P/N in P ~] [PN]  =>  omega~ (in P) = -[PN]' [PN]^T.
    const Mat3 W = -((b - a) / (2.0 * d)) * p.ref.dcm_RN.transpose();
    const Vec3 omega_P(W(2, 1), W(0, 2), W(1, 0));
    CHECK((p.ref.dcm_RN.transpose() * omega_P - p.ref.omega_RN_N).norm() < 1e-9);
    if (std::abs(t - (t0 + 0.5 * (T - t0))) < 1.0) {
      // In the coast the profile's acceleration is zero: the plan's inertial acceleration is the
      // cross term omega_R/N x omega_P/R alone; check it against the difference of omega.
      const Vec3 wa = plan.at(t - d, reference_at(t - d), none).ref.omega_RN_N;
      const Vec3 wb = plan.at(t + d, reference_at(t + d), none).ref.omega_RN_N;
      CHECK(((wb - wa) / (2.0 * d) - p.omega_dot_RN_N).norm() < 1e-10);
    }
  }
}

TEST_CASE("eigenaxis slew flown: closed-form time within one step, rate at the end on the reference's, peak rate "
          "within max_rate",
          "[engine][guidance]") {
  // theta = 169 deg: the coast is reached at 0.02 deg/s^2 (w^2 / alpha = 50 deg), not at 0.005
  // (200 deg: a triangle).
  for (double accel_deg : {0.02, 0.005}) {
    const Scenario s = resting_paper_craft(1.0, accel_deg);
    const Trajectory tr = simulate(s, Case::single(Mode::sun), 600.0);
    const double theta = mrp_angle(dcm_to_mrp(mrp_to_dcm(s.sigma0_BN) * sun_reference().dcm_RN.transpose()));
    const double T = closed_form_time(theta, 1.0 * kDeg, accel_deg * kDeg);
    REQUIRE(T < 550.0);
    INFO("max_accel " << accel_deg << " deg/s^2, theta " << theta / kDeg << " deg, T " << T << " s");
    // The flown slew: the samples with the flag set, from t = 0 (the craft starts at rest).
    double t_flown = -1.0, peak = 0.0;
    std::size_t k_end = 0;
    for (std::size_t k = 0; k < tr.samples.size(); ++k) {
      const Sample& x = tr.samples[k];
      peak = std::max(peak, x.omega_BN_B.norm());
      if (!x.slew && t_flown < 0.0) {
        t_flown = x.t;
        k_end = k;
      }
    }
    REQUIRE(tr.samples.front().slew);
    REQUIRE(t_flown > 0.0);
    // The plan ends at T; the first step time at or after it hands over (dt = 1 s).
    CHECK(t_flown >= T);
    CHECK(t_flown - T < s.dt);
    // With the law's feed-forward of the plan's mean acceleration over each step, what is left is
    // the zero-order hold of the gyroscopic terms: d/dt |omega x [I] omega| <= 2 |omega| I_max alpha
    // = 2 x 0.0175 x 10 x 3.5e-4 = 1.2e-4 N m/s, so the torque held over a step is off by at most
    // 6e-5 N m, 1.2e-5 rad/s per step on I_min = 5 kg m^2, which the feedback (decay 60-120 s) holds
    // to a few steps' worth: 5e-5 rad/s, 0.3 % of max_rate. The peak is held to 1 % of max_rate.
    CHECK(peak <= 1.0 * kDeg * 1.01);
    const Sample& end = tr.samples[k_end];
    // At the hand-over the body rate is the reference's (the Sun frame: at rest) to that tracking
    // error; the 1e-6 rad/s holds for the plan itself (the test above).
    CHECK(end.omega_BR_B.norm() < 5e-5);
    // The pointing error at the hand-over: the plan ends on the reference, the body within the
    // tracking error (0.05 deg here; the step's PD after ~T has ~degrees).
    CHECK(mrp_angle(end.sigma_BR) < 0.05 * kDeg);
  }
}

TEST_CASE("eigenaxis slews in the mission: every switch starts a plan, the planned frame ends on the new reference, "
          "and the pointing error there is below the reference step's at the same time",
          "[engine][guidance]") {
  Scenario s = paper_scenario();
  s.control.law = ControlDesign::Law::pd_gyro;
  const Trajectory stepped = simulate(s, Case::full_mission());
  s.guidance.slew = SlewGuidance::Slew::eigenaxis;
  const Trajectory tr = simulate(s, Case::full_mission());
  REQUIRE(stepped.samples.size() == tr.samples.size());
  REQUIRE(tr.events.size() == 4);
  for (const SwitchEvent& e : tr.events) {
    std::size_t k = 0;
    while (tr.samples[k].t < e.t_step) ++k;
    INFO("switch at " << e.t_step << " s");
    CHECK(tr.samples[k].slew);  // the craft tracks below 1 deg/s: the plan starts at the switch
    while (k < tr.samples.size() && tr.samples[k].slew) ++k;
    REQUIRE(k < tr.samples.size());
    // After the plan the law tracks the reference itself: the planned columns are the reference's.
    const Sample& x = tr.samples[k];
    const Mat3 dcm_RN = mrp_to_dcm(x.sigma_PN);
    const Mat3 dcm_BN = mrp_to_dcm(x.sigma_BN);
    CHECK(mrp_angle(dcm_to_mrp(dcm_BN * dcm_RN.transpose())) == Approx(mrp_angle(x.sigma_BR)).margin(1e-9));
    // Not zero: at the switch the craft turns with the old reference (the nadir frame at the
    // orbit rate, ~1e-3 rad/s) and the plan starts at rest relative to the new one, a rate step the
    // feedback absorbs over its decay time (0.3-1.3 deg left at the hand-over of these switches).
    INFO("hand-over at " << x.t << " s: eigenaxis " << mrp_angle(x.sigma_BR) / kDeg << " deg, step "
                         << mrp_angle(stepped.samples[k].sigma_BR) / kDeg << " deg");
    CHECK(mrp_angle(x.sigma_BR) < mrp_angle(stepped.samples[k].sigma_BR));
  }
}

TEST_CASE("slew = step (the default) flies the paper bit for bit whatever the other [guidance] keys say",
          "[engine][guidance]") {
  const Scenario paper = paper_scenario();
  Scenario s = paper;
  s.guidance.max_rate = 0.3 * kDeg;
  s.guidance.max_accel = 0.001 * kDeg;
  const Trajectory a = simulate(paper, Case::full_mission(), 2500.0);
  const Trajectory b = simulate(s, Case::full_mission(), 2500.0);
  REQUIRE(a.samples.size() == b.samples.size());
  bool same = true;
  for (std::size_t k = 0; k < a.samples.size(); ++k)
    same = same && a.samples[k].sigma_BN == b.samples[k].sigma_BN && a.samples[k].omega_BN_B == b.samples[k].omega_BN_B &&
           a.samples[k].u_B == b.samples[k].u_B && !b.samples[k].slew;
  CHECK(same);
}

TEST_CASE("wheels' body torque limit: the allocation gives it unclipped and clips 1 % more", "[engine][guidance]") {
  const WheelAllocation alloc(pyramid_wheels());
  const Vec3 tau = alloc.max_body_torque();
  const WheelVec Omega = WheelVec::Zero(4);
  for (int j = 0; j < 3; ++j) {
    bool saturated = true;
    alloc.motor_torques(Vec3::Unit(j) * tau[j] * (1.0 - 1e-12), Omega, saturated);
    CHECK_FALSE(saturated);
    alloc.motor_torques(Vec3::Unit(j) * tau[j] * 1.01, Omega, saturated);
    CHECK(saturated);
  }
  // The pyramid: G_s^+ = G_s^T (G_s G_s^T)^-1 = G_s^T / (4 c^2) = G_s^T 3/4, so each column's
  // largest entry is 3 c / 4 and tau = max_torque 4 / (3 c) = 0.01 x 4 sqrt(3) / 3 = 0.02309 N m.
  CHECK(tau[0] == Approx(0.01 * 4.0 / std::sqrt(3.0)).epsilon(1e-12));
}

TEST_CASE("guidance: max_accel beyond the wheels' limit is refused with the limit named", "[engine][guidance]") {
  Scenario s = paper_scenario();
  s.wheels = pyramid_wheels();
  s.guidance.slew = SlewGuidance::Slew::eigenaxis;
  // min_j tau_j / I_j = 0.02309 N m / 10 kg m^2 = 2.309e-3 rad/s^2 = 0.1323 deg/s^2.
  s.guidance.max_accel = 0.2 * kDeg;
  try {
    check_guidance(s);
    FAIL("accepted a max_accel beyond the wheels' limit");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK(m.find("guidance.max_accel") == 0);
    CHECK(m.find("0.1323") != std::string::npos);
  }
  s.guidance.max_accel = 0.13 * kDeg;
  CHECK_NOTHROW(check_guidance(s));
  // The default: half the limit.
  s.guidance.max_accel.reset();
  CHECK(slew_limits(s).max_accel == Approx(0.5 * 0.01 * 4.0 / std::sqrt(3.0) / 10.0).epsilon(1e-12));
}
