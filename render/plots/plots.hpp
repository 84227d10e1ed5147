#pragma once
/// The time-history plots of one case (the paper's Figures 1-4): sigma_B/N, omega_B/N [deg/s],
/// sigma_B/R, omega_B/R [deg/s], control torque u [N m], the pointing error angle
/// Phi = 4 atan(|sigma_B/R|) [deg] on a log axis, a mode timeline when the mode varies, and a
/// summary grid of the six panels. When the mode varies the time axis is shaded by mode (the
/// palette's mode colours, as in the HUD) and every switch is marked at its located time.
/// Time axis in seconds, or minutes for runs longer than kMinutesAbove (said on the axis). A run
/// that starts late (|t0| > kOffsetAbove x its duration, e.g. t = 1e9 .. 1e9 + 600 s) is
/// plotted against t - t0, with t0 in the axis label: absolute tick labels would need more
/// digits than fit (or than a double holds).
#include <optional>
#include <string>
#include <vector>

#include "engine/run_data.hpp"
#include "analysis/momentum_budget.hpp"
#include "engine/requirements.hpp"
#include "engine/simulate.hpp"
#include "render/frame_size.hpp"
#include "render/plots/plot_model.hpp"
#include "render/plots/plot_scene.hpp"

namespace marsadcs {

struct PlotOptions {
  FrameSize size{1200, 700};       // [px] of each single plot; the summary is 1.5 W x 2 H
  std::string title_prefix;        // e.g. "Mission"; titles read "Mission: Attitude ..."
  std::optional<Vec3> torque_limit;  // [N m] per axis ([actuators] max_torque): grey lines at +-limit on u
  std::optional<Wheels> wheels;      // [wheels]: their limits on the wheel plots
  std::optional<MomentumUnloading> momentum;  // [momentum]: its thresholds on the momentum plot
  /// The run's requirements per mode (Requirements::run_bounds): each mode window's accuracy bound
  /// on pointing_error.png and +-stability bound on omega_BR.png, drawn over the window's counted
  /// time (from the settle allowance on). Unset (plot, the goldens): no requirement lines.
  std::optional<ModeBoundsSet> requirements;
  /// Which budgets the run has ([power], [link], [science]; their rows are Trajectory::budget):
  /// power.png with [power], the link and science strips under the mode timeline with the others.
  struct Budgets {
    bool power = false, link = false, science = false;
  } budgets = {};
  /// The case's momentum budget (analysis/momentum_budget.hpp; with [wheels] and environment
  /// rows): momentum_budget.png and momentum_envelope.png. Unset: neither.
  std::optional<MomentumBudget> momentum_budget;
};

/// Writes every plot PNG of one case into out_dir (created when missing), with stable names:
/// sigma_BN.png, omega_BN.png, sigma_BR.png, omega_BR.png, u.png, pointing_error.png,
/// then with estimates (Trajectory::estimates of a run with [sensors], one per sample)
/// knowledge_error.png (the knowledge error dtheta per body axis with its +-3 sigma bounds,
/// arcsec or deg), knowledge_log.png (its angle |dtheta| [arcsec] on a log axis with the 3-sigma
/// bound 3 sqrt(trace P_att)) and gyro_bias.png (estimated against true bias per axis [deg/h]), both with
/// the star tracker's outages shaded, then with wheel rows (Trajectory::wheels, one per sample)
/// and opt.wheels wheel_speeds.png (Omega_i [rpm] with +-max_speed), wheel_torques.png (u_s,i
/// [mN m] with +-max_torque) and wheel_momentum.png (|h_B| [mN m s] with the unloading start and
/// stop thresholds of opt.momentum, as momentum: max_i J_s,i x fraction x max_speed), each with
/// the unloading phases shaded, then
/// with environment rows (Trajectory::environment: a run with [environment] keys) Mars' umbra
/// and penumbra shaded on every time plot and lit_fraction.png (nu [-]),
/// disturbance_torques.png (|L| of each source that acts, one log axis [N m]) and
/// disturbance_momentum.png (|H_N| = |int [NB] L_B dt| of each source [N m s]), then with budget
/// rows and opt.budgets.power power.png (P_in and P_load [W] over the state of charge [-]), then
/// mode_timeline.png (only when the mode varies or events exist, or with opt.budgets.link or
/// science: their windows as strips under the modes) and summary.png (the six panels, then one panel each of the
/// and
/// with opt.momentum_budget momentum_budget.png (per source |H_N| [N m s] with its secular part
/// |r_N| (t - t0) as a thin line, and the cyclic part |H_N - r_N (t - t0)| [N m s]) and
/// momentum_envelope.png (the envelope's cuts by the b1-b2 and b1-b3 planes [N m s] with the
/// run's h_B projected on each), then
/// mode_timeline.png (only when the mode varies or events exist) and summary.png (the six panels, then one panel each of the
/// knowledge error, the gyro bias and the three wheel plots when they exist). Returns the
/// file names written (no folder part), in display order; each PNG has its axes geometry
/// beside it (NAME.json, see figure_geometry_json). InputError for an empty trajectory.
std::vector<std::string> write_plots(const std::vector<Sample>& samples,
                                     const std::vector<SwitchEvent>& events,
                                     const std::string& out_dir, const PlotOptions& opt,
                                     const std::vector<EstimateSample>& estimates = {},
                                     const std::vector<WheelSample>& wheels = {},
                                     const std::vector<EnvironmentSample>& environment = {});

/// The knowledge-error plot is in arcsec while its 3-sigma bounds (from the first star-tracker
/// solution on) stay under this [deg], else in deg.
inline constexpr double kArcsecBelow = 0.1;

/// Runs longer than this [s] get a time axis in minutes.
inline constexpr double kMinutesAbove = 3.0 * 3600.0;

/// Start time / duration ratio above which the time axis shows t - t0.
inline constexpr double kOffsetAbove = 1000.0;

/// How a time axis maps seconds to its axis units: axis = (t - offset) * per_second.
struct TimeScale {
  double offset = 0.0;      // [s]
  double per_second = 1.0;  // axis units per second (1/60 on a minutes axis)
};

/// One figure and the file name it is written to; time set when its x axis is the time.
struct NamedFigure {
  std::string file;
  Figure figure;
  std::optional<TimeScale> time;
};

/// The axes geometry of a laid-out figure as one JSON object, written beside each PNG as
/// NAME.json (sigma_BN.png -> sigma_BN.json) so that a page can place a cursor or hit-test a
/// click exactly: {"png", "width", "height" [px], "time": {"offset_s", "per_second"} or null,
/// "panels": [{"plot": [x0, y0, x1, y1] (the plot-area rectangle, pixels from the top-left
/// corner), "x" and "y": {"scale": "linear"|"log10", "lo", "hi" (data range), "px_lo", "px_hi"
/// (the pixels lo and hi map to)}}]}. Numbers in shortest round-trip form. The mapping is that of
/// AxisMap::to_px: linear, or linear in log10(v) on a log axis.
std::string figure_geometry_json(const NamedFigure& f, const PlotScene& scene);

/// "sigma_BN.png" -> "sigma_BN.json".
std::string geometry_file_for(const std::string& png_file);

/// The figures write_plots draws, in display order (no GL; for tests and other front ends).
/// InputError "empty trajectory: nothing to plot" when samples is empty.
std::vector<NamedFigure> case_figures(const std::vector<Sample>& samples,
                                      const std::vector<SwitchEvent>& events,
                                      const PlotOptions& opt, const std::vector<EstimateSample>& estimates = {},
                                      const std::vector<WheelSample>& wheels = {},
                                     const std::vector<EnvironmentSample>& environment = {},
                                     const std::vector<BudgetSample>& budget = {});

/// One plot written by write_plot_files: its PNG name (no folder part) and its axes geometry,
/// the text of the NAME.json written beside it.
struct PlotFile {
  std::string file, geometry_json;
};

/// Draws figures into out_dir (created when missing) as PNGs named by NamedFigure::file, each
/// with its geometry file beside it (figure_geometry_json); returns them in order. Needs no GL
/// context (it makes its own): call it in a child process.
std::vector<PlotFile> write_plot_files(const std::vector<NamedFigure>& figs, const std::string& out_dir);
/// The PNG names of write_plot_files.
std::vector<std::string> write_figures(const std::vector<NamedFigure>& figs, const std::string& out_dir);

}  // namespace marsadcs
