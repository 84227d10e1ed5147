#pragma once
// A small campaign for tests: 24 mission runs of 2500 s (the first switch, about 1917 s, and the
// slew after it), three dispersed keys and two requirements.
namespace marsadcs::test {

inline constexpr const char* kSmallCampaign = R"([simulation]
mission_duration = 2500.0
[dispersions]
runs = 24
seed = 3
[dispersions.spacecraft.inertia]
distribution = "normal"
relative_sigma = 0.1
[dispersions.spacecraft.omega0]
distribution = "normal"
sigma = 0.5
[dispersions.lmo.theta0]
distribution = "uniform"
relative_half_width = 0.2
[requirements]
settle_s = 330.0
peak_u_Nm = 0.012
)";

}  // namespace marsadcs::test
