#include "engine/step/torques.hpp"

#include "engine/environment/body_fixed_torque.hpp"
#include "engine/environment/drag_torque.hpp"
#include "engine/environment/gravity_gradient.hpp"
#include "engine/environment/solar_pressure_torque.hpp"
#include "engine/mrp.hpp"

namespace marsadcs {

namespace {

// The environment's torque contributors, in the order they are summed. A new torque: its file
// under engine/environment/ and one row here.
struct TorqueRow {
  const char* name;
  const char* fix;
  TorqueLog log;
  std::unique_ptr<TorqueContributor> (*make)(const Scenario&);
};
const TorqueRow kTorqueRows[] = {
    {"environment.torque", "check environment.torque", TorqueLog::none, make_body_fixed_torque},
    {"the gravity-gradient torque", "check [mars] mu and radius, the orbits and the inertia",
     TorqueLog::gravity_gradient, make_gravity_gradient_torque},
    {"the solar-pressure torque", "check the [[spacecraft.surface]] plates (area, center, reflectivities)",
     TorqueLog::solar_pressure, make_solar_pressure_torque},
    {"the aerodynamic drag torque", "check the [[spacecraft.surface]] plates and environment.density_scale",
     TorqueLog::drag, make_drag_torque},
};

}  // namespace

TorqueSet::TorqueSet(const Scenario& s, bool torque_free) {
  if (torque_free) return;
  for (const TorqueRow& row : kTorqueRows)
    if (auto model = row.make(s)) {
      needs_attitude_ = needs_attitude_ || model->needs_attitude();
      sources_.push_back({row.name, row.fix, row.log, std::move(model)});
    }
}

bool any_environment_torque(const Scenario& s) {
  for (const TorqueRow& row : kTorqueRows)
    if (row.make(s)) return true;
  return false;
}

Vec3 TorqueSet::at(int stage, const Vec3& sigma_BN) const {
  const Mat3 dcm_BN = needs_attitude_ ? mrp_to_dcm(sigma_BN) : Mat3::Identity();
  Vec3 L = sources_.front().model->torque(stage, dcm_BN);
  for (std::size_t i = 1; i < sources_.size(); ++i) L += sources_[i].model->torque(stage, dcm_BN);
  return L;
}

}  // namespace marsadcs
