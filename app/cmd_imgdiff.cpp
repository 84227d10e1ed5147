// marsadcs imgdiff: compare PNG files or folders of PNGs (render/gl/imgdiff.hpp); exit 0 within
// tolerance, 1 different, 2 error.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "app/command.hpp"
#include "app/own_stdout.hpp"
#include "engine/types.hpp"
#include "process/files.hpp"
#include "render/gl/imgdiff.hpp"
#include "io/run_folder.hpp"

namespace fs = std::filesystem;

namespace marsadcs::app::cmd_imgdiff {
namespace {

struct ImgdiffOptions {
  std::string expected, actual, diff;
  DiffTolerance tol;
  int amplify = 8;
  bool quiet = false;
};

void bind(CLI::App* sub, ImgdiffOptions& o) {
  sub->add_option("EXPECTED", o.expected, "Expected PNG file or folder")->required();
  sub->add_option("ACTUAL", o.actual, "Actual PNG file or folder")->required();
  sub->add_option("--diff", o.diff,
                  "Write the amplified difference image here (a PNG path for two files, a folder for "
                  "two folders): red = over tolerance, blue = within, magenta = outside the other image");
  add_defaulted(sub, "--channel-tolerance", o.tol.channel_tolerance, "Levels (0..255) a channel may differ and still agree");
  add_defaulted(sub, "--max-fraction", o.tol.max_fraction, "Fraction (0..1) of pixels allowed over the channel tolerance");
  add_defaulted(sub, "--max-mean", o.tol.max_mean, "Largest mean |difference| over R, G, B [levels]");
  add_defaulted(sub, "--min-ssim", o.tol.min_ssim,
                "Lowest mean SSIM of the luminance (-1..1; -1 = no threshold)");
  add_defaulted(sub, "--amplify", o.amplify, "Diff image brightness per level of difference");
  sub->add_flag("--quiet", o.quiet, "Print only the pairs that differ (and the summary)");
}

void check_options(const ImgdiffOptions& opt) {
  if (opt.tol.channel_tolerance < 0 || opt.tol.channel_tolerance > 255)
    throw InputError("--channel-tolerance must lie in 0..255 levels");
  if (!std::isfinite(opt.tol.max_fraction) || opt.tol.max_fraction < 0.0 || opt.tol.max_fraction > 1.0)
    throw InputError("--max-fraction must lie in 0..1 (a fraction of the pixels, not a percentage)");
  if (!std::isfinite(opt.tol.max_mean) || opt.tol.max_mean < 0.0)
    throw InputError("--max-mean must be a finite number >= 0 levels");
  if (!std::isfinite(opt.tol.min_ssim) || opt.tol.min_ssim < -1.0 || opt.tol.min_ssim > 1.0)
    throw InputError("--min-ssim must lie in -1..1 (1 = identical structure; -1 = no threshold)");
  if (opt.amplify < 1 || opt.amplify > 255) throw InputError("--amplify must lie in 1..255");
}

int run_imgdiff(const ImgdiffOptions& opt) {
  check_options(opt);
  std::vector<PairResult> results;
  try {
    // The diff output may never be, hold or lie inside an input; a diff folder follows the
    // output-folder rule of every command and is swapped into place when all pairs were read.
    std::optional<OutputFolder> folder;
    std::string diff = opt.diff;
    std::error_code ec;
    install_stop_handlers();
    if (!opt.diff.empty()) {  // given (main refuses an empty value)
      if (fs::is_directory(opt.expected, ec) && fs::is_directory(opt.actual, ec)) {
        check_output_folder(opt.diff, OutputKind::imgdiff, {opt.expected, opt.actual}, "--diff");
        folder.emplace(opt.diff, OutputKind::imgdiff);
        diff = folder->path();
      } else {
        check_output_file(opt.diff, {opt.expected, opt.actual}, "--diff");
      }
    }
    results = compare_paths(opt.expected, opt.actual, opt.tol, diff, opt.amplify);
    throw_if_stopped();  // Ctrl-C: the temporary diff folder goes, exit 128 + signal
    if (folder && exit_code(results) != 2) folder->commit();
  } catch (const Interrupted&) {
    throw;
  } catch (const std::exception& e) {
    // Any failure here is an error (2), never "different" (1).
    std::fprintf(stderr, "marsadcs imgdiff: error: %s\n", e.what());
    return 2;
  }
  // One line per pair: errors on stderr, figures on stdout.
  int within = 0, different = 0, missing = 0, errors = 0;
  for (const auto& r : results) {
    const std::string line = format_result(r, opt.tol);
    switch (r.status) {
      case PairStatus::within: ++within; break;
      case PairStatus::different: ++different; break;
      case PairStatus::error: ++errors; break;
      case PairStatus::missing_expected:
      case PairStatus::missing_actual: ++missing; break;
    }
    if (r.status == PairStatus::error)
      std::fprintf(stderr, "%s\n", line.c_str());
    else if (!(opt.quiet && r.status == PairStatus::within))
      std::fprintf(own_stdout(), "%s\n", line.c_str());
  }
  if (results.size() > 1 || missing > 0)
    std::fprintf(own_stdout(), "imgdiff: %zu pairs: %d within tolerance, %d different, %d missing, %d errors\n",
                results.size(), within, different, missing, errors);
  std::fflush(own_stdout());
  return exit_code(results);
}

const RegisterCommand reg{80, "imgdiff", "Compare two PNG files, or two folders of PNGs paired by relative path; exit 0 within tolerance, 1 different, 2 error.", "tests/golden out/plots --diff /tmp/diffs", bind, run_imgdiff};

}  // namespace
}  // namespace marsadcs::app::cmd_imgdiff
