#pragma once
/// The constant description of one run (the README's "Scenario files" section); the built-in one is the
/// paper's (Table 1, Eq. 2-3, gains by Eq. 32-33). Units are the engine's (km, s, rad, rad/s).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "actuators/wheels.hpp"
#include "budget/budget.hpp"
#include "environment/environment.hpp"
#include "units.hpp"
#include "control.hpp"
#include "estimation/mekf.hpp"
#include "guidance/slew_plan.hpp"
#include "sensors/sensors.hpp"
#include "orbit.hpp"
#include "reference.hpp"
#include "requirements.hpp"

namespace marsadcs {

struct Scenario {
  double mu = 42828.3;            // Mars [km^3/s^2]
  double mars_radius = 3396.19;   // [km]
  CircularOrbit lmo, gmo;         // radius [km], angles [rad]
  Vec3 inertia;                   // principal inertia = body axes [kg m^2]
  Vec3 sigma0_BN;                 // MRP at t = 0 [-]
  Vec3 omega0_BN_B;               // [rad/s] at t = 0
  ControlDesign control;          // gains: design rule or explicit
  ControlPlugin plugin;           // [control] plugin: the user's law instead of the PD (empty: PD)
  ModeRules modes;                // comm_angle [rad], GMO secondary axis
  double dt = 1.0;                // RK4 step [s]
  double mission_duration = 6500.0;  // [s]
  double mode_duration = 600.0;      // single-mode cases [s]
  /// ISO 8601 UTC time of t = 0 for the CCSDS messages; unset: io/ccsds.hpp kDefaultEpoch.
  std::optional<std::string> epoch;
  // Optional models beyond the paper (absent: the paper's ideal actuators in a torque-free
  // environment, bit for bit). The torque-free case stays torque-free with them.
  std::optional<Vec3> max_torque;    // [actuators] per body axis [N m]: u_i clipped to +-max_i
  bool gravity_gradient = false;     // [environment] L_gg = 3 mu / |R|^5 (R_B x [I] R_B)
  std::optional<Vec3> disturbance_torque;  // [environment] torque: constant, body-fixed [N m]
  /// [environment] shadow, moons, sun, solar_pressure, drag, density_scale, j2 (the Mars
  /// environment of engine/environment/; all off by default).
  Environment environment;
  /// [[spacecraft.surface]]: the flat plates solar pressure and drag act on (B, SI units).
  std::vector<Plate> surfaces;
  /// [wheels]: the control torque is made by reaction wheels (engine/actuators/wheels.hpp);
  /// exclusive with max_torque.
  std::optional<Wheels> wheels;
  /// [momentum]: thruster unloading of the wheels (needs wheels).
  std::optional<MomentumUnloading> momentum;
  /// [sensors]: a gyro and a star tracker (engine/sensors/sensors.hpp); with [estimation] filter
  /// "mekf" (the default once [sensors] is given) the control law acts on the MEKF's estimate.
  std::optional<Sensors> sensors;
  Estimation estimation;  // [estimation]; read only with [sensors]
  /// Whether the craft estimates its attitude (sensors and filter "mekf"); else control on truth.
  bool has_estimator() const { return sensors.has_value() && estimation.filter == Estimation::Filter::mekf; }
  /// [power], [link], [science]: the mission's budgets (engine/budget/budget.hpp), logged per
  /// step; none of them acts on the attitude.
  std::optional<Power> power;
  std::optional<Link> link;
  std::optional<Science> science;
  bool has_budgets() const { return power.has_value() || link.has_value() || science.has_value(); }
  /// [guidance]: planned slews at the mode switches (default "step": the paper's reference step).
  SlewGuidance guidance;
  /// [requirements.MODE] and [requirements.mission]: what the run is held to (no physics reads it).
  Requirements requirements;
};

/// The paper's scenario.
Scenario paper_scenario();

/// The orbit o ([lmo] or [gmo]) as the run flies it: with [environment] j2 the secular J2 of
/// Mars (kMarsJ2, radius mars_radius), else the two-body orbit Orbit(o, mu).
Orbit scenario_orbit(const Scenario& s, const CircularOrbit& o);

/// Gains the scenario's design gives (explicit values or the design rule).
PdGains scenario_gains(const Scenario& s);

/// Checks every physical constraint (positive and finite values, LMO above the surface, the two
/// orbits distinct, angles in range). Throws InputError naming the key, e.g.
/// "lmo.altitude: the LMO orbit radius 3000 km is inside Mars (radius 3396.19 km)".
/// Most RK4 steps a scenario may ask for (simulation.dt against the longer duration): what
/// every stage (simulate, plot, render, report) can hold in memory on the 24 GiB, 2-core target.
inline constexpr std::uint64_t kMaxSteps = 5000000;

/// Largest orbit radius (and Mars radius) a scenario may give, and an OEM position may lie at
/// [km]: beyond it an orbit leaves Mars' sphere of influence (~5.8e5 km) by far, and r^3 overflows.
inline constexpr double kMaxOrbitRadius = 1e7;

void validate(const Scenario& s);

/// validate without loading the control-law plug-in: for a scenario whose plug-in (file and
/// [control.params]) was checked already and whose numbers alone changed (a campaign's draws,
/// simulate's --dt and --duration).
void validate_values(const Scenario& s);

}  // namespace marsadcs
