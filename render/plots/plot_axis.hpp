#pragma once
/// Plot axes without GL: data ranges, "nice" tick values (1, 2 or 5 x 10^n), tick labels, and the
/// data -> pixel mapping, linear or base-10 logarithmic.
///
/// Log-axis rule for zeros and negatives: a log axis shows only positive values. A value v <= 0
/// (or NaN) maps to the axis minimum, i.e. it is drawn on the lower edge of the plot, never NaN;
/// log_range() ignores such values when choosing the range. Positive values below the range lie
/// outside the plot area and are clipped there like any out-of-range value. Mapped pixel
/// coordinates are clamped to +-kPixelLimit so that no value produces an infinite coordinate.
#include <string>
#include <vector>

namespace marsadcs {

enum class ScaleKind { linear, log10 };

/// A closed data interval [lo, hi] with lo < hi (both finite; lo > 0 on a log axis).
struct AxisRange {
  double lo = 0.0, hi = 1.0;
};

/// Largest magnitude accepted for axis limits; larger (or infinite) data are clamped to it so
/// that differences of limits never overflow: a range inside +-kAxisLimit with its margins (a
/// span up to 8.8e307 for the usual 5 %) and a tick step stay below the largest double, 1.8e308.
/// A curve of values up to it is drawn (rates of ~1e300 rad/s of a diverging run, say); values
/// beyond it lie outside the plot area.
inline constexpr double kAxisLimit = 4e307;
/// Narrowest span a linear axis resolves. A narrower range (a constant series of denormal-small
/// values, say) is widened to this span about its centre, so that steps, ticks and labels stay
/// normal doubles: a step below ~1e-308 loses its digits and can underflow to zero.
inline constexpr double kAxisMinSpan = 1e-300;
/// Mapped pixel coordinates are clamped to [-kPixelLimit, kPixelLimit].
inline constexpr double kPixelLimit = 1e6;

/// The smallest value of {1, 2, 5} x 10^n that is >= raw (raw > 0, finite).
double nice_step(double raw);

/// Range for a linear axis showing every finite value in [data_min, data_max] with `margin`
/// (fraction of the span) added on both sides. A zero-width range (a constant series, or a span
/// below 1e-12 of the magnitude) becomes v +- 10 % of |v|, or [-1, 1] for v = 0; a range still
/// narrower than kAxisMinSpan is widened to it. Data beyond +-kAxisLimit count as +-kAxisLimit.
/// Non-finite input gives [0, 1].
AxisRange linear_range(double data_min, double data_max, double margin = 0.05);

/// Range for a log axis from the positive finite values among `values`: whole decades
/// [10^floor(log10 min), 10^ceil(log10 max)], at least one decade, at most max_decades (the top
/// decades are kept). No positive value gives [1, 10]. Values are taken as clamped to
/// [1e-300, kAxisLimit]: smaller positive values (denormals included) sit on the lower edge.
AxisRange log_range(const std::vector<double>& values, int max_decades = 8);

/// Major tick values of a linear axis: the multiples k * step of one nice step inside [lo, hi],
/// the step being the nice value whose tick count is nearest `target` (at least 2 ticks, never
/// more than 2 * target + 1).
struct LinearTicks {
  std::vector<double> values;
  double step = 1.0;
};
LinearTicks linear_ticks(AxisRange r, int target = 6);

/// Ticks of a log axis: major ticks at the decades 10^k inside [lo, hi] (every stride-th
/// decade when there are more than max_major), minor ticks at m x 10^k (m = 2..9) when the
/// stride is 1.
struct LogTicks {
  std::vector<double> major, minor;
  std::vector<int> exponents;  // k of each major tick
};
LogTicks log_ticks(AxisRange r, int max_major = 8);

/// The typographic minus (U+2212) used in tick labels, as in printed figures.
inline constexpr const char* kMinusSign = "\u2212";
/// text with a leading '-' replaced by kMinusSign.
std::string with_minus_sign(std::string text);

/// Labels for linear ticks with one common number of decimals. When the largest |tick| is
/// >= 1e5 or < 1e-3 the ticks are divided by 10^exponent (shown once beside the axis as
/// "x10^exponent"); otherwise exponent = 0. A tick within step * 1e-9 of zero reads "0";
/// negative labels start with kMinusSign.
struct TickLabels {
  std::vector<std::string> text;
  int exponent = 0;
};
TickLabels linear_tick_labels(const LinearTicks& t);

/// Data -> pixel mapping of one axis: the value lo maps to pixel px_lo and hi to px_hi (px_hi
/// < px_lo for a vertical axis whose pixels grow downwards).
struct AxisMap {
  ScaleKind kind = ScaleKind::linear;
  AxisRange range;
  double px_lo = 0.0, px_hi = 1.0;
  double to_px(double v) const;
  /// Inverse of to_px (for tests and hit-testing).
  double from_px(double px) const;
};

}  // namespace marsadcs
