#pragma once
/// Image comparison for regression tests and `marsadcs imgdiff`. Two images agree when
///   (1) the sizes match,
///   (2) at most max_fraction of the pixels have a channel (R, G, B or A) that differs by more
///       than channel_tolerance levels (Drake's "99.5 % conformity" idea), and
///   (3) the mean absolute difference over R, G, B is at most max_mean levels (0..255 scale).
/// PSNR = 10 log10(255^2 / MSE) over R, G, B [dB] and the worst pixel are reported, not tested.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "render/image.hpp"

namespace marsadcs {

/// Thresholds. The defaults pass llvmpipe on another CPU class (a fraction of a percent of
/// pixels, mostly on edges, off by a few levels) and fail real changes (see README, "Image
/// regression testing", and tests/test_golden.cpp, where they are proved on real frames).
struct DiffTolerance {
  int channel_tolerance = 16;    // [levels] a channel may differ by this much and still agree
  double max_fraction = 0.002;   // [-] fraction of pixels allowed over channel_tolerance (0.2 %)
  double max_mean = 0.5;         // [levels] mean |expected - actual| over R, G, B
};

/// Figures of one comparison. When the sizes differ only the sizes are meaningful.
struct DiffStats {
  bool same_size = false;
  int expected_width = 0, expected_height = 0, actual_width = 0, actual_height = 0;
  int channel_tolerance = 0;     // [levels] the tolerance pixels_over was counted with
  std::size_t pixels = 0;        // pixels compared
  std::size_t pixels_over = 0;   // pixels with a channel differing by more than the tolerance
  double fraction_over = 0.0;    // pixels_over / pixels [-]
  double mean_abs = 0.0;         // mean |difference| over R, G, B [levels]
  double psnr_db = 0.0;          // [dB]; +infinity for identical images
  int worst_diff = 0;            // largest channel difference [levels]
  int worst_x = -1, worst_y = -1;  // first pixel (row-major from the top) with worst_diff
  std::array<std::uint8_t, 4> worst_expected{}, worst_actual{};  // its RGBA on both sides
};

DiffStats compare_images(const Image& expected, const Image& actual, int channel_tolerance);

/// Sizes match and criteria (2) and (3) of the header hold.
bool within_tolerance(const DiffStats& d, const DiffTolerance& tol);

/// One line of figures, e.g. "3.141 % of pixels over 16 levels (limit 0.200 %), mean |diff|
/// 1.27 levels (limit 0.50), PSNR 27.3 dB, worst pixel (120, 45): expected #ff0000ff actual
/// #000000ff (255 levels)", or "size differs: expected 480x270, actual 640x360".
std::string describe(const DiffStats& d, const DiffTolerance& tol);

/// Amplified difference image, sized to cover both inputs. Identical pixels show the expected
/// image as dim grey (context); pixels differing within the tolerance are blue and pixels over
/// it red, brighter the larger the difference (amplify levels of colour per level of difference);
/// pixels that exist in only one image (size mismatch) are magenta.
Image diff_image(const Image& expected, const Image& actual, int channel_tolerance, int amplify = 8);

/// Result of one pair in compare_paths.
enum class PairStatus { within, different, missing_expected, missing_actual, error };

struct PairResult {
  std::string name;          // ACTUAL's path (two files) or the path relative to both folders
  PairStatus status = PairStatus::error;
  DiffStats stats;           // valid for within / different
  std::string message;       // error text for PairStatus::error
};

/// Compares two PNG files, or two folders of PNGs paired by relative path (searched
/// recursively; a file on one side only is a difference). diff_out, when not empty, receives
/// the diff image (two files) or one diff image per compared pair at the same relative path
/// (two folders). An unreadable or non-PNG file becomes a PairStatus::error entry; paths that do
/// not exist, a file paired with a folder, or two folders without any PNG throw InputError.
std::vector<PairResult> compare_paths(const std::string& expected, const std::string& actual,
                                      const DiffTolerance& tol, const std::string& diff_out,
                                      int amplify = 8);

/// "OK   name: figures", "DIFF name: figures", "MISSING name: only in expected (...)" or
/// "ERROR name: message".
std::string format_result(const PairResult& r, const DiffTolerance& tol);

/// 0 when every pair is within tolerance, 2 when any pair is an error, else 1.
int exit_code(const std::vector<PairResult>& results);

}  // namespace marsadcs
