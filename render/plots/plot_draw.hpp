#pragma once
/// Rasterises plot scenes (plot_scene.hpp) headless: one pass of Dear ImGui draw lists
/// (AddRectFilled, antialiased AddPolyline, AddText) into the OSMesa context of gl_context.hpp,
/// read back as an Image. Text is DejaVu Sans with Latin, Greek and math-sign glyphs at 14, 18,
/// 24 and 32 px; scenes are laid out with the same font's metrics, so text boxes are exact.
#include <memory>

#include "render/gl/image.hpp"
#include "render/plots/plot_scene.hpp"

namespace marsadcs {

class PlotRenderer {
 public:
  /// Creates the GL context and the ImGui font atlas; std::runtime_error when either fails.
  PlotRenderer();
  ~PlotRenderer();
  PlotRenderer(const PlotRenderer&) = delete;
  PlotRenderer& operator=(const PlotRenderer&) = delete;

  /// Width of a text run in the plot font at px (nearest atlas size, scaled to px).
  float text_width(const std::string& utf8, int px) const;
  /// build_scene with this renderer's text metrics.
  PlotScene layout(const Figure& fig) const;
  /// Draws a scene into a fresh image of its size.
  Image draw(const PlotScene& scene);
  /// layout + draw.
  Image render(const Figure& fig) { return draw(layout(fig)); }
  /// "GL_RENDERER / GL_VERSION" of the context.
  std::string renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace marsadcs
