#pragma once
// Reads the axes geometry files written beside plot PNGs (NAME.json, render/plots/plots.hpp) with
// a few regular expressions, and maps data to pixels by the formula that header states, written
// out here independently of the program's AxisMap.
#include <catch2/catch.hpp>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

namespace marsadcs::test {

/// The number after "key": in text, searching from the first occurrence of `after`.
inline double json_value(const std::string& text, const std::string& after, const std::string& key) {
  const std::size_t from = text.find(after);
  REQUIRE(from != std::string::npos);
  std::smatch m;
  const std::string rest = text.substr(from);
  REQUIRE(std::regex_search(rest, m, std::regex("\"" + key + "\":(-?[0-9.eE+-]+)")));
  return std::stod(m[1]);
}

struct GeoAxis {
  bool log = false;
  double lo = 0, hi = 1, px_lo = 0, px_hi = 1;
  double px(double v) const {
    const double f = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : (v - lo) / (hi - lo);
    return px_lo + f * (px_hi - px_lo);
  }
  double value(double px) const {
    const double f = (px - px_lo) / (px_hi - px_lo);
    return log ? std::pow(10.0, std::log10(lo) + f * (std::log10(hi) - std::log10(lo))) : lo + f * (hi - lo);
  }
};

/// The axis "x" or "y" of the first panel found in json at or after `from`.
inline GeoAxis geo_axis(const std::string& json, const std::string& which, std::size_t from = 0) {
  const std::string key = "\"" + which + "\":{";
  const std::string part = json.substr(from);
  GeoAxis a;
  const std::size_t at = part.find(key);
  REQUIRE(at != std::string::npos);
  const std::string log_scale = "\"scale\":\"log10\"";
  a.log = part.compare(at + key.size(), log_scale.size(), log_scale) == 0;
  a.lo = json_value(part, key, "lo");
  a.hi = json_value(part, key, "hi");
  a.px_lo = json_value(part, key, "px_lo");
  a.px_hi = json_value(part, key, "px_hi");
  return a;
}

struct GeoPanel {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // plot rectangle [px]
  GeoAxis x, y;
};

/// Every panel of a geometry file, in order.
inline std::vector<GeoPanel> geo_panels(const std::string& json) {
  std::vector<GeoPanel> out;
  const std::regex rect("\"plot\":\\[([^,]+),([^,]+),([^,]+),([^\\]]+)\\]");
  for (auto it = std::sregex_iterator(json.begin(), json.end(), rect); it != std::sregex_iterator(); ++it) {
    GeoPanel p{std::stod((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3]), std::stod((*it)[4]), {}, {}};
    const std::size_t at = std::size_t(it->position());
    p.x = geo_axis(json, "x", at);
    p.y = geo_axis(json, "y", at);
    out.push_back(p);
  }
  return out;
}

/// The time scale of a geometry file: axis = (t - offset) * per_second.
struct GeoTime {
  double offset = 0, per_second = 1;
  double axis(double t) const { return (t - offset) * per_second; }
};
inline GeoTime geo_time(const std::string& json) {
  return {json_value(json, "\"time\"", "offset_s"), json_value(json, "\"time\"", "per_second")};
}

}  // namespace marsadcs::test
