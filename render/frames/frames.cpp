// render_frames / render_still: context, map, scenes, HUD, PNG queue and video per run.
#include "render/frames/frames.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "process/files.hpp"
#include "render/gl/gl_context.hpp"
#include "render/frames/gl_draw.hpp"
#include "render/frames/hud.hpp"
#include "render/gl/imgui_headless.hpp"
#include "render/frames/mars_map.hpp"
#include "render/gl/png_io.hpp"
#include "render/frames/scene.hpp"
#include "render/frames/video.hpp"

namespace marsadcs {

namespace fs = std::filesystem;

namespace {

// Everything one frame needs, made once per run.
class FrameRenderer {
 public:
  FrameRenderer(const Scenario& s, const std::vector<Sample>& samples, const std::vector<SwitchEvent>& events,
                const RenderOptions& opt, const MarsMap& map, FrameRows rows)
      : gl_(opt.size.width, opt.size.height, opt.msaa),
        drawer_(map.image),
        builder_(s, samples, rows),
        spans_(mode_spans(samples)),
        samples_(samples),
        events_(events),
        width_(opt.size.width),
        height_(opt.size.height),
        banner_(opt.banner) {}

  // Draws frame i into the context's target (not read back yet).
  void draw(std::size_t i) {
    gl_.bind();
    const FrameScenes f = builder_.build(i, width_, height_);
    drawer_.draw(f.overview, width_, height_);
    drawer_.draw(f.closeup, width_, height_);
    const HudInput in{&samples_[i], samples_.front().t, samples_.back().t, &spans_, &events_,
                      builder_.estimate(i), builder_.wheels(i), builder_.wheel_model(), builder_.momentum(),
                      builder_.environment(i)};
    draw_hud(ui_, f, in, width_, height_, banner_);
  }

  void render(std::size_t i, Image& out) {
    draw(i);
    gl_.read_into(out);
  }

  GlContext& gl() { return gl_; }

  std::string renderer() const { return gl_.renderer(); }

 private:
  GlContext gl_;  // first: everything below needs the current context
  ImGuiHeadless ui_;
  GlDrawer drawer_;
  SceneBuilder builder_;
  std::vector<ModeSpan> spans_;
  const std::vector<Sample>& samples_;
  const std::vector<SwitchEvent>& events_;
  int width_, height_;
  std::string banner_;
};

std::size_t nearest_index(const std::vector<Sample>& samples, double t) {
  const auto it = std::lower_bound(samples.begin(), samples.end(), t,
                                   [](const Sample& x, double v) { return x.t < v; });
  if (it == samples.begin()) return 0;
  if (it == samples.end()) return samples.size() - 1;
  const std::size_t k = std::size_t(it - samples.begin());
  return (it->t - t) < (t - samples[k - 1].t) ? k : k - 1;
}

void check_samples(const std::vector<Sample>& samples) {
  if (samples.empty()) throw InputError("the trajectory has no samples");
}

// Moves the finished frames from tmp into dir (replacing an older frame set), removes tmp.
void move_frames_into_place(const fs::path& tmp, const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir)) {
    fs::rename(tmp, dir, ec);
    if (!ec) return;
  }
  fs::create_directories(dir, ec);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("frame_", 0) == 0 && e.path().extension() == ".png") fs::remove(e.path(), ec);
  }
  for (const auto& e : fs::directory_iterator(tmp)) {
    fs::rename(e.path(), dir / e.path().filename(), ec);
    if (ec) throw InputError(dir.string() + ": cannot move frames into place: " + ec.message());
  }
  fs::remove_all(tmp, ec);
}

// Removes the temporary frames folder unless released.
struct TempDir {
  fs::path path;
  bool keep = false;
  ~TempDir() {
    std::error_code ec;
    if (!keep && !path.empty()) fs::remove_all(path, ec);
  }
};

}  // namespace

void validate_render_options(const RenderOptions& opt) {
  if (opt.size.width < 16 || opt.size.height < 16 || opt.size.width > 8192 || opt.size.height > 8192)
    throw InputError("frame size " + size_text(opt.size) +
                     ": width and height must lie in 16..8192 pixels");
  if (!std::isfinite(opt.every) || opt.every <= 0)
    throw InputError("--every must be a finite time > 0 s");
  if (!std::isfinite(opt.fps) || opt.fps <= 0 || opt.fps > 240)
    throw InputError("--fps must lie in (0, 240] frames/s");
  if (opt.msaa < 0 || opt.msaa > 16) throw InputError("msaa must lie in 0..16 samples");
}

std::vector<std::size_t> frame_sample_indices(const std::vector<Sample>& samples, double every) {
  std::vector<std::size_t> out;
  if (samples.empty()) return out;
  const double t0 = samples.front().t, t1 = samples.back().t, span = t1 - t0;
  if (!std::isfinite(every) || !(every > 0.0)) throw InputError("--every must be a finite time > 0 s");
  // Frame k at t0 + k every for k = 0 .. k_last, counted before anything is allocated. The
  // slack (1e-9 of a frame interval) keeps t1 itself when span / every rounds just below an
  // integer; it is relative to the interval, not to t1, so a late start (t0 = 1e9 s) adds no
  // frame past the end.
  const double k_last = std::floor(span / every + 1e-9);
  if (!(k_last + 1 <= static_cast<double>(kMaxFrames))) {
    char msg[320];
    std::snprintf(msg, sizeof msg,
                  "--every %g s gives %.0f frames over the trajectory's %g s; at most %zu frames "
                  "are allowed (frame_00000 .. frame_99999): use --every %.3g s or more",
                  every, k_last + 1, span, kMaxFrames, span / static_cast<double>(kMaxFrames - 1));
    throw InputError(msg);
  }
  out.reserve(static_cast<std::size_t>(k_last) + 1);
  for (std::size_t k = 0; k <= static_cast<std::size_t>(k_last); ++k)
    out.push_back(nearest_index(samples, t0 + static_cast<double>(k) * every));
  return out;
}

std::string frame_file_name(std::size_t k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05zu.png", k);
  return name;
}

RenderStats render_frames(const Scenario& s, const std::vector<Sample>& samples,
                          const std::vector<SwitchEvent>& events, const RenderOptions& opt, FrameRows rows) {
  const auto start = std::chrono::steady_clock::now();
  validate_render_options(opt);
  check_samples(samples);
  if (opt.frames_dir.empty() && opt.video_path.empty())
    throw InputError("nothing to render: give a frames folder and/or a video file");
  const std::vector<std::size_t> indices = frame_sample_indices(samples, opt.every);
  const MarsMap map = choose_mars_map(opt.mars_texture, opt.procedural_mars);

  // Outputs: a temporary frames folder beside the target, the video through a temporary file.
  TempDir tmp;
  if (!opt.frames_dir.empty()) {
    tmp.path = fs::path(opt.frames_dir).lexically_normal();
    if (tmp.path.filename().empty()) tmp.path = tmp.path.parent_path();
    tmp.path += ".tmp" + std::to_string(::getpid());
    std::error_code ec;
    fs::create_directories(tmp.path, ec);
    if (ec)
      throw InputError(opt.frames_dir + ": cannot create the frames folder (" + ec.message() + ")");
  }
  std::optional<VideoEncoder> video;
  if (!opt.video_path.empty()) {
    if (ffmpeg_available())
      video.emplace(opt.video_path, opt.size.width, opt.size.height, opt.fps);
    else
      std::fprintf(stderr, "marsadcs render: ffmpeg not found on PATH: video %s not written "
                           "(install ffmpeg; frames are still written)\n", opt.video_path.c_str());
  }

  FrameRenderer renderer(s, samples, events, opt, map, rows);
  RenderStats stats;
  stats.renderer = renderer.renderer();
  stats.mars_map = map.source;
  {
    PngWriteQueue queue(3);
    auto last_print = std::chrono::steady_clock::now();
    // Frame n - 1 is taken from the read-back pipeline once frame n has been drawn, so the
    // rasterizer threads work on one frame while this thread builds the next.
    std::size_t delivered = 0;
    const auto deliver_oldest = [&] {
      Image img;
      renderer.gl().read_end(img);
      if (video) video->add(img);
      if (!tmp.path.empty()) queue.push((tmp.path / frame_file_name(delivered)).string(), std::move(img));
      ++delivered;
    };
    for (std::size_t n = 0; n < indices.size(); ++n) {
      throw_if_stopped();  // SIGINT / SIGTERM: the guards below remove the temporary outputs
      renderer.draw(indices[n]);
      renderer.gl().read_begin();
      if (renderer.gl().pending_reads() == GlContext::kMaxPendingReads) deliver_oldest();
      // Progress line, at most twice a second.
      const auto now = std::chrono::steady_clock::now();
      if (opt.progress && (now - last_print > std::chrono::milliseconds(500) || n + 1 == indices.size())) {
        const double el = std::chrono::duration<double>(now - start).count();
        std::fprintf(stderr, "\rrender: frame %zu/%zu  t = %.0f s  %.1f frames/s   ", n + 1, indices.size(),
                     samples[indices[n]].t, double(n + 1) / std::max(el, 1e-9));
        last_print = now;
      }
    }
    while (renderer.gl().pending_reads() > 0) deliver_oldest();
    queue.finish();
  }
  if (opt.progress) std::fputc('\n', stderr);
  if (video) {
    video->finish();
    stats.video_written = true;
  }
  if (!tmp.path.empty()) {
    move_frames_into_place(tmp.path, fs::path(opt.frames_dir));
    tmp.keep = true;
  }
  stats.frames = int(indices.size());
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

namespace {

// The stills' common part: checks, the map and one renderer, then shoot(renderer).
template <class F>
void with_still_renderer(const Scenario& s, const std::vector<Sample>& samples,
                         const std::vector<SwitchEvent>& events, const RenderOptions& opt, FrameRows rows,
                         F&& shoot) {
  validate_render_options(opt);
  check_samples(samples);
  const MarsMap map = choose_mars_map(opt.mars_texture, opt.procedural_mars);
  FrameRenderer renderer(s, samples, events, opt, map, rows);
  shoot(renderer);
}

}  // namespace

void render_stills(const Scenario& s, const std::vector<Sample>& samples, const std::vector<SwitchEvent>& events,
                   const std::vector<std::pair<double, std::string>>& shots, const RenderOptions& opt,
                   FrameRows rows) {
  with_still_renderer(s, samples, events, opt, rows, [&](FrameRenderer& renderer) {
    Image img;
    for (const auto& [t, path] : shots) {
      renderer.render(nearest_index(samples, t), img);
      write_png(path, img);
    }
  });
}

Image render_image(const Scenario& s, const std::vector<Sample>& samples, const std::vector<SwitchEvent>& events,
                   double t, const RenderOptions& opt, FrameRows rows) {
  Image img;
  with_still_renderer(s, samples, events, opt, rows,
                      [&](FrameRenderer& renderer) { renderer.render(nearest_index(samples, t), img); });
  return img;
}

void render_still(const Scenario& s, const std::vector<Sample>& samples, const std::vector<SwitchEvent>& events,
                  double t, const std::string& png_path, const RenderOptions& opt, FrameRows rows) {
  render_stills(s, samples, events, {{t, png_path}}, opt, rows);
}

}  // namespace marsadcs
