// The campaign metrics of planned slews and of the star tracker (mc/metrics.*): slew_time_s, the
// longest run of the slew flag, and blinded_s, the tracker's outages, on trajectories whose
// answers are counted by hand; both only in scope with what produces them.
#include <catch2/catch.hpp>

#include "engine/simulate.hpp"
#include "mc/metrics.hpp"

using namespace marsadcs;

namespace slew_metrics_mc_test {

// t = 0..n-1 s in sun mode at rest on the reference, the flags from the patterns.
Trajectory flagged(const std::string& slew, const std::string& tracker) {
  Trajectory tr;
  for (std::size_t k = 0; k < slew.size(); ++k) {
    Sample x{};
    x.t = double(k);
    x.mode = Mode::sun;
    x.sigma_BN = x.omega_BN_B = x.sigma_BR = x.omega_BR_B = x.u_B = Vec3::Zero();
    x.r_LMO_N = Vec3(3796.19, 0.0, 0.0);
    x.r_GMO_N = Vec3(20424.2, 0.0, 0.0);
    x.slew = slew[k] == '1';
    tr.samples.push_back(x);
    if (!tracker.empty()) {
      EstimateSample e{};
      e.star_tracker = tracker[k] == '1';
      e.blinding = e.star_tracker ? Blinding::none : Blinding::sun;
      tr.estimates.push_back(e);
    }
  }
  tr.planned = true;
  return tr;
}

}  // namespace slew_metrics_mc_test

TEST_CASE("mc: slew_time_s is the longest slew flown and blinded_s the tracker's outage time", "[mc][guidance]") {
  using namespace slew_metrics_mc_test;
  Scenario s = paper_scenario();
  s.guidance.slew = SlewGuidance::Slew::eigenaxis;
  // Slews of 3 s (t = 1..4) and 4 s (t = 6..10); the tracker out at t = 2..4 (2 s) and 7..8 (1 s):
  // each sample's flag holds until the next sample.
  const Trajectory tr = flagged("01110111100", "11001110111");
  const RunMetrics r = measure_run(Case::single(Mode::sun), tr, s);
  REQUIRE(r.get(model_metric(ModelMetric::slew_time_s)));
  CHECK(*r.get(model_metric(ModelMetric::slew_time_s)) == 4.0);
  REQUIRE(r.get(model_metric(ModelMetric::blinded_s)));
  CHECK(*r.get(model_metric(ModelMetric::blinded_s)) == 3.0);
  // A run that ends slewing counts to its last sample.
  CHECK(*measure_run(Case::single(Mode::sun), flagged("00111", ""), s).get(model_metric(ModelMetric::slew_time_s)) == 2.0);
  // In scope only with what produces them.
  auto listed = [](const MetricScope& scope, ModelMetric m) {
    const auto l = case_metrics_list(Case::single(Mode::sun), {}, scope);
    return std::find(l.begin(), l.end(), model_metric(m)) != l.end();
  };
  CHECK_FALSE(listed(metric_scope(paper_scenario()), ModelMetric::slew_time_s));
  CHECK(listed(metric_scope(s), ModelMetric::slew_time_s));
  CHECK_FALSE(listed(metric_scope(s), ModelMetric::blinded_s));
  CHECK(find_metric("slew_time_s") != nullptr);
  CHECK(find_metric("blinded_s") != nullptr);
}
