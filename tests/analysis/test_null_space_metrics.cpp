// The wheel metrics' null-space speed error (analysis/wheel_metrics.hpp) with null-space
// management on (engine/flight/null_space.hpp), against the pyramid's null vector written out.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "analysis/wheel_metrics.hpp"
#include "engine/mrp.hpp"
#include "engine/reference.hpp"
#include "engine/simulate.hpp"
#include "io/scenario_toml.hpp"

using namespace marsadcs;

namespace null_metrics_test {

std::string pyramid_with(const std::string& extra) {
  return "[wheels]\naxes = [[0.57735, 0.57735, 0.57735], [-0.57735, 0.57735, 0.57735], [-0.57735, -0.57735, 0.57735], "
         "[0.57735, -0.57735, 0.57735]]\ninertia = 6e-4\nmax_torque = 0.01\nmax_speed = 6000\n" + extra;
}

// n . x with n = (1, -1, 1, -1) / 2, the pyramid's unit null vector: |P_N x| = |n . x|.
double along_null(const WheelVec& x) { return 0.5 * (x[0] - x[1] + x[2] - x[3]); }

}  // namespace null_metrics_test

using namespace null_metrics_test;

TEST_CASE("null space: the wheel metrics give the null-space speed error at the first and last sample", "[analysis]") {
  Scenario s = parse_scenario(pyramid_with("speed0 = [1380, -1380, 1380, -1380]\nnull_time_constant = 60\n"
                                           "null_target = [300, -300, 300, -300]\n"),
                              "null_metrics.toml");
  s.omega0_BN_B.setZero();
  s.sigma0_BN = dcm_to_mrp(sun_reference().dcm_RN);
  const Trajectory tr = simulate(s, Case::single(Mode::sun), 300.0);
  const WheelMetrics m = wheel_metrics(tr.samples, tr.wheels, *s.wheels, nullptr);
  const WheelVec t = s.wheels->null_target;
  REQUIRE(m.null_speed_start);
  REQUIRE(m.null_speed_end);
  // n . (Omega0 - target) = 2 x 1080 rpm; the end value as n . (Omega - target) of the last row.
  CHECK(*m.null_speed_start / kRadPerSecPerRpm == Approx(2.0 * 1080.0).epsilon(1e-12));
  CHECK(*m.null_speed_end == Approx(std::abs(along_null(WheelVec(tr.wheels.back().Omega - t)))).epsilon(1e-9));
  CHECK(*m.null_speed_end < 0.01 * *m.null_speed_start);  // e^-5 after 300 s with tau = 60 s
  const Scenario off = parse_scenario(pyramid_with(""), "null_metrics_off.toml");
  CHECK_FALSE(wheel_metrics(tr.samples, tr.wheels, *off.wheels, nullptr).null_speed_start);
}
