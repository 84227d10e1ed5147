#include "render/plots/plots.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis/environment_metrics.hpp"
#include "analysis/estimation_metrics.hpp"
#include "engine/mrp.hpp"
#include "engine/scenario.hpp"
#include "render/gl/palette.hpp"
#include "render/plots/plot_draw.hpp"
#include "render/plots/plot_table.hpp"
#include "render/gl/png_io.hpp"
#include "process/files.hpp"

namespace marsadcs {

namespace {

Rgba rgba(Rgb c, std::uint8_t a = 255) { return {c.r, c.g, c.b, a}; }

// The shading of a star-tracker outage on the estimation plots.
constexpr Rgba kOutageShade{220, 60, 40, 45};
// The shading of an unloading phase on the wheel plots.
constexpr Rgba kUnloadingShade{240, 150, 30, 50};
constexpr Rgba kLimitColor{120, 120, 120, 255};

// Seconds or minutes, by the run's length, from t0 (offset) when the run starts late.
struct TimeAxis {
  double per_second = 1.0;  // axis units per second
  double offset = 0.0;      // [s] subtracted from every time
  std::string label = "t [s]", unit = "s";
  double at(double t) const { return (t - offset) * per_second; }
};

TimeAxis time_axis(const std::vector<Sample>& samples) {
  const double t0 = samples.front().t, span = samples.back().t - t0;
  TimeAxis ta;
  if (span > kMinutesAbove) ta = {1.0 / 60.0, 0.0, "t [min]", "min"};
  if (std::fabs(t0) > kOffsetAbove * span) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, t0);
    ta.offset = t0;
    ta.label = "t \u2212 t_{0} [" + ta.unit + "],  t_{0} = " + with_minus_sign(std::string(buf, r.ptr)) + " s";
  }
  return ta;
}

// The mode spans in axis units.
std::vector<ModeSpan> mode_spans(const std::vector<Sample>& samples, const TimeAxis& ta) {
  std::vector<ModeSpan> spans = mode_spans(samples);
  for (ModeSpan& s : spans) {
    s.t0 = ta.at(s.t0);
    s.t1 = ta.at(s.t1);
  }
  return spans;
}

// What every time-history panel shares: time axis, mode shading, switch markers.
struct CaseContext {
  TimeAxis ta;
  std::vector<double> t;  // axis units
  std::vector<ModeSpan> spans;
  std::vector<SwitchEvent> events;
  bool modes_vary = false;
  AxisRange t_range;
};

Panel time_panel(const CaseContext& c, std::string title, std::string y_label) {
  Panel p;
  p.title = std::move(title);
  p.x.label = c.ta.label;
  p.x.range = c.t_range;
  p.y.label = std::move(y_label);
  if (c.modes_vary) {
    for (const auto& s : c.spans) p.bands.push_back({s.t0, s.t1, rgba(mode_color(s.mode), 40), mode_name(s.mode)});
    for (const auto& e : c.events) p.markers.push_back({c.ta.at(e.t_located), "", {70, 70, 70, 200}});
    if (!c.events.empty()) p.marker_legend = "mode switch";
  }
  return p;
}

// A panel of the three components of one vector quantity, scaled by `scale`.
Panel vector_panel(const CaseContext& c, const std::vector<Sample>& samples, Vec3 Sample::*field,
                   double scale, std::string title, std::string y_label, const std::string& symbol) {
  Panel p = time_panel(c, std::move(title), std::move(y_label));
  for (int i = 0; i < 3; ++i) {
    Series s;
    s.label = symbol + "_{" + std::to_string(i + 1) + "}";
    s.color = rgba(axis_color(i));
    s.x = c.t;
    s.y.reserve(samples.size());
    for (const Sample& smp : samples) s.y.push_back((smp.*field)[i] * scale);
    p.series.push_back(std::move(s));
  }
  return p;
}

// The torque limit of each axis as grey lines at +-limit across the run (one legend entry per
// distinct limit), so saturation shows as the curves running along them.
void add_torque_limits(Panel& p, const CaseContext& c, const Vec3& limit) {
  std::vector<double> drawn;
  for (int i = 0; i < 3; ++i) {
    if (std::find(drawn.begin(), drawn.end(), limit[i]) != drawn.end()) continue;
    drawn.push_back(limit[i]);
    for (double sign : {1.0, -1.0}) {
      Series s;
      if (sign > 0) {
        char text[48];
        std::snprintf(text, sizeof text, "limit \u00b1%g N m", limit[i]);
        s.label = text;
      }
      s.color = {120, 120, 120, 255};
      s.width = 1.5f;
      s.x = {c.t.front(), c.t.back()};
      s.y = {sign * limit[i], sign * limit[i]};
      p.series.push_back(std::move(s));
    }
  }
}

// A requirement's bound as a magenta step across each mode window's counted time: from the
// switch plus the mode's settle allowance to the next switch (nothing where the window is shorter).
void add_requirement(Panel& p, const CaseContext& c, const std::vector<Sample>& samples, const ModeBoundsSet& bounds,
                     double ModeBounds::*bound, double scale, bool mirrored, const char* label) {
  bool labelled = false;
  for (const ModeSpan& span : mode_spans(samples)) {
    const auto& b = bounds[std::size_t(span.mode)];
    if (!b || !(span.t0 + b->settle_allowance_s < span.t1)) continue;
    for (int k = 0; k < (mirrored ? 2 : 1); ++k) {
      const double sign = k == 0 ? 1.0 : -1.0;
      Series s;
      if (!labelled) {
        char text[96];
        std::snprintf(text, sizeof text, "%s (after the %g s allowance)", label, b->settle_allowance_s);
        s.label = text;
        labelled = true;
      }
      s.color = {150, 0, 120, 255};  // apart from the three axes' red, green and blue
      s.width = 1.5f;
      s.x = {c.ta.at(span.t0 + b->settle_allowance_s), c.ta.at(span.t1)};
      s.y = {sign * (*b.*bound) * scale, sign * (*b.*bound) * scale};
      p.series.push_back(std::move(s));
    }
  }
}

Panel pointing_error_panel(const CaseContext& c, const std::vector<Sample>& samples) {
  Panel p = time_panel(c, plot_title("pointing_error.png"), "\u03a6 [deg]");
  p.y.scale = ScaleKind::log10;
  Series s;
  s.label = "\u03a6 = 4 arctan|\u03c3_{B/R}|";
  s.color = {25, 25, 25, 255};
  s.x = c.t;
  for (const Sample& smp : samples) s.y.push_back(mrp_angle(smp.sigma_BR) / kDeg);
  p.series.push_back(std::move(s));
  return p;
}

// Mode timeline: one bar row per mode, switches marked and labelled with their time.
Panel mode_timeline_panel(const CaseContext& c) {
  Panel p = time_panel(c, plot_title("mode_timeline.png"), "");
  p.bands.clear();
  std::vector<Mode> shown;
  for (const ModeInfo& row : mode_table())
    for (const auto& s : c.spans)
      if (s.mode == row.mode) {
        shown.push_back(row.mode);
        break;
      }
  // Top row first: the first mode of the mode table gets the highest value.
  for (std::size_t i = 0; i < shown.size(); ++i)
    p.y.categories.push_back({static_cast<double>(shown.size() - i), mode_name(shown[i])});
  p.y.range = AxisRange{0.4, shown.size() + 0.6};
  for (const auto& s : c.spans) {
    const auto row = std::find(shown.begin(), shown.end(), s.mode) - shown.begin();
    const double y = static_cast<double>(shown.size() - row);
    p.bars.push_back({s.t0, s.t1, y - 0.3, y + 0.3, rgba(mode_color(s.mode)), ""});
  }
  for (auto& m : p.markers) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.1f %s", m.x, c.ta.unit.c_str());
    m.label = buf;
  }
  return p;
}

// The budgets' windows (BudgetSample::*flag, each sample's flag held until the next) as a strip
// of bars at height y of the mode timeline, labelled on its axis.
void add_window_strip(Panel& p, const CaseContext& c, const std::vector<BudgetSample>& budget, bool BudgetSample::*flag,
                      double y, const char* name, Rgba color) {
  p.y.categories.push_back({y, name});
  for (std::size_t k = 0; k < budget.size(); ++k) {
    if (!(budget[k].*flag)) continue;
    const std::size_t first = k;
    while (k + 1 < budget.size() && budget[k + 1].*flag) ++k;
    p.bars.push_back({c.t[first], c.t[std::min(k + 1, budget.size() - 1)], y - 0.3, y + 0.3, color, ""});
  }
}

// Array power and load [W] over the battery's state of charge [-].
std::vector<Panel> power_panels(const CaseContext& c, const std::vector<BudgetSample>& budget) {
  Panel power = time_panel(c, "Array power P_{in} and load P_{load}", "P [W]");
  Series in, load;
  in.label = "P_{in}";
  in.color = {230, 140, 20, 255};
  load.label = "P_{load}";
  load.color = {40, 70, 160, 255};
  in.x = load.x = c.t;
  for (const BudgetSample& b : budget) {
    in.y.push_back(b.P_in);
    load.y.push_back(b.P_load);
  }
  power.series.push_back(std::move(in));
  power.series.push_back(std::move(load));
  Panel soc = time_panel(c, "Battery state of charge", "state of charge [-]");
  soc.y.range = linear_range(0.0, 1.0, 0.05);
  Series e;
  e.label = "soc";
  e.color = {25, 25, 25, 255};
  e.x = c.t;
  for (const BudgetSample& b : budget) e.y.push_back(b.soc);
  soc.series.push_back(std::move(e));
  return {std::move(power), std::move(soc)};
}

// The star tracker's outages as shaded bands (the only shading of the estimation panels).
void shade_outages(Panel& p, const CaseContext& c, const std::vector<Outage>& outages) {
  p.bands.clear();
  for (const Outage& o : outages) p.bands.push_back({c.ta.at(o.t0), c.ta.at(o.t1), kOutageShade, "star tracker blinded"});
}

// Knowledge error per body axis with its +-3 sigma bounds, one panel per axis. The y range is
// that of the bounds from the first star-tracker solution on (before it the filter holds its
// initial uncertainty, degrees wide, which would flatten the rest; the error of that start runs
// off the scale), in arcsec while those bounds stay under kArcsecBelow, else in deg.
struct KnowledgeScale {
  double top = 0.0;    // [rad] the largest 3-sigma bound shown
  double scale = 1.0;  // axis units per rad
  std::string unit;
};
KnowledgeScale knowledge_scale(const std::vector<EstimateSample>& est) {
  double top = 0.0;
  bool seen = false;
  for (const EstimateSample& e : est) {
    seen |= e.star_tracker;
    if (seen && std::isfinite(e.sigma3.maxCoeff())) top = std::max(top, e.sigma3.maxCoeff());
  }
  if (!seen)  // never a solution: the whole run
    for (const EstimateSample& e : est)
      if (std::isfinite(e.sigma3.maxCoeff())) top = std::max(top, e.sigma3.maxCoeff());
  const bool arcsec = top / kDeg < kArcsecBelow;
  return {top, arcsec ? 3600.0 / kDeg : 1.0 / kDeg, arcsec ? "arcsec" : "deg"};
}

std::vector<Panel> knowledge_panels(const CaseContext& c, const std::vector<EstimateSample>& est,
                                    const std::vector<Outage>& outages) {
  const auto [top, scale, unit] = knowledge_scale(est);
  std::vector<Panel> out;
  for (int i = 0; i < 3; ++i) {
    const std::string axis = std::to_string(i + 1);
    Panel p = time_panel(c, "Knowledge error \u03b4\u03b8_{" + axis + "} and \u00b13\u03c3", "\u03b4\u03b8_{" + axis + "} [" + unit + "]");
    shade_outages(p, c, outages);
    if (top > 0.0) p.y.range = linear_range(-top * scale, top * scale, 0.08);
    for (double sign : {1.0, -1.0}) {
      Series b;
      if (sign > 0) b.label = "\u00b13\u03c3";
      b.color = {120, 120, 120, 255};
      b.width = 1.5f;
      b.x = c.t;
      for (const EstimateSample& e : est) b.y.push_back(sign * e.sigma3[i] * scale);
      p.series.push_back(std::move(b));
    }
    Series s;
    s.label = "\u03b4\u03b8_{" + axis + "}";
    s.color = rgba(axis_color(i));
    s.x = c.t;
    for (const EstimateSample& e : est) s.y.push_back(e.knowledge_B[i] * scale);
    p.series.push_back(std::move(s));
    out.push_back(std::move(p));
  }
  return out;
}

// The knowledge error's angle |dtheta| [arcsec] on a log axis with the filter's 3-sigma bound of
// it, 3 sqrt(trace P_att) = |sigma3| (the norm of the per-axis 3-sigma), outages shaded.
Panel knowledge_log_panel(const CaseContext& c, const std::vector<EstimateSample>& est, const std::vector<Outage>& outages) {
  const double arcsec = 3600.0 / kDeg;
  Panel p = time_panel(c, plot_title("knowledge_log.png"), "|\u03b4\u03b8| [arcsec]");
  shade_outages(p, c, outages);
  p.y.scale = ScaleKind::log10;
  Series bound, angle;
  bound.label = "3\u03c3 = 3 \u221a(tr P_{att})";
  bound.color = {120, 120, 120, 255};
  bound.width = 1.5f;
  angle.label = "|\u03b4\u03b8|";
  angle.color = {25, 25, 25, 255};
  bound.x = angle.x = c.t;
  for (const EstimateSample& e : est) {
    bound.y.push_back(e.sigma3.norm() * arcsec);
    angle.y.push_back(e.knowledge_B.norm() * arcsec);
  }
  p.series.push_back(std::move(bound));
  p.series.push_back(std::move(angle));
  return p;
}

// The estimated (axis colour) and the true (dark) gyro bias of body axis i [deg/h] on a panel.
void add_bias_series(Panel& p, const CaseContext& c, const std::vector<EstimateSample>& est, int i,
                     std::string hat_label, std::string truth_label, float truth_width) {
  const double deg_h = 3600.0 / kDeg;
  Series truth, hat;
  truth.label = std::move(truth_label);
  truth.color = {25, 25, 25, 255};
  truth.width = truth_width;
  hat.label = std::move(hat_label);
  hat.color = rgba(axis_color(i));
  truth.x = hat.x = c.t;
  for (const EstimateSample& e : est) {
    truth.y.push_back(e.bias[i] * deg_h);
    hat.y.push_back(e.bias_hat[i] * deg_h);
  }
  p.series.push_back(std::move(hat));
  p.series.push_back(std::move(truth));
}

// The gyro bias estimate against the true bias per body axis [deg/h].
std::vector<Panel> bias_panels(const CaseContext& c, const std::vector<EstimateSample>& est,
                               const std::vector<Outage>& outages) {
  std::vector<Panel> out;
  for (int i = 0; i < 3; ++i) {
    const std::string axis = std::to_string(i + 1);
    Panel p = time_panel(c, "Gyro bias b_{" + axis + "}: estimate and truth", "b_{" + axis + "} [deg/h]");
    shade_outages(p, c, outages);
    add_bias_series(p, c, est, i, "estimated b_{" + axis + "}", "true b_{" + axis + "}", 1.5f);
    out.push_back(std::move(p));
  }
  return out;
}

// The summary's knowledge panel: the three components of the knowledge error (in the unit and
// range of knowledge_error.png).
Panel knowledge_summary_panel(const CaseContext& c, const std::vector<EstimateSample>& est,
                              const std::vector<Outage>& outages) {
  const auto [top, scale, unit] = knowledge_scale(est);
  Panel p = time_panel(c, "Knowledge error \u03b4\u03b8", "\u03b4\u03b8 [" + unit + "]");
  shade_outages(p, c, outages);
  if (top > 0.0) p.y.range = linear_range(-top * scale, top * scale, 0.08);
  for (int i = 0; i < 3; ++i) {
    Series s;
    s.label = "\u03b4\u03b8_{" + std::to_string(i + 1) + "}";
    s.color = rgba(axis_color(i));
    s.x = c.t;
    for (const EstimateSample& e : est) s.y.push_back(e.knowledge_B[i] * scale);
    p.series.push_back(std::move(s));
  }
  return p;
}

// The summary's bias panel: the three estimates and, thin and dark, the three true biases [deg/h].
Panel bias_summary_panel(const CaseContext& c, const std::vector<EstimateSample>& est,
                         const std::vector<Outage>& outages) {
  Panel p = time_panel(c, "Gyro bias: estimate and truth", "b [deg/h]");
  shade_outages(p, c, outages);
  for (int i = 0; i < 3; ++i) add_bias_series(p, c, est, i, "b\u0302_{" + std::to_string(i + 1) + "}", i == 0 ? "true b" : "", 1.0f);
  return p;
}

// The unloading phases as shaded bands (the only shading of the wheel panels).
void shade_unloading(Panel& p, const CaseContext& c, const std::vector<UnloadingPhase>& phases, double t_last) {
  p.bands.clear();
  for (const UnloadingPhase& u : phases) p.bands.push_back({c.ta.at(u.t_start), c.ta.at(u.end(t_last)), kUnloadingShade, "unloading"});
}

// Mars' umbra and penumbra as shaded bands, added to a time panel's other bands.
constexpr Rgba kUmbraShade{40, 40, 60, 60};
constexpr Rgba kPenumbraShade{110, 110, 140, 40};
void shade_shadow(Panel& p, const CaseContext& c, const std::vector<ShadowInterval>& shadow) {
  for (const ShadowInterval& iv : shadow)
    p.bands.push_back({c.ta.at(iv.t0), c.ta.at(iv.t1), iv.umbra ? kUmbraShade : kPenumbraShade,
                       iv.umbra ? "umbra" : "penumbra"});
}

// The Mars environment's panels: the lit fraction nu, |L| of each source on one log axis [N m],
// and |H_N| = |int [NB] L_B dt| of each source [N m s] (analysis/environment_metrics.hpp).
std::vector<Panel> environment_panels(const CaseContext& c, const std::vector<Sample>& samples,
                                      const std::vector<EnvironmentSample>& env) {
  std::vector<Panel> out;
  Panel lit = time_panel(c, plot_title("lit_fraction.png"), "ν [-]");
  lit.y.range = linear_range(0.0, 1.0, 0.05);
  Series nu;
  nu.label = "ν";
  nu.color = {25, 25, 25, 255};
  nu.x = c.t;
  for (const EnvironmentSample& e : env) nu.y.push_back(e.lit);
  lit.series.push_back(std::move(nu));
  out.push_back(std::move(lit));
  Panel torque = time_panel(c, plot_title("disturbance_torques.png"), "|L| [N m]");
  torque.y.scale = ScaleKind::log10;
  Panel momentum = time_panel(c, plot_title("disturbance_momentum.png"), "|H_{N}| [N m s]");
  for (int i = 0; i < kDisturbanceSources; ++i) {
    const auto d = DisturbanceSource(i);
    Series L;
    L.label = disturbance_label(d);
    L.color = rgba(axis_color(i));
    L.x = c.t;
    double peak = 0.0;
    for (const EnvironmentSample& e : env) {
      L.y.push_back(disturbance_torque(e, d).norm());
      peak = std::max(peak, L.y.back());
    }
    if (!(peak > 0.0)) continue;  // a source that is off
    Series H = L;
    H.y.clear();
    for (const Vec3& h : disturbance_momentum_N(samples, env, d)) H.y.push_back(h.norm());
    torque.series.push_back(std::move(L));
    momentum.series.push_back(std::move(H));
  }
  out.push_back(std::move(torque));
  out.push_back(std::move(momentum));
  return out;
}

// The momentum budget's panels (analysis/momentum_budget.hpp): per source |H_N| with its secular
// part |r_N| (t - t0) (thin, same colour), and the cyclic part |H_N - r_N (t - t0)| [N m s].
std::vector<Panel> momentum_budget_panels(const CaseContext& c, const std::vector<Sample>& samples,
                                          const MomentumBudget& b) {
  Panel total = time_panel(c, "Momentum per source in N and its secular part (thin)", "|H_{N}| [N m s]");
  Panel cyclic = time_panel(c, "Cyclic part per source |H_{N} - r_{N} (t - t_{0})|", "[N m s]");
  const double t0 = samples.front().t;
  for (std::size_t i = 0; i < b.sources.size(); ++i) {
    const SourceBudget& src = b.sources[i];
    Series H, secular, left;
    H.label = src.label;
    // The secular line keeps no legend entry of its own: the title says thin is secular.
    H.color = secular.color = left.color = rgba(axis_color(int(i)));
    secular.width = 1.0f;
    left.label = src.label;
    H.x = secular.x = left.x = c.t;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const double dt = samples[k].t - t0;
      H.y.push_back(src.H_N[k].norm());
      secular.y.push_back(src.secular_N.norm() * dt);
      left.y.push_back((src.H_N[k] - src.secular_N * dt).norm());
    }
    total.series.push_back(std::move(H));
    total.series.push_back(std::move(secular));
    cyclic.series.push_back(std::move(left));
  }
  return {std::move(total), std::move(cyclic)};
}

// The wheel array's envelope cut by the plane of body axes (i, j), as dots every 0.5 deg, with
// the run's h_B projected on the plane (dots, at most ~3000) [N m s].
Panel momentum_envelope_panel(const std::vector<WheelSample>& wheels, const Wheels& w, int i, int j) {
  Panel p;
  const std::string bi = std::to_string(i + 1), bj = std::to_string(j + 1);
  p.title = "Wheel momentum envelope, b_{" + bi + "}-b_{" + bj + "} cut, with the run's h_{B}";
  p.x.label = "h_{B," + bi + "} [N m s]";
  p.y.label = "h_{B," + bj + "} [N m s]";
  Series edge, path;
  edge.label = "envelope (J_{s} max_speed per wheel)";
  edge.color = kLimitColor;
  edge.markers = true;
  edge.width = 1.0f;
  double reach = 0.0;
  for (int k = 0; k < 720; ++k) {
    const double a = kPi * k / 360.0;
    Vec3 d = Vec3::Zero();
    d[i] = std::cos(a);
    d[j] = std::sin(a);
    const double r = momentum_envelope(w, d);
    reach = std::max(reach, r);
    edge.x.push_back(r * d[i]);
    edge.y.push_back(r * d[j]);
  }
  path.label = "h_{B} of the run";
  path.color = rgba(axis_color(0));
  path.markers = true;
  path.width = 1.5f;
  const std::size_t every = std::max<std::size_t>(1, wheels.size() / 3000);
  for (std::size_t k = 0; k < wheels.size(); k += every) {
    path.x.push_back(wheels[k].h_B[i]);
    path.y.push_back(wheels[k].h_B[j]);
  }
  p.x.range = linear_range(-reach, reach, 0.08);
  p.y.range = linear_range(-reach, reach, 0.08);
  p.series.push_back(std::move(edge));
  p.series.push_back(std::move(path));
  return p;
}

// Grey horizontal lines at each value across the run, the first one labelled.
void add_levels(Panel& p, const CaseContext& c, const std::vector<double>& levels, const std::string& label,
                Rgba color = kLimitColor) {
  for (std::size_t k = 0; k < levels.size(); ++k) {
    Series s;
    if (k == 0) s.label = label;
    s.color = color;
    s.width = 1.5f;
    s.x = {c.t.front(), c.t.back()};
    s.y = {levels[k], levels[k]};
    p.series.push_back(std::move(s));
  }
}

std::string limit_text(const char* what, double v, const char* unit) {
  char text[64];
  std::snprintf(text, sizeof text, "%s \u00b1%g %s", what, v, unit);
  return text;
}

// One series per wheel of a per-wheel quantity (WheelSample::*field, scaled).
Panel per_wheel_panel(const CaseContext& c, const std::vector<WheelSample>& wheels, WheelVec WheelSample::*field,
                      double scale, std::string title, std::string y_label, const std::string& symbol) {
  Panel p = time_panel(c, std::move(title), std::move(y_label));
  const int n = static_cast<int>((wheels.front().*field).size());
  for (int i = 0; i < n; ++i) {
    Series s;
    s.label = symbol + "_{" + std::to_string(i + 1) + "}";
    s.color = rgba(palette::wheels[std::size_t(i) % palette::wheels.size()]);  // the frames' colour of wheel i
    s.x = c.t;
    s.y.reserve(wheels.size());
    for (const WheelSample& w : wheels) s.y.push_back((w.*field)[i] * scale);
    p.series.push_back(std::move(s));
  }
  return p;
}

// The three wheel panels (speeds, motor torques, momentum magnitude), unloading shaded.
std::vector<Panel> wheel_panels(const CaseContext& c, const std::vector<Sample>& samples,
                                const std::vector<WheelSample>& wheels, const Wheels& w,
                                const std::optional<MomentumUnloading>& momentum) {
  const std::vector<UnloadingPhase> phases = unloading_phases(samples, wheels);
  const double t_last = samples.back().t;
  const double rpm = 1.0 / kRadPerSecPerRpm, max_rpm = w.max_speed * rpm;
  std::vector<Panel> out;
  out.push_back(per_wheel_panel(c, wheels, &WheelSample::Omega, rpm, plot_title("wheel_speeds.png"), "\u03a9 [rpm]", "\u03a9"));
  add_levels(out.back(), c, {max_rpm, -max_rpm}, limit_text("max_speed", max_rpm, "rpm"));
  out.push_back(per_wheel_panel(c, wheels, &WheelSample::u_s, 1e3, plot_title("wheel_torques.png"), "u_{s} [mN m]", "u_{s}"));
  add_levels(out.back(), c, {1e3 * w.max_torque, -1e3 * w.max_torque}, limit_text("max_torque", 1e3 * w.max_torque, "mN m"));
  Panel h = time_panel(c, plot_title("wheel_momentum.png"), "|h_{B}| [mN m s]");
  Series s;
  s.label = "|h_{B}|";
  s.color = {25, 25, 25, 255};
  s.x = c.t;
  for (const WheelSample& x : wheels) s.y.push_back(1e3 * x.h_B.norm());
  h.series.push_back(std::move(s));
  if (momentum) {
    // A wheel at fraction x max_speed holds J_s x fraction x max_speed: the largest wheel's.
    const double h_max = 1e3 * w.J_s.maxCoeff() * w.max_speed;
    char text[80];
    std::snprintf(text, sizeof text, "unloading start (%g max_speed)", momentum->start);
    add_levels(h, c, {momentum->start * h_max}, text, {200, 90, 20, 255});
    std::snprintf(text, sizeof text, "unloading stops below (%g max_speed)", momentum->stop);
    add_levels(h, c, {momentum->stop * h_max}, text, {40, 120, 200, 255});
  }
  out.push_back(std::move(h));
  for (Panel& p : out) shade_unloading(p, c, phases, t_last);
  return out;
}

// Smaller type for small panels (cells under 850 x 420 px), so plots keep their area.
PlotStyle style_for(double cell_w, double cell_h) {
  PlotStyle st;
  if (cell_w < 850 || cell_h < 420) {
    st.title_px = 18;
    st.label_px = st.tick_px = st.legend_px = st.small_px = 14;
    st.pad = 8;
    st.tick_length = 5;
  }
  return st;
}

// A figure of panels stacked in one column (each panel keeps the single plot's height share).
Figure stacked_figure(const PlotOptions& opt, std::string title, std::vector<Panel> panels) {
  Figure f;
  f.width = opt.size.width;
  f.height = opt.size.height * 3 / 2;
  f.title = std::move(title);
  f.style = style_for(f.width, f.height / double(panels.size()));
  f.panels = std::move(panels);
  return f;
}

// The summary's shared legend: the modes present and the switch marker (taken off the panels).
void share_mode_legend(Figure& summary) {
  for (auto& p : summary.panels) {
    for (auto& b : p.bands) {
      const LegendItem item{LegendItem::patch, b.color, b.label};
      bool known = false;
      for (const auto& l : summary.legend) known |= l.label == item.label;
      if (!known) summary.legend.push_back(item);
      b.label.clear();
    }
    if (!p.marker_legend.empty() && !p.markers.empty() && &p == &summary.panels.back())
      summary.legend.push_back({LegendItem::dash, p.markers.front().color, p.marker_legend});
  }
  for (auto& p : summary.panels) p.marker_legend.clear();
}

std::string titled(const PlotOptions& opt, const std::string& title) {
  return opt.title_prefix.empty() ? title : opt.title_prefix + ": " + title;
}

// A figure of one panel at the single plot's size, its title prefixed.
Figure single_figure(const PlotOptions& opt, Panel panel) {
  Figure f;
  f.width = opt.size.width;
  f.height = opt.size.height;
  f.style = style_for(f.width, f.height);
  panel.title = titled(opt, panel.title);
  f.panels.push_back(std::move(panel));
  return f;
}

}  // namespace

std::vector<NamedFigure> case_figures(const std::vector<Sample>& samples,
                                      const std::vector<SwitchEvent>& events,
                                      const PlotOptions& opt, const std::vector<EstimateSample>& estimates,
                                      const std::vector<WheelSample>& wheels,
                                      const std::vector<EnvironmentSample>& environment,
                                      const std::vector<BudgetSample>& budget) {
  if (samples.empty()) throw InputError("empty trajectory: nothing to plot");
  if (!budget.empty() && budget.size() != samples.size())
    throw InputError(std::to_string(budget.size()) + " budget rows for " + std::to_string(samples.size()) +
                     " samples: the simulation logs one per sample");
  if (!estimates.empty() && estimates.size() != samples.size())
    throw InputError(std::to_string(estimates.size()) + " estimates for " + std::to_string(samples.size()) +
                     " samples: the estimator logs one per sample");
  if (!wheels.empty() && wheels.size() != samples.size())
    throw InputError(std::to_string(wheels.size()) + " wheel rows for " + std::to_string(samples.size()) +
                     " samples: the simulation logs one per sample");
  CaseContext c;
  c.ta = time_axis(samples);
  for (const Sample& s : samples) c.t.push_back(c.ta.at(s.t));
  c.spans = mode_spans(samples, c.ta);
  c.events = events;
  c.modes_vary = c.spans.size() > 1 || !events.empty();
  c.t_range = linear_range(c.t.front(), c.t.back(), 0.0);

  // The six panels, in the order of the summary grid (two columns).
  const double deg = 1.0 / kDeg;
  struct Named {
    std::string file;
    Panel panel;
  };
  std::vector<Named> panels;
  panels.push_back({"sigma_BN.png", vector_panel(c, samples, &Sample::sigma_BN, 1.0, plot_title("sigma_BN.png"), "\u03c3_{B/N} [-]", "\u03c3")});
  panels.push_back({"omega_BN.png", vector_panel(c, samples, &Sample::omega_BN_B, deg, plot_title("omega_BN.png"), "\u03c9_{B/N} [deg/s]", "\u03c9")});
  panels.push_back({"sigma_BR.png", vector_panel(c, samples, &Sample::sigma_BR, 1.0, plot_title("sigma_BR.png"), "\u03c3_{B/R} [-]", "\u03c3")});
  panels.push_back({"omega_BR.png", vector_panel(c, samples, &Sample::omega_BR_B, deg, plot_title("omega_BR.png"), "\u03c9_{B/R} [deg/s]", "\u03c9")});
  if (opt.requirements)
    add_requirement(panels.back().panel, c, samples, *opt.requirements, &ModeBounds::stability_deg_s, 1.0, true,
                    "requirement |\u03c9_{B/R}| \u2264 bound");
  panels.push_back({"u.png", vector_panel(c, samples, &Sample::u_B, 1.0, plot_title("u.png"), "u [N m]", "u")});
  if (opt.torque_limit) add_torque_limits(panels.back().panel, c, *opt.torque_limit);
  panels.push_back({"pointing_error.png", pointing_error_panel(c, samples)});
  if (opt.requirements)
    add_requirement(panels.back().panel, c, samples, *opt.requirements, &ModeBounds::accuracy_deg, 1.0, false,
                    "requirement \u03a6 \u2264 bound");

  std::vector<NamedFigure> out;
  const TimeScale time{c.ta.offset, c.ta.per_second};
  Figure summary;
  std::vector<Outage> outages;
  if (!estimates.empty()) outages = tracker_outages(samples, estimates);
  std::vector<Panel> extra;  // the summary's panels after the six
  if (!estimates.empty()) {
    extra.push_back(knowledge_summary_panel(c, estimates, outages));
    extra.push_back(bias_summary_panel(c, estimates, outages));
  }
  std::vector<Panel> wheel;
  if (!wheels.empty() && opt.wheels) {
    wheel = wheel_panels(c, samples, wheels, *opt.wheels, opt.momentum);
    extra.insert(extra.end(), wheel.begin(), wheel.end());
  }
  std::vector<Panel> env;
  // Every time panel shows the shadow (the estimation figures' too, below); the environment's own
  // panels follow the wheels'.
  std::vector<ShadowInterval> shadow;
  const auto shaded = [&](std::vector<Panel> ps) {
    for (Panel& p : ps) shade_shadow(p, c, shadow);
    return ps;
  };
  if (!environment.empty()) {
    shadow = shadow_intervals(samples, environment);
    env = environment_panels(c, samples, environment);
    for (auto& n : panels) shade_shadow(n.panel, c, shadow);
    for (Panel& p : extra) shade_shadow(p, c, shadow);
    for (Panel& p : wheel) shade_shadow(p, c, shadow);
    for (Panel& p : env) shade_shadow(p, c, shadow);
  }
  const int rows = int(panels.size() + extra.size() + 1) / 2;
  summary.width = opt.size.width * 3 / 2;
  summary.height = opt.size.height * 2 * rows / 3;
  summary.cols = 2;
  summary.title = opt.title_prefix.empty() ? plot_title("summary.png") : opt.title_prefix;
  summary.style = style_for(summary.width / 2.0, summary.height / double(rows));
  for (auto& n : panels) {
    summary.panels.push_back(n.panel);
    out.push_back({n.file, single_figure(opt, std::move(n.panel)), time});
  }
  for (Panel& p : extra) summary.panels.push_back(std::move(p));
  if (!estimates.empty()) {
    out.push_back({"knowledge_error.png", stacked_figure(opt, titled(opt, plot_title("knowledge_error.png")),
                                                         shaded(knowledge_panels(c, estimates, outages))), time});
    Panel log_panel = knowledge_log_panel(c, estimates, outages);
    shade_shadow(log_panel, c, shadow);
    out.push_back({"knowledge_log.png", single_figure(opt, std::move(log_panel)), time});
    out.push_back({"gyro_bias.png", stacked_figure(opt, titled(opt, plot_title("gyro_bias.png")),
                                                   shaded(bias_panels(c, estimates, outages))), time});
  }
  const char* const wheel_files[] = {"wheel_speeds.png", "wheel_torques.png", "wheel_momentum.png"};
  for (std::size_t i = 0; i < wheel.size(); ++i) out.push_back({wheel_files[i], single_figure(opt, std::move(wheel[i])), time});
  const char* const environment_files[] = {"lit_fraction.png", "disturbance_torques.png", "disturbance_momentum.png"};
  for (std::size_t i = 0; i < env.size(); ++i) out.push_back({environment_files[i], single_figure(opt, std::move(env[i])), time});
  if (!budget.empty() && opt.budgets.power)
    out.push_back({"power.png", stacked_figure(opt, titled(opt, plot_title("power.png")), power_panels(c, budget)), time});
  if (opt.momentum_budget && opt.wheels && !wheels.empty()) {
    std::vector<Panel> momentum_panels = momentum_budget_panels(c, samples, *opt.momentum_budget);
    if (!environment.empty()) {
      const std::vector<ShadowInterval> shadow = shadow_intervals(samples, environment);
      for (Panel& p : momentum_panels) shade_shadow(p, c, shadow);
    }
    out.push_back({"momentum_budget.png", stacked_figure(opt, titled(opt, plot_title("momentum_budget.png")), std::move(momentum_panels)), time});
    out.push_back({"momentum_envelope.png",
                   stacked_figure(opt, titled(opt, plot_title("momentum_envelope.png")),
                                  {momentum_envelope_panel(wheels, *opt.wheels, 0, 1), momentum_envelope_panel(wheels, *opt.wheels, 0, 2)}),
                   std::nullopt});
  }
  const bool strips = !budget.empty() && (opt.budgets.link || opt.budgets.science);
  if (c.modes_vary || strips) {
    Figure f;
    f.width = opt.size.width;
    f.height = std::max(240, opt.size.height * (strips ? 60 : 45) / 100);
    f.style = style_for(f.width, opt.size.height);
    f.panels.push_back(mode_timeline_panel(c));
    if (strips) {
      // Under the modes (rows 1 .. n): the link's windows, then the science time.
      Panel& p = f.panels.back();
      double y = 0.0;
      if (opt.budgets.link) add_window_strip(p, c, budget, &BudgetSample::link_up, y--, "link up", {30, 150, 70, 255});
      if (opt.budgets.science) add_window_strip(p, c, budget, &BudgetSample::science, y--, "science", {150, 60, 150, 255});
      p.y.range->lo = y + 0.4;
      p.title = "Pointing mode, link and science windows";
    }
    f.panels.back().title = titled(opt, f.panels.back().title);
    out.push_back({"mode_timeline.png", std::move(f), time});
  }
  share_mode_legend(summary);
  out.push_back({"summary.png", std::move(summary), time});
  return out;
}

std::vector<std::string> write_plots(const std::vector<Sample>& samples,
                                     const std::vector<SwitchEvent>& events,
                                     const std::string& out_dir, const PlotOptions& opt,
                                     const std::vector<EstimateSample>& estimates,
                                     const std::vector<WheelSample>& wheels,
                                     const std::vector<EnvironmentSample>& environment) {
  return write_figures(case_figures(samples, events, opt, estimates, wheels, environment), out_dir);
}

namespace {

// Shortest round-trip text of a double (JSON has no inf/NaN: those become null).
std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string axis_json(const AxisMap& a) {
  return std::string("{\"scale\":\"") + (a.kind == ScaleKind::log10 ? "log10" : "linear") +
         "\",\"lo\":" + json_number(a.range.lo) + ",\"hi\":" + json_number(a.range.hi) +
         ",\"px_lo\":" + json_number(a.px_lo) + ",\"px_hi\":" + json_number(a.px_hi) + "}";
}

}  // namespace

std::string geometry_file_for(const std::string& png_file) {
  return std::filesystem::path(png_file).replace_extension(".json").string();
}

std::string figure_geometry_json(const NamedFigure& f, const PlotScene& scene) {
  std::string o = "{\"png\":\"" + f.file + "\",\"width\":" + std::to_string(scene.width) +
                  ",\"height\":" + std::to_string(scene.height) + ",\"time\":";
  o += f.time ? "{\"offset_s\":" + json_number(f.time->offset) + ",\"per_second\":" +
                    json_number(f.time->per_second) + "}"
              : std::string("null");
  o += ",\"panels\":[";
  for (std::size_t i = 0; i < scene.panels.size(); ++i) {
    const PanelGeometry& g = scene.panels[i];
    o += std::string(i ? "," : "") + "{\"plot\":[" + json_number(g.plot.x0) + "," + json_number(g.plot.y0) + "," +
         json_number(g.plot.x1) + "," + json_number(g.plot.y1) + "],\"x\":" + axis_json(g.x) +
         ",\"y\":" + axis_json(g.y) + "}";
  }
  return o + "]}\n";
}

std::vector<std::string> write_figures(const std::vector<NamedFigure>& figs, const std::string& out_dir) {
  std::vector<std::string> names;
  for (PlotFile& f : write_plot_files(figs, out_dir)) names.push_back(std::move(f.file));
  return names;
}

std::vector<PlotFile> write_plot_files(const std::vector<NamedFigure>& figs, const std::string& out_dir) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir + ": cannot create the plot folder (" + ec.message() + ")");
  // Draw each figure; PNG encoding overlaps with drawing the next one.
  PlotRenderer renderer;
  PngWriteQueue queue(2);
  std::vector<PlotFile> written;
  for (const auto& f : figs) {
    const PlotScene scene = renderer.layout(f.figure);
    std::string json = figure_geometry_json(f, scene);
    write_atomically((std::filesystem::path(out_dir) / geometry_file_for(f.file)).string(),
                     [&](std::ostream& o) { o << json; });
    queue.push((std::filesystem::path(out_dir) / f.file).string(), renderer.draw(scene));
    written.push_back({f.file, std::move(json)});
  }
  queue.finish();
  return written;
}

}  // namespace marsadcs
