#include "control.hpp"

#include <cmath>

namespace marsadcs {

PdGains design_gains(const Vec3& inertia, const ControlDesign& design) {
  PdGains g;
  g.P = design.P ? *design.P : 2.0 * inertia.maxCoeff() / design.decay_time;
  g.K = design.K ? *design.K
                 : g.P * g.P / (design.damping * design.damping * inertia.minCoeff());
  return g;
}

AxisResponse axis_response(const Vec3& inertia, const PdGains& g) {
  AxisResponse r;
  for (int i = 0; i < 3; ++i) {
    const double I = inertia[i];
    r.decay_time[i] = 2.0 * I / g.P;
    r.damping[i] = g.P / std::sqrt(g.K * I);
    r.natural_frequency[i] = std::sqrt(g.K * I) / (2.0 * I);
  }
  return r;
}

}  // namespace marsadcs
