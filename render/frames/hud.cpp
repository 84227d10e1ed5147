// HUD: ImGui draw lists at fixed pixel positions (no windows, so nothing is hidden on frame 1).
#include "render/frames/hud.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/mrp.hpp"
#include "engine/units.hpp"
#include "render/gl/palette.hpp"

namespace marsadcs {

namespace {


ImU32 col(const Rgb& c, float alpha = 1.0f) { return IM_COL32(c.r, c.g, c.b, int(alpha * 255)); }
ImU32 col(const glm::vec4& c) {
  const auto b = [](float v) { return int(std::clamp(v, 0.0f, 1.0f) * 255 + 0.5f); };
  return IM_COL32(b(c.r), b(c.g), b(c.b), b(c.a));
}

// A font at an exact pixel size: the nearest atlas font, scaled, so text keeps to the layout
// (which scales with k) at every frame size.
struct Face {
  ImFont* font;
  float size;  // [px]
};

Face face(ImGuiHeadless& ui, float px) { return {ui.font(int(std::lround(px))), px}; }

// Text with a dark drop shadow so it reads over bright Mars and dark space alike.
void text(ImDrawList* dl, Face f, ImVec2 p, ImU32 c, const char* s) {
  const float d = std::max(1.0f, f.size / 14.0f);
  dl->AddText(f.font, f.size, ImVec2(p.x + d, p.y + d), IM_COL32(0, 0, 0, 200), s);
  dl->AddText(f.font, f.size, p, c, s);
}

ImVec2 text_size(Face f, const char* s) { return f.font->CalcTextSizeA(f.size, 1e9f, 0.0f, s); }

bool inside(const Viewport& v, const glm::vec2& p) {
  return p.x >= v.x && p.x < v.x + v.w && p.y >= v.y && p.y < v.y + v.h;
}

// Scene labels where place_labels puts them.
void draw_labels(ImDrawList* dl, ImGuiHeadless& ui, const Scene& s, float k, const Viewport* hide) {
  const auto boxes = place_labels(ui, s, k, hide);
  for (std::size_t i = 0; i < boxes.size(); ++i)
    if (boxes[i]) {
      const Label& l = s.labels[i];
      text(dl, face(ui, float(l.px) * k), ImVec2(boxes[i]->x, boxes[i]->y), col(l.color), l.text.c_str());
    }
}

// Rings around the craft positions.
void draw_markers(ImDrawList* dl, const Scene& s, float k, const Viewport* hide) {
  for (const Marker& m : s.markers) {
    const auto p = project_to_frame(s, m.pos);
    if (!p || !inside(s.viewport, *p) || (hide && inside(*hide, *p)) || hidden_by_mars(s, m.pos)) continue;
    dl->AddCircle(ImVec2(p->x, p->y), m.radius_px * k + 1.5f * k, IM_COL32(0, 0, 0, 160), 32, 4.0f * k);
    dl->AddCircle(ImVec2(p->x, p->y), m.radius_px * k, col(m.color), 32, 2.5f * k);
  }
}

// Mode timeline strip with ticks, switch marks and the current time.
void draw_timeline(ImDrawList* dl, ImGuiHeadless& ui, const HudInput& in, int width, int height, float k) {
  const float x0 = 24 * k, x1 = width - 24 * k, y0 = height - 46 * k, h = 14 * k;
  const double span = std::max(in.t_end - in.t_begin, 1e-9);
  const auto xt = [&](double t) { return float(x0 + (x1 - x0) * (t - in.t_begin) / span); };
  dl->AddRectFilled(ImVec2(x0 - 8 * k, y0 - 30 * k), ImVec2(x1 + 8 * k, height - 6 * k), IM_COL32(0, 0, 0, 140), 6 * k);
  const Face small = face(ui, 14 * k);
  for (const ModeSpan& m : *in.spans)
    dl->AddRectFilled(ImVec2(xt(m.t0), y0), ImVec2(std::max(xt(m.t1), xt(m.t0) + 1), y0 + h), col(mode_color(m.mode)));
  dl->AddRect(ImVec2(x0, y0), ImVec2(x1, y0 + h), IM_COL32(255, 255, 255, 90));
  // Ticks every 1, 2 or 5 x 10^n s, about 8 over the strip.
  const double raw = span / 8, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 2 ? 2 * mag : raw / mag < 5 ? 5 * mag : 10 * mag;
  char buf[64];
  for (double t = std::ceil(in.t_begin / step) * step; t <= in.t_end + 1e-9; t += step) {
    dl->AddLine(ImVec2(xt(t), y0 + h), ImVec2(xt(t), y0 + h + 4 * k), IM_COL32(220, 220, 220, 200));
    std::snprintf(buf, sizeof buf, "%g", t);
    const ImVec2 sz = text_size(small, buf);
    text(dl, small, ImVec2(xt(t) - sz.x / 2, y0 + h + 4 * k), IM_COL32(210, 210, 210, 255), buf);
  }
  text(dl, small, ImVec2(x1 - text_size(small, "t [s]").x, y0 - 18 * k), IM_COL32(210, 210, 210, 255), "t [s]");
  // Mode legend above the strip.
  float lx = x0;
  text(dl, small, ImVec2(lx, y0 - 19 * k), IM_COL32(210, 210, 210, 255), "mode timeline:");
  lx += text_size(small, "mode timeline:").x + 10 * k;
  for (const ModeInfo& row : mode_table()) {
    dl->AddRectFilled(ImVec2(lx, y0 - 15 * k), ImVec2(lx + 12 * k, y0 - 5 * k), col(mode_color(row.mode)), 2 * k);
    const char* name = row.legend;
    text(dl, small, ImVec2(lx + 16 * k, y0 - 19 * k), IM_COL32(230, 230, 230, 255), name);
    lx += text_size(small, name).x + 30 * k;
  }
  // Current time.
  const float xc = xt(in.sample->t);
  dl->AddLine(ImVec2(xc, y0 - 3 * k), ImVec2(xc, y0 + h + 3 * k), IM_COL32(255, 255, 255, 255), 2.5f * k);
  dl->AddTriangleFilled(ImVec2(xc - 5 * k, y0 - 8 * k), ImVec2(xc + 5 * k, y0 - 8 * k), ImVec2(xc, y0 - 1 * k),
                        IM_COL32(255, 255, 255, 255));
}

constexpr float kPanelX = 16, kPanelY = 14, kPanelW = 330;  // top-left panel at 1280x720 [px]
constexpr float kRow = 24;                                   // a figure row [px]

// Top-left panel: time, mode label, the three figures (and the filter's three with an estimate).
// Returns the panel's bottom edge [px].
float draw_panel(ImDrawList* dl, ImGuiHeadless& ui, const Sample& x, const EstimateSample* est,
                 const EnvironmentSample* env, const std::string& banner, float k) {
  const Face big = face(ui, 24 * k);
  const Face mid = face(ui, 18 * k);
  const float px = kPanelX * k, py = kPanelY * k, w = kPanelW * k;
  const float bottom = py + (168 + (est ? 3 * kRow : 0)) * k;
  dl->AddRectFilled(ImVec2(px - 8 * k, py - 6 * k), ImVec2(px + w, bottom), IM_COL32(0, 0, 0, 150), 8 * k);
  char buf[96];
  std::snprintf(buf, sizeof buf, "t = %.0f s  (%02d:%02d min)", x.t, int(x.t) / 60, int(x.t) % 60);
  text(dl, big, ImVec2(px, py), IM_COL32(255, 255, 255, 255), buf);
  // Mode as a coloured label.
  const char* label = banner.empty() ? mode_info(x.mode).banner : banner.c_str();
  const ImVec2 sz = text_size(mid, label);
  const float ly = py + 34 * k;
  dl->AddRectFilled(ImVec2(px, ly), ImVec2(px + sz.x + 16 * k, ly + sz.y + 8 * k), col(mode_color(x.mode)), 5 * k);
  dl->AddText(mid.font, mid.size, ImVec2(px + 8 * k, ly + 4 * k), IM_COL32(10, 10, 14, 255), label);
  // Mars' shadow: a slate tag right of the mode label (umbra dark, penumbra lighter).
  if (const char* word = env ? hud_shadow_word(env->lit) : ""; *word) {
    const bool umbra = word[0] == 'E';
    const float tx = px + sz.x + 26 * k;
    const ImVec2 tsz = text_size(mid, word);
    dl->AddRectFilled(ImVec2(tx, ly), ImVec2(tx + tsz.x + 16 * k, ly + tsz.y + 8 * k),
                      umbra ? IM_COL32(46, 52, 86, 255) : IM_COL32(118, 124, 160, 255), 5 * k);
    dl->AddRect(ImVec2(tx, ly), ImVec2(tx + tsz.x + 16 * k, ly + tsz.y + 8 * k), IM_COL32(210, 215, 240, 220), 5 * k);
    dl->AddText(mid.font, mid.size, ImVec2(tx + 8 * k, ly + 4 * k), IM_COL32(240, 242, 255, 255), word);
  }
  // Figures.
  const HudFigures f = hud_figures(x);
  const char* names[3] = {"pointing error", "|\xCF\x89 B/R|", "|u|"};  // omega
  char values[3][48];
  std::snprintf(values[0], sizeof values[0], "%.2f deg", f.pointing_error_deg);
  std::snprintf(values[1], sizeof values[1], "%.4f deg/s", f.omega_BR_deg_s);
  std::snprintf(values[2], sizeof values[2], "%.2e N m", f.u_Nm);
  if (!has_attitude(x))
    for (auto& v : values) std::snprintf(v, sizeof v, "no attitude");
  const auto row = [&](int i, const char* name, const char* value, ImU32 c) {
    const float y = ly + 40 * k + i * kRow * k;
    text(dl, mid, ImVec2(px, y), IM_COL32(200, 200, 200, 255), name);
    if (value) text(dl, mid, ImVec2(px + 150 * k, y), c, value);
  };
  for (int i = 0; i < 3; ++i) row(i, names[i], values[i], IM_COL32(255, 255, 255, 255));
  if (est) {
    // Knowledge error and the filter's 3-sigma bound, 3 significant digits.
    const HudEstimateFigures e = hud_estimate_figures(*est);
    char knowledge[48], bound[48];
    std::snprintf(knowledge, sizeof knowledge, "%.3g deg", e.knowledge_deg);
    std::snprintf(bound, sizeof bound, "%.3g deg", e.sigma3_deg);
    row(3, "knowledge error", knowledge, IM_COL32(255, 255, 255, 255));
    row(4, "MEKF 3\xCF\x83 bound", bound, IM_COL32(255, 255, 255, 255));  // sigma
    const float y = ly + 40 * k + 5 * kRow * k;
    text(dl, mid, ImVec2(px, y), IM_COL32(200, 200, 200, 255), "MEKF  tracker:");
    text(dl, mid, ImVec2(px + text_size(mid, "MEKF  tracker: ").x, y),
         e.tracker ? col(palette::star_tracker) : col(palette::blinded), e.tracker ? "ok" : "blind");
  }
  return bottom;
}

// Wheel panel below the top-left one: per wheel a speed bar from -max_speed to +max_speed (like
// a flight display: centre at 0, ticks at +-the unloading start), its rpm, and UNLOADING while the
// thrusters unload.
void draw_wheel_panel(ImDrawList* dl, ImGuiHeadless& ui, const HudInput& in, float top, float k) {
  const Face mid = face(ui, 16 * k), small = face(ui, 14 * k);
  const float px = kPanelX * k, w = kPanelW * k, rh = 20 * k;
  const std::vector<HudWheelBar> bars = hud_wheel_bars(*in.wheels, *in.wheel_model, in.momentum);
  const float y0 = top + 10 * k, bottom = y0 + (30 + 20 * float(bars.size())) * k;
  dl->AddRectFilled(ImVec2(px - 8 * k, y0), ImVec2(px + w, bottom), IM_COL32(0, 0, 0, 150), 8 * k);
  char buf[64];
  std::snprintf(buf, sizeof buf, "wheels [rpm]  limit \xC2\xB1%.0f", in.wheel_model->max_speed / kRadPerSecPerRpm);
  text(dl, small, ImVec2(px, y0 + 6 * k), IM_COL32(210, 210, 210, 255), buf);
  if (in.wheels->unloading) {
    const char* tag = "UNLOADING";
    const ImVec2 sz = text_size(small, tag);
    const ImVec2 a(px + w - sz.x - 18 * k, y0 + 4 * k);
    dl->AddRectFilled(a, ImVec2(a.x + sz.x + 10 * k, a.y + sz.y + 4 * k), col(palette::lmo_orbit), 4 * k);
    dl->AddText(small.font, small.size, ImVec2(a.x + 5 * k, a.y + 2 * k), IM_COL32(10, 10, 14, 255), tag);
  }
  const float bx0 = px + 40 * k, bx1 = px + w - 86 * k, bc = 0.5f * (bx0 + bx1), half = 0.5f * (bx1 - bx0);
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const HudWheelBar& b = bars[i];
    const float y = y0 + 28 * k + float(i) * rh, by0 = y + 4 * k, by1 = y + 14 * k;
    std::snprintf(buf, sizeof buf, "w%zu", i + 1);
    text(dl, mid, ImVec2(px, y), col(palette::wheels[i % palette::wheels.size()]), buf);
    dl->AddRectFilled(ImVec2(bx0, by0), ImVec2(bx1, by1), IM_COL32(60, 60, 66, 220));
    const float xf = bc + half * float(b.fraction);
    dl->AddRectFilled(ImVec2(std::min(bc, xf), by0), ImVec2(std::max(bc, xf), by1),
                      b.alarm ? col(palette::blinded) : col(palette::wheel_ok));
    if (in.momentum)
      for (float sgn : {-1.0f, 1.0f}) {
        const float xs = bc + sgn * half * float(in.momentum->start);
        dl->AddLine(ImVec2(xs, by0 - 2 * k), ImVec2(xs, by1 + 2 * k), IM_COL32(255, 214, 102, 230), 1.5f * k);
      }
    dl->AddLine(ImVec2(bc, by0 - 3 * k), ImVec2(bc, by1 + 3 * k), IM_COL32(230, 230, 230, 255), 1.5f * k);
    dl->AddRect(ImVec2(bx0, by0), ImVec2(bx1, by1), IM_COL32(200, 200, 200, 160));
    std::snprintf(buf, sizeof buf, "%.0f", b.rpm);
    const ImVec2 sz = text_size(mid, buf);
    text(dl, mid, ImVec2(px + w - 12 * k - sz.x, y), b.alarm ? col(palette::blinded) : IM_COL32(255, 255, 255, 255), buf);
  }
}

// Overview legend (bottom left, above the timeline).
void draw_legend(ImDrawList* dl, ImGuiHeadless& ui, int width, int height, float k, bool environment) {
  const Face small = face(ui, 14 * k);
  const float x = width - 330 * k;
  float y = height - (environment ? 168 : 150) * k;
  const auto entry = [&](ImU32 c, bool dashed, const char* s) {
    if (dashed) {
      for (int d = 0; d < 3; ++d)
        dl->AddLine(ImVec2(x + d * 9 * k, y + 8 * k), ImVec2(x + d * 9 * k + 5 * k, y + 8 * k), c, 2 * k);
    } else {
      dl->AddLine(ImVec2(x, y + 8 * k), ImVec2(x + 24 * k, y + 8 * k), c, 3 * k);
    }
    text(dl, small, ImVec2(x + 32 * k, y), IM_COL32(220, 220, 220, 255), s);
    y += 18 * k;
  };
  entry(col(palette::lmo_orbit), false, "LMO orbit, travelled arc coloured by mode");
  entry(col(palette::gmo_orbit), false, "GMO orbit");
  if (!environment) {
    entry(IM_COL32(200, 200, 200, 255), true, "dashed: eclipse half-space r\xE2\x82\x82 \xE2\x89\xA4 0");
    entry(col(palette::sunlight), false, "Sun direction n\xE2\x82\x82");
    return;
  }
  // The run's Sun (sun_N) and Mars' umbra (translucent slate, as drawn).
  entry(IM_COL32(200, 200, 200, 255), true, "dashed: night half-space r \xC2\xB7 s \xE2\x89\xA4 0");
  entry(col(palette::sunlight), false, "Sun direction s (the run's sun_N)");
  dl->AddRectFilled(ImVec2(x, y + 3 * k), ImVec2(x + 24 * k, y + 13 * k), col(palette::umbra), 2 * k);
  text(dl, small, ImVec2(x + 32 * k, y), IM_COL32(220, 220, 220, 255), "Mars' umbra (craft dark in it)");
}

}  // namespace

std::vector<std::optional<LabelBox>> place_labels(ImGuiHeadless& ui, const Scene& s, float k, const Viewport* hide) {
  std::vector<std::optional<LabelBox>> out(s.labels.size());
  std::vector<LabelBox> clear;  // keep_clear boxes placed so far
  const auto free = [&](const LabelBox& b) {
    return std::none_of(clear.begin(), clear.end(), [&](const LabelBox& c) { return b.intersects(c); });
  };
  for (std::size_t i = 0; i < s.labels.size(); ++i) {
    const Label& l = s.labels[i];
    const auto p = project_to_frame(s, l.pos);
    if (!p || !inside(s.viewport, *p) || (hide && inside(*hide, *p)) || hidden_by_mars(s, l.pos)) continue;
    const Face f = face(ui, float(l.px) * k);
    const ImVec2 sz = text_size(f, l.text.c_str());
    LabelBox b = l.below ? LabelBox{p->x - sz.x - 4 * k, p->y + 2 * k, sz.x, sz.y}
                         : LabelBox{p->x + 6 * k, p->y - f.size - 2 * k, sz.x, sz.y};
    if (l.keep_clear) {
      const float y0 = b.y;
      for (int n = 1; n <= 8 && !free(b); ++n) b.y = y0 + float(n % 2 ? (n + 1) / 2 : -(n / 2)) * sz.y;
      if (!free(b)) b.y = y0;  // nowhere clear: where it was
      clear.push_back(b);
    }
    out[i] = b;
  }
  return out;
}

float hud_scale(int width, int height) {
  return std::max(0.6f, std::min(float(height) / 720.0f, float(width) / 1280.0f));
}

HudFigures hud_figures(const Sample& x) {
  return {mrp_angle(x.sigma_BR) * kRadToDeg, x.omega_BR_B.norm() * kRadToDeg, x.u_B.norm()};
}

const char* hud_shadow_word(double lit) {
  if (!std::isfinite(lit) || lit >= 1.0) return "";
  return lit <= 0.0 ? "ECLIPSE" : "PENUMBRA";
}

HudEstimateFigures hud_estimate_figures(const EstimateSample& e) {
  return {e.knowledge_B.norm() * kRadToDeg, e.sigma3.norm() * kRadToDeg, e.star_tracker};
}

std::vector<HudWheelBar> hud_wheel_bars(const WheelSample& w, const Wheels& model, const MomentumUnloading* momentum) {
  std::vector<HudWheelBar> bars;
  for (int i = 0; i < w.Omega.size(); ++i) {
    // The engine's start comparison (unloading_active): |Omega_i| >= start max_speed, in rad/s.
    const double a = std::abs(w.Omega[i]);
    const bool alarm = a >= model.max_speed || (momentum && a >= momentum->start * model.max_speed);
    bars.push_back({w.Omega[i] / kRadPerSecPerRpm, std::clamp(w.Omega[i] / model.max_speed, -1.0, 1.0), alarm});
  }
  return bars;
}

void draw_hud(ImGuiHeadless& ui, const FrameScenes& scenes, const HudInput& in, int width, int height,
              const std::string& banner) {
  // Layout designed at 1280x720 and scaled with the frame, but never below 0.6 (text of 8.4 px
  // and more): smaller frames get a relatively larger HUD rather than unreadable text.
  const float k = hud_scale(width, height);
  ui.begin(width, height);
  ImDrawList* dl = ImGui::GetForegroundDrawList();
  draw_markers(dl, scenes.overview, k, &scenes.closeup.viewport);
  draw_labels(dl, ui, scenes.overview, k, &scenes.closeup.viewport);
  draw_labels(dl, ui, scenes.closeup, k, nullptr);
  // Inset frame and caption.
  const Viewport& v = scenes.closeup.viewport;
  dl->AddRect(ImVec2(v.x - 1, v.y - 1), ImVec2(v.x + v.w + 1, v.y + v.h + 1), IM_COL32(230, 230, 230, 200), 0, 0, 2 * k);
  const Face small = face(ui, 14 * k);
  // The full caption where the inset is wide enough for it, a short one otherwise.
  const char* cap = "close-up following the LMO nanosat:  b solid,  r (reference) dashed";
  if (text_size(small, cap).x > float(v.w) - 12 * k) cap = "close-up:  b solid,  r dashed";
  dl->AddRectFilled(ImVec2(v.x, v.y + v.h - 20 * k), ImVec2(v.x + v.w, v.y + v.h), IM_COL32(0, 0, 0, 150));
  text(dl, small, ImVec2(v.x + 6 * k, v.y + v.h - 18 * k), IM_COL32(230, 230, 230, 255), cap);
  const float panel_bottom = draw_panel(dl, ui, *in.sample, in.estimate, in.environment, banner, k);
  if (in.wheels && in.wheel_model) draw_wheel_panel(dl, ui, in, panel_bottom, k);
  draw_legend(dl, ui, width, height, k, in.environment != nullptr);
  draw_timeline(dl, ui, in, width, height, k);
  ui.end_and_draw();
}

}  // namespace marsadcs
