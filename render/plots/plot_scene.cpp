#include "render/plots/plot_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "render/plots/plot_decimate.hpp"

namespace marsadcs {

namespace {

constexpr float kSubShift = 0.45f;   // subscript top below the line top [em]
constexpr float kSupShift = -0.15f;  // superscript top above the line top [em]

// Font size of a run at markup level (sub/superscripts at three quarters).
int run_px(int px, int level) {
  return level == 0 ? px : std::max(10, static_cast<int>(std::lround(px * 0.75)));
}

// Number of UTF-8 code points.
std::size_t code_points(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s)
    if ((c & 0xC0) != 0x80) ++n;
  return n;
}

float round_px(double v) { return static_cast<float>(std::round(v)); }

// Emits primitives into a scene; text is measured with the caller's font metrics.
struct Writer {
  PlotScene& scene;
  const TextWidth& measure;
  RectF full;

  float width_of(const std::string& markup, int px) const {
    float w = 0;
    for (const auto& r : parse_markup(markup)) w += measure(r.text, run_px(px, r.level));
    return w;
  }

  // Text box aligned at (ax, ay): halign along the reading direction, valign across it
  // (0 = start/top, 0.5 = centre, 1 = end/bottom).
  void text(const std::string& markup, float ax, float ay, int px, Rgba color, float halign,
            float valign, bool vertical = false) {
    const float w = width_of(markup, px);
    float along = 0;
    for (const auto& r : parse_markup(markup)) {
      const int rpx = run_px(px, r.level);
      const float across = r.level > 0 ? kSupShift * px : r.level < 0 ? kSubShift * px : 0.0f;
      SceneText t{{}, r.text, rpx, color, vertical};
      if (vertical)
        t.pos = {round_px(ax - valign * px + across), round_px(ay + halign * w - along)};
      else
        t.pos = {round_px(ax - halign * w + along), round_px(ay - valign * px + across)};
      scene.items.push_back(std::move(t));
      along += measure(r.text, rpx);
    }
  }

  void fill(RectF r, Rgba c, RectF clip) { scene.items.push_back(SceneFill{r, c, clip}); }

  void line(Vec2f a, Vec2f b, Rgba c, float width, RectF clip) {
    scene.items.push_back(ScenePath{{a, b}, c, width, clip});
  }

  // Dashed segment a -> b: `on` pixels drawn, `off` skipped.
  void dashed(Vec2f a, Vec2f b, Rgba c, float width, RectF clip, float on = 7, float off = 5) {
    const float dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
    if (!(len > 0)) return;
    for (float s = 0; s < len; s += on + off) {
      const float e = std::min(len, s + on);
      line({a.x + dx * s / len, a.y + dy * s / len}, {a.x + dx * e / len, a.y + dy * e / len}, c,
           width, clip);
    }
  }
};

// Major ticks of one axis with their labels (markup), minor ticks and the common exponent.
struct AxisTicks {
  std::vector<double> major, minor;
  std::vector<std::string> labels;
  int exponent = 0;
};

AxisTicks make_ticks(const AxisSpec& spec, AxisRange r, int target) {
  AxisTicks t;
  if (!spec.categories.empty()) {
    for (const auto& [v, name] : spec.categories)
      if (v >= r.lo && v <= r.hi) {
        t.major.push_back(v);
        t.labels.push_back(name);
      }
  } else if (spec.scale == ScaleKind::log10) {
    const LogTicks lt = log_ticks(r, target + 2);
    t.major = lt.major;
    t.minor = lt.minor;
    for (int k : lt.exponents) t.labels.push_back("10^{" + with_minus_sign(std::to_string(k)) + "}");
  } else {
    const LinearTicks lt = linear_ticks(r, target);
    const TickLabels tl = linear_tick_labels(lt);
    t.major = lt.values;
    t.labels = tl.text;
    t.exponent = tl.exponent;
  }
  return t;
}

// Range of one axis: fixed, categorical, or from the finite data values.
AxisRange axis_range(const AxisSpec& spec, const std::vector<double>& values) {
  if (spec.range) return *spec.range;
  if (spec.scale == ScaleKind::log10) return log_range(values, spec.max_decades);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  for (const auto& c : spec.categories) {
    lo = std::min(lo, c.first - 0.5);
    hi = std::max(hi, c.first + 0.5);
  }
  return linear_range(lo, hi, spec.categories.empty() ? spec.margin : 0.0);
}

std::vector<LegendItem> legend_entries(const Panel& p) {
  std::vector<LegendItem> out;
  auto add_once = [&](LegendItem e) {
    if (e.label.empty()) return;
    for (const auto& o : out)
      if (o.label == e.label && o.kind == e.kind) return;
    out.push_back(std::move(e));
  };
  for (const auto& s : p.series) add_once({LegendItem::line, s.color, s.label, s.width});
  for (const auto& b : p.bands) add_once({LegendItem::patch, b.color, b.label});
  for (const auto& b : p.bars) add_once({LegendItem::patch, b.color, b.label});
  if (!p.markers.empty()) add_once({LegendItem::dash, p.markers.front().color, p.marker_legend});
  return out;
}

// Legend geometry in units of the legend font size: swatch length, swatch-text gap, entry gap.
constexpr float kSwatchEm = 1.45f, kSwatchGapEm = 0.35f, kEntryGapEm = 1.1f;

// Legend entries broken into rows no wider than `avail` pixels.
struct LegendRows {
  std::vector<std::vector<std::size_t>> rows;
  std::vector<float> width;
  float row_h = 0;
  float height() const { return rows.size() * row_h; }
};

LegendRows legend_rows(const Writer& w, const std::vector<LegendItem>& items, int px, float avail) {
  LegendRows l;
  l.row_h = px + 8.0f;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const float ew = (kSwatchEm + kSwatchGapEm) * px + w.width_of(items[i].label, px);
    if (l.rows.empty() || l.width.back() + kEntryGapEm * px + ew > avail) {
      l.rows.push_back({});
      l.width.push_back(-kEntryGapEm * px);
    }
    l.rows.back().push_back(i);
    l.width.back() += kEntryGapEm * px + ew;
  }
  return l;
}

// Draws the rows from `top`, each aligned at x_anchor (halign 0 left, 0.5 centre, 1 right).
void draw_legend(Writer& w, const std::vector<LegendItem>& items, const LegendRows& l, int px,
                 Rgba text, float x_anchor, float halign, float top) {
  for (std::size_t r = 0; r < l.rows.size(); ++r) {
    float x = x_anchor - halign * l.width[r];
    const float sw = kSwatchEm * px, half = 0.4f * px;
    const float yc = top + r * l.row_h + 0.5f * l.row_h;
    for (std::size_t i : l.rows[r]) {
      const LegendItem& e = items[i];
      if (e.kind == LegendItem::patch)
        w.fill({x + 0.2f * sw, yc - half, x + 0.8f * sw, yc + half}, e.color, w.full);
      else if (e.kind == LegendItem::dash)
        w.dashed({x, yc}, {x + sw, yc}, e.color, 1.5f, w.full, 0.3f * sw, 0.2f * sw);
      else
        w.line({x, yc}, {x + sw, yc}, e.color, std::max(2.0f, e.width), w.full);
      x += sw + kSwatchGapEm * px;
      w.text(e.label, x, yc, px, text, 0.0f, 0.5f);
      x += w.width_of(e.label, px) + kEntryGapEm * px;
    }
  }
}

// Lays out one panel in its cell and emits it; the plot area starts at least min_inset
// pixels right of the cell (to align the panels of one grid column).
void layout_panel(Writer& w, const Panel& p, RectF cell, const PlotStyle& st, float min_inset,
                  PanelGeometry& geo) {
  // Data ranges and ticks (tick counts from the cell size).
  std::vector<double> xs, ys;
  for (const auto& s : p.series) {
    xs.insert(xs.end(), s.x.begin(), s.x.end());
    ys.insert(ys.end(), s.y.begin(), s.y.end());
  }
  for (const auto& b : p.bars) {
    xs.insert(xs.end(), {b.x0, b.x1});
    ys.insert(ys.end(), {b.y0, b.y1});
  }
  const AxisRange xr = axis_range(p.x, xs), yr = axis_range(p.y, ys);
  const float cw = cell.x1 - cell.x0, ch = cell.y1 - cell.y0;
  const AxisTicks xt = make_ticks(p.x, xr, std::clamp(static_cast<int>(cw / 110), 3, 10));
  const AxisTicks yt = make_ticks(p.y, yr, std::clamp(static_cast<int>(ch / 60), 3, 8));

  // Horizontal layout: y label | y tick labels | ticks | plot | room for the last x label.
  float ytick_w = 0, xtick_half = 0;
  for (const auto& l : yt.labels) ytick_w = std::max(ytick_w, w.width_of(l, st.tick_px));
  for (const auto& l : xt.labels) xtick_half = std::max(xtick_half, 0.5f * w.width_of(l, st.tick_px));
  RectF plot;
  const float ylabel_w = p.y.label.empty() ? 0.0f : st.label_px * 1.3f + st.pad * 0.5f;
  plot.x0 = round_px(cell.x0 + std::max(min_inset, st.pad + ylabel_w + ytick_w + st.tick_length + 5));
  plot.x1 = round_px(cell.x1 - std::max(st.pad * 2, xtick_half + 4));

  // Vertical layout: title, legend rows, marker labels, plot, x tick labels, x label.
  float top = cell.y0 + st.pad;
  const float title_top = top;
  if (!p.title.empty()) top += st.title_px + st.pad * 0.6f;
  const std::vector<LegendItem> entries = p.legend ? legend_entries(p) : std::vector<LegendItem>{};
  const std::string exponent_text =
      yt.exponent != 0 ? "\u00d710^{" + with_minus_sign(std::to_string(yt.exponent)) + "}" : "";
  const float exponent_w = exponent_text.empty() ? 0 : w.width_of(exponent_text, st.tick_px) + st.pad * 2;
  // Legend rows right-aligned to the plot, wrapping when too wide; the exponent sits at left.
  const LegendRows legend =
      legend_rows(w, entries, st.legend_px, std::max(50.0f, plot.x1 - plot.x0 - exponent_w));
  const float legend_top = top;
  top += std::max(legend.height(), exponent_text.empty() ? 0.0f : st.legend_px + 8.0f);
  bool marker_labels = false;
  for (const auto& m : p.markers) marker_labels |= !m.label.empty();
  if (marker_labels) top += st.small_px + 6;
  plot.y0 = round_px(top + 2);
  const float xlabel_h = p.x.label.empty() ? 0.0f : st.label_px * 1.3f + 2;
  plot.y1 = round_px(cell.y1 - st.pad - xlabel_h - st.tick_px - st.tick_length - 6);
  if (plot.y1 < plot.y0 + 10) plot.y1 = plot.y0 + 10;
  if (plot.x1 < plot.x0 + 10) plot.x1 = plot.x0 + 10;

  // Data -> pixel maps (y grows upwards on screen).
  geo.plot = plot;
  geo.x = AxisMap{p.x.scale, xr, plot.x0, plot.x1};
  geo.y = AxisMap{p.y.scale, yr, plot.y1, plot.y0};
  const AxisMap &mx = geo.x, &my = geo.y;
  auto X = [&](double v) { return static_cast<float>(mx.to_px(v)); };
  auto Y = [&](double v) { return static_cast<float>(my.to_px(v)); };

  // Shaded intervals under everything else.
  for (const auto& b : p.bands) w.fill({X(b.x0), plot.y0, X(b.x1), plot.y1}, b.color, plot);

  // Light grid at the major ticks (lighter at log minor ticks); lines on pixel centres.
  // Minor grid only where decades are tall enough (120 px) not to crowd the plot.
  if (!yt.minor.empty() && std::fabs(Y(10 * yr.lo) - Y(yr.lo)) >= 120)
    for (double v : yt.minor) w.line({plot.x0, round_px(Y(v)) + 0.5f}, {plot.x1, round_px(Y(v)) + 0.5f}, st.minor_grid, 1, plot);
  for (double v : xt.major) w.line({round_px(X(v)) + 0.5f, plot.y0}, {round_px(X(v)) + 0.5f, plot.y1}, st.grid, 1, plot);
  for (double v : yt.major) w.line({plot.x0, round_px(Y(v)) + 0.5f}, {plot.x1, round_px(Y(v)) + 0.5f}, st.grid, 1, plot);

  // Opaque bars above the grid.
  for (const auto& b : p.bars)
    w.fill({X(b.x0), std::min(Y(b.y0), Y(b.y1)), X(b.x1), std::max(Y(b.y0), Y(b.y1))}, b.color, plot);

  // Series: map, decimate per pixel column, one polyline each.
  std::vector<double> px, py;
  for (const auto& s : p.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    px.resize(n);
    py.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      px[i] = mx.to_px(s.x[i]);
      py[i] = my.to_px(s.y[i]);
    }
    if (s.markers) {
      const float r = s.width;
      for (std::size_t i = 0; i < n; ++i) {
        const float x = static_cast<float>(px[i]), y = static_cast<float>(py[i]);
        w.fill({x - r, y - r, x + r, y + r}, s.color, plot);
      }
      continue;
    }
    ScenePath path{{}, s.color, s.width, plot};
    for (std::size_t i : decimate_minmax(px, py))
      path.points.push_back({static_cast<float>(px[i]), static_cast<float>(py[i])});
    // A single point still shows, as a short dash centred on it.
    if (path.points.size() == 1) {
      const Vec2f q = path.points[0];
      path.points = {{q.x - 4, q.y}, {q.x + 4, q.y}};
    }
    if (!path.points.empty()) w.scene.items.push_back(std::move(path));
  }

  // Event markers: dashed vertical lines, optional labels above the plot.
  for (const auto& m : p.markers) {
    const float x = round_px(X(m.x)) + 0.5f;
    if (x < plot.x0 || x > plot.x1) continue;
    w.dashed({x, plot.y0}, {x, plot.y1}, m.color, 1.5f, plot);
    if (!m.label.empty()) w.text(m.label, x, plot.y0 - 3, st.small_px, st.text, 0.5f, 1.0f);
  }

  // Frame, tick marks and tick labels.
  const RectF& all = w.full;
  const float fx0 = plot.x0 + 0.5f, fy0 = plot.y0 + 0.5f, fx1 = plot.x1 - 0.5f, fy1 = plot.y1 - 0.5f;
  w.scene.items.push_back(ScenePath{{{fx0, fy0}, {fx1, fy0}, {fx1, fy1}, {fx0, fy1}, {fx0, fy0}}, st.frame, 1, all});
  for (std::size_t i = 0; i < xt.major.size(); ++i) {
    const float x = round_px(X(xt.major[i])) + 0.5f;
    w.line({x, plot.y1}, {x, plot.y1 + st.tick_length}, st.frame, 1, all);
    w.text(xt.labels[i], x, plot.y1 + st.tick_length + 3, st.tick_px, st.text, 0.5f, 0.0f);
  }
  for (std::size_t i = 0; i < yt.major.size(); ++i) {
    const float y = round_px(Y(yt.major[i])) + 0.5f;
    w.line({plot.x0 - st.tick_length, y}, {plot.x0, y}, st.frame, 1, all);
    w.text(yt.labels[i], plot.x0 - st.tick_length - 4, y, st.tick_px, st.text, 1.0f, 0.5f);
  }
  for (double v : yt.minor) {
    const float y = round_px(Y(v)) + 0.5f;
    w.line({plot.x0 - st.tick_length * 0.6f, y}, {plot.x0, y}, st.frame, 1, all);
  }
  if (!exponent_text.empty())
    w.text(exponent_text, plot.x0, legend_top + 2, st.tick_px, st.text, 0.0f, 0.0f);

  // Axis labels and title.
  if (!p.x.label.empty())
    w.text(p.x.label, 0.5f * (plot.x0 + plot.x1), cell.y1 - st.pad, st.label_px, st.text, 0.5f, 1.0f);
  if (!p.y.label.empty())
    w.text(p.y.label, cell.x0 + st.pad, 0.5f * (plot.y0 + plot.y1), st.label_px, st.text, 0.5f, 0.0f, true);
  if (!p.title.empty())
    w.text(p.title, 0.5f * (plot.x0 + plot.x1), title_top, st.title_px, st.text, 0.5f, 0.0f);

  draw_legend(w, entries, legend, st.legend_px, st.text, plot.x1, 1.0f, legend_top);
}

}  // namespace

float approx_text_width(const std::string& utf8, int px) {
  return 0.6f * px * static_cast<float>(code_points(utf8));
}

std::vector<TextRun> parse_markup(const std::string& markup) {
  std::vector<TextRun> runs;
  auto add = [&](std::string text, int level) {
    if (text.empty()) return;
    if (!runs.empty() && runs.back().level == level) runs.back().text += text;
    else runs.push_back({std::move(text), level});
  };
  std::string plain;
  for (std::size_t i = 0; i < markup.size(); ++i) {
    // "_{" or "^{" opens a run up to the matching "}" (no nesting).
    if ((markup[i] == '_' || markup[i] == '^') && i + 1 < markup.size() && markup[i + 1] == '{') {
      const std::size_t close = markup.find('}', i + 2);
      if (close != std::string::npos) {
        add(plain, 0);
        plain.clear();
        add(markup.substr(i + 2, close - i - 2), markup[i] == '_' ? -1 : 1);
        i = close;
        continue;
      }
    }
    plain += markup[i];
  }
  add(plain, 0);
  return runs;
}

std::string plain_text(const std::string& markup) {
  std::string s;
  for (const auto& r : parse_markup(markup)) s += r.text;
  return s;
}

PlotScene build_scene(const Figure& fig, const TextWidth& measure) {
  PlotScene scene;
  scene.width = fig.width;
  scene.height = fig.height;
  scene.background = fig.style.background;
  const RectF full{0, 0, static_cast<float>(fig.width), static_cast<float>(fig.height)};
  Writer w{scene, measure, full};
  w.fill(full, fig.style.background, full);

  // Figure title row, then a grid of cells.
  float top = 0;
  const int title_px = fig.style.title_px + 8;
  if (!fig.title.empty()) {
    w.text(fig.title, 0.5f * fig.width, fig.style.pad, title_px, fig.style.text, 0.5f, 0.0f);
    top = fig.style.pad * 1.5f + title_px;
  }
  // Shared legend, centred under the title.
  if (!fig.legend.empty()) {
    const LegendRows l = legend_rows(w, fig.legend, fig.style.legend_px, fig.width - 4 * fig.style.pad);
    draw_legend(w, fig.legend, l, fig.style.legend_px, fig.style.text, 0.5f * fig.width, 0.5f,
                std::max(top, fig.style.pad));
    top = std::max(top, fig.style.pad) + l.height();
  }
  const int cols = std::max(1, fig.cols);
  const int rows = std::max<int>(1, (static_cast<int>(fig.panels.size()) + cols - 1) / cols);
  const float cw = static_cast<float>(fig.width) / cols, ch = (fig.height - top) / rows;
  auto cell_of = [&](std::size_t i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    return RectF{c * cw, top + r * ch, (c + 1) * cw, top + (r + 1) * ch};
  };
  // First pass into a scratch scene: the widest left inset of each column.
  std::vector<float> inset(cols, 0.0f);
  if (rows > 1) {
    PlotScene scratch;
    Writer sw{scratch, measure, full};
    for (std::size_t i = 0; i < fig.panels.size(); ++i) {
      PanelGeometry geo;
      layout_panel(sw, fig.panels[i], cell_of(i), fig.style, 0.0f, geo);
      inset[i % cols] = std::max(inset[i % cols], geo.plot.x0 - cell_of(i).x0);
    }
  }
  for (std::size_t i = 0; i < fig.panels.size(); ++i) {
    PanelGeometry geo;
    layout_panel(w, fig.panels[i], cell_of(i), fig.style, inset[i % cols], geo);
    scene.panels.push_back(geo);
  }
  return scene;
}

}  // namespace marsadcs
