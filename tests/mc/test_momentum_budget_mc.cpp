// The momentum budget's campaign metrics (mc/metrics.*): momentum_margin and
// propellant_g_per_year are measured only when [requirements.mission] asks for them, judged with
// the right sense, and are the run page's numbers (analysis/momentum_budget.*: one computation).
#include <catch2/catch.hpp>

#include <algorithm>

#include "analysis/momentum_budget.hpp"
#include "mc/campaign.hpp"
#include "mc/metrics.hpp"

using namespace marsadcs;

namespace momentum_budget_mc_test {

const char* kBudgetCampaign = R"(
[simulation]
mode_duration = 300
[environment]
shadow = "cylindrical"
gravity_gradient = true
[control]
law = "pd_gyro"
[wheels]
axes = [[0.57735, 0.57735, 0.57735], [-0.57735, 0.57735, 0.57735],
        [-0.57735, -0.57735, 0.57735], [0.57735, -0.57735, 0.57735]]
inertia = 6e-4
max_torque = 0.01
max_speed = 6000
[momentum]
thruster_torque = 5e-3
arm = 0.15
isp = 70
[dispersions]
runs = 4
[dispersions.lmo.theta0]
distribution = "uniform"
min = 0.0
max = 360.0
)";

bool lists(const std::vector<Metric>& list, ModelMetric k) {
  return std::find(list.begin(), list.end(), model_metric(k)) != list.end();
}

}  // namespace momentum_budget_mc_test

TEST_CASE("momentum budget metrics: only with their requirement, each with its sense, the run page's numbers", "[mc][momentum]") {
  using namespace momentum_budget_mc_test;
  const Campaign plain = parse_campaign(kBudgetCampaign, "c.toml", false);
  const auto plain_list = case_metrics_list(Case::single(Mode::sun), plain.mode_bounds, metric_scope(plain.nominal));
  CHECK_FALSE(lists(plain_list, ModelMetric::momentum_margin));  // a campaign without the keys: runs.csv as before
  CHECK_FALSE(lists(plain_list, ModelMetric::propellant_g_per_year));

  const std::string text = std::string(kBudgetCampaign) +
                           "[requirements.mission]\nmomentum_margin = 0.5\npropellant_g_per_year = 2000\n";
  const Campaign c = parse_campaign(text, "c.toml", false);
  const auto list = case_metrics_list(Case::single(Mode::sun), c.mode_bounds, metric_scope(c.nominal));
  CHECK(lists(list, ModelMetric::momentum_margin));
  CHECK(lists(list, ModelMetric::propellant_g_per_year));
  const auto find = [&](const std::string& name) {
    return std::find_if(c.requirements.begin(), c.requirements.end(), [&](const Requirement& r) { return r.metric == name; });
  };
  REQUIRE(find("momentum_margin") != c.requirements.end());
  REQUIRE(find("propellant_g_per_year") != c.requirements.end());
  CHECK(find("momentum_margin")->at_least);          // a margin is a floor
  CHECK_FALSE(find("propellant_g_per_year")->at_least);  // propellant a ceiling
  CHECK(find("momentum_margin")->meets(0.6));
  CHECK_FALSE(find("momentum_margin")->meets(0.4));
  CHECK(find("propellant_g_per_year")->meets(1999.0));
  CHECK_FALSE(find("propellant_g_per_year")->meets(2001.0));

  const Trajectory tr = simulate(c.nominal, Case::single(Mode::sun));
  const RunMetrics m = measure_run(Case::single(Mode::sun), tr, c.nominal);
  const MomentumBudget b = momentum_budget(c.nominal, tr);
  REQUIRE(m.get(model_metric(ModelMetric::momentum_margin)));
  CHECK(*m.get(model_metric(ModelMetric::momentum_margin)) == b.margin);
  REQUIRE(m.get(model_metric(ModelMetric::propellant_g_per_year)));
  CHECK(*m.get(model_metric(ModelMetric::propellant_g_per_year)) == b.propellant_g_per_year);
  CHECK(b.margin > 0.0);
  CHECK(b.margin < 1.0);
}
