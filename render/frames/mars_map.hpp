#pragma once
/// The Mars surface map: an equirectangular RGBA image (row 0 = north pole, column 0 = longitude
/// -180 deg measured from n1 towards n2). Either a real map (Debian's openuniverse-common ships
/// a 2048x1024 mars.jpg, GPL-2+; any JPEG/PNG via --mars-texture) or a built-in procedural map
/// (deterministic fBm noise, dark albedo regions, craters, polar caps; no download).
#include <string>

#include "render/gl/image.hpp"

namespace marsadcs {

struct MarsMap {
  Image image;         // equirectangular, width = 2 height
  std::string source;  // "procedural" or the file it came from
};

/// Where openuniverse-common installs its Mars map.
inline constexpr const char* kOpenUniverseMarsJpg = "/usr/share/openuniverse/textures/mars.jpg";

/// The built-in map, width x width/2 pixels; the same bytes on every run.
MarsMap procedural_mars_map(int width = 1024);

/// A map from an image file (JPEG, PNG, ... through stb_image), shrunk to at most 4096 px a side;
/// a file larger than 16384x8192 (or over 16384 px a side) is refused before decoding.
/// InputError "PATH: cannot read the Mars texture (reason)" when it cannot be read or decoded.
MarsMap load_mars_map(const std::string& path);

/// procedural when forced; else the given file; else the installed openuniverse map when
/// present; else procedural.
MarsMap choose_mars_map(const std::string& texture_path, bool force_procedural);

}  // namespace marsadcs
