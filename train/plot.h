// A tiny line plotter for the training curves (`runs/<name>/curves.png`): panels in a grid of two columns, each
// with its own axes (y range from its data, 5 % margin), horizontal grid lines labelled with their values, the
// x range written under the axes, a title and a legend in the series' colours (core::draw_text), saved with
// core::write_png.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"

namespace sfa::train {

struct PlotSeries {
  std::string name;
  std::vector<double> x, y;  // non-finite points are skipped
  std::array<uint8_t, 3> color{31, 119, 180};
  bool markers = false;      // a square at every point (few points, e.g. one per epoch)
};

struct PlotPanel {
  std::string title;
  std::string x_label;
  std::vector<PlotSeries> series;
};

core::Image render_plot(const std::vector<PlotPanel>& panels, int panel_width = 560, int panel_height = 340);

}  // namespace sfa::train
