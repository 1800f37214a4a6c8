// Software z-buffer rasteriser: draws a TriangleSoup into per-pixel depth, colour, normal and link id for
// each camera. Flat colours per face, so only depth needs perspective-correct interpolation (1/z is linear in
// screen space, which makes the depth of a planar face exact). Deterministic: faces are drawn in order and a
// pixel keeps the first face at the nearest depth (strict z-test), so the output does not depend on threads.
#pragma once
#include <cstdint>
#include <vector>

#include "datagen/render/camera.h"
#include "datagen/render/triangle_soup.h"

namespace sfa::datagen {

// One camera's image. Row-major, pixel (u, v) at index v * width + u. Background pixels: depth 0, face -1,
// link -1, rgb 0, normal 0.
struct RenderedView {
  int width = 0, height = 0;
  std::vector<float> depth;             // camera-frame z of the surface (RGB-D convention)
  std::vector<int32_t> face;            // index of the soup face seen at the pixel
  std::vector<int32_t> link;            // that face's link id
  std::vector<Eigen::Vector3f> rgb;     // that face's colour in [0,1]
  std::vector<Eigen::Vector3f> normal;  // world-frame unit face normal, turned to face the camera

  int index(int u, int v) const { return v * width + u; }
  bool hit(int u, int v) const { return face[index(u, v)] >= 0; }
};

struct RasterConfig {
  double near_clip = 0.05;  // camera-frame z below which geometry is clipped away
};

RenderedView render_view(const TriangleSoup& soup, const Camera& camera, const RasterConfig& config = {});

// All cameras; OpenMP over views (each view is independent, so any thread count gives the same images).
std::vector<RenderedView> render_views(const TriangleSoup& soup, const std::vector<Camera>& cameras,
                                       const RasterConfig& config = {});

}  // namespace sfa::datagen
