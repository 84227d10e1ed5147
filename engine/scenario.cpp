#include "scenario.hpp"

#include <cmath>
#include <sstream>

namespace marsadcs {

Scenario paper_scenario() {
  Scenario s;
  s.lmo = {3396.19 + 400.0, 30.0 * kDeg, 20.0 * kDeg, 60.0 * kDeg};
  s.gmo = {20424.2, 0.0, 0.0, 250.0 * kDeg};
  s.inertia = Vec3(10.0, 5.0, 7.5);
  s.sigma0_BN = Vec3(0.3, -0.4, 0.5);
  s.omega0_BN_B = Vec3(1.00, 1.75, -2.20) * kDeg;
  s.modes.comm_angle = 35.0 * kDeg;
  s.modes.gmo_secondary_axis = SecondaryAxis::n2;
  return s;
}

PdGains scenario_gains(const Scenario& s) { return design_gains(s.inertia, s.control); }

namespace {

void fail(const std::string& key, const std::string& what) { throw InputError(key + ": " + what); }

void positive(const std::string& key, double v, const char* unit) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    std::ostringstream os;
    os << "must be a finite number > 0 " << unit << ", got " << v;
    fail(key, os.str());
  }
}

void finite(const std::string& key, double v) {
  if (!std::isfinite(v)) fail(key, "must be a finite number");
}

void angle_range(const std::string& key, double v, double lo_deg, double hi_deg) {
  finite(key, v);
  if (v < lo_deg * kDeg || v > hi_deg * kDeg) {
    std::ostringstream os;
    os << "must lie in [" << lo_deg << ", " << hi_deg << "] deg, got " << v / kDeg << " deg";
    fail(key, os.str());
  }
}

void check_orbit(const std::string& name, const CircularOrbit& o, double mars_radius) {
  positive(name + ".radius", o.radius, "km");
  if (o.radius <= mars_radius) {
    std::ostringstream os;
    os << "the " << name << " orbit radius " << o.radius << " km is inside Mars (radius "
       << mars_radius << " km); give a larger radius or altitude";
    fail(name + ".radius", os.str());
  }
  angle_range(name + ".inclination", o.inclination, 0.0, 180.0);
  angle_range(name + ".raan", o.raan, -360.0, 360.0);
  angle_range(name + ".theta0", o.theta0, -360.0, 360.0);
}

}  // namespace

void validate(const Scenario& s) {
  positive("mars.mu", s.mu, "km^3/s^2");
  positive("mars.radius", s.mars_radius, "km");
  check_orbit("lmo", s.lmo, s.mars_radius);
  check_orbit("gmo", s.gmo, s.mars_radius);
  if (s.lmo.radius == s.gmo.radius && s.lmo.inclination == s.gmo.inclination &&
      s.lmo.raan == s.gmo.raan && s.lmo.theta0 == s.gmo.theta0)
    fail("gmo", "the GMO orbit and position equal the LMO's: the line of sight is undefined");
  for (int i = 0; i < 3; ++i) {
    positive("spacecraft.inertia", s.inertia[i], "kg m^2");
    finite("spacecraft.sigma0", s.sigma0_BN[i]);
    finite("spacecraft.omega0", s.omega0_BN_B[i]);
  }
  positive("control.decay_time", s.control.decay_time, "s");
  positive("control.damping", s.control.damping, "");
  if (s.control.K) positive("control.K", *s.control.K, "N m");
  if (s.control.P) positive("control.P", *s.control.P, "N m s");
  if (!std::isfinite(s.modes.comm_angle) || s.modes.comm_angle <= 0.0 ||
      s.modes.comm_angle > 180.0 * kDeg)
    fail("modes.comm_angle", "must lie in (0, 180] deg");
  positive("simulation.dt", s.dt, "s");
  positive("simulation.mission_duration", s.mission_duration, "s");
  positive("simulation.mode_duration", s.mode_duration, "s");
  if (s.dt > s.mission_duration || s.dt > s.mode_duration)
    fail("simulation.dt", "the step must not exceed the durations");
  // Bound the work so a typo cannot ask for billions of steps.
  const double steps = std::max(s.mission_duration, s.mode_duration) / s.dt;
  if (steps > 5e7) {
    std::ostringstream os;
    os << "gives " << steps << " steps; at most 5e7 are allowed (raise dt or shorten the run)";
    fail("simulation.dt", os.str());
  }
}

}  // namespace marsadcs
