#pragma once
/// MP4 video through an ffmpeg pipe: raw RGBA frames on ffmpeg's stdin, H.264 (libx264) in
/// yuv420p so browsers play it, +faststart so it streams. Written to a temporary file beside
/// the target and renamed by finish(); a failed or abandoned encode leaves nothing behind.
#include <cstdio>
#include <string>

#include "render/gl/image.hpp"

namespace marsadcs {

/// True when an executable `ffmpeg` is on PATH.
bool ffmpeg_available();

/// Why the file at path is not a complete MP4, or "" when it is: its top-level boxes must tile
/// the file exactly (nothing cut short), start with 'ftyp' and include 'moov' and 'mdat'.
std::string mp4_problem(const std::string& path);

class VideoEncoder {
 public:
  /// Starts ffmpeg for width x height frames at fps frames per second. Throws InputError when the
  /// target folder is not writable and std::runtime_error when ffmpeg cannot be started.
  VideoEncoder(const std::string& path, int width, int height, double fps);
  ~VideoEncoder();  // abandons an unfinished video (temporary file removed)
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  void add(const Image& frame);
  /// Closes the pipe, checks ffmpeg's exit status, its log for error lines (it exits 0 after
  /// "Error writing trailer ... No space left on device") and that the file is a complete MP4,
  /// then moves the video into place; std::runtime_error (temporary file removed) otherwise.
  void finish();
  int frames() const { return frames_; }

 private:
  std::string path_, tmp_, log_;
  int width_, height_, frames_ = 0;
  FILE* pipe_ = nullptr;
};

}  // namespace marsadcs
