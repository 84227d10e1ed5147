#pragma once
/// The size of an image made of frames or plots [px], with the one default frame size (1280x720):
/// render, bench-render, run and mc's worst runs start from it. A plain value (header only, no
/// parser: the command line reads "WxH" with parse_size in app/command.hpp), so every room can use it.
#include <string>

namespace marsadcs {

struct FrameSize {
  int width = 1280, height = 720;  // [px]
  bool operator==(const FrameSize&) const = default;
};

/// "WxH", as --size takes it.
inline std::string size_text(FrameSize s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

}  // namespace marsadcs
