#pragma once
/// The craft's attitude sensors read together at the gyro's rate (README "Sensors and attitude
/// estimation"): the gyro and the star tracker see the truth and give measurements; the filter
/// (engine/estimation/navigation.hpp) sees only these. One reading per gyro period: the gyro's
/// reading of the period's mean rate and, when a solution is due (every
/// gyro_ticks_per_star_tracker readings, t = 0 first) and the tracker sees stars, its attitude.
#include <optional>

#include "engine/dynamics.hpp"
#include "engine/sensors/sensors.hpp"

namespace marsadcs {

/// What the sensors give at one reading.
struct Measurements {
  Vec3 omega_meas_B = Vec3::Zero();  // the gyro's reading [rad/s]
  std::optional<Mat3> dcm_BN_meas;   // the tracker's measured [BN], when a solution is due and it sees stars
  bool tracker_sees = false;         // the tracker has a solution at this time (not blinded)
  Blinding blinding = Blinding::none;  // why not (none when it sees)
  /// The gyro's true bias in this reading [rad/s]: the sensor model's own state, handed to the
  /// step's logger to judge the filter's bias estimate; the filter never reads it.
  Vec3 bias_true_B = Vec3::Zero();
};

class SensorSuite {
 public:
  /// The gyro and tracker streams of (sensors.seed, sensors.run).
  SensorSuite(const Sensors& sensors, double mars_radius);

  /// At t = 0 (the truth at x, the LMO at r_LMO_N): the reading of the rate at t = 0 and the
  /// tracker's first solution when it sees stars.
  const Measurements& start(const AttitudeState& x, const Vec3& r_LMO_N);
  /// After one gyro period of the truth (now at x): the reading of the period's mean rate (the
  /// mean of its two end rates) and a solution when one is due and the tracker sees stars.
  const Measurements& tick(const AttitudeState& x, const Vec3& r_LMO_N);

  const Measurements& last() const { return m_; }
  /// The tracker's measurement noise covariance in B [rad^2] (the filter's R).
  const Mat3& tracker_covariance_B() const { return tracker_.covariance_B(); }

 private:
  void read(const Vec3& omega_mean, const AttitudeState& x, const Vec3& r_LMO_N);

  double mars_radius_;
  Gyro gyro_;
  StarTracker tracker_;
  long ticks_per_solution_;
  long tick_ = 0;
  Vec3 omega_prev_ = Vec3::Zero();  // the true rate at the last reading
  Measurements m_;
};

}  // namespace marsadcs
