#include "engine/sensors/sensor_suite.hpp"

#include "engine/mrp.hpp"

namespace marsadcs {

SensorSuite::SensorSuite(const Sensors& sensors, double mars_radius)
    : mars_radius_(mars_radius),
      gyro_(sensors.gyro, sensors.seed, sensors.run),
      tracker_(sensors.star_tracker, sensors.seed, sensors.run),
      ticks_per_solution_(gyro_ticks_per_star_tracker(sensors)) {}

const Measurements& SensorSuite::start(const AttitudeState& x, const Vec3& r_LMO_N) {
  tick_ = 0;
  // At t = 0 no period has passed: the first reading is of the rate at t = 0.
  read(x.omega_BN_B, x, r_LMO_N);
  return m_;
}

const Measurements& SensorSuite::tick(const AttitudeState& x, const Vec3& r_LMO_N) {
  ++tick_;
  read(0.5 * (omega_prev_ + x.omega_BN_B), x, r_LMO_N);
  return m_;
}

void SensorSuite::read(const Vec3& omega_mean, const AttitudeState& x, const Vec3& r_LMO_N) {
  // The gyro and the tracker draw from streams of their own: the order of the two reads does
  // not change a draw.
  m_.bias_true_B = gyro_.bias();
  m_.omega_meas_B = gyro_.measure(omega_mean);
  omega_prev_ = x.omega_BN_B;
  const Mat3 dcm_BN = mrp_to_dcm(x.sigma_BN);
  m_.blinding = tracker_.blinding(dcm_BN, r_LMO_N, mars_radius_);
  m_.tracker_sees = m_.blinding == Blinding::none;
  m_.dcm_BN_meas.reset();
  if (tick_ % ticks_per_solution_ == 0 && m_.tracker_sees) m_.dcm_BN_meas = tracker_.measure(dcm_BN);
}

}  // namespace marsadcs
