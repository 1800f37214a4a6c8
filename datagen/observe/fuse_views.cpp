#include "datagen/observe/fuse_views.h"

#include <stdexcept>
#include <string>

namespace sfa::datagen {

LabeledCloud fuse_views(const std::vector<RenderedView>& views, const std::vector<Camera>& cameras) {
  if (views.size() != cameras.size())
    throw std::invalid_argument("fuse_views: " + std::to_string(views.size()) + " views but " +
                                std::to_string(cameras.size()) + " cameras");
  size_t hits = 0;
  for (size_t c = 0; c < views.size(); ++c) {
    const RenderedView& view = views[c];
    if (view.width != cameras[c].intrinsics.width || view.height != cameras[c].intrinsics.height)
      throw std::invalid_argument("fuse_views: view " + std::to_string(c) + " is " + std::to_string(view.width) +
                                  "x" + std::to_string(view.height) + " but its camera is " +
                                  std::to_string(cameras[c].intrinsics.width) + "x" +
                                  std::to_string(cameras[c].intrinsics.height));
    for (int32_t f : view.face) hits += f >= 0;
  }
  // Sized once and written by index: push_back into four vectors cost more than the back-projection itself.
  LabeledCloud cloud;
  cloud.xyz.resize(hits);
  cloud.rgb.resize(hits);
  cloud.link.resize(hits);
  cloud.camera.resize(hits);
  size_t out = 0;
  for (size_t c = 0; c < views.size(); ++c) {
    const RenderedView& view = views[c];
    const CameraIntrinsics& k = cameras[c].intrinsics;
    const Eigen::Isometry3f world_from_camera = cameras[c].world_from_camera.cast<float>();
    const float inv_fx = 1.0f / static_cast<float>(k.fx), inv_fy = 1.0f / static_cast<float>(k.fy);
    const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
    for (int v = 0; v < view.height; ++v)
      for (int u = 0; u < view.width; ++u) {
        const int p = view.index(u, v);
        if (view.face[p] < 0) continue;
        const float z = view.depth[p];
        const Eigen::Vector3f p_cam((u + 0.5f - cx) * inv_fx * z, (v + 0.5f - cy) * inv_fy * z, z);
        cloud.xyz[out] = world_from_camera * p_cam;
        cloud.rgb[out] = view.rgb[p];
        cloud.link[out] = view.link[p];
        cloud.camera[out] = static_cast<int32_t>(c);
        ++out;
      }
  }
  return cloud;
}

}  // namespace sfa::datagen
