// The fifth mode's reference frame (its row: inertial_hold.def): R_i = N, at rest.
#include "engine/modes.hpp"

namespace marsadcs {

Reference inertial_hold_row(const ReferenceContext&, const OrbitPoint&, double) {
  return {Mat3::Identity(), Vec3::Zero()};
}

}  // namespace marsadcs
