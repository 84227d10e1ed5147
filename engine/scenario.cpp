#include "scenario.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "diagnosis.hpp"
#include "estimation/navigation.hpp"
#include "flight/null_space.hpp"
#include "guidance/guidance.hpp"
#include "simulate.hpp"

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

Orbit scenario_orbit(const Scenario& s, const CircularOrbit& o) {
  return s.environment.j2 ? Orbit(o, s.mu, J2Secular{kMarsJ2, s.mars_radius}) : Orbit(o, s.mu);
}

PdGains scenario_gains(const Scenario& s) { return design_gains(s.inertia, s.control); }

namespace {

void fail(const std::string& key, const std::string& what) { throw InputError(key + ": " + what); }

void positive(const std::string& key, double v, const char* unit) {
  if (!std::isfinite(v) || !(v > 0.0)) {
    std::ostringstream os;
    os << "must be a finite number > 0" << (*unit ? " " : "") << unit << ", got " << v;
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


void at_most(const std::string& key, double v, double max, const char* unit) {
  if (v > max) {
    std::ostringstream os;
    os << "must be at most " << max << " " << unit << ", got " << v;
    fail(key, os.str());
  }
}

void check_orbit(const std::string& name, const CircularOrbit& o, double mars_radius) {
  positive(name + ".radius", o.radius, "km");
  at_most(name + ".radius", o.radius, kMaxOrbitRadius, "km");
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

// [environment], [modes] sun_rule and [[spacecraft.surface]] (README "The Mars environment").
void check_environment(const Scenario& s) {
  const Environment& e = s.environment;
  for (std::size_t i = 0; i < s.surfaces.size(); ++i) {
    const Plate& p = s.surfaces[i];
    const std::string key = "spacecraft.surface[" + std::to_string(i) + "].";
    for (int k = 0; k < 3; ++k) {
      finite(key + "normal", p.normal_B[k]);
      finite(key + "center", p.center_B[k]);
    }
    if (!(p.normal_B.norm() > 0.5))  // normalised on reading: a unit vector, or zero when none was given
      fail(key + "normal", "the plate's outward normal has zero length; give its direction in B");
    positive(key + "area", p.area, "m^2");
    positive(key + "drag_coefficient", p.drag_coefficient, "");
    const auto unit_range = [&](const char* name, double v) {
      if (!std::isfinite(v) || v < 0.0 || v > 1.0) {
        std::ostringstream os;
        os << "must lie in [0, 1], got " << v;
        fail(key + name, os.str());
      }
    };
    unit_range("specular", p.specular);
    unit_range("diffuse", p.diffuse);
    if (p.specular + p.diffuse > 1.0) {
      std::ostringstream os;
      os << "specular + diffuse = " << p.specular + p.diffuse
         << " exceeds 1 (the plate would reflect more light than it receives); lower one of them";
      fail(key + "diffuse", os.str());
    }
  }
  if (e.solar_pressure && s.surfaces.empty())
    fail("environment.solar_pressure", "acts on the craft's plates; give [[spacecraft.surface]] tables, or remove it");
  if (e.drag && s.surfaces.empty())
    fail("environment.drag", "acts on the craft's plates; give [[spacecraft.surface]] tables, or remove it");
  if (e.moons && e.shadow != ShadowModel::conical)
    fail("environment.moons", "Phobos and Deimos occult the Sun in the conical model only; give shadow = \"conical\", or remove it");
  if (!std::isfinite(e.density_scale) || !(e.density_scale > 0.0)) {
    std::ostringstream os;
    os << "must be a finite number > 0, got " << e.density_scale;
    fail("environment.density_scale", os.str());
  }
  if (s.modes.sun_rule == SunRule::lit && e.shadow == ShadowModel::none)
    fail("modes.sun_rule", "\"lit\" reads the lit fraction of a shadow model; give [environment] shadow = \"conical\" or \"cylindrical\", or sun_rule = \"half_space\"");
  if (e.sun == SunModel::ephemeris) {
    // Standish's Table 1 holds 1800-2050: the epoch and the end of the run inside.
    const double year0 = 2000.0 + e.epoch_j2000 / (365.25 * 86400.0);
    const double year1 = year0 + std::max(s.mission_duration, s.mode_duration) / (365.25 * 86400.0);
    if (!(year0 >= kEphemerisFirstYear) || !(year1 <= kEphemerisLastYear + 1.0)) {
      std::ostringstream os;
      os << "the Mars ephemeris (JPL mean elements) holds " << kEphemerisFirstYear << "-" << kEphemerisLastYear
         << "; the run spans the years " << std::floor(year0) << "-" << std::floor(year1)
         << " (give an epoch inside, or sun = \"fixed\")";
      fail("simulation.epoch", os.str());
    }
  }
}

// [power], [link], [science] (README "Power, the relay link and science time").
void check_budgets(const Scenario& s) {
  const auto unit_vector = [](const std::string& key, const Vec3& v) {
    for (int k = 0; k < 3; ++k) finite(key, v[k]);
    if (!(v.norm() > 0.5)) fail(key, "has zero length; give its direction in B");  // normalised on reading
  };
  const auto fraction = [](const std::string& key, double v, bool zero_allowed) {
    if (!std::isfinite(v) || !(zero_allowed ? v >= 0.0 : v > 0.0) || v > 1.0) {
      std::ostringstream os;
      os << "must lie in " << (zero_allowed ? "[0, 1]" : "(0, 1]") << ", got " << v;
      fail(key, os.str());
    }
  };
  if (const std::optional<Power>& p = s.power) {
    unit_vector("power.array_normal", p->array_normal_B);
    positive("power.array_area", p->array_area, "m^2");
    fraction("power.array_efficiency", p->array_efficiency, false);
    positive("power.battery_capacity", p->battery_capacity / 3600.0, "Wh");
    fraction("power.soc0", p->soc0, false);
    for (const ModeInfo& m : mode_table()) {
      const double w = p->load[std::size_t(m.mode)];
      if (!std::isfinite(w) || w < 0.0) {
        std::ostringstream os;
        os << "the load of mode " << m.name << " must be a finite number >= 0 W, got " << w;
        fail("power.load", os.str());
      }
    }
    if (!std::isfinite(p->wheel_power) || p->wheel_power < 0.0) fail("power.wheel_power", "must be a finite number >= 0 W");
    fraction("power.motor_efficiency", p->motor_efficiency, false);
  }
  if (const std::optional<Link>& l = s.link) {
    unit_vector("link.antenna", l->antenna_B);
    angle_range("link.half_angle", l->half_angle, 0.0, 180.0);
    positive("link.max_range", l->max_range, "km");
    positive("link.rate", l->rate, "kbit/s");
  }
  if (const std::optional<Science>& sc = s.science) {
    unit_vector("science.sensor", sc->sensor_B);
    angle_range("science.half_angle", sc->half_angle, 0.0, 180.0);
  }
  // A budget requirement needs the budget it is about.
  for (const BudgetRequirementKey& k : budget_requirement_keys()) {
    if (!(s.requirements.budget.*k.field)) continue;
    const char* section = k.need == BudgetNeed::power ? "power" : k.need == BudgetNeed::link ? "link" : "science";
    const bool has = k.need == BudgetNeed::power ? s.power.has_value()
                     : k.need == BudgetNeed::link ? s.link.has_value()
                                                  : s.science.has_value();
    if (!has)
      fail(std::string("requirements.mission.") + k.key,
           std::string("holds the run's [") + section + "] budget; give a [" + section + "] table, or remove the requirement");
  }
}

}  // namespace

void validate(const Scenario& s) {
  validate_values(s);
  // Last: loading runs the user's code (init and free), only for an otherwise valid scenario.
  check_control_plugin(s.plugin);
}

void validate_values(const Scenario& s) {
  positive("mars.mu", s.mu, "km^3/s^2");
  positive("mars.radius", s.mars_radius, "km");
  at_most("mars.radius", s.mars_radius, kMaxOrbitRadius, "km");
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
  // An MRP this long is a rotation within 1e-3 rad of 360 deg; beyond, |sigma|^4 overflows soon.
  if (s.sigma0_BN.stableNorm() > 1e3) {
    std::ostringstream os;
    os << "|sigma0| must be at most 1000 (give the shadow set -sigma/|sigma|^2), got "
       << s.sigma0_BN.stableNorm();
    fail("spacecraft.sigma0", os.str());
  }
  // 100 revolutions per second: far beyond any nanosatellite tumble.
  at_most("spacecraft.omega0", s.omega0_BN_B.stableNorm() / kDeg, 36000.0, "deg/s in norm");
  positive("control.decay_time", s.control.decay_time, "s");
  positive("control.damping", s.control.damping, "");
  if (s.control.K) positive("control.K", *s.control.K, "N m");
  if (s.control.P) positive("control.P", *s.control.P, "N m s");
  if (!std::isfinite(s.modes.comm_angle) || s.modes.comm_angle <= 0.0 ||
      s.modes.comm_angle > 180.0 * kDeg) {
    std::ostringstream os;
    os << "must lie in (0, 180] deg, got " << s.modes.comm_angle / kDeg << " deg";
    fail("modes.comm_angle", os.str());
  }
  // The design rule can overflow (K = P^2 / (xi^2 I_min)) even from finite inputs.
  const PdGains g = scenario_gains(s);
  if (!std::isfinite(g.K) || !std::isfinite(g.P) || !(g.K > 0.0) || !(g.P > 0.0)) {
    std::ostringstream os;
    os << "the gains come out as K = " << g.K << " N m, P = " << g.P
       << " N m s; they must be finite and > 0 (change decay_time, damping or give K and P)";
    fail("control", os.str());
  }
  if (s.plugin.step_timeout != 0.0) {
    // A day per call is no bound a user means; past it the nanosecond clock arithmetic overflows too.
    positive("control.step_timeout", s.plugin.step_timeout, "s");
    at_most("control.step_timeout", s.plugin.step_timeout, 86400.0, "s");
    if (s.plugin.path.empty())
      fail("control.step_timeout", "bounds the calls into a plug-in only; give control.plugin too, or remove it");
  }
  if (s.plugin.path.empty() && !s.plugin.params.empty())
    fail("control.params", "is handed to a plug-in only; give control.plugin too, or remove [control.params]");
  if (s.control.detumble_rate) {
    positive("control.detumble_rate", *s.control.detumble_rate / kDeg, "deg/s");
    if (!s.wheels || !s.momentum)
      fail("control.detumble_rate", "detumbles on the thrusters of [momentum] and hands over to [wheels]; give both, or remove it");
  }
  if (!s.plugin.path.empty() && s.control.law != ControlDesign::Law::pd)
    fail("control.law", "chooses a built-in law, and control.plugin replaces the built-in law; remove one of the two");
  if (s.max_torque)
    for (int i = 0; i < 3; ++i) positive("actuators.max_torque", (*s.max_torque)[i], "N m");
  if (s.disturbance_torque)
    for (int i = 0; i < 3; ++i) finite("environment.torque", (*s.disturbance_torque)[i]);
  check_environment(s);
  check_budgets(s);
  if (s.wheels && s.max_torque)
    fail("actuators.max_torque", "[wheels] makes the torque and limits it (wheels.max_torque per motor); keep "
                                 "[wheels] and remove [actuators] max_torque, or remove [wheels] for the ideal "
                                 "torque clipped per body axis");
  if (s.wheels) check_wheels(*s.wheels, s.inertia);
  if (s.wheels && std::isfinite(s.dt) && s.dt > 0.0) check_wheel_step(*s.wheels, s.dt);
  if (s.wheels) check_null_space(*s.wheels, s.dt);
  if (s.momentum && !s.wheels) fail("momentum", "unloads reaction wheels; give [wheels] too, or remove [momentum]");
  if (s.momentum) check_momentum(*s.momentum);
  if (s.requirements.momentum_margin && !s.wheels)
    fail("requirements.mission.momentum_margin", "is the margin of the wheels' momentum to their envelope; give [wheels] too, or remove it");
  if (s.requirements.propellant_g_per_year && !s.momentum)
    fail("requirements.mission.propellant_g_per_year", "is the unloading thrusters' propellant; give [wheels] and [momentum] too, or remove it");
  positive("simulation.dt", s.dt, "s");
  positive("simulation.mission_duration", s.mission_duration, "s");
  positive("simulation.mode_duration", s.mode_duration, "s");
  if (s.sensors) {
    check_sensors(*s.sensors, s.dt);
    check_estimation(s.estimation);
  }
  if (s.dt > s.mission_duration || s.dt > s.mode_duration) {
    std::ostringstream os;
    os << "the step must not exceed the durations, got dt = " << s.dt
       << " s, mission_duration = " << s.mission_duration
       << " s, mode_duration = " << s.mode_duration << " s";
    fail("simulation.dt", os.str());
  }
  // The integrator's accuracy guard, up front from the initial rate (the run checks every step).
  try {
    check_step_for_rate(s.omega0_BN_B.norm(), s.dt);
  } catch (const InputError& e) {
    fail("simulation.dt", e.what());
  }
  // Bound the work so a typo cannot ask for billions of steps.
  const double steps = std::max(s.mission_duration, s.mode_duration) / s.dt;
  if (steps > static_cast<double>(kMaxSteps)) {
    std::ostringstream os;
    os << "gives " << steps << " steps; at most " << static_cast<double>(kMaxSteps)
       << " are allowed (raise dt or shorten the run)";
    fail("simulation.dt", os.str());
  }
  check_models_for_step(s);
  check_guidance(s);
  if (s.sensors) {
    // The sensors and the filter as one set-up (a singular filter is refused here, not met mid-run).
    check_navigation(*s.sensors, s.estimation, std::min(s.mission_duration, s.mode_duration));
    // The work of a run with sensors: the truth is integrated in gyro sub-steps (steps x ticks
    // per step RK4 steps) and, with the MEKF, each sub-step propagates the filter too (counted
    // as one more step: its 6x6 products cost about one RK4 step of the truth).
    const double work = steps * double(gyro_ticks_per_step(*s.sensors, s.dt)) * (s.has_estimator() ? 2.0 : 1.0);
    if (work > static_cast<double>(kMaxSteps)) {
      char text[320];
      std::snprintf(text, sizeof text,
                    "gives %.10g steps x %ld gyro sub-steps%s = %.0f units of work; at most %.0f are allowed (lower the "
                    "gyro rate, shorten the run, or use filter = \"truth\")",
                    steps, gyro_ticks_per_step(*s.sensors, s.dt), s.has_estimator() ? " x 2 (the truth and the filter)" : "",
                    work, static_cast<double>(kMaxSteps));
      fail("sensors.gyro.rate", text);
    }
  }
}

}  // namespace marsadcs
