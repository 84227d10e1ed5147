#include "engine/random.hpp"

#include <cmath>

#include "engine/types.hpp"

namespace marsadcs {

double RunStream::normal() {
  const double u1 = uniform(), u2 = uniform();
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * kPi * u2);
}

}  // namespace marsadcs
