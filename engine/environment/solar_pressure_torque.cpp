#include "engine/environment/solar_pressure_torque.hpp"

#include <vector>

#include "engine/environment/environment.hpp"
#include "engine/orbit.hpp"

namespace marsadcs {

namespace {

class SolarPressureTorque final : public TorqueContributor {
 public:
  explicit SolarPressureTorque(const Scenario& s);
  /// The Sun, the craft -> Sun direction and the lit fraction at the three stage times.
  void begin_step(double t, double h) override;
  Vec3 torque(int stage, const Mat3& dcm_BN) const override;

 private:
  Orbit lmo_;
  Environment env_;
  double mars_radius_;
  std::vector<Plate> plates_;
  Vec3 s_N_[3];      // unit craft -> Sun
  double flux_[3];   // [W/m^2]
  double lit_[3];    // [-]
};

}  // namespace

SolarPressureTorque::SolarPressureTorque(const Scenario& s)
    : lmo_(scenario_orbit(s, s.lmo)), env_(s.environment), mars_radius_(s.mars_radius), plates_(s.surfaces) {}

void SolarPressureTorque::begin_step(double t, double h) {
  for (int stage = 0; stage < 3; ++stage) {
    const double ts = t + 0.5 * stage * h;
    const SunState sun = environment_sun(env_, ts);
    const Vec3 r_N = lmo_.r_N(ts);
    s_N_[stage] = (sun.r_sun_N() - r_N).normalized();
    flux_[stage] = sun.flux;
    lit_[stage] = lit_fraction(env_, r_N, sun, mars_radius_, ts);
  }
}

Vec3 SolarPressureTorque::torque(int stage, const Mat3& dcm_BN) const {
  return solar_pressure(plates_, dcm_BN * s_N_[stage], flux_[stage], lit_[stage]).torque_B;
}

std::unique_ptr<TorqueContributor> make_solar_pressure_torque(const Scenario& s) {
  return s.environment.solar_pressure ? std::make_unique<SolarPressureTorque>(s) : nullptr;
}

}  // namespace marsadcs
