#include "navigation.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/mrp.hpp"

namespace marsadcs {

void check_navigation(const Sensors& sensors, const Estimation& estimation, double shortest_run) {
  if (estimation.filter != Estimation::Filter::mekf) return;
  const StarTrackerModel& st = sensors.star_tracker;
  for (int i = 0; i < 3; ++i)
    if (!std::isnormal(st.noise[i] * st.noise[i]))
      throw InputError("sensors.star_tracker.noise: the MEKF needs the tracker's noise covariance R, and sigma " +
                       std::to_string(i + 1) + " of 3 is " + (st.noise[i] == 0.0 ? "0" : "too small to square") +
                       " (a perfect tracker): the filter's covariance collapses to 0 at the first solution and "
                       "it becomes singular; give each of the 3 sigmas > 0 arcsec (e.g. [10, 10, 60]), or "
                       "[estimation] filter = \"truth\"");
  if (!std::isnormal(estimation.sigma0 * estimation.sigma0))
    throw InputError("estimation.sigma0_deg: its square is the initial attitude covariance and comes out as 0; "
                     "give an uncertainty of at least 1e-100 deg");
  if (!std::isnormal(estimation.bias_sigma0 * estimation.bias_sigma0))
    throw InputError("estimation.bias_sigma0: its square is the initial bias covariance and comes out as 0; "
                     "give an uncertainty of at least 1e-100 deg/h");
  const double period = 1.0 / st.rate;
  if (period > shortest_run) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "sensors.star_tracker.rate: one solution every %g s, longer than the shorter run (%g s): the "
                  "filter would be updated at t = 0 only; give a rate of at least %g Hz",
                  period, shortest_run, 1.0 / shortest_run);
    throw InputError(buf);
  }
}

Navigation::Navigation(const Estimation& estimation, const GyroModel& gyro, const Mat3& tracker_R_B)
    : estimation_(estimation),
      gyro_(gyro),
      R_B_(tracker_R_B),
      mekf_(Mat3::Identity(), Vec3::Zero(), estimation.sigma0, estimation.bias_sigma0, gyro.arw, gyro.rrw) {}

Mat3 drawn_prior_dcm_BN(const Sensors& sensors, const Estimation& estimation, const Vec3& sigma_BN) {
  RunStream stream(sensors.seed, sensors.run, "noise:estimation.initial");
  Vec3 e0;
  for (int i = 0; i < 3; ++i) e0[i] = estimation.sigma0 * stream.normal();
  // [BN] = exp(-[e0 x]) [B^N], so [B^N] = exp(+[e0 x]) [BN].
  return rotation_dcm(-e0) * mrp_to_dcm(sigma_BN);
}

void Navigation::start(const Mat3& dcm_BN_prior, const Measurements& m) {
  mekf_ = Mekf(dcm_BN_prior, Vec3::Zero(), estimation_.sigma0, estimation_.bias_sigma0, gyro_.arw, gyro_.rrw);
  take(m);
}

void Navigation::tick(const Measurements& m, double h) {
  omega_meas_ = m.omega_meas_B;
  mekf_.propagate(omega_meas_, h);
  take(m);
}

void Navigation::take(const Measurements& m) {
  omega_meas_ = m.omega_meas_B;
  if (m.dcm_BN_meas) mekf_.update(*m.dcm_BN_meas, R_B_);
}

AttitudeState Navigation::control_state() const {
  return {mekf_.sigma_BN_hat(), omega_meas_ - mekf_.bias_hat()};
}

void log_estimate(const Navigation& nav, const Measurements& m, const AttitudeState& x, EstimateSample& out) {
  const Mekf& f = nav.filter();
  out.sigma_BN_hat = f.sigma_BN_hat();
  out.omega_meas_B = nav.omega_meas();
  out.bias_hat = f.bias_hat();
  out.bias = m.bias_true_B;
  out.sigma3 = 3.0 * f.P().diagonal().head<3>().cwiseSqrt();
  const Vec6 e = f.error(mrp_to_dcm(x.sigma_BN), m.bias_true_B);
  out.knowledge_B = e.head<3>();
  out.nees = f.nees(e);
  out.nees_att = Mekf::block_nees(e.head<3>(), f.P().topLeftCorner<3, 3>());
  out.nees_bias = Mekf::block_nees(e.tail<3>(), f.P().bottomRightCorner<3, 3>());
  out.star_tracker = m.tracker_sees;
  out.blinding = m.blinding;
}

}  // namespace marsadcs
