#pragma once
/// The craft's knowledge of its attitude with [sensors]: the gyro, the star tracker and the MEKF
/// run together at the gyro's rate (README "Sensors and attitude estimation"). The step loop
/// (engine/simulate.cpp) reads the sensors (SensorSuite) after every gyro period of the truth,
/// hands their measurements to the filter (Navigation::tick), gives the control law
/// control_state() at each control step and logs the filter against the truth (log_estimate).
#include <cstdint>

#include "engine/dynamics.hpp"
#include "engine/estimation/mekf.hpp"
#include "engine/run_data.hpp"
#include "engine/sensors/sensor_suite.hpp"
#include "engine/sensors/sensors.hpp"

namespace marsadcs {

/// The sensors and the filter checked as one set-up before any work starts (README "Sensors and
/// attitude estimation", Refused): with the MEKF, each star-tracker sigma must be > 0 (R = 0
/// makes the update's gain the identity, P's attitude block exactly 0 after every solution and
/// the NEES infinite: the README's default noise [0, 0, 0] is such a set-up), the squares of
/// sigma0, bias_sigma0 and the tracker's sigmas must be normal doubles (their squares are P0 and
/// R), and the tracker must solve at least once after t = 0 within the shorter of the runs
/// (shortest: the smaller of mission_duration and mode_duration). InputError "sensors.KEY: ..."
/// or "estimation.KEY: ..." naming the key that fixes it.
void check_navigation(const Sensors& sensors, const Estimation& estimation, double shortest_run);

/// The filter's side of the craft's knowledge: it takes the sensors' measurements
/// (engine/sensors/sensor_suite.hpp) and nothing of the truth, and returns its estimate and
/// covariance; the step's logger (log_estimate) compares them with the truth.
class Navigation {
 public:
  /// The MEKF with the gyro's noise (arw, rrw) for its process noise and the tracker's R.
  Navigation(const Estimation& estimation, const GyroModel& gyro, const Mat3& tracker_R_B);

  /// At t = 0: start from the prior attitude estimate (bias estimate 0) and take the first
  /// measurements (an update when the tracker has a solution).
  void start(const Mat3& dcm_BN_prior, const Measurements& m);
  /// After one gyro period h: propagate with the period's gyro reading, then update when the
  /// tracker has a solution.
  void tick(const Measurements& m, double h);

  /// What the control law acts on: the attitude estimate and the gyro rate minus the bias estimate.
  AttitudeState control_state() const;

  const Mekf& filter() const { return mekf_; }
  const Vec3& omega_meas() const { return omega_meas_; }

 private:
  void take(const Measurements& m);

  Estimation estimation_;
  GyroModel gyro_;
  Mat3 R_B_;
  Mekf mekf_;
  Vec3 omega_meas_ = Vec3::Zero();
};

/// The filter's initial attitude estimate as the simulation draws it: the true [BN] at t = 0
/// turned by a draw of N(0, sigma0^2) per axis from the stream (sensors.seed, sensors.run,
/// "estimation.initial"), [B^N] = exp(+[e0 x]) [BN]. The one place the truth reaches the filter,
/// as its prior.
Mat3 drawn_prior_dcm_BN(const Sensors& sensors, const Estimation& estimation, const Vec3& sigma_BN);

/// The logger's judgement of one step: the filter's estimate and covariance against the truth x
/// and the sensors' true bias (knowledge error, 3-sigma, NEES of the whole state and of the
/// attitude and bias blocks), with the measurements' tracker state.
void log_estimate(const Navigation& nav, const Measurements& m, const AttitudeState& x, EstimateSample& out);

}  // namespace marsadcs
