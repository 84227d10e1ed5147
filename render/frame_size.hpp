#pragma once
/// The size of an image made of frames or plots [px], with the one default frame size (1280x720):
/// render, bench-render, run and mc's worst runs start from it, and its bounds. A plain value
/// (header only, no parser: the command line reads "WxH" with parse_size in app/command.hpp), so
/// every room can use it; the run folder's render info (io/run_folder.hpp) records one.
#include <string>

#include "engine/types.hpp"

namespace marsadcs {

struct FrameSize {
  int width = 1280, height = 720;  // [px]
  bool operator==(const FrameSize&) const = default;

  /// The sides an image may have [px]: below 16 nothing of a frame or a plot is legible; above
  /// 8192 one RGBA image is 256 MiB and llvmpipe's framebuffer limit is near.
  static constexpr int kMinSide = 16, kMaxSide = 8192;
  bool within_bounds() const {
    return width >= kMinSide && height >= kMinSide && width <= kMaxSide && height <= kMaxSide;
  }
  /// This size, or InputError "WHAT: width and height must lie in 16..8192 pixels".
  const FrameSize& checked(const std::string& what) const {
    if (!within_bounds())
      throw InputError(what + ": width and height must lie in " + std::to_string(kMinSide) + ".." +
                       std::to_string(kMaxSide) + " pixels");
    return *this;
  }
};

/// "WxH", as --size takes it.
inline std::string size_text(FrameSize s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

}  // namespace marsadcs
