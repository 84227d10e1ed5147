#pragma once
/// Simulated attitude sensors (README "Sensors and attitude estimation"): a rate-integrating gyro
/// with angle random walk and a random-walk bias, and a star tracker with per-axis noise and Sun
/// and Mars exclusion cones. Engine units: rad, rad/s, s. Noise comes from the project's own
/// counter-based generator (engine/random.hpp), keyed by (seed, run index, sensor).
#include <cstdint>

#include "engine/random.hpp"
#include "engine/types.hpp"
#include "engine/units.hpp"

namespace marsadcs {

/// [sensors.gyro]: measured rate = true rate + bias + white noise; bias = random walk.
/// A rate-integrating gyro: each reading is the mean rate over its sample period dt = 1 / rate
/// (the true mean taken as the average of the rates at the period's ends, exact to second
/// order), in the discrete model of Crassidis & Junkins, Optimal Estimation of Dynamic Systems,
/// 2nd ed., sec. 7.2.1 (first-order form):
///   omega_meas_k = mean omega over (t_k-1, t_k] + b_k + (arw / sqrt(dt)) n_v,
///   b_k+1 = b_k + rrw sqrt(dt) n_u
/// with n_v, n_u standard normal per axis. Allan deviation: arw / sqrt(tau) + rrw sqrt(tau / 3).
struct GyroModel {
  double rate = 10.0;         // sample rate [Hz]
  double arw = 0.0;           // angle random walk sigma_v [rad/sqrt(s)]
  double rrw = 0.0;           // rate random walk sigma_u [rad/s/sqrt(s)]
  Vec3 bias0 = Vec3::Zero();  // bias at t = 0 [rad/s]
};

/// [sensors.star_tracker]: the true attitude rotated by a small random error, per axis in the
/// tracker frame S (s3 = boresight; s1, s2 across it), at its rate; no solution while the Sun is
/// within sun_exclusion of the boresight or the Mars limb within mars_exclusion of it.
struct StarTrackerModel {
  double rate = 2.0;                   // solution rate [Hz]
  Vec3 noise = Vec3::Zero();           // 1-sigma about s1, s2 (cross-boresight), s3 (about it) [rad]
  Vec3 boresight_B = Vec3(0, -1, 0);   // unit boresight in B
  double sun_exclusion = 0.0;          // half-angle [rad]
  double mars_exclusion = 0.0;         // from the Mars limb [rad]
};

/// [sensors]: the noise stream (in a campaign the run's index picks the run's stream).
struct Sensors {
  std::uint64_t seed = 1;
  std::uint64_t run = 0;  // run index of the stream: 0 outside campaigns
  GyroModel gyro;
  StarTrackerModel star_tracker;
};

/// InputError "sensors.KEY: ..." for negative noise, a rate <= 0, a zero-length boresight,
/// exclusion angles outside [0, 90] deg, a star-tracker rate that does not divide the gyro's, or
/// a simulation step that is not a whole number of gyro periods.
void check_sensors(const Sensors& s, double dt);

/// Whole gyro periods in one simulation step (dt = n / gyro.rate), or 0 when dt is not one.
long gyro_ticks_per_step(const Sensors& s, double dt);
/// Whole gyro periods between star-tracker solutions, or 0 when the rates do not divide.
long gyro_ticks_per_star_tracker(const Sensors& s);

/// The tracker frame [SB] (rows s1, s2, s3 in B): s3 = boresight, s1 = the unit vector of
/// b1 x s3 (b3 x s3 when the boresight is along b1), s2 = s3 x s1.
Mat3 star_tracker_dcm_SB(const Vec3& boresight_B);

/// The gyro: its bias state and noise stream.
class Gyro {
 public:
  Gyro(const GyroModel& m, std::uint64_t seed, std::uint64_t run);
  /// The reading for the true (mean) rate of the period, then the bias walks one period.
  Vec3 measure(const Vec3& omega_BN_B);
  /// The bias of the sample measure() reads next [rad/s].
  const Vec3& bias() const { return bias_; }
  double period() const { return dt_; }

 private:
  GyroModel m_;
  double dt_, white_, walk_;
  Vec3 bias_;
  RunStream stream_;
};

/// Why the star tracker has no solution (none: it has one); both: the Sun and the Mars disc at
/// once. The values are the CSV's `star_tracker_blinding` codes.
enum class Blinding { none = 0, sun = 1, mars = 2, both = 3 };

/// The tracker: its frame and noise stream.
class StarTracker {
 public:
  StarTracker(const StarTrackerModel& m, std::uint64_t seed, std::uint64_t run);
  /// Whether the Sun (the scenario's n2), the Mars disc grown by mars_exclusion, or both are in
  /// the exclusion cones at the attitude dcm_BN and the LMO position r_LMO_N [km].
  Blinding blinding(const Mat3& dcm_BN, const Vec3& r_LMO_N, double mars_radius) const;
  /// A measured [BN]: exp(-[v x]) dcm_BN with v = [BS] (noise .* n) (three draws per call).
  Mat3 measure(const Mat3& dcm_BN);
  /// Covariance of the measurement error v in B: [BS] diag(noise^2) [SB] [rad^2].
  const Mat3& covariance_B() const { return R_B_; }
  const StarTrackerModel& model() const { return m_; }

 private:
  StarTrackerModel m_;
  Mat3 dcm_SB_, R_B_;
  double cos_sun_;
  RunStream stream_;
};

}  // namespace marsadcs
