#include "analysis/number_format.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace marsadcs {

std::string reader_number(double x, int decimals) {
  decimals = std::clamp(decimals, 0, 12);
  if (!std::isfinite(x)) return "not finite";
  char buf[64];
  const double ax = std::abs(x);
  if (ax == 0.0) {
    std::snprintf(buf, sizeof buf, "%.*f", decimals, 0.0);
    return buf;
  }
  if (ax >= 1e6 || ax < 1e-3) {
    std::snprintf(buf, sizeof buf, "%.3e", x);
    // Above 1.7975e308 the rounded text ("1.798e+308") exceeds the largest double: round down.
    if (!std::isfinite(std::strtod(buf, nullptr))) std::snprintf(buf, sizeof buf, "%.3e", std::copysign(1.797e308, x));
    return buf;
  }
  // Decimals that show 3 significant digits: the leading digit sits at 10^floor(log10|x|).
  const int leading = int(std::floor(std::log10(ax)));
  const int shown = std::max(decimals, 2 - leading);
  std::snprintf(buf, sizeof buf, "%.*f", shown, x);
  std::string text = buf;
  // The extra decimals are there for precision only: drop their trailing zeros.
  for (int extra = shown - decimals; extra > 0 && text.back() == '0'; --extra) text.pop_back();
  if (text.back() == '.') text.pop_back();
  return text;
}

}  // namespace marsadcs
