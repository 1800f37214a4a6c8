#include "train/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/bitmap_font.h"

namespace sfa::train {

namespace {

constexpr int kScale = 2;  // font pixels per glyph pixel
constexpr int kCharW = (core::kGlyphWidth + 1) * kScale, kCharH = core::kGlyphHeight * kScale;
const core::Rgb8 kBlack{0, 0, 0}, kGrid{225, 225, 225}, kAxis{90, 90, 90};

void text(core::Image& img, int x, int y, const std::string& s, const core::Rgb8& c) {
  core::draw_text(img, x, y, s, c, kScale);
}

void line(core::Image& img, int x0, int y0, int x1, int y1, const core::Rgb8& c, int width = 1) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0), sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    for (int a = 0; a < width; ++a)
      for (int b = 0; b < width; ++b) img.set(x0 + a - width / 2, y0 + b - width / 2, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, x0 += sx;
    if (e2 <= dx) err += dx, y0 += sy;
  }
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

void panel(core::Image& img, const PlotPanel& p, int ox, int oy, int w, int h) {
  const int left = ox + 9 * kCharW, right = ox + w - 16, top = oy + 2 * kCharH + 16, bottom = oy + h - 2 * kCharH - 8;
  text(img, ox + 10, oy + 6, p.title, kBlack);
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const PlotSeries& s : p.series)
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) {
        xmin = std::min(xmin, s.x[i]), xmax = std::max(xmax, s.x[i]);
        ymin = std::min(ymin, s.y[i]), ymax = std::max(ymax, s.y[i]);
      }
  // Axes box.
  line(img, left, top, right, top, kAxis);
  line(img, left, bottom, right, bottom, kAxis);
  line(img, left, top, left, bottom, kAxis);
  line(img, right, top, right, bottom, kAxis);
  if (!std::isfinite(xmin)) {
    text(img, left + 10, (top + bottom) / 2, "no data yet", kAxis);
    return;
  }
  if (xmax == xmin) xmin -= 0.5, xmax += 0.5;
  const double pad = ymax > ymin ? 0.05 * (ymax - ymin) : std::max(1e-3, std::abs(ymax) * 0.05);
  ymin -= pad, ymax += pad;
  auto px = [&](double x) { return left + static_cast<int>(std::lround((x - xmin) / (xmax - xmin) * (right - left))); };
  auto py = [&](double y) { return bottom - static_cast<int>(std::lround((y - ymin) / (ymax - ymin) * (bottom - top))); };
  for (int g = 0; g <= 4; ++g) {
    const double y = ymin + (ymax - ymin) * g / 4.0;
    const int yy = py(y);
    if (g > 0 && g < 4) line(img, left + 1, yy, right - 1, yy, kGrid);
    const std::string label = number(y);
    text(img, left - static_cast<int>(label.size()) * kCharW - 4, yy - kCharH / 2, label, kBlack);
  }
  text(img, left, bottom + 6, number(xmin), kBlack);
  const std::string xm = number(xmax);
  text(img, right - static_cast<int>(xm.size()) * kCharW, bottom + 6, xm, kBlack);
  if (!p.x_label.empty())
    text(img, (left + right) / 2 - static_cast<int>(p.x_label.size()) * kCharW / 2, bottom + 6, p.x_label, kAxis);
  int legend_x = left + 4;
  for (const PlotSeries& s : p.series) {
    text(img, legend_x, oy + kCharH + 12, s.name, s.color);
    legend_x += (static_cast<int>(s.name.size()) + 2) * kCharW;
    bool have = false;
    int lx = 0, ly = 0;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const int x = px(s.x[i]), y = py(s.y[i]);
      if (have) line(img, lx, ly, x, y, s.color, s.markers ? 2 : 1);
      if (s.markers)
        for (int a = -3; a <= 3; ++a)
          for (int b = -3; b <= 3; ++b) img.set(x + a, y + b, s.color);
      have = true, lx = x, ly = y;
    }
  }
}

}  // namespace

core::Image render_plot(const std::vector<PlotPanel>& panels, int pw, int ph) {
  const int cols = panels.size() > 1 ? 2 : 1;
  const int rows = static_cast<int>((panels.size() + cols - 1) / cols);
  core::Image img(cols * pw, std::max(1, rows) * ph);
  for (size_t i = 0; i < panels.size(); ++i)
    panel(img, panels[i], static_cast<int>(i % cols) * pw, static_cast<int>(i / cols) * ph, pw, ph);
  return img;
}

}  // namespace sfa::train
