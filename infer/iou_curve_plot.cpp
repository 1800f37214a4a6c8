#include "infer/iou_curve_plot.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/bitmap_font.h"

namespace sfa::infer {

namespace {

struct Named {
  const char* name;
  Eigen::Vector3f rgb;
};
const Named kColours[] = {{"blue", {0.12f, 0.47f, 0.71f}},  {"orange", {1.0f, 0.5f, 0.05f}},
                          {"green", {0.17f, 0.63f, 0.17f}}, {"red", {0.84f, 0.15f, 0.16f}},
                          {"purple", {0.58f, 0.4f, 0.74f}}, {"brown", {0.55f, 0.34f, 0.29f}},
                          {"pink", {0.89f, 0.47f, 0.76f}},  {"grey", {0.5f, 0.5f, 0.5f}},
                          {"olive", {0.74f, 0.74f, 0.13f}}, {"cyan", {0.09f, 0.75f, 0.81f}},
                          {"navy", {0.1f, 0.1f, 0.5f}},     {"black", {0.0f, 0.0f, 0.0f}},
                          {"teal", {0.0f, 0.5f, 0.5f}},     {"gold", {0.85f, 0.65f, 0.0f}},
                          {"lime", {0.5f, 0.9f, 0.1f}},     {"maroon", {0.5f, 0.0f, 0.0f}}};  // one per eval method
constexpr int kNumColours = sizeof(kColours) / sizeof(kColours[0]);

// A line of width ~3 px by stepping along its longer extent.
void draw_line(core::Image& img, double x0, double y0, double x1, double y1, const Eigen::Vector3f& c,
               int half_width) {
  const int n = static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))) + 1;
  for (int i = 0; i <= n; ++i) {
    const double a = static_cast<double>(i) / n;
    const int x = static_cast<int>(std::lround(x0 + a * (x1 - x0))), y = static_cast<int>(std::lround(y0 + a * (y1 - y0)));
    for (int dy = -half_width; dy <= half_width; ++dy)
      for (int dx = -half_width; dx <= half_width; ++dx)
        if (x + dx >= 0 && y + dy >= 0 && x + dx < img.width && y + dy < img.height) img.set(x + dx, y + dy, c);
  }
}

}  // namespace

Eigen::Vector3f curve_colour(int k) { return kColours[k % kNumColours].rgb; }
const char* curve_colour_name(int k) { return kColours[k % kNumColours].name; }

core::Image plot_iou_curves(const std::vector<std::vector<double>>& curves, int width, int height,
                            const std::vector<std::string>& names) {
  core::Image img(width, height, Eigen::Vector3f::Ones());
  // The legend: 95 px a method, in as many rows along the bottom as the width needs.
  const int left = 40, right = 20, top = 20, legend_step = 95;
  const int legend_items = static_cast<int>(std::min(names.size(), curves.size()));
  const int per_row = std::max(1, (width - left) / legend_step);
  const int legend_rows = std::max(1, (legend_items + per_row - 1) / per_row);
  const int bottom = 26 + 14 * legend_rows;
  const core::Rgb8 ink{60, 60, 60};
  size_t steps = 1;
  for (const auto& c : curves) steps = std::max(steps, c.size());
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  auto px = [&](double t) { return left + (steps > 1 ? (t - 1) / static_cast<double>(steps - 1) : 0.5) * plot_w; };
  auto py = [&](double iou) { return top + (1.0 - std::clamp(iou, 0.0, 1.0)) * plot_h; };
  const Eigen::Vector3f grid(0.88f, 0.88f, 0.88f), axis(0.2f, 0.2f, 0.2f);
  for (int g = 0; g <= 10; ++g) draw_line(img, left, py(g / 10.0), left + plot_w, py(g / 10.0), grid, 0);
  for (size_t t = 1; t <= steps; ++t) draw_line(img, px(t), top, px(t), top + plot_h, grid, 0);
  draw_line(img, left, top + plot_h, left + plot_w, top + plot_h, axis, 0);
  draw_line(img, left, top, left, top + plot_h, axis, 0);
  for (int g = 0; g <= 10; g += 2)
    core::draw_text(img, 4, static_cast<int>(py(g / 10.0)) - 3, std::to_string(g * 10), ink, 1);
  for (size_t t = 1; t <= steps; ++t)
    core::draw_text(img, static_cast<int>(px(static_cast<double>(t))) - 9, top + static_cast<int>(plot_h) + 6,
                    "t=" + std::to_string(t), ink, 1);
  core::draw_text(img, left, 4, "part iou (%) after each step", ink, 1);
  for (int k = 0; k < legend_items; ++k) {
    const int x = left + (k % per_row) * legend_step, y = height - 14 * (legend_rows - k / per_row);
    draw_line(img, x, y + 3, x + 14, y + 3, curve_colour(k), 1);
    core::draw_text(img, x + 18, y, names[k], ink, 1);
  }
  for (size_t k = 0; k < curves.size(); ++k) {
    const Eigen::Vector3f c = curve_colour(static_cast<int>(k));
    bool have_prev = false;
    double prev_x = 0, prev_y = 0;
    for (size_t t = 0; t < curves[k].size(); ++t) {
      if (!std::isfinite(curves[k][t])) {
        have_prev = false;
        continue;
      }
      const double x = px(static_cast<double>(t + 1)), y = py(curves[k][t]);
      if (have_prev) draw_line(img, prev_x, prev_y, x, y, c, 1);
      draw_line(img, x, y, x, y, c, 3);  // marker
      have_prev = true, prev_x = x, prev_y = y;
    }
  }
  return img;
}

}  // namespace sfa::infer
