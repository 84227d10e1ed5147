#pragma once
/// The HUD of a frame, drawn with Dear ImGui over both views: time, the mode as a coloured
/// label, pointing error 4 atan|sigma_BR| [deg], |omega_B/R| [deg/s], |u| [N m], the mode
/// timeline strip with the current time, the scene labels (projected world points), the inset
/// frame and a legend. Colours from render/gl/palette.hpp. With an estimator: the knowledge
/// error and the filter's state; with reaction wheels: a wheel panel (one speed bar a wheel); with
/// environment rows: ECLIPSE / PENUMBRA beside the mode label while the craft is in Mars' umbra /
/// penumbra, and the umbra in the legend.
#include <optional>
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
  const EstimateSample* estimate = nullptr;       // the sample's estimate (with an estimator)
  const WheelSample* wheels = nullptr;            // the sample's wheel states (with wheels)
  const Wheels* wheel_model = nullptr;            // the scenario's [wheels] (with wheels)
  const MomentumUnloading* momentum = nullptr;    // the scenario's [momentum], if any
  const EnvironmentSample* environment = nullptr; // the sample's environment row (with [environment] keys)
};

/// The HUD's shadow state word for a lit fraction nu: "ECLIPSE" at nu = 0 (umbra), "PENUMBRA" for
/// 0 < nu < 1, "" in full Sun (nu = 1) and for a non-finite nu.
const char* hud_shadow_word(double lit);

/// The filter's figures the HUD prints for an estimate.
struct HudEstimateFigures {
  double knowledge_deg;  // |dtheta|, the estimate's angle from the truth [deg]
  double sigma3_deg;     // 3 sqrt(tr P_theta): the root-sum-square of the per-axis 3-sigma [deg]
  bool tracker;          // the star tracker has a solution
};
HudEstimateFigures hud_estimate_figures(const EstimateSample& e);

/// A wheel bar's state: red (`alarm`) at or above the unloading start fraction of max_speed
/// (when [momentum] is set) or at the speed limit.
struct HudWheelBar {
  double rpm;       // Omega_i [rpm]
  double fraction;  // Omega_i / max_speed, in [-1, 1] (clamped) [-]
  bool alarm;
};
std::vector<HudWheelBar> hud_wheel_bars(const WheelSample& w, const Wheels& model, const MomentumUnloading* momentum);

/// The figures the HUD prints for a sample.
struct HudFigures {
  double pointing_error_deg;  // 4 atan|sigma_BR| [deg]
  double omega_BR_deg_s;      // |omega_B/R| [deg/s]
  double u_Nm;                // |u| [N m]
};
HudFigures hud_figures(const Sample& x);

/// The HUD's scale: the layout is designed at 1280x720 and scaled with the frame, never below 0.6.
float hud_scale(int width, int height);

/// A scene label's text box on the frame [px]: top left (x, y), size w x h.
struct LabelBox {
  float x, y, w, h;
  bool intersects(const LabelBox& o) const { return x < o.x + o.w && o.x < x + w && y < o.y + o.h && o.y < y + h; }
};

/// Where the HUD draws the labels of a scene at HUD scale k: one entry per label, none when it is
/// not drawn (behind the camera, outside the scene's viewport or inside `hide`, behind Mars).
/// Above-right of its point (below-left when `below`); a `keep_clear` label whose box would
/// intersect the box of a keep_clear label placed before it moves by whole box heights (down,
/// up, 2 down, 2 up, ... up to 8 times) to the first place clear of them all.
std::vector<std::optional<LabelBox>> place_labels(ImGuiHeadless& ui, const Scene& s, float k, const Viewport* hide);

/// Draws the HUD into the bound framebuffer (ImGui frame begin .. end_and_draw inside); banner
/// replaces the mode table's label of the sample's mode when not empty.
void draw_hud(ImGuiHeadless& ui, const FrameScenes& scenes, const HudInput& in, int width, int height,
              const std::string& banner = "");

}  // namespace marsadcs
