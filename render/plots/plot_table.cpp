#include "render/plots/plot_table.hpp"

#include "engine/demand.hpp"

namespace marsadcs {

const std::vector<PlotRow>& plot_table() {
  // The run's plots (a case's folder plots/CASE/), then the campaign's (plots/). Titles as drawn;
  // captions HTML; alternative texts plain, the page puts the case's title before them.
  static const std::vector<PlotRow> rows = {
    {"sigma_BN.png", "Attitude \u03c3_{B/N}",
     "Attitude &sigma;<sub>B/N</sub> (MRP)",
     "attitude sigma_B/N, the three MRP components [-] vs time",
     PlotSection::attitude},
    {"omega_BN.png", "Angular velocity \u03c9_{B/N}",
     "Body rate &omega;<sub>B/N</sub>",
     "body rate omega_B/N, the three body-axis components [deg/s] vs time",
     PlotSection::attitude},
    {"sigma_BR.png", "Attitude error \u03c3_{B/R}",
     "Attitude error &sigma;<sub>B/R</sub> (MRP)",
     "attitude error sigma_B/R, the three MRP components [-] vs time",
     PlotSection::attitude, true},
    {"omega_BR.png", "Rate error \u03c9_{B/R}",
     "Rate error &omega;<sub>B/R</sub>, the stability bound in magenta",
     "rate error omega_B/R, the three body-axis components [deg/s] vs time, with the mode's stability bound "
       "(+-stability_deg_s) as magenta lines over each window's counted time",
     PlotSection::attitude},
    {"u.png", "Control torque u",
     "Control torque u<sub>B</sub>",
     "control torque u_B, the three body-axis components [N m] vs time",
     PlotSection::attitude},
    {"pointing_error.png", "Pointing error \u03a6",
     "Pointing error (principal angle of [BR]), the accuracy bound in magenta",
     "pointing error 4 atan|sigma_B/R| [deg] vs time, log axis, with the mode's accuracy bound (accuracy_deg) as a "
       "magenta line over each window's counted time",
     PlotSection::attitude},
    {"summary.png", "Attitude control time histories",
     "Summary of the six panels (click for full size)",
     "six panels vs time: sigma_B/N [-], omega_B/N [deg/s], sigma_B/R [-], omega_B/R [deg/s], torque u_B [N m] "
       "and the pointing error [deg]",
     PlotSection::attitude},
    {"mode_timeline.png", "Pointing mode",
     "Mode timeline",
     "mode timeline: when Sun, nadir and GMO pointing are active, each switch marked with its time",
     PlotSection::attitude},
    {"knowledge_error.png", "Attitude knowledge error (estimate vs truth)",
     "Attitude knowledge error &delta;&theta; per body axis with &plusmn;3&sigma; (star-tracker outages shaded)",
     "attitude knowledge error dtheta (estimate vs truth), one panel per body axis, with the filter's +-3 sigma "
       "bounds [arcsec or deg] vs time, star-tracker outages shaded",
     PlotSection::estimation},
    {"knowledge_log.png", "Knowledge error |\u03b4\u03b8| and its 3\u03c3 bound",
     "Knowledge error |&delta;&theta;| on a log axis with its 3&sigma; bound (star-tracker outages shaded)",
     "angle of the attitude knowledge error |dtheta| [arcsec] vs time on a log axis, with the filter's 3-sigma bound "
       "3 sqrt(trace P_att), star-tracker outages shaded",
     PlotSection::estimation},
    {"gyro_bias.png", "Gyro bias: estimate and truth",
     "Gyro bias: estimate b&#770; against the true b (star-tracker outages shaded)",
     "gyro bias estimate and true bias, one panel per body axis [deg/h] vs time, star-tracker outages shaded",
     PlotSection::estimation},
    {"wheel_speeds.png", "Wheel speeds \u03a9_{i}",
     "Wheel speeds &Omega;<sub>i</sub> with &plusmn;max_speed (unloading shaded)",
     "reaction wheel speeds Omega_i relative to the body [rpm] vs time, grey lines at +-max_speed, unloading phases shaded",
     PlotSection::wheels},
    {"wheel_torques.png", "Wheel motor torques u_{s,i}",
     "Wheel motor torques u<sub>s,i</sub> with &plusmn;max_torque (unloading shaded)",
     "reaction wheel motor torques u_s,i [mN m] vs time, grey lines at +-max_torque, unloading phases shaded",
     PlotSection::wheels},
    {"wheel_momentum.png", "Wheel momentum |h_{B}|",
     "Wheel momentum |h<sub>B</sub>| with the unloading thresholds (unloading shaded)",
     "magnitude of the wheels' momentum h_B [mN m s] vs time, with the unloading start and stop thresholds "
       "(J_s x fraction x max_speed of the largest wheel), unloading phases shaded",
     PlotSection::wheels},
    {"lit_fraction.png", "Lit fraction ν of the Sun's disc",
     "Lit fraction &nu; of the Sun's disc (umbra and penumbra shaded)",
     "lit fraction nu of the Sun's disc seen from the craft [-] vs time, Mars' umbra and penumbra shaded",
     PlotSection::environment},
    {"disturbance_torques.png", "Disturbance torques |L| per source",
     "Disturbance torques |L| per source (log axis)",
     "magnitude of each environmental disturbance torque [N m] on a log axis vs time, umbra and penumbra shaded",
     PlotSection::environment},
    {"disturbance_momentum.png", "Momentum from each source |∫ L dt| (in N)",
     "Momentum each source puts into the craft |&int; L dt| (in N)",
     "magnitude of the running integral in N of each disturbance torque [N m s] vs time, umbra and penumbra shaded",
     PlotSection::environment},
    {"power.png", "Power budget",
     "Array power and load, battery state of charge",
     "array power P_in and load P_load [W] vs time over the battery's state of charge [-] vs time",
     PlotSection::attitude},
    {"momentum_budget.png", "Momentum budget",
     "Momentum budget: each source's momentum in N with its secular part, and the cyclic part",
     "momentum budget: magnitude of each disturbance source's momentum in N [N m s] vs time with its secular part "
       "(mean rate over whole orbits times time, thin line), and below the cyclic part left [N m s]",
     PlotSection::momentum_budget},
    {"momentum_envelope.png", "Wheel momentum envelope",
     "Wheel momentum envelope (b1-b2 and b1-b3 cuts) with the run's h<sub>B</sub>",
     "the wheel array's momentum envelope cut by the b1-b2 and b1-b3 planes [N m s], with the run's wheel momentum "
       "h_B projected on each plane",
     PlotSection::momentum_budget},
    {"envelope.png", "", "Pointing error envelope over time: median, 90 % and 99 % bands and the full range per time bin, log axis, "
     "nominal modes shaded and as a strip along the top",
     "Pointing error envelope over time: median, 90 % and 99 % bands and the full range per time bin, log axis, "
     "nominal modes shaded and as a strip along the top",
     PlotSection::campaign},
    {"envelope_modes.png", "", "Pointing error envelope per mode window: for each pointing mode, every window of every run over the time "
     "since the switch into the mode, so the slews line up (median, 90 % and 99 % bands, full range, log axis)",
     "Pointing error envelope per mode window: for each pointing mode, every window of every run over the time "
     "since the switch into the mode, so the slews line up (median, 90 % and 99 % bands, full range, log axis)",
     PlotSection::campaign},
    {"histograms.png", "", "Histogram of every metric over the runs (log x when its values span more than two decades), with the "
     "requirement as a red dashed line labelled with its value",
     "Histogram of every metric over the runs (log x when its values span more than two decades), with the "
     "requirement as a red dashed line labelled with its value",
     PlotSection::campaign},
    {"scatter.png", "", "Scatter plots of the deciding metric against each dispersed parameter, runs that meet its requirement green, "
     "runs that miss it red, the requirement as a red line",
     "Scatter plots of the deciding metric against each dispersed parameter, runs that meet its requirement green, "
     "runs that miss it red, the requirement as a red line",
     PlotSection::campaign},
  };
  return rows;
}

const PlotRow* plot_row(const std::string& file) {
  for (const PlotRow& r : plot_table())
    if (file == r.file) return &r;
  return nullptr;
}

const char* plot_title(const char* file) {
  const PlotRow* r = plot_row(file);
  MARSADCS_DEMAND(r != nullptr, "a plot the writer draws has its row in the plot table");
  return r->title;
}

std::vector<std::string> plot_files(PlotSection section) {
  std::vector<std::string> out;
  for (const PlotRow& r : plot_table())
    if (r.section == section || (section == PlotSection::estimation && r.beside_estimation)) out.push_back(r.file);
  return out;
}

}  // namespace marsadcs
