#pragma once
/// [environment] solar_pressure: the Sun's radiation pressure on the [[spacecraft.surface]]
/// plates (engine/environment/surfaces.hpp), times the lit fraction of the shadow model.
#include <memory>

#include "engine/step/torques.hpp"

namespace marsadcs {

/// The table's factory: null unless [environment] solar_pressure.
std::unique_ptr<TorqueContributor> make_solar_pressure_torque(const Scenario& s);

}  // namespace marsadcs
