// marsadcs render: mission frames (PNG) and an MP4 from a trajectory CSV.
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/command.hpp"
#include "process/files.hpp"
#include "io/trajectory_csv.hpp"
#include "render/frames/frames.hpp"
#include "render/frames/video.hpp"
#include "io/run_folder.hpp"

namespace marsadcs::app::cmd_render {
namespace {

struct RenderCliOptions {
  TrajectoryInput in;
  std::string scenario, out, video, texture, size = default_frame_size();
  double every = RenderOptions{}.every, fps = RenderOptions{}.fps;
  bool procedural = false, quiet = false;
};

// --fps in 1..240, checked before any frame is drawn. Below 1 frame/s each frame stands for
// seconds (ffmpeg itself fails only at the very end below ~1e-5 frames/s, "Application provided
// duration ... is invalid"); above 240 no display shows the frames. A slower animation: fewer
// frames (a larger --every) at a low rate.
CLI::Validator fps_range() {
  return CLI::Validator(
      [](std::string& text) {
        char* end = nullptr;
        const double fps = std::strtod(text.c_str(), &end);
        if (end != text.c_str() + text.size() || !(fps >= 1.0 && fps <= 240.0))
          return "'" + text + "' is not a frame rate in 1..240 frames/s; use 1 for the slowest playback, "
                 "and a larger --every for fewer frames";
        return std::string();
      },
      "", "fps_range");
}

int run_render(const RenderCliOptions& opt) {
  // Everything the user gives is checked before anything is written.
  const FrameSize size = parse_size(opt.size);
  const Scenario s = scenario_or_paper(opt.scenario);
  const LoadedTrajectory tr = opt.in.load(s, opt.every);
  const std::string scenario_name = opt.scenario.empty() ? "the paper's scenario" : opt.scenario;
  if (opt.in.aem.empty())  // an AEM's positions come from its OEM, not from the scenario's orbits
    check_trajectory_orbits(s, tr.samples, opt.in.trajectory, scenario_name);
  if (s.wheels && !tr.wheels.empty() && tr.wheels.front().Omega.size() != s.wheels->count())
    throw InputError(opt.in.trajectory + ": has " + std::to_string(tr.wheels.front().Omega.size()) +
                     " wheel columns but " + scenario_name + " has " + std::to_string(s.wheels->count()) +
                     " wheels: give the scenario the trajectory was simulated with (--scenario)");
  std::vector<std::string> inputs = opt.in.paths(tr);
  inputs.insert(inputs.end(), {opt.scenario, opt.texture});
  check_output_folder(opt.out, OutputKind::render, inputs, "--out");
  if (!opt.video.empty() && !ffmpeg_available())
    throw std::runtime_error("--video " + opt.video + ": ffmpeg not found on PATH: install it "
                             "(apt-get install ffmpeg), or leave out --video for frames only");
  install_stop_handlers();
  OutputFolder folder(opt.out, OutputKind::render);
  const std::string video = folder.redirect(opt.video);  // a video inside --out is written with the frames
  if (!video.empty()) check_output_file(video, inputs, "--video");
  RenderOptions r;
  r.size = size;
  r.every = opt.every;
  r.fps = opt.fps;
  r.frames_dir = folder.path();
  r.video_path = video;
  r.mars_texture = opt.texture;
  r.procedural_mars = opt.procedural;
  r.progress = !opt.quiet;
  if (!opt.in.aem.empty()) r.banner = "ATTITUDE FROM AEM (angles from N)";
  // The wheel and estimator columns are drawn when the scenario has their models ([wheels],
  // [sensors]), the environment's (lit, sun_N) whenever the CSV has them (Mars' shadow with the
  // scenario's [environment] shadow); without them the frames are those of the samples alone.
  const RenderStats st = render_frames(s, tr.samples, tr.events, r, {&tr.wheels, &tr.estimates, &tr.environment});
  folder.commit();
  std::fprintf(stderr, "%s: %d frames %dx%d in %.1f s (%.1f frames/s), Mars map: %s, renderer: %s\n",
               opt.out.c_str(), st.frames, size.width, size.height, st.seconds, st.frames / std::max(st.seconds, 1e-9),
               st.mars_map.c_str(), st.renderer.c_str());
  if (!opt.video.empty()) std::fprintf(stderr, "video: %s\n", opt.video.c_str());
  return 0;
}

void bind(CLI::App* sub, RenderCliOptions& o) {
  o.in.add_options(sub);
  add_scenario_option(sub, o.scenario, "Scenario TOML the trajectory came from (default: the paper's)");
  add_output_folder_option(sub, o.out, "frame_00000.png ...", "render");
  add_defaulted(sub, "--every", o.every, "Simulated time between frames [s]");
  add_size_option(sub, o.size);
  sub->add_option("--video", o.video, "Also write an H.264 MP4 (needs ffmpeg)");
  add_defaulted(sub, "--fps", o.fps, "Video frame rate [frames/s], 1..240")->check(fps_range());
  auto* texture = sub->add_option("--mars-texture", o.texture,
                                  "Equirectangular Mars map (JPEG/PNG); default: openuniverse's mars.jpg "
                                  "when installed, else the procedural map");
  sub->add_flag("--procedural-mars", o.procedural, "Use the built-in procedural Mars map")->excludes(texture);
  sub->add_flag("--quiet", o.quiet, "No progress line");
}

const RegisterCommand reg{41, "render", "Render mission frames (PNG) and optionally an MP4 from a trajectory CSV.", "--trajectory m.csv --out frames --video m.mp4", bind, run_render};

}  // namespace
}  // namespace marsadcs::app::cmd_render
