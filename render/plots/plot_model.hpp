#pragma once
/// The plot model: what a figure shows, as plain data (no GL, no ImGui). A Figure is a grid of
/// Panels; a Panel has two axes, line series, shaded x-intervals (e.g. one per pointing mode),
/// vertical event markers, filled bars (the mode timeline) and a legend. plot_scene.hpp turns a
/// Figure into pixels-space primitives; plot_draw.hpp rasterises them.
///
/// Text uses a small markup for labels: "_{...}" is a subscript and "^{...}" a superscript,
/// e.g. "\u03c3_{B/N,1}" or "10^{-3}". Text is UTF-8 (DejaVu Sans: Latin, Greek, math signs).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "render/plots/plot_axis.hpp"

namespace marsadcs {

/// sRGB 8-bit colour with alpha (255 = opaque).
struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

/// One line: points (x[i], y[i]) joined in order, x ascending.
struct Series {
  std::string label;  // legend text (markup); empty = not in the legend
  std::vector<double> x, y;
  Rgba color;
  float width = 2.0f;  // [px] at the figure's base size
  bool markers = false;  // a dot of `width` x 2 px per point instead of a line (scatter plots)
};

/// A shaded interval x0..x1 over the whole height of the plot (e.g. a pointing mode).
struct Band {
  double x0 = 0, x1 = 0;
  Rgba color;          // drawn with its own alpha
  std::string label;   // legend entry (one per distinct label); empty = none
};

/// A vertical marker line at x (e.g. a mode switch), dashed, with an optional label at the top.
struct EventMarker {
  double x = 0;
  std::string label;
  Rgba color{60, 60, 60, 200};
};

/// A filled rectangle in data coordinates (the mode timeline's bars).
struct Bar {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  Rgba color;
  std::string label;   // legend entry (one per distinct label); empty = none
};

/// One legend entry: a line swatch, a filled patch or a dashed line, and its text (markup).
struct LegendItem {
  enum Kind { line, patch, dash } kind = line;
  Rgba color;
  std::string label;
  float width = 2.0f;  // [px] of a line swatch
};

struct AxisSpec {
  std::string label;                    // with the unit, e.g. "t [s]"
  ScaleKind scale = ScaleKind::linear;
  std::optional<AxisRange> range;       // fixed range; otherwise from the data
  double margin = 0.05;                 // linear auto range: fraction of the span added per side
  int max_decades = 8;                  // log auto range: at most this many decades
  /// Categorical axis: ticks at these values with these labels instead of numbers.
  std::vector<std::pair<double, std::string>> categories;
};

struct Panel {
  std::string title;
  AxisSpec x, y;
  std::vector<Series> series;
  std::vector<Band> bands;
  std::vector<EventMarker> markers;
  std::string marker_legend;  // legend text for the markers (e.g. "mode switch"); empty = none
  std::vector<Bar> bars;
  bool legend = true;
};

/// Sizes and colours of a figure (pixels at the figure's size).
struct PlotStyle {
  int title_px = 24, label_px = 18, tick_px = 18, legend_px = 18, small_px = 14;
  Rgba background{255, 255, 255, 255};
  Rgba text{20, 20, 20, 255};
  Rgba frame{60, 60, 60, 255};
  Rgba grid{0, 0, 0, 34};         // translucent, so it reads the same over mode shading
  Rgba minor_grid{0, 0, 0, 14};
  float tick_length = 6.0f;   // [px], outward
  float pad = 10.0f;          // [px] between blocks
};

struct Figure {
  int width = 1200, height = 700;   // [px]
  std::string title;                // figure title above the grid (empty = none)
  std::vector<LegendItem> legend;   // shared legend under the title (e.g. the mode colours)
  int cols = 1;                     // panels fill rows of `cols`
  std::vector<Panel> panels;
  PlotStyle style;
};

}  // namespace marsadcs
