#pragma once
/// Mission frames and animations : for every `every` seconds of simulated time the
/// sample nearest that time is drawn (overview + close-up + HUD, 4x MSAA), written as
/// frame_00000.png ... through a PngWriteQueue (PNG encoding overlaps the next frame) and, when
/// asked, piped into ffmpeg for an H.264 MP4. Outputs go to temporary names and are moved into
/// place at the end, so a failure leaves no half-written folder or video.
#include <string>
#include <utility>
#include <vector>

#include "engine/scenario.hpp"
#include "engine/simulate.hpp"
#include "render/frame_size.hpp"
#include "render/frames/scene.hpp"
#include "render/gl/image.hpp"

namespace marsadcs {

struct RenderOptions {
  FrameSize size;                  // [px]
  double every = 10.0;             // s of simulated time between frames
  std::string frames_dir;          // frame_00000.png ... ; empty = no PNG frames
  std::string video_path;          // .mp4 (H.264, yuv420p, via ffmpeg pipe); empty = no video
  std::string mars_texture;        // empty = auto (openuniverse mars.jpg if present, else procedural)
  bool procedural_mars = false;    // force the built-in procedural map (golden tests)
  bool progress = true;            // progress line on stderr
  double fps = 30.0;               // video frame rate [1/s]
  int msaa = 4;                    // samples per pixel
  std::string banner;              // HUD mode label instead of the mode table's (empty: the table's)
};

struct RenderStats {
  int frames = 0;
  double seconds = 0;              // wall time of render_frames [s]
  std::string renderer;            // GL_RENDERER / GL_VERSION
  bool video_written = false;
  std::string mars_map;            // "procedural" or the texture file used
};

/// Checks sizes, times and options; InputError with a one-line reason.
void validate_render_options(const RenderOptions& opt);

/// Most frames one render writes: the five-digit names frame_00000 .. frame_99999. At the
/// measured 28 frames/s (1280x720) that is about an hour of rendering and some 50 GB of PNGs.
inline constexpr std::size_t kMaxFrames = 100000;

/// The name of frame k in RenderOptions::frames_dir: frame_00000.png ...
std::string frame_file_name(std::size_t k);

/// Indices of the samples drawn: the sample nearest t0 + k * every for k = 0, 1, ... while
/// k * every <= t_last - t0 (t0, t_last: first and last sample times). InputError naming the
/// count and the limit when that is more than kMaxFrames frames (checked before allocating),
/// or when every is not a finite time > 0.
std::vector<std::size_t> frame_sample_indices(const std::vector<Sample>& samples, double every);

/// Renders frames (and a video). ffmpeg missing: a message on stderr, frames still written,
/// video_written = false. rows: the run's wheel and estimator rows (frame_rows(trajectory)),
/// drawn when the scenario has their models; none (the default): the frames of the samples alone.
RenderStats render_frames(const Scenario& s, const std::vector<Sample>& samples,
                          const std::vector<SwitchEvent>& events, const RenderOptions& opt,
                          FrameRows rows = {});

/// One still at the sample nearest time t (key frames for the report), written atomically.
void render_still(const Scenario& s, const std::vector<Sample>& samples,
                  const std::vector<SwitchEvent>& events, double t, const std::string& png_path,
                  const RenderOptions& opt, FrameRows rows = {});

/// The still of render_still in memory (the same pixels its PNG holds), without a file.
Image render_image(const Scenario& s, const std::vector<Sample>& samples,
                   const std::vector<SwitchEvent>& events, double t, const RenderOptions& opt,
                   FrameRows rows = {});

/// Several stills with one context and one map upload: (t [s], png path) pairs.
void render_stills(const Scenario& s, const std::vector<Sample>& samples,
                   const std::vector<SwitchEvent>& events,
                   const std::vector<std::pair<double, std::string>>& shots, const RenderOptions& opt,
                   FrameRows rows = {});

}  // namespace marsadcs
