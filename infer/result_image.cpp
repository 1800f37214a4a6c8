#include "infer/result_image.h"

#include <stb_easy_font.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <system_error>

#include "datagen/render/camera.h"
#include "datagen/render/rasterizer.h"
#include "datagen/render/triangle_soup.h"
#include "infer/part_color.h"

namespace sfa::infer {
namespace {

using Colour = Eigen::Vector3f;

const Colour kWhite(1, 1, 1), kBlack(0, 0, 0), kFrame(0.82f, 0.82f, 0.82f), kText(0.1f, 0.1f, 0.1f);
// The hold marker is a black-and-white target: no part colour (part_color.h covers the hues) can hide it.
const Colour kHold(1.0f, 1.0f, 1.0f), kPush(1.0f, 0.45f, 0.0f);
const Colour kRevoluteAxis(0.85f, 0.1f, 0.65f), kPrismaticAxis(0.1f, 0.35f, 0.95f);

// In front of the object's +X face (where procedural objects open), from the right and above, looking at the
// origin; the object's [-1, 1]^3 cube fills most of the picture and stays whole.
datagen::Camera result_camera(int size) {
  return datagen::look_at(Eigen::Vector3d(3.3, 2.2, 2.2), Eigen::Vector3d(0, 0, -0.15),
                          datagen::CameraIntrinsics::from_fov(size, size, 50.0));
}

void put(core::Image& img, int u, int v, const Colour& c) {
  if (u >= 0 && v >= 0 && u < img.width && v < img.height) img.set(u, v, c);
}

void disk(core::Image& img, const Eigen::Vector2f& centre, float radius, const Colour& c) {
  const int r = static_cast<int>(std::ceil(radius));
  for (int dv = -r; dv <= r; ++dv)
    for (int du = -r; du <= r; ++du)
      if (du * du + dv * dv <= radius * radius)
        put(img, static_cast<int>(std::floor(centre.x())) + du, static_cast<int>(std::floor(centre.y())) + dv, c);
}

void line(core::Image& img, const Eigen::Vector2f& a, const Eigen::Vector2f& b, float width, const Colour& c) {
  const float length = (b - a).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length * 2)));
  for (int s = 0; s <= steps; ++s) disk(img, a + (b - a) * (static_cast<float>(s) / steps), width / 2, c);
}

void triangle(core::Image& img, const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c,
              const Colour& colour) {
  auto edge = [](const Eigen::Vector2f& p, const Eigen::Vector2f& q, const Eigen::Vector2f& x) {
    return (q.x() - p.x()) * (x.y() - p.y()) - (q.y() - p.y()) * (x.x() - p.x());
  };
  const float area = edge(a, b, c);
  if (std::abs(area) < 1e-6f) return;
  const int u0 = static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()})));
  const int u1 = static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()})));
  const int v0 = static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()})));
  const int v1 = static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()})));
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      const Eigen::Vector2f x(u + 0.5f, v + 0.5f);
      const float w0 = edge(b, c, x) / area, w1 = edge(c, a, x) / area, w2 = edge(a, b, x) / area;
      if (w0 >= 0 && w1 >= 0 && w2 >= 0) put(img, u, v, colour);
    }
}

// stb_easy_font builds each glyph from axis-aligned quads; they are filled at `scale` pixels per font unit.
// Returns the width drawn.
int text(core::Image& img, int x, int y, const std::string& s, float scale, const Colour& c) {
  std::vector<char> str(s.begin(), s.end());
  str.push_back('\0');
  std::vector<char> buffer(s.size() * 300 + 64);
  const int quads = stb_easy_font_print(0, 0, str.data(), nullptr, buffer.data(), static_cast<int>(buffer.size()));
  const float* q = reinterpret_cast<const float*>(buffer.data());  // 4 vertices of (x, y, z, rgba) per quad
  for (int i = 0; i < quads; ++i, q += 16) {
    const int u0 = x + static_cast<int>(std::lround(q[0] * scale)), v0 = y + static_cast<int>(std::lround(q[1] * scale));
    const int u1 = x + static_cast<int>(std::lround(q[8] * scale)), v1 = y + static_cast<int>(std::lround(q[9] * scale));
    for (int v = v0; v < std::max(v1, v0 + 1); ++v)
      for (int u = u0; u < std::max(u1, u0 + 1); ++u) put(img, u, v, c);
  }
  return static_cast<int>(std::lround(stb_easy_font_width(str.data()) * scale));
}

// Clips `s` so that it fits `width` pixels at `scale`.
std::string fit(const std::string& s, int width, float scale) {
  std::string out = s;
  while (!out.empty()) {
    std::vector<char> str(out.begin(), out.end());
    str.push_back('\0');
    if (stb_easy_font_width(str.data()) * scale <= width) break;
    out.pop_back();
  }
  return out;
}

struct Projected {
  Eigen::Vector2f pixel;
  float depth;
};
Projected project(const datagen::Camera& camera, const Eigen::Vector3f& p) {
  const Eigen::Vector3d uvz = camera.project(p.cast<double>());
  return {uvz.head<2>().cast<float>(), static_cast<float>(uvz.z())};
}

// The URDF's link names, so the legend of a step panel matches the model panel and the files.
std::string part_name(int label) { return label == 1 ? "base" : label == 0 ? "free" : "part_" + std::to_string(label); }

// The edges of the object's normalised cube [-1, 1]^3 in light grey, under everything else, for scale and
// orientation.
void draw_unit_cube(core::Image& tile, const datagen::Camera& camera) {
  const Colour grey(0.86f, 0.86f, 0.86f);
  for (int a = 0; a < 8; ++a)
    for (int axis = 0; axis < 3; ++axis) {
      if (a & (1 << axis)) continue;
      const int b = a | (1 << axis);
      auto corner = [](int c) { return Eigen::Vector3f(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1); };
      line(tile, project(camera, corner(a)).pixel, project(camera, corner(b)).pixel, 1.5f, grey);
    }
}

// The observed cloud, splatted with a z-buffer and shaded by the normal against the view direction.
void draw_cloud(core::Image& tile, const datagen::Camera& camera, const ResultPanelStep& step) {
  const size_t n = step.labels.size();
  std::vector<float> depth(static_cast<size_t>(tile.width) * tile.height, std::numeric_limits<float>::infinity());
  const Eigen::Vector3f eye = camera.position().cast<float>();
  const float radius = std::max(2.0f, tile.width / 150.0f);  // ~2000 points close into a surface
  const int r = static_cast<int>(std::ceil(radius));
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Map<const Eigen::Vector3f> xyz(step.points.data() + 9 * i), normal(step.points.data() + 9 * i + 3);
    if (!xyz.allFinite()) continue;
    const Projected p = project(camera, xyz);
    if (!(p.depth > 0)) continue;
    const float lambert = normal.allFinite() && normal.norm() > 0
                              ? std::abs(normal.normalized().dot((eye - xyz).normalized()))
                              : 0.7f;
    const Colour c = part_color(step.labels[i]) * (0.45f + 0.55f * lambert);
    const int u0 = static_cast<int>(std::floor(p.pixel.x())), v0 = static_cast<int>(std::floor(p.pixel.y()));
    for (int dv = -r; dv <= r; ++dv)
      for (int du = -r; du <= r; ++du) {
        const int u = u0 + du, v = v0 + dv;
        if (du * du + dv * dv > radius * radius || u < 0 || v < 0 || u >= tile.width || v >= tile.height) continue;
        float& z = depth[static_cast<size_t>(v) * tile.width + u];
        if (p.depth >= z) continue;
        z = p.depth;
        tile.set(u, v, c);
      }
  }
}

void draw_hold_and_push(core::Image& tile, const datagen::Camera& camera, const ResultPanelStep& step) {
  const float s = tile.width / 360.0f;
  if (step.push_direction.allFinite() && step.push_direction.norm() > 0 && step.push_point.allFinite()) {
    const Eigen::Vector3f dir = step.push_direction.normalized();
    const Eigen::Vector2f head = project(camera, step.push_point).pixel;
    const Eigen::Vector2f tail = project(camera, step.push_point - 0.6f * dir).pixel;
    Eigen::Vector2f along = head - tail;
    if (along.norm() < 1e-3f) along = Eigen::Vector2f(1, 0);  // pushing straight at the camera
    along.normalize();
    const Eigen::Vector2f side(-along.y(), along.x());
    const Eigen::Vector2f base = head - 14 * s * along;
    line(tile, tail, base, 6 * s, kBlack);
    line(tile, tail, base, 3.5f * s, kPush);
    triangle(tile, head + 2 * s * along, base + 8 * s * side, base - 8 * s * side, kBlack);
    triangle(tile, head, base + 6 * s * side - s * along, base - 6 * s * side - s * along, kPush);
  }
  if (step.hold_point.allFinite()) {
    const Eigen::Vector2f hold = project(camera, step.hold_point).pixel;
    disk(tile, hold, 8 * s, kBlack);
    disk(tile, hold, 5.5f * s, kHold);
    disk(tile, hold, 2 * s, kBlack);
  }
}

Eigen::Vector3d axis_anchor(const ModelPart& part) {
  if (part.joint.type == kRevolute || part.mesh.vertices.empty()) return part.joint.pivot;
  Eigen::Vector3f lo = part.mesh.vertices[0], hi = lo;
  for (const auto& p : part.mesh.vertices) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (0.5f * (lo + hi)).cast<double>();
}

void draw_model(core::Image& tile, const datagen::Camera& camera, const ArticulatedModel& model) {
  datagen::TriangleSoup soup;
  for (size_t p = 0; p < model.parts.size(); ++p) {
    const TriangleMesh& mesh = model.parts[p].mesh;
    const int base = static_cast<int>(soup.vertices.size());
    soup.vertices.insert(soup.vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
    for (const auto& t : mesh.triangles) {
      soup.faces.push_back(t + Eigen::Vector3i::Constant(base));
      soup.face_colors.push_back(part_color(model.parts[p].label));
      soup.face_links.push_back(static_cast<int>(p));
    }
  }
  if (!soup.faces.empty()) {
    const datagen::RenderedView view = datagen::render_view(soup, camera);
    const Eigen::Vector3f light = Eigen::Vector3f(0.4f, 0.3f, 1.0f).normalized();  // from above, camera side
    for (int v = 0; v < view.height; ++v)
      for (int u = 0; u < view.width; ++u) {
        const int i = view.index(u, v);
        if (view.face[i] < 0) continue;
        const float lambert = std::max(0.0f, view.normal[i].dot(light));
        tile.set(u, v, view.rgb[i] * (0.35f + 0.65f * lambert));
      }
  }
  const float s = tile.width / 360.0f;
  for (const ModelPart& part : model.parts) {
    if (!part.has_joint || !part.joint.axis.allFinite() || !(part.joint.axis.norm() > 0)) continue;
    const Eigen::Vector3d anchor = axis_anchor(part), axis = part.joint.axis.normalized();
    if (!anchor.allFinite()) continue;
    const Eigen::Vector2f a = project(camera, (anchor - 0.9 * axis).cast<float>()).pixel;
    const Eigen::Vector2f b = project(camera, (anchor + 0.9 * axis).cast<float>()).pixel;
    const Colour& c = part.joint.type == kRevolute ? kRevoluteAxis : kPrismaticAxis;
    line(tile, a, b, 6 * s, kBlack);
    line(tile, a, b, 3.5f * s, c);
    disk(tile, project(camera, anchor.cast<float>()).pixel, 5 * s, kBlack);
    disk(tile, project(camera, anchor.cast<float>()).pixel, 3 * s, c);
  }
}

// Legend entries: a colour swatch (or a marker) and a name, laid out left to right.
struct LegendEntry {
  enum Kind { Swatch, Hold, Push, Line } kind;
  Colour colour;
  std::string name;
};

void draw_legend(core::Image& img, int x0, int y0, int width, const std::vector<LegendEntry>& entries) {
  int x = x0 + 6, y = y0 + 6;
  const float scale = 1.5f;
  for (const LegendEntry& e : entries) {
    std::vector<char> str(e.name.begin(), e.name.end());
    str.push_back('\0');
    const int w = 18 + static_cast<int>(stb_easy_font_width(str.data()) * scale) + 12;
    if (x + w > x0 + width && x > x0 + 6) {
      x = x0 + 6;
      y += 17;
    }
    const Eigen::Vector2f centre(x + 6.5f, y + 6.5f);
    switch (e.kind) {
      case LegendEntry::Swatch:
        for (int v = 0; v < 13; ++v)
          for (int u = 0; u < 13; ++u) put(img, x + u, y + v, (u == 0 || v == 0 || u == 12 || v == 12) ? kBlack : e.colour);
        break;
      case LegendEntry::Hold:
        disk(img, centre, 6.5f, kBlack);
        disk(img, centre, 4.5f, e.colour);
        break;
      case LegendEntry::Push:
        line(img, centre - Eigen::Vector2f(6, 0), centre + Eigen::Vector2f(2, 0), 4, e.colour);
        triangle(img, centre + Eigen::Vector2f(7, 0), centre + Eigen::Vector2f(1, -5), centre + Eigen::Vector2f(1, 5),
                 e.colour);
        break;
      case LegendEntry::Line:
        line(img, centre - Eigen::Vector2f(6, 0), centre + Eigen::Vector2f(6, 0), 4, e.colour);
        break;
    }
    text(img, x + 18, y + 1, e.name, scale, kText);
    x += w;
  }
}

void draw_panel_frame(core::Image& img, const ResultLayout& layout, int p, const std::string& title) {
  const Eigen::Vector2i o = layout.panel_origin(p);
  for (int v = 0; v < layout.panel_height(); ++v)
    for (int u = 0; u < layout.panel_width(); ++u) put(img, o.x() + u, o.y() + v, kWhite);
  // Large type; a title that does not fit gets smaller type, and is clipped only if it still does not fit.
  const int room = layout.panel_width() - 16;
  const float scale = fit(title, room, 2.0f) == title ? 2.0f : 1.5f;
  text(img, o.x() + 8, o.y() + (scale == 2.0f ? 7 : 10), fit(title, room, scale), scale, kText);
}

}  // namespace

ResultLayout result_layout(int num_steps, const ResultImageConfig& config) {
  if (config.panel_size < 64)
    throw std::invalid_argument("result image: panel_size must be at least 64, got " + std::to_string(config.panel_size));
  ResultLayout layout;
  layout.panels = num_steps + 1;
  layout.columns = std::min(layout.panels, 3);
  layout.rows = (layout.panels + layout.columns - 1) / layout.columns;
  layout.panel_size = config.panel_size;
  return layout;
}

core::Image render_result_image(const std::vector<ResultPanelStep>& steps, const ArticulatedModel& model,
                             const ResultImageConfig& config) {
  for (size_t t = 0; t < steps.size(); ++t)
    if (steps[t].points.size() != 9 * steps[t].labels.size())
      throw std::invalid_argument("result image: step " + std::to_string(t + 1) + " has " +
                                  std::to_string(steps[t].points.size()) + " point values for " +
                                  std::to_string(steps[t].labels.size()) + " labels (expected 9 per point)");
  const ResultLayout layout = result_layout(static_cast<int>(steps.size()), config);
  core::Image img(layout.width(), layout.height(), kFrame);
  const datagen::Camera camera = result_camera(layout.panel_size);

  for (size_t t = 0; t < steps.size(); ++t) {
    const ResultPanelStep& step = steps[t];
    const int p = static_cast<int>(t);
    draw_panel_frame(img, layout, p, step.title.empty() ? "step " + std::to_string(t + 1) : step.title);
    core::Image tile(layout.panel_size, layout.panel_size, kWhite);
    draw_unit_cube(tile, camera);
    draw_cloud(tile, camera, step);
    draw_hold_and_push(tile, camera, step);
    const Eigen::Vector2i o = layout.panel_origin(p);
    img.paste(tile, o.x(), o.y() + layout.title_height);
    std::vector<LegendEntry> legend;
    for (int label : std::set<int>(step.labels.begin(), step.labels.end()))
      legend.push_back({LegendEntry::Swatch, part_color(label), part_name(label)});
    legend.push_back({LegendEntry::Hold, kHold, "hold"});
    legend.push_back({LegendEntry::Push, kPush, "push"});
    draw_legend(img, o.x(), o.y() + layout.title_height + layout.panel_size, layout.panel_width(), legend);
  }

  const int p = static_cast<int>(steps.size());
  draw_panel_frame(img, layout, p, model.object_id.empty() ? "model" : "model: " + model.object_id);
  core::Image tile(layout.panel_size, layout.panel_size, kWhite);
  draw_unit_cube(tile, camera);
  draw_model(tile, camera, model);
  const Eigen::Vector2i o = layout.panel_origin(p);
  img.paste(tile, o.x(), o.y() + layout.title_height);
  std::vector<LegendEntry> legend;
  for (const ModelPart& part : model.parts) legend.push_back({LegendEntry::Swatch, part_color(part.label), part.name});
  for (const int type : {kRevolute, kPrismatic})
    if (std::any_of(model.parts.begin(), model.parts.end(),
                    [&](const ModelPart& part) { return part.has_joint && part.joint.type == type; }))
      legend.push_back({LegendEntry::Line, type == kRevolute ? kRevoluteAxis : kPrismaticAxis,
                        type == kRevolute ? "revolute" : "prismatic"});
  draw_legend(img, o.x(), o.y() + layout.title_height + layout.panel_size, layout.panel_width(), legend);
  return img;
}

void write_result_png(const std::filesystem::path& file, const std::vector<ResultPanelStep>& steps,
                      const ArticulatedModel& model, const ResultImageConfig& config) {
  const core::Image img = render_result_image(steps, model, config);
  const std::filesystem::path tmp = file.string() + ".tmp";
  core::write_png(tmp, img);
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw std::runtime_error(file.string() + ": cannot rename the temp file into place: " + ec.message());
}

}  // namespace sfa::infer
