#pragma once
/// [environment] drag: the aerodynamic torque of Mars' thin upper atmosphere on the
/// [[spacecraft.surface]] plates (engine/environment/surfaces.hpp, atmosphere.hpp); the air
/// co-rotates with Mars.
#include <memory>

#include "engine/step/torques.hpp"

namespace marsadcs {

/// The table's factory: null unless [environment] drag.
std::unique_ptr<TorqueContributor> make_drag_torque(const Scenario& s);

}  // namespace marsadcs
