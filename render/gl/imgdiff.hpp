#pragma once
/// Image comparison for regression tests and `marsadcs imgdiff`. Two images agree when
///   (1) the sizes match,
///   (2) at most max_fraction of the pixels have a channel (R, G, B or A) that differs by more
///       than channel_tolerance levels (Drake's "99.5 % conformity" idea), and
///   (3) the mean absolute difference over R, G, B is at most max_mean levels (0..255 scale),
///   (4) the mean SSIM of the luminance is at least min_ssim (off by default: -1 passes all).
/// PSNR = 10 log10(255^2 / MSE) over R, G, B [dB] and the worst pixel are reported, not tested.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "render/gl/image.hpp"

namespace marsadcs {

/// Thresholds. Measured on this project's goldens (480x270 frames, 640x400 plots) against
/// llvmpipe made to generate code for other CPU classes (GALLIUM_OVERRIDE_CPU_CAPS=sse4.1, sse2,
/// nosse: no AVX/FMA, down to scalar code): channels move by at most 23 levels, at most 3 pixels
/// (0.002 %) move by more than 16, and the mean stays under 0.09 levels. Deliberate small changes
/// move far more: one axis arrow missing in the close-up 0.04 %, the attitude turned by 2 degrees
/// 0.3 %, a plot curve shifted by 1.5 px 0.9 % of the pixels by more than 16 levels.
/// tests/test_golden*.cpp check both sides on every run.
struct DiffTolerance {
  int channel_tolerance = 16;    // [levels] anti-aliasing / FMA round-off stays well below this
  double max_fraction = 1e-4;    // [-] 0.01 % of pixels (13 px of a 480x270 frame) may exceed it
  double max_mean = 0.5;         // [levels] mean |expected - actual| over R, G, B: catches global
                                 // shifts (lighting, colour) that stay under channel_tolerance
  double min_ssim = -1.0;        // [-] lowest mean SSIM (mean_ssim below); -1 = no threshold (the
                                 // golden tests keep criteria 1-3 only)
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
  double ssim = 1.0;             // mean SSIM of the luminance (mean_ssim) [-], 1 when identical
};

DiffStats compare_images(const Image& expected, const Image& actual, int channel_tolerance);

/// Mean structural similarity (Wang, Bovik, Sheikh, Simoncelli 2004, "Image quality assessment:
/// from error visibility to structural similarity") of the 8-bit luminance
/// Y = round(0.299 R + 0.587 G + 0.114 B) of two images of the same size (alpha ignored): the
/// local SSIM ((2 mu_x mu_y + C1)(2 sigma_xy + C2)) / ((mu_x^2 + mu_y^2 + C1)(sigma_x^2 +
/// sigma_y^2 + C2)) with C1 = (0.01 * 255)^2, C2 = (0.03 * 255)^2, under an 11x11 Gaussian window
/// of standard deviation 1.5 px (normalised to sum 1), averaged over every window position that
/// lies wholly inside the image (the paper's MATLAB code, "valid" filtering, no downsampling).
/// An image narrower or lower than 11 px is taken as one window of equal weights. 1 for
/// identical images; in [-1, 1]. InputError when the sizes differ.
double mean_ssim(const Image& a, const Image& b);

/// Sizes match and criteria (2), (3) and (4) of the header hold.
bool within_tolerance(const DiffStats& d, const DiffTolerance& tol);

/// One line of figures, e.g. "3.141 % of pixels over 16 levels (limit 0.010 %), mean |diff|
/// 1.27 levels (limit 0.50), PSNR 27.3 dB, SSIM 0.98123, worst pixel (120, 45): expected #ff0000ff actual
/// #000000ff (255 levels)", or "size differs: expected 480x270, actual 640x360".
std::string describe(const DiffStats& d, const DiffTolerance& tol);

/// The rule in words: "at most 0.010 % of pixels over 16 levels, mean |diff| at most 0.500
/// levels" (+ ", SSIM at least 0.99000" when min_ssim is set).
std::string describe_rule(const DiffTolerance& tol);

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

/// Which pairs get a diff image: every pair, or only those over the tolerance.
enum class DiffWhen { always, different };

/// Reads two PNG files and compares them (name goes into the result); writes the diff image to
/// diff_path when it is not empty (its folder created) and `when` says so. A file that cannot be
/// read or is not a PNG gives PairStatus::error with the reason.
PairResult compare_png_files(const std::string& name, const std::string& expected_path,
                             const std::string& actual_path, const DiffTolerance& tol,
                             const std::string& diff_path, int amplify = 8, DiffWhen when = DiffWhen::always);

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
