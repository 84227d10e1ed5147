#include "engine/environment/drag_torque.hpp"

#include <vector>

#include "engine/environment/environment.hpp"
#include "engine/orbit.hpp"

namespace marsadcs {

namespace {

class DragTorque final : public TorqueContributor {
 public:
  explicit DragTorque(const Scenario& s);
  /// The velocity relative to the air (in N) and the density at the three stage times.
  void begin_step(double t, double h) override;
  Vec3 torque(int stage, const Mat3& dcm_BN) const override;

 private:
  Orbit lmo_;
  double mars_radius_, density_scale_;
  std::vector<Plate> plates_;
  Vec3 v_rel_N_[3];  // [m/s]
  double rho_[3];    // [kg/m^3]
};

}  // namespace

DragTorque::DragTorque(const Scenario& s)
    : lmo_(scenario_orbit(s, s.lmo)),
      mars_radius_(s.mars_radius),
      density_scale_(s.environment.density_scale),
      plates_(s.surfaces) {}

void DragTorque::begin_step(double t, double h) {
  for (int stage = 0; stage < 3; ++stage) {
    const OrbitPoint p = lmo_.at(t + 0.5 * stage * h);
    v_rel_N_[stage] = air_relative_velocity_N(p.r_N, p.v_N) * 1e3;  // km/s -> m/s
    rho_[stage] = mars_density(p.r_N.norm() - mars_radius_, density_scale_);
  }
}

Vec3 DragTorque::torque(int stage, const Mat3& dcm_BN) const {
  return drag(plates_, dcm_BN * v_rel_N_[stage], rho_[stage]).torque_B;
}

std::unique_ptr<TorqueContributor> make_drag_torque(const Scenario& s) {
  return s.environment.drag ? std::make_unique<DragTorque>(s) : nullptr;
}

}  // namespace marsadcs
