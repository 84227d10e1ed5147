#pragma once
/// The HUD of a frame, drawn with Dear ImGui over both views: time, the mode as a coloured
/// label, pointing error 4 atan|sigma_BR| [deg], |omega_B/R| [deg/s], |u| [N m], the mode
/// timeline strip with the current time, the scene labels (projected world points), the inset
/// frame and a legend. Colours from render/gl/palette.hpp.
#include <string>
#include <vector>

#include "engine/simulate.hpp"
#include "render/gl/imgui_headless.hpp"
#include "render/frames/scene.hpp"

namespace marsadcs {

struct HudInput {
  const Sample* sample = nullptr;
  double t_begin = 0.0, t_end = 0.0;    // timeline range [s]
  const std::vector<ModeSpan>* spans = nullptr;
  const std::vector<SwitchEvent>* events = nullptr;
};

/// The figures the HUD prints for a sample.
struct HudFigures {
  double pointing_error_deg;  // 4 atan|sigma_BR| [deg]
  double omega_BR_deg_s;      // |omega_B/R| [deg/s]
  double u_Nm;                // |u| [N m]
};
HudFigures hud_figures(const Sample& x);

/// Draws the HUD into the bound framebuffer (ImGui frame begin .. end_and_draw inside); banner
/// replaces the mode table's label of the sample's mode when not empty.
void draw_hud(ImGuiHeadless& ui, const FrameScenes& scenes, const HudInput& in, int width, int height,
              const std::string& banner = "");

}  // namespace marsadcs
