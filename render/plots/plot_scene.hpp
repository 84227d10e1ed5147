#pragma once
/// Figure -> scene: lays out every panel (title, legend row, tick labels, axis labels, plot
/// area), maps data to pixels with plot_axis.hpp, decimates long series (plot_decimate.hpp) and
/// emits an ordered list of pixel-space primitives: filled rectangles, polylines and text runs.
/// No GL: the scene is testable as data, and plot_draw.hpp rasterises it in one pass.
/// Coordinates are pixels with (0, 0) at the top-left corner of the image.
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "render/plots/plot_model.hpp"

namespace marsadcs {

struct Vec2f {
  float x = 0, y = 0;
};

struct RectF {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool contains(float x, float y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

/// Filled axis-aligned rectangle, clipped to `clip`.
struct SceneFill {
  RectF rect;
  Rgba color;
  RectF clip;
};

/// Antialiased polyline of `width` pixels, clipped to `clip`.
struct ScenePath {
  std::vector<Vec2f> points;
  Rgba color;
  float width = 1.0f;
  RectF clip;
};

/// One run of text at font size px. pos is the top-left corner of the unrotated text box; a
/// vertical run is turned 90 degrees counter-clockwise about pos, so it reads bottom to top
/// with pos at its lower-left corner.
struct SceneText {
  Vec2f pos;
  std::string text;  // UTF-8, no markup
  int px = 18;
  Rgba color;
  bool vertical = false;
};

using SceneItem = std::variant<SceneFill, ScenePath, SceneText>;

/// Where each panel's plot area lies and how it maps data to pixels (for tests and overlays).
struct PanelGeometry {
  RectF plot;
  AxisMap x, y;
};

struct PlotScene {
  int width = 0, height = 0;
  Rgba background;
  std::vector<SceneItem> items;  // in drawing order
  std::vector<PanelGeometry> panels;
};

/// Width in pixels of a UTF-8 run (no markup) at font size px.
using TextWidth = std::function<float(const std::string& utf8, int px)>;

/// Estimate for DejaVu Sans without a font atlas: 0.6 px per code point (its mean advance is
/// about 0.55 to 0.62 em for mixed text and digits).
float approx_text_width(const std::string& utf8, int px);

/// A run of markup text: "_{...}" subscript (level -1), "^{...}" superscript (level +1).
struct TextRun {
  std::string text;
  int level = 0;
};
std::vector<TextRun> parse_markup(const std::string& markup);
/// The text with the markup removed (for searching a scene).
std::string plain_text(const std::string& markup);

/// Lays out and maps the figure. measure gives text widths (the real font's when drawing).
PlotScene build_scene(const Figure& fig, const TextWidth& measure = approx_text_width);

}  // namespace marsadcs
