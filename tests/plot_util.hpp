#pragma once
// Test figures shared by the plot layout and drawing tests.
#include <string>
#include <utility>

#include "render/plots/plot_model.hpp"

namespace marsadcs::test {

inline const Rgba kPlotBlue{31, 119, 180, 255};

/// An 800 x 500 figure with one panel: x fixed to [0, 200] s, y from the data unless y says.
inline Figure one_panel(Series s, AxisSpec y = {}, std::string title = "test signal") {
  Figure f;
  f.width = 800;
  f.height = 500;
  Panel p;
  p.title = std::move(title);
  p.x.label = "t [s]";
  p.x.range = AxisRange{0, 200};
  p.y = y;
  p.y.label = y.label.empty() ? "y [-]" : y.label;
  p.series.push_back(std::move(s));
  f.panels.push_back(std::move(p));
  return f;
}

}  // namespace marsadcs::test
