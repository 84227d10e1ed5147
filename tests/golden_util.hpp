#pragma once
// Shared by the golden image tests: the pinned mission, frame and plot settings, golden files in
// tests/golden/, and checks that write actual / expected / diff images on failure.
// (Kept free of render/frames/scene.hpp and render/plots/plots.hpp so each test file can include either.)
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "engine/simulate.hpp"
#include "render/frames/frames.hpp"
#include "render/gl/image.hpp"
#include "render/gl/imgdiff.hpp"
#include "test_paths.hpp"

namespace marsadcs::golden {

/// The defaults under test: every golden must pass them and every proof must fail them.
inline const DiffTolerance kTolerance{};

/// MARSADCS_UPDATE_GOLDENS=1: checks rewrite the goldens instead of comparing.
bool updating();
std::filesystem::path golden_dir();   // tests/golden in the source tree
std::filesystem::path failure_dir();  // MARSADCS_TEST_OUT/golden

/// The paper's mission, simulated once per process.
const Trajectory& mission();
/// Index of the mission sample at time t [s] (dt = 1 s, so whole seconds are sample times).
std::size_t sample_at(double t);

/// Pinned frame settings: 480x270, the built-in procedural map, no progress line, MSAA as shipped.
RenderOptions frame_options();

using NamedImages = std::vector<std::pair<std::string, Image>>;

/// The golden frames: (file name, mission time [s]).
std::vector<std::pair<std::string, double>> frame_shots();
/// render_stills of the shots from samples (the mission's events), through PNG files in a fresh
/// scratch folder; images by file name.
NamedImages render_frames_at(const std::vector<Sample>& samples,
                             const std::vector<std::pair<std::string, double>>& shots,
                             const std::string& folder);
/// write_plots of samples at 640x400 ("plot_" + file name).
NamedImages render_plots(const std::vector<Sample>& samples, const std::string& folder);
/// Every golden image (frames, then plots) as this machine renders it now.
NamedImages render_all_goldens(const std::string& folder);

/// "GL: GL_RENDERER / GL_VERSION" and "CPU: model" lines.
std::string renderer_description();

/// Golden check: rewrite in update mode, else CHECK that actual agrees with golden name.
void check_golden(const std::string& name, const Image& actual);
/// Proof: a deliberately changed image must fail against golden name (skipped in update mode).
void check_fails_against_golden(const std::string& name, const Image& changed, const std::string& what);

}  // namespace marsadcs::golden
