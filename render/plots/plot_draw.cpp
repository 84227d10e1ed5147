#include "render/plots/plot_draw.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <variant>

#include "render/gl/gl_context.hpp"
#include "render/gl/imgui_headless.hpp"
#include "render/gl/third_party/imgui_impl_opengl3.h"

namespace marsadcs {

namespace {

constexpr int kPlotFontSizes[4] = {14, 18, 24, 32};  // [px]
// Latin-1, Greek, dashes and quotes, minus sign and other math operators.
const ImWchar kGlyphRanges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2010, 0x2027,
                                0x2200, 0x22FF, 0};

ImU32 im_color(Rgba c) { return IM_COL32(c.r, c.g, c.b, c.a); }

// Largest polyline handed to ImGui at once (keeps 16-bit indices of one primitive in range).
constexpr std::size_t kChunk = 4000;

}  // namespace

struct PlotRenderer::Impl {
  // No MSAA: ImGui antialiases lines and text itself.
  GlContext gl{64, 64, 0};
  ImGuiHeadless imgui;
  ImFont* fonts[4] = {};

  Impl() {
    // The plot fonts go into the same atlas, with Greek and math glyphs; rebuild the texture
    // when the backend has already uploaded it.
    ImGuiIO& io = ImGui::GetIO();
    for (int i = 0; i < 4; ++i) {
      fonts[i] = io.Fonts->AddFontFromFileTTF(kDejaVuSansPath, float(kPlotFontSizes[i]), nullptr,
                                              kGlyphRanges);
      if (!fonts[i]) throw std::runtime_error(std::string(kDejaVuSansPath) + ": cannot load the plot font");
    }
    io.Fonts->Build();
    if (io.Fonts->TexID) {
      ImGui_ImplOpenGL3_DestroyFontsTexture();
      ImGui_ImplOpenGL3_CreateFontsTexture();
    }
  }

  ImFont* font(int px) const {
    int best = 0;
    for (int i = 1; i < 4; ++i)
      if (std::abs(kPlotFontSizes[i] - px) < std::abs(kPlotFontSizes[best] - px)) best = i;
    return fonts[best];
  }
};

PlotRenderer::PlotRenderer() : impl_(std::make_unique<Impl>()) {}
PlotRenderer::~PlotRenderer() = default;

std::string PlotRenderer::renderer() const { return impl_->gl.renderer(); }

float PlotRenderer::text_width(const std::string& utf8, int px) const {
  const char* b = utf8.c_str();
  return impl_->font(px)->CalcTextSizeA(float(px), 1e9f, 0.0f, b, b + utf8.size()).x;
}

PlotScene PlotRenderer::layout(const Figure& fig) const {
  return build_scene(fig, [this](const std::string& s, int px) { return text_width(s, px); });
}

Image PlotRenderer::draw(const PlotScene& scene) {
  Impl& m = *impl_;
  if (m.gl.width() != scene.width || m.gl.height() != scene.height)
    m.gl.resize(scene.width, scene.height);
  m.gl.bind();
  m.imgui.begin(scene.width, scene.height);
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  auto push_clip = [&](const RectF& r) { dl->PushClipRect({r.x0, r.y0}, {r.x1, r.y1}, false); };

  // One visit per item, in scene order.
  for (const SceneItem& item : scene.items) {
    if (const auto* f = std::get_if<SceneFill>(&item)) {
      push_clip(f->clip);
      dl->AddRectFilled({f->rect.x0, f->rect.y0}, {f->rect.x1, f->rect.y1}, im_color(f->color));
      dl->PopClipRect();
    } else if (const auto* p = std::get_if<ScenePath>(&item)) {
      push_clip(p->clip);
      const auto* pts = reinterpret_cast<const ImVec2*>(p->points.data());
      // Long lines in overlapping chunks so one primitive never outgrows 16-bit indices.
      for (std::size_t i = 0; i + 1 < p->points.size(); i += kChunk) {
        const std::size_t n = std::min(kChunk + 1, p->points.size() - i);
        dl->AddPolyline(pts + i, static_cast<int>(n), im_color(p->color), ImDrawFlags_None, p->width);
      }
      dl->PopClipRect();
    } else if (const auto* t = std::get_if<SceneText>(&item)) {
      ImFont* font = m.font(t->px);
      if (!t->vertical) {
        dl->AddText(font, float(t->px), {t->pos.x, t->pos.y}, im_color(t->color), t->text.c_str());
        continue;
      }
      // Vertical text: lay it out horizontally unclipped, then turn its vertices 90 degrees
      // counter-clockwise about pos: (x, y) -> (pos.x + (y - pos.y), pos.y - (x - pos.x)).
      dl->PushClipRect({-1e5f, -1e5f}, {1e5f, 1e5f}, false);
      const int v0 = dl->VtxBuffer.Size;
      dl->AddText(font, float(t->px), {t->pos.x, t->pos.y}, im_color(t->color), t->text.c_str());
      for (int v = v0; v < dl->VtxBuffer.Size; ++v) {
        ImVec2& q = dl->VtxBuffer[v].pos;
        q = {t->pos.x + (q.y - t->pos.y), t->pos.y - (q.x - t->pos.x)};
      }
      dl->PopClipRect();
    }
  }
  m.imgui.end_and_draw();
  return m.gl.read();
}

}  // namespace marsadcs
