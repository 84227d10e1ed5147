#pragma once
/// PNG files through libpng: a fast writer (zlib level 1 + the SUB row filter: about 13 ms for a
/// 1280x720 frame here, 3-9x faster than stb's writer), a reader that turns any PNG colour type
/// into RGBA8, and a queue that encodes on a background thread while the caller renders.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "render/gl/image.hpp"

namespace marsadcs {

/// Writes img as an 8-bit RGBA PNG, atomically (temporary file beside path, then rename).
/// InputError naming the path when the folder is not writable or the image is malformed.
void write_png(const std::string& path, const Image& img);

/// Largest width or height read_png accepts: the largest frame this tool renders (8192 px).
inline constexpr int kMaxPngSide = 8192;
/// Largest PNG file read_png accepts: the biggest image of kMaxPngSide^2 pixels stored without
/// compression (16-bit RGBA, 8 bytes a pixel: 512 MiB) plus 64 MiB for filter bytes and chunks.
inline constexpr std::uint64_t kMaxPngBytes = (512ull + 64ull) << 20;

/// Reads any PNG (grey, palette, RGB, 16-bit, interlaced...) as RGBA8, row 0 = top. InputError
/// "PATH: cannot open ...", "PATH: not a PNG file" or "PATH: truncated or corrupt PNG (...)";
/// also for a folder, FIFO, device or socket (refused before it is opened for reading), a file
/// over kMaxPngBytes, or an image wider or taller than kMaxPngSide.
Image read_png(const std::string& path);

/// Encodes PNGs on one background thread. push() blocks while max_pending images wait, so memory
/// stays flat however fast the caller renders. The first worker error is rethrown from push() or
/// finish() (and from every later call: the queue writes nothing more after an error).
class PngWriteQueue {
 public:
  explicit PngWriteQueue(std::size_t max_pending = 3);
  PngWriteQueue(const PngWriteQueue&) = delete;
  PngWriteQueue& operator=(const PngWriteQueue&) = delete;
  void push(std::string path, Image img);
  void finish();  // waits for all pending writes
  ~PngWriteQueue();  // finish() without throwing

 private:
  void work();
  void rethrow_locked();  // caller holds mutex_

  std::size_t max_pending_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<std::string, Image>> pending_;
  bool busy_ = false;   // the worker is encoding one image outside the queue
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread worker_;  // last: starts after the members above exist
};

}  // namespace marsadcs
