#include "render/plots/plot_axis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace marsadcs {

namespace {

double clamp_limit(double v) { return std::clamp(v, -kAxisLimit, kAxisLimit); }

// True when [lo, hi] is too narrow to hold distinct ticks (relative to its magnitude).
bool degenerate(double lo, double hi) {
  const double mag = std::max(std::fabs(lo), std::fabs(hi));
  return !(hi - lo > mag * 1e-12);
}

// [lo, hi] widened to at least kAxisMinSpan about its centre.
AxisRange at_least_min_span(double lo, double hi) {
  if (hi - lo >= kAxisMinSpan) return {lo, hi};
  const double c = 0.5 * lo + 0.5 * hi;
  return {c - 0.5 * kAxisMinSpan, c + 0.5 * kAxisMinSpan};
}

// v * 10^-e; beyond 10^+-300 as two factors, so that it neither overflows nor underflows on
// the way for any exponent of a finite double (10^324 alone is inf).
double scale_by_ten_to_minus(double v, int e) {
  if (e >= -300 && e <= 300) return v * std::pow(10.0, -e);
  const int half = e / 2;
  return v * std::pow(10.0, -half) * std::pow(10.0, half - e);
}

// The nice step below a nice step: 5 -> 2 -> 1 -> 0.5 ...
double smaller_nice(double step) {
  const double m = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  return step * (m < 3.5 ? 0.5 : 0.4);
}

}  // namespace

std::string with_minus_sign(std::string text) {
  if (!text.empty() && text[0] == '-') text.replace(0, 1, kMinusSign);
  return text;
}

double nice_step(double raw) {
  if (!(raw > 0.0) || !std::isfinite(raw)) return 1.0;
  // Below the normal range 10^e is inexact or zero: work 300 decades up and scale back.
  if (raw < 1e-300) return nice_step(raw * 1e300) * 1e-300;
  const double e = std::floor(std::log10(raw));
  const double p = std::pow(10.0, e);
  const double f = raw / p;
  // The 1e-9 slack keeps an exact 2 x 10^n from rounding up to 5 x 10^n.
  for (double c : {1.0, 2.0, 5.0})
    if (f <= c * (1.0 + 1e-9)) return c * p;
  return 10.0 * p;
}

AxisRange linear_range(double data_min, double data_max, double margin) {
  if (!std::isfinite(data_min) || !std::isfinite(data_max)) {
    // One finite end: treat the series as constant there.
    if (std::isfinite(data_min)) data_max = data_min;
    else if (std::isfinite(data_max)) data_min = data_max;
    else return {0.0, 1.0};
  }
  double lo = clamp_limit(std::min(data_min, data_max));
  double hi = clamp_limit(std::max(data_min, data_max));
  // A constant series still gets a visible range around its value.
  if (degenerate(lo, hi)) {
    const double v = 0.5 * lo + 0.5 * hi;
    if (v == 0.0) return {-1.0, 1.0};
    const double d = 0.1 * std::fabs(v);
    return at_least_min_span(v - d, v + d);
  }
  const double m = (hi - lo) * std::max(0.0, margin);
  return at_least_min_span(lo - m, hi + m);
}

AxisRange log_range(const std::vector<double>& values, int max_decades) {
  double vmin = INFINITY, vmax = 0.0;
  for (double v : values)
    if (v > 0.0 && std::isfinite(v)) {
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
  if (!(vmax > 0.0)) return {1.0, 10.0};
  vmin = std::clamp(vmin, 1e-300, kAxisLimit);
  vmax = std::clamp(vmax, 1e-300, kAxisLimit);
  // Whole decades; the 1e-12 slack keeps exact powers of ten on their own decade.
  double e_lo = std::floor(std::log10(vmin) + 1e-12);
  double e_hi = std::ceil(std::log10(vmax) - 1e-12);
  if (e_hi <= e_lo) e_hi = e_lo + 1.0;
  max_decades = std::max(1, max_decades);
  if (e_hi - e_lo > max_decades) e_lo = e_hi - max_decades;
  return {std::pow(10.0, e_lo), std::pow(10.0, e_hi)};
}

LinearTicks linear_ticks(AxisRange r, int target) {
  target = std::clamp(target, 2, 20);
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || r.lo > r.hi || degenerate(r.lo, r.hi) ||
      r.hi - r.lo < kAxisMinSpan)
    r = linear_range(r.lo, r.hi, 0.0);
  r.lo = clamp_limit(r.lo);
  r.hi = clamp_limit(r.hi);
  LinearTicks t;
  // Of the nice steps just above and just below span / target, the one whose tick count is
  // nearer the target (ties: fewer ticks).
  const double raw = r.hi / target - r.lo / target;
  const double up = nice_step(raw), down = smaller_nice(up);
  auto count = [&](double step) { return std::floor(r.hi / step) - std::ceil(r.lo / step) + 1; };
  t.step = std::fabs(count(down) - target) < std::fabs(count(up) - target) ? down : up;
  // Each pass at least halves the step; from a span of at least kAxisMinSpan (and at least
  // 1e-12 of the magnitude) two ticks fit within a few passes, so 64 is a bound never reached.
  for (int pass = 0; pass < 64 && t.step > 0.0; ++pass) {
    // Integer multiples of the step (no accumulated rounding); 1e-9 slack keeps the ends.
    const double k0 = std::ceil(r.lo / t.step - 1e-9);
    const double k1 = std::floor(r.hi / t.step + 1e-9);
    if (k1 - k0 >= 1.0 || t.step < (r.hi / 4 - r.lo / 4) * 1e-3) {
      t.values.clear();
      for (double k = k0; k <= k1 && t.values.size() <= static_cast<size_t>(2 * target); k += 1.0)
        t.values.push_back(k == 0.0 ? 0.0 : k * t.step);
      return t;
    }
    // Fewer than two ticks: the next smaller nice step.
    t.step = smaller_nice(t.step);
  }
  // Not reached for any range above (the tests sweep the whole double range); the ends still
  // make a usable axis.
  t.step = r.hi - r.lo;
  t.values = {r.lo, r.hi};
  return t;
}

LogTicks log_ticks(AxisRange r, int max_major) {
  if (!(r.lo > 0.0) || !(r.hi > r.lo) || !std::isfinite(r.hi)) r = {1.0, 10.0};
  LogTicks t;
  const double l0 = std::log10(r.lo), l1 = std::log10(r.hi);
  const int k0 = static_cast<int>(std::ceil(l0 - 1e-9));
  const int k1 = static_cast<int>(std::floor(l1 + 1e-9));
  const int count = std::max(0, k1 - k0 + 1);
  max_major = std::max(1, max_major);
  const int stride = std::max(1, (count + max_major - 1) / max_major);
  for (int k = k0; k <= k1; ++k)
    if (((k % stride) + stride) % stride == 0) {
      t.major.push_back(std::pow(10.0, k));
      t.exponents.push_back(k);
    }
  // Minor ticks 2..9 x 10^k inside the range, only when every decade is labelled.
  if (stride == 1)
    for (int k = static_cast<int>(std::floor(l0)); k <= k1; ++k)
      for (int m = 2; m <= 9; ++m) {
        const double v = m * std::pow(10.0, k);
        if (v >= r.lo * (1 - 1e-12) && v <= r.hi * (1 + 1e-12)) t.minor.push_back(v);
      }
  return t;
}

TickLabels linear_tick_labels(const LinearTicks& t) {
  TickLabels out;
  double maxabs = 0.0;
  for (double v : t.values) maxabs = std::max(maxabs, std::fabs(v));
  if (maxabs >= 1e5 || (maxabs > 0.0 && maxabs < 1e-3))
    out.exponent = static_cast<int>(std::floor(std::log10(maxabs) + 1e-9));
  const double step = scale_by_ten_to_minus(t.step, out.exponent);
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(step) + 1e-9)), 0, 15);
  for (double v : t.values) {
    char buf[64];
    if (std::fabs(v) < t.step * 1e-9) std::snprintf(buf, sizeof buf, "0");
    else std::snprintf(buf, sizeof buf, "%.*f", decimals, scale_by_ten_to_minus(v, out.exponent));
    out.text.push_back(with_minus_sign(buf));
  }
  return out;
}

double AxisMap::to_px(double v) const {
  double f = 0.0;
  if (kind == ScaleKind::log10) {
    // Log rule (header): v <= 0 or NaN sits on the axis minimum.
    if (v > 0.0 && range.lo > 0.0 && range.hi > range.lo)
      f = (std::log10(v) - std::log10(range.lo)) / (std::log10(range.hi) - std::log10(range.lo));
  } else if (std::isfinite(v) && range.hi > range.lo) {
    f = v / (range.hi - range.lo) - range.lo / (range.hi - range.lo);
  } else if (std::isinf(v)) {
    f = v > 0 ? kPixelLimit : -kPixelLimit;
  }
  const double px = px_lo + f * (px_hi - px_lo);
  return std::isfinite(px) ? std::clamp(px, -kPixelLimit, kPixelLimit) : px_lo;
}

double AxisMap::from_px(double px) const {
  const double f = (px - px_lo) / (px_hi - px_lo);
  if (kind == ScaleKind::log10)
    return std::pow(10.0, std::log10(range.lo) + f * (std::log10(range.hi) - std::log10(range.lo)));
  return range.lo + f * (range.hi - range.lo);
}

}  // namespace marsadcs
