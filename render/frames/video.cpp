// ffmpeg pipe encoder.
#include "render/frames/video.hpp"

#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/types.hpp"
#include "process/files.hpp"

namespace marsadcs {

namespace {

std::string last_line_of(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// The log's last line, or what an empty log means (ffmpeg killed before it said anything).
std::string last_words_of(const std::string& path) {
  const std::string last = last_line_of(path);
  return last.empty() ? "it ended without a word in its log (killed, or out of memory?)" : last;
}

// The first line of ffmpeg's log that reports an error (it exits 0 after some, e.g. "Error
// writing trailer of x.mp4: No space left on device"), or "".
std::string error_line_of(const std::string& path) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::string lower = line;
    for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
    for (const char* word : {"error", "no space", "failed", "invalid"})
      if (lower.find(word) != std::string::npos) return line;
  }
  return "";
}

}  // namespace

std::string mp4_problem(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot be read back";
  in.seekg(0, std::ios::end);
  const std::uint64_t size = std::uint64_t(in.tellg());
  if (size == 0) return "is empty";
  bool ftyp = false, moov = false, mdat = false;
  std::uint64_t at = 0;
  while (at < size) {
    unsigned char h[16];
    in.seekg(std::streamoff(at));
    if (size - at < 8 || !in.read(reinterpret_cast<char*>(h), 8)) return "ends inside a box header (cut short)";
    std::uint64_t box = (std::uint64_t(h[0]) << 24) | (std::uint64_t(h[1]) << 16) | (std::uint64_t(h[2]) << 8) | h[3];
    const std::string type(reinterpret_cast<char*>(h + 4), 4);
    if (box == 1) {  // 64-bit size after the type
      if (size - at < 16 || !in.read(reinterpret_cast<char*>(h + 8), 8)) return "ends inside a box header (cut short)";
      box = 0;
      for (int i = 8; i < 16; ++i) box = (box << 8) | h[i];
    } else if (box == 0) {
      box = size - at;  // to the end of the file
    }
    if (box < 8 || box > size - at) return "box '" + type + "' runs past the end of the file (cut short)";
    if (at == 0 && type != "ftyp") return "does not start with an 'ftyp' box (not an MP4)";
    ftyp = ftyp || type == "ftyp";
    moov = moov || type == "moov";
    mdat = mdat || type == "mdat";
    at += box;
  }
  if (!moov) return "has no 'moov' box (the index ffmpeg writes last is missing)";
  if (!mdat || !ftyp) return "has no 'mdat' box (no frames)";
  return "";
}

namespace {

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
  register_temporary(tmp_);  // removed by exit_now too, should the process have to end at once
  register_temporary(log_);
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
                          sh_quote(tmp_) + " 2>" + sh_quote(log_);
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
  forget_temporary(tmp_);
  forget_temporary(log_);
}

void VideoEncoder::add(const Image& frame) {
  if (frame.width != width_ || frame.height != height_)
    throw std::runtime_error("video frame size differs from the first frame");
  if (std::fwrite(frame.rgba.data(), 1, frame.rgba.size(), pipe_) != frame.rgba.size()) {
    throw_if_stopped();  // Ctrl-C reached ffmpeg too
    throw std::runtime_error(path_ + ": ffmpeg stopped accepting frames: " + last_words_of(log_));
  }
  ++frames_;
}

void VideoEncoder::finish() {
  const int status = ::pclose(pipe_);
  pipe_ = nullptr;
  // ffmpeg's exit status is not enough: it exits 0 after failing to write the trailer.
  std::string why;
  if (status != 0)
    why = "ffmpeg failed (status " + std::to_string(status) + "): " + replace_all(last_words_of(log_), tmp_, path_);
  else if (const std::string line = error_line_of(log_); !line.empty())
    why = "ffmpeg reported an error: " + replace_all(line, tmp_, path_);
  else if (const std::string problem = mp4_problem(tmp_); !problem.empty())
    why = "the video ffmpeg wrote " + problem;
  std::remove(log_.c_str());
  std::error_code ec;
  if (why.empty()) std::filesystem::rename(tmp_, path_, ec);
  if (!why.empty() || ec) {
    std::remove(tmp_.c_str());
    throw std::runtime_error(path_ + ": " + (why.empty() ? "cannot move the finished video into place: " + ec.message() : why));
  }
}

}  // namespace marsadcs
