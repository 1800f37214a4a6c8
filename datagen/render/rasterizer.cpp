#include "datagen/render/rasterizer.h"

#include <algorithm>
#include <cmath>

namespace sfa::datagen {
namespace {

// Screen-space vertex: pixel coordinates and 1/z (linear in screen space for a planar face).
struct ScreenVertex {
  float x, y, inv_z;
};

struct DepthTarget {
  int width, height;
  std::vector<float> inv_z;  // 0 = nothing drawn yet (everything drawn has inv_z > 0)
  std::vector<int32_t>& face;
};

float edge(const ScreenVertex& a, const ScreenVertex& b, float px, float py) {
  return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
}

void draw_triangle(ScreenVertex a, ScreenVertex b, ScreenVertex c, int32_t face_id, DepthTarget& target) {
  float area = edge(a, b, c.x, c.y);
  if (!(std::abs(area) > 1e-12f)) return;  // degenerate on screen (also rejects NaN)
  if (area < 0) {
    std::swap(b, c);
    area = -area;
  }
  const int x_min = std::max(0, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}) - 0.5f)));
  const int x_max = std::min(target.width - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}) - 0.5f)));
  const int y_min = std::max(0, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}) - 0.5f)));
  const int y_max = std::min(target.height - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}) - 0.5f)));
  if (x_min > x_max || y_min > y_max) return;
  const float inv_area = 1.0f / area;
  // Edge functions are affine in (x, y): step them along the row instead of re-evaluating.
  const float step_a = -(c.y - b.y), step_b = -(a.y - c.y), step_c = -(b.y - a.y);
  for (int y = y_min; y <= y_max; ++y) {
    const float py = y + 0.5f, px0 = x_min + 0.5f;
    float wa = edge(b, c, px0, py), wb = edge(c, a, px0, py), wc = edge(a, b, px0, py);
    int32_t* face_row = target.face.data() + y * target.width;
    float* depth_row = target.inv_z.data() + y * target.width;
    for (int x = x_min; x <= x_max; ++x, wa += step_a, wb += step_b, wc += step_c) {
      // Inclusive edges: a pixel centre on a shared edge may be claimed by both faces; the strict z-test
      // below keeps the first one, so there are no holes and no order dependence beyond face order.
      if (wa < 0 || wb < 0 || wc < 0) continue;
      const float inv_z = (wa * a.inv_z + wb * b.inv_z + wc * c.inv_z) * inv_area;
      if (inv_z > depth_row[x]) {
        depth_row[x] = inv_z;
        face_row[x] = face_id;
      }
    }
  }
}

// Sutherland–Hodgman against the plane z = near in camera space; the kept polygon has at most 4 vertices.
int clip_near(const Eigen::Vector3f in[3], float near, Eigen::Vector3f out[4]) {
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3f& p = in[i];
    const Eigen::Vector3f& q = in[(i + 1) % 3];
    const bool p_in = p.z() >= near, q_in = q.z() >= near;
    if (p_in) out[n++] = p;
    if (p_in != q_in) out[n++] = p + (q - p) * ((near - p.z()) / (q.z() - p.z()));
  }
  return n;
}

RenderedView render_validated(const TriangleSoup& soup, const Camera& camera, const RasterConfig& config) {
  const CameraIntrinsics& k = camera.intrinsics;
  RenderedView view;
  view.width = k.width;
  view.height = k.height;
  const size_t pixels = static_cast<size_t>(k.width) * k.height;
  view.face.assign(pixels, -1);
  DepthTarget target{k.width, k.height, std::vector<float>(pixels, 0.0f), view.face};

  const Eigen::Isometry3f camera_from_world = camera.world_from_camera.inverse().cast<float>();
  std::vector<Eigen::Vector3f> cam_vertices(soup.vertices.size());
  for (size_t i = 0; i < soup.vertices.size(); ++i) cam_vertices[i] = camera_from_world * soup.vertices[i];

  const float fx = k.fx, fy = k.fy, cx = k.cx, cy = k.cy, near = config.near_clip;
  auto to_screen = [&](const Eigen::Vector3f& p) {
    return ScreenVertex{fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy, 1.0f / p.z()};
  };
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    const Eigen::Vector3i& tri = soup.faces[f];
    const Eigen::Vector3f corners[3] = {cam_vertices[tri[0]], cam_vertices[tri[1]], cam_vertices[tri[2]]};
    const int32_t face_id = static_cast<int32_t>(f);
    if (corners[0].z() >= near && corners[1].z() >= near && corners[2].z() >= near) {
      draw_triangle(to_screen(corners[0]), to_screen(corners[1]), to_screen(corners[2]), face_id, target);
      continue;
    }
    Eigen::Vector3f clipped[4];
    const int n = clip_near(corners, near, clipped);
    for (int i = 1; i + 1 < n; ++i)
      draw_triangle(to_screen(clipped[0]), to_screen(clipped[i]), to_screen(clipped[i + 1]), face_id, target);
  }

  // Resolve: per-pixel attributes from the winning face.
  view.depth.assign(pixels, 0.0f);
  view.link.assign(pixels, -1);
  view.rgb.assign(pixels, Eigen::Vector3f::Zero());
  view.normal.assign(pixels, Eigen::Vector3f::Zero());
  const Eigen::Vector3f eye = camera.position().cast<float>();
  for (size_t p = 0; p < pixels; ++p) {
    const int32_t f = view.face[p];
    if (f < 0) continue;
    view.depth[p] = 1.0f / target.inv_z[p];
    view.link[p] = soup.face_links[f];
    view.rgb[p] = soup.face_colors[f];
    const Eigen::Vector3i& tri = soup.faces[f];
    const Eigen::Vector3f& a = soup.vertices[tri[0]];
    Eigen::Vector3f n = (soup.vertices[tri[1]] - a).cross(soup.vertices[tri[2]] - a).normalized();
    if (n.dot(eye - a) < 0) n = -n;  // meshes are not consistently oriented: show the side the camera sees
    view.normal[p] = n;
  }
  return view;
}

}  // namespace

RenderedView render_view(const TriangleSoup& soup, const Camera& camera, const RasterConfig& config) {
  soup.validate();
  return render_validated(soup, camera, config);
}

std::vector<RenderedView> render_views(const TriangleSoup& soup, const std::vector<Camera>& cameras,
                                       const RasterConfig& config) {
  soup.validate();
  std::vector<RenderedView> views(cameras.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int c = 0; c < static_cast<int>(cameras.size()); ++c) views[c] = render_validated(soup, cameras[c], config);
  return views;
}

}  // namespace sfa::datagen
