// ffmpeg pipe encoder.
#include "render/video.hpp"

#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/types.hpp"

namespace marsadcs {

namespace {

// Single-quoted for /bin/sh.
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string last_line_of(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

}  // namespace

bool ffmpeg_available() {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    if (!dir.empty() && ::access((dir + "/ffmpeg").c_str(), X_OK) == 0) return true;
  return false;
}

VideoEncoder::VideoEncoder(const std::string& path, int width, int height, double fps)
    : path_(path), width_(width), height_(height) {
  const std::string pid = std::to_string(::getpid());
  tmp_ = path + ".tmp" + pid + ".mp4";
  log_ = path + ".tmp" + pid + ".log";
  // Check the folder is writable before starting ffmpeg.
  {
    std::ofstream probe(log_);
    if (!probe)
      throw InputError(path + ": cannot write the video (" + std::strerror(errno) +
                       "); check that the folder exists and is writable");
  }
  char rate[32];
  std::snprintf(rate, sizeof rate, "%g", fps);
  // Odd sizes are padded to even ones (yuv420p needs them).
  const std::string cmd = "ffmpeg -nostdin -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgba -s " +
                          std::to_string(width) + "x" + std::to_string(height) + " -r " + rate +
                          " -i - -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' -c:v libx264 -preset veryfast -crf 20"
                          " -pix_fmt yuv420p -movflags +faststart -f mp4 " +
                          shell_quote(tmp_) + " 2>" + shell_quote(log_);
  // A dead ffmpeg must give a write error, not kill us.
  std::signal(SIGPIPE, SIG_IGN);
  pipe_ = ::popen(cmd.c_str(), "w");
  if (!pipe_) {
    std::remove(log_.c_str());
    throw std::runtime_error("cannot start ffmpeg: " + std::string(std::strerror(errno)));
  }
}

VideoEncoder::~VideoEncoder() {
  if (pipe_) ::pclose(pipe_);
  std::remove(tmp_.c_str());
  std::remove(log_.c_str());
}

void VideoEncoder::add(const Image& frame) {
  if (frame.width != width_ || frame.height != height_)
    throw std::runtime_error("video frame size differs from the first frame");
  if (std::fwrite(frame.rgba.data(), 1, frame.rgba.size(), pipe_) != frame.rgba.size())
    throw std::runtime_error(path_ + ": ffmpeg stopped accepting frames: " + last_line_of(log_));
  ++frames_;
}

void VideoEncoder::finish() {
  const int status = ::pclose(pipe_);
  pipe_ = nullptr;
  if (status != 0) {
    const std::string why = last_line_of(log_);
    std::remove(tmp_.c_str());
    std::remove(log_.c_str());
    throw std::runtime_error(path_ + ": ffmpeg failed (status " + std::to_string(status) + "): " + why);
  }
  std::remove(log_.c_str());
  std::error_code ec;
  std::filesystem::rename(tmp_, path_, ec);
  if (ec) {
    std::remove(tmp_.c_str());
    throw InputError(path_ + ": cannot move the finished video into place: " + ec.message());
  }
}

}  // namespace marsadcs
