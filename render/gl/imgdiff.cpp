#include "render/gl/imgdiff.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>

#include "engine/types.hpp"
#include "render/gl/png_io.hpp"

namespace marsadcs {

namespace fs = std::filesystem;

DiffStats compare_images(const Image& expected, const Image& actual, int channel_tolerance) {
  DiffStats d;
  d.expected_width = expected.width;
  d.expected_height = expected.height;
  d.actual_width = actual.width;
  d.actual_height = actual.height;
  d.channel_tolerance = channel_tolerance;
  d.same_size = expected.width == actual.width && expected.height == actual.height &&
                expected.rgba.size() == actual.rgba.size();
  if (!d.same_size) return d;
  // One pass: per-pixel largest channel difference, sums over R, G, B for mean and MSE.
  double sum_abs = 0.0, sum_sq = 0.0;
  for (int y = 0; y < expected.height; ++y)
    for (int x = 0; x < expected.width; ++x) {
      const std::uint8_t* e = expected.pixel(x, y);
      const std::uint8_t* a = actual.pixel(x, y);
      int worst_here = 0;
      for (int c = 0; c < 4; ++c) {
        const int diff = std::abs(int(e[c]) - int(a[c]));
        worst_here = std::max(worst_here, diff);
        if (c < 3) {
          sum_abs += diff;
          sum_sq += double(diff) * diff;
        }
      }
      if (worst_here > channel_tolerance) ++d.pixels_over;
      if (worst_here > d.worst_diff) {
        d.worst_diff = worst_here;
        d.worst_x = x;
        d.worst_y = y;
        std::copy(e, e + 4, d.worst_expected.begin());
        std::copy(a, a + 4, d.worst_actual.begin());
      }
    }
  d.pixels = static_cast<std::size_t>(expected.width) * static_cast<std::size_t>(expected.height);
  // Empty images: nothing differs.
  const double samples = 3.0 * double(d.pixels);
  d.fraction_over = d.pixels ? double(d.pixels_over) / double(d.pixels) : 0.0;
  d.mean_abs = d.pixels ? sum_abs / samples : 0.0;
  const double mse = d.pixels ? sum_sq / samples : 0.0;
  d.psnr_db = mse > 0.0 ? 10.0 * std::log10(255.0 * 255.0 / mse)
                        : std::numeric_limits<double>::infinity();
  d.ssim = expected.rgba == actual.rgba ? 1.0 : mean_ssim(expected, actual);  // identical: exactly 1
  return d;
}

namespace {

// 8-bit luminance (Rec. 601 weights, rounded as MATLAB's rgb2gray) of every pixel, row-major
// (whole numbers 0..255: exact in a float, half the memory of doubles; sums are in double).
std::vector<float> luminance(const Image& img) {
  std::vector<float> y(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height));
  for (std::size_t i = 0; i < y.size(); ++i) {
    const std::uint8_t* p = img.rgba.data() + 4 * i;
    y[i] = static_cast<float>(std::round(0.299 * p[0] + 0.587 * p[1] + 0.114 * p[2]));
  }
  return y;
}

constexpr double kSsimC1 = (0.01 * 255.0) * (0.01 * 255.0);
constexpr double kSsimC2 = (0.03 * 255.0) * (0.03 * 255.0);

// Local SSIM from the window's weighted means of x, y, x^2, y^2 and x y.
double local_ssim(double mx, double my, double mxx, double myy, double mxy) {
  const double vx = mxx - mx * mx, vy = myy - my * my, cxy = mxy - mx * my;
  return ((2.0 * mx * my + kSsimC1) * (2.0 * cxy + kSsimC2)) /
         ((mx * mx + my * my + kSsimC1) * (vx + vy + kSsimC2));
}

}  // namespace

double mean_ssim(const Image& a, const Image& b) {
  if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size())
    throw InputError("SSIM needs two images of the same size");
  const std::vector<float> x = luminance(a), y = luminance(b);
  const int w = a.width, h = a.height;
  if (x.empty()) return 1.0;
  constexpr int kWin = 11;
  if (w < kWin || h < kWin) {  // one window of equal weights over the whole image
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double xv = x[i], yv = y[i];
      sx += xv, sy += yv, sxx += xv * xv, syy += yv * yv, sxy += xv * yv;
    }
    const double n = double(x.size());
    return local_ssim(sx / n, sy / n, sxx / n, syy / n, sxy / n);
  }
  // The 2-D Gaussian window is the outer product of this normalised 1-D one: filter the columns
  // (vertical pass into one row of sums per statistic), then the rows of those sums.
  std::array<double, kWin> g{};
  double gsum = 0.0;
  for (int i = 0; i < kWin; ++i) gsum += g[i] = std::exp(-double((i - 5) * (i - 5)) / (2.0 * 1.5 * 1.5));
  for (double& v : g) v /= gsum;
  std::vector<double> cx(w), cy(w), cxx(w), cyy(w), cxy(w);
  double total = 0.0;
  for (int r = 0; r + kWin <= h; ++r) {
    std::fill(cx.begin(), cx.end(), 0.0), std::fill(cy.begin(), cy.end(), 0.0);
    std::fill(cxx.begin(), cxx.end(), 0.0), std::fill(cyy.begin(), cyy.end(), 0.0);
    std::fill(cxy.begin(), cxy.end(), 0.0);
    for (int k = 0; k < kWin; ++k) {
      const double gk = g[k];
      const float* xr = x.data() + std::size_t(r + k) * w;
      const float* yr = y.data() + std::size_t(r + k) * w;
      for (int c = 0; c < w; ++c) {
        const double xv = xr[c], yv = yr[c];
        cx[c] += gk * xv, cy[c] += gk * yv;
        cxx[c] += gk * xv * xv, cyy[c] += gk * yv * yv, cxy[c] += gk * xv * yv;
      }
    }
    for (int c = 0; c + kWin <= w; ++c) {
      double mx = 0, my = 0, mxx = 0, myy = 0, mxy = 0;
      for (int k = 0; k < kWin; ++k) {
        const double gk = g[k];
        mx += gk * cx[c + k], my += gk * cy[c + k];
        mxx += gk * cxx[c + k], myy += gk * cyy[c + k], mxy += gk * cxy[c + k];
      }
      total += local_ssim(mx, my, mxx, myy, mxy);
    }
  }
  return total / (double(w - kWin + 1) * double(h - kWin + 1));
}

bool within_tolerance(const DiffStats& d, const DiffTolerance& tol) {
  return d.same_size && d.fraction_over <= tol.max_fraction && d.mean_abs <= tol.max_mean &&
         (tol.min_ssim <= -1.0 || d.ssim >= tol.min_ssim);
}

namespace {

std::string hex_rgba(const std::array<std::uint8_t, 4>& p) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x%02x", p[0], p[1], p[2], p[3]);
  return buf;
}

}  // namespace

std::string describe(const DiffStats& d, const DiffTolerance& tol) {
  char buf[512];
  if (!d.same_size) {
    std::snprintf(buf, sizeof buf, "size differs: expected %dx%d, actual %dx%d", d.expected_width,
                  d.expected_height, d.actual_width, d.actual_height);
    return buf;
  }
  std::snprintf(buf, sizeof buf,
                "%.3f %% of pixels over %d levels (%zu px, limit %.3f %%), mean |diff| %.3f levels "
                "(limit %.3f), PSNR %.1f dB, SSIM %.5f",
                100.0 * d.fraction_over, d.channel_tolerance, d.pixels_over, 100.0 * tol.max_fraction,
                d.mean_abs, tol.max_mean, d.psnr_db, d.ssim);
  std::string line = buf;
  if (tol.min_ssim > -1.0) {
    std::snprintf(buf, sizeof buf, " (limit %.5f)", tol.min_ssim);
    line += buf;
  }
  if (d.worst_diff > 0) {
    std::snprintf(buf, sizeof buf, ", worst pixel (%d, %d): expected %s actual %s (%d levels)",
                  d.worst_x, d.worst_y, hex_rgba(d.worst_expected).c_str(),
                  hex_rgba(d.worst_actual).c_str(), d.worst_diff);
    line += buf;
  } else {
    line += ", identical";
  }
  return line;
}

std::string describe_rule(const DiffTolerance& tol) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "at most %.3f %% of pixels over %d levels, mean |diff| at most %.3f levels",
                100.0 * tol.max_fraction, tol.channel_tolerance, tol.max_mean);
  std::string rule = buf;
  if (tol.min_ssim > -1.0) {
    std::snprintf(buf, sizeof buf, ", SSIM at least %.5f", tol.min_ssim);
    rule += buf;
  }
  return rule;
}

Image diff_image(const Image& expected, const Image& actual, int channel_tolerance, int amplify) {
  const int w = std::max(expected.width, actual.width), h = std::max(expected.height, actual.height);
  Image out = make_image(w, h);
  auto inside = [](const Image& img, int x, int y) { return x < img.width && y < img.height; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* o = out.pixel(x, y);
      // Only one image covers this pixel: magenta.
      if (!inside(expected, x, y) || !inside(actual, x, y)) {
        o[0] = 255, o[1] = 0, o[2] = 255;
        continue;
      }
      const std::uint8_t* e = expected.pixel(x, y);
      const std::uint8_t* a = actual.pixel(x, y);
      int worst = 0;
      for (int c = 0; c < 4; ++c) worst = std::max(worst, std::abs(int(e[c]) - int(a[c])));
      const int bright = std::min(255, 96 + worst * amplify);
      if (worst == 0) {
        // Context: the expected luminance (Rec. 601 weights) at 30 %.
        const auto grey = static_cast<std::uint8_t>(0.3 * (0.299 * e[0] + 0.587 * e[1] + 0.114 * e[2]));
        o[0] = o[1] = o[2] = grey;
      } else if (worst <= channel_tolerance) {
        o[2] = static_cast<std::uint8_t>(bright);
      } else {
        o[0] = static_cast<std::uint8_t>(bright);
      }
    }
  return out;
}

namespace {

bool is_png_name(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png";
}

// Relative paths (generic form, '/') of every *.png under root.
std::vector<std::string> pngs_under(const fs::path& root) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file() && is_png_name(e.path()))
      names.push_back(fs::relative(e.path(), root).generic_string());
  return names;
}

}  // namespace

PairResult compare_png_files(const std::string& name, const std::string& expected_path,
                             const std::string& actual_path, const DiffTolerance& tol,
                             const std::string& diff_path, int amplify, DiffWhen when) {
  PairResult r;
  r.name = name;
  try {
    const Image expected = read_png(expected_path);
    const Image actual = read_png(actual_path);
    r.stats = compare_images(expected, actual, tol.channel_tolerance);
    r.status = within_tolerance(r.stats, tol) ? PairStatus::within : PairStatus::different;
    if (!diff_path.empty() && (when == DiffWhen::always || r.status == PairStatus::different)) {
      if (fs::path(diff_path).has_parent_path()) fs::create_directories(fs::path(diff_path).parent_path());
      write_png(diff_path, diff_image(expected, actual, tol.channel_tolerance, amplify));
    }
  } catch (const std::exception& e) {
    r.status = PairStatus::error;
    r.message = e.what();
  }
  return r;
}

std::vector<PairResult> compare_paths(const std::string& expected, const std::string& actual,
                                      const DiffTolerance& tol, const std::string& diff_out,
                                      int amplify) {
  // Both sides must exist and be of the same kind.
  for (const auto& p : {expected, actual})
    if (!fs::exists(p)) throw InputError(p + ": no such file or folder");
  const bool dir_e = fs::is_directory(expected), dir_a = fs::is_directory(actual);
  if (dir_e != dir_a)
    throw InputError(expected + " and " + actual + ": cannot compare a file with a folder");
  if (!dir_e) return {compare_png_files(actual, expected, actual, tol, diff_out, amplify)};

  // Folders: pair by relative path; a name on one side only is a difference.
  std::map<std::string, int> sides;  // bit 1: in expected, bit 2: in actual
  for (const auto& n : pngs_under(expected)) sides[n] |= 1;
  for (const auto& n : pngs_under(actual)) sides[n] |= 2;
  if (sides.empty()) throw InputError(expected + " and " + actual + ": no PNG files in either folder");
  std::vector<PairResult> results;
  for (const auto& [name, in] : sides) {
    if (in != 3) {
      PairResult r;
      r.name = name;
      r.status = in == 1 ? PairStatus::missing_actual : PairStatus::missing_expected;
      results.push_back(r);
      continue;
    }
    const std::string diff_path = diff_out.empty() ? "" : (fs::path(diff_out) / name).string();
    results.push_back(compare_png_files(name, (fs::path(expected) / name).string(),
                                    (fs::path(actual) / name).string(), tol, diff_path, amplify));
  }
  return results;
}

std::string format_result(const PairResult& r, const DiffTolerance& tol) {
  switch (r.status) {
    case PairStatus::within: return "OK      " + r.name + ": " + describe(r.stats, tol);
    case PairStatus::different: return "DIFF    " + r.name + ": " + describe(r.stats, tol);
    case PairStatus::missing_actual: return "MISSING " + r.name + ": only in expected, not in actual";
    case PairStatus::missing_expected: return "MISSING " + r.name + ": only in actual, not in expected";
    case PairStatus::error: break;
  }
  // The reader's message names the file already when it is the pair's name (two files given).
  const std::string prefix = r.name + ": ";
  return "ERROR   " + r.name + ": " + (r.message.rfind(prefix, 0) == 0 ? r.message.substr(prefix.size()) : r.message);
}

int exit_code(const std::vector<PairResult>& results) {
  bool differs = false;
  for (const auto& r : results) {
    if (r.status == PairStatus::error) return 2;
    differs = differs || r.status != PairStatus::within;
  }
  return differs ? 1 : 0;
}

}  // namespace marsadcs
