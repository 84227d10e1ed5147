#pragma once
/// The mission's budgets ([power], [link], [science]; README "Power, the relay link and science
/// time"): what the craft gets from the attitude it flies. Evaluated once at the start of each
/// step from the sample (the attitude, both orbits, the mode) and held over the step like the
/// torque; the battery integrates the held net power over the step. No budget acts on the
/// attitude: the paper's numbers are unchanged with or without these keys.
#include <array>
#include <optional>

#include "engine/environment/environment.hpp"
#include "engine/run_data.hpp"
#include "engine/types.hpp"

namespace marsadcs {

struct Scenario;
struct Sample;
struct WheelSample;

/// [power]: body-mounted arrays, a battery and the loads per mode.
struct Power {
  Vec3 array_normal_B = Vec3::UnitZ();    // the arrays' outward normal in B (unit; one-sided)
  double array_area = 0.0;                // A, both arrays [m^2]
  double array_efficiency = 0.0;          // eta, cell and conversion [-]
  double battery_capacity = 0.0;          // [J] (the file's Wh times 3600)
  double soc0 = 1.0;                      // state of charge at t = 0, in (0, 1]
  std::array<double, kModeCount> load{};  // [W] per mode, indexed by the Mode value
  double wheel_power = 0.0;               // [W] per wheel at rest (with [wheels])
  double motor_efficiency = 1.0;          // (0, 1]: mechanical power |u_s Omega| over electrical
};

/// [link]: the relay link to the GMO craft.
struct Link {
  Vec3 antenna_B = -Vec3::UnitX();  // boresight in B (unit)
  double half_angle = 0.0;          // [rad]
  double max_range = 0.0;           // [km]
  double rate = 0.0;                // [kbit/s] while up
};

/// [science]: the sensor platform's time on nadir.
struct Science {
  Vec3 sensor_B = Vec3::UnitX();  // boresight in B (unit)
  double half_angle = 0.0;        // [rad]
};

/// The array power for the craft at r_N [km] with [BN] under the Sun at sun: eta A S nu
/// max(0, n_N . s_N), nu the environment's lit fraction (1 with shadow "none").
double array_power(const Power& p, const Environment& env, const SunState& sun, const Mat3& dcm_BN, const Vec3& r_N,
                   double mars_radius, double t);

/// Whether the segment from a to b [km] clears a sphere of radius R at the origin.
bool line_of_sight_clear(const Vec3& a, const Vec3& b, double R);

/// Whether the link is up: the antenna within half_angle of the GMO's direction, the range at most
/// max_range, the line of sight clear of Mars (radius mars_radius).
bool link_up(const Link& l, const Mat3& dcm_BN, const Vec3& r_LMO_N, const Vec3& r_GMO_N, double mars_radius);

/// Whether the sensor is within half_angle of nadir (-r_LMO). Lit ground is not asked for.
bool science_on(const Science& sc, const Mat3& dcm_BN, const Vec3& r_LMO_N);

/// The budgets of one run: the battery's state between steps.
class BudgetModel {
 public:
  explicit BudgetModel(const Scenario& s);
  /// The budgets at the start of the step [t, t + h] from its sample (and the wheels' states,
  /// null without wheels); then the battery over the step: E + (P_in - P_load) h clipped to
  /// [0, capacity], what falls outside counted as spilled or missing.
  BudgetSample step(const Sample& at, const WheelSample* wheels, double h);

 private:
  const Scenario& s_;
  double E_ = 0.0, spilled_ = 0.0, missing_ = 0.0;  // [J]
};

}  // namespace marsadcs
