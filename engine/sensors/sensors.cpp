#include "sensors.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <string>
#include <utility>

#include "engine/mrp.hpp"

namespace marsadcs {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw InputError("sensors." + key + ": " + what);
}

void check_rate(const std::string& key, double rate) {
  if (!std::isfinite(rate) || !(rate > 0.0) || rate > 1e4)
    bad(key, "must be a sample rate in (0, 10000] Hz, got " + num(rate));
}

void check_noise(const std::string& key, double v) {
  if (!std::isfinite(v) || v < 0.0) bad(key, "must be a finite number >= 0");
}

// n when x is within 1e-9 of the whole number n >= 1, else 0.
long whole(double x) {
  const double n = std::round(x);
  return n >= 1.0 && n < 1e12 && std::abs(x - n) <= 1e-9 * n ? static_cast<long>(n) : 0;
}

}  // namespace

long gyro_ticks_per_step(const Sensors& s, double dt) { return whole(dt * s.gyro.rate); }

long gyro_ticks_per_star_tracker(const Sensors& s) { return whole(s.gyro.rate / s.star_tracker.rate); }

void check_sensors(const Sensors& s, double dt) {
  check_rate("gyro.rate", s.gyro.rate);
  check_noise("gyro.arw", s.gyro.arw);
  check_noise("gyro.rrw", s.gyro.rrw);
  if (!s.gyro.bias0.allFinite() || s.gyro.bias0.cwiseAbs().maxCoeff() > 1.0)
    bad("gyro.bias0", "must be finite, each |bias| <= 1 rad/s (206265 deg/h)");
  const StarTrackerModel& st = s.star_tracker;
  check_rate("star_tracker.rate", st.rate);
  for (int i = 0; i < 3; ++i) check_noise("star_tracker.noise", st.noise[i]);
  if (st.noise.maxCoeff() > 0.1) bad("star_tracker.noise", "each sigma must be <= 0.1 rad (20626 arcsec)");
  if (!st.boresight_B.allFinite() || !(st.boresight_B.norm() > 1e-9))
    bad("star_tracker.boresight", "must be a finite vector of non-zero length in B");
  for (auto [key, angle] : {std::pair<const char*, double>{"star_tracker.sun_exclusion", st.sun_exclusion},
                            {"star_tracker.mars_exclusion", st.mars_exclusion}})
    if (!std::isfinite(angle) || angle < 0.0 || angle > 0.5 * kPi) bad(key, "must be an angle in [0, 90] deg");
  if (gyro_ticks_per_star_tracker(s) == 0)
    bad("star_tracker.rate", "must divide sensors.gyro.rate (a star-tracker solution every whole number of gyro "
                             "samples), e.g. " + num(s.gyro.rate / 5.0) + " Hz");
  if (gyro_ticks_per_step(s, dt) == 0)
    bad("gyro.rate", "simulation.dt = " + num(dt) + " s must be a whole number of gyro periods (1 / " + num(s.gyro.rate) +
                         " Hz); choose a rate that is a multiple of 1 / dt, or a dt that is a multiple of the period");
}

Mat3 star_tracker_dcm_SB(const Vec3& boresight_B) {
  const Vec3 s3 = boresight_B.normalized();
  Vec3 s1 = Vec3::UnitX().cross(s3);
  if (s1.norm() < 1e-6) s1 = Vec3::UnitZ().cross(s3);
  s1.normalize();
  Mat3 dcm_SB;
  dcm_SB.row(0) = s1.transpose();
  dcm_SB.row(1) = s3.cross(s1).transpose();
  dcm_SB.row(2) = s3.transpose();
  return dcm_SB;
}

Gyro::Gyro(const GyroModel& m, std::uint64_t seed, std::uint64_t run)
    : m_(m),
      dt_(1.0 / m.rate),
      white_(m.arw / std::sqrt(dt_)),
      walk_(m.rrw * std::sqrt(dt_)),
      bias_(m.bias0),
      stream_(seed, run, "noise:sensors.gyro") {}

Vec3 Gyro::measure(const Vec3& omega_BN_B) {
  Vec3 out;
  for (int i = 0; i < 3; ++i) out[i] = omega_BN_B[i] + bias_[i] + white_ * stream_.normal();
  for (int i = 0; i < 3; ++i) bias_[i] += walk_ * stream_.normal();
  return out;
}

StarTracker::StarTracker(const StarTrackerModel& m, std::uint64_t seed, std::uint64_t run)
    : m_(m),
      dcm_SB_(star_tracker_dcm_SB(m.boresight_B)),
      cos_sun_(std::cos(m.sun_exclusion)),
      stream_(seed, run, "noise:sensors.star_tracker") {
  R_B_ = dcm_SB_.transpose() * m.noise.cwiseAbs2().asDiagonal() * dcm_SB_;
}

Blinding StarTracker::blinding(const Mat3& dcm_BN, const Vec3& r_LMO_N, double mars_radius) const {
  const Vec3 boresight_N = dcm_BN.transpose() * dcm_SB_.row(2).transpose();
  // The Sun is along n2 (the scenario's convention: n2 points at the Sun).
  const bool sun = boresight_N[1] > cos_sun_;
  const double r = r_LMO_N.norm();
  const double limb = std::asin(std::min(1.0, mars_radius / r));  // angular radius of Mars
  const double to_centre = std::acos(std::clamp(-boresight_N.dot(r_LMO_N) / r, -1.0, 1.0));
  const bool mars = to_centre < limb + m_.mars_exclusion;
  return sun && mars ? Blinding::both : sun ? Blinding::sun : mars ? Blinding::mars : Blinding::none;
}

Mat3 StarTracker::measure(const Mat3& dcm_BN) {
  Vec3 n;
  for (int i = 0; i < 3; ++i) n[i] = m_.noise[i] * stream_.normal();
  return rotation_dcm(dcm_SB_.transpose() * n) * dcm_BN;
}

}  // namespace marsadcs
