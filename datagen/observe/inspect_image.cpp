#include "datagen/observe/inspect_image.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "datagen/objects/kinematics.h"
#include "datagen/observe/fuse_views.h"
#include "datagen/render/link_color.h"
#include "datagen/render/rasterizer.h"
#include "datagen/render/triangle_soup.h"

namespace sfa::datagen {
namespace {

const Eigen::Vector3f kBackground(1.0f, 1.0f, 1.0f);

// Display colour: lifted a little so black materials still show their shape, shaded by a head-light.
core::Image shaded_rgb(const RenderedView& view, const Camera& camera) {
  core::Image tile(view.width, view.height, kBackground);
  const Eigen::Vector3f eye = camera.position().cast<float>();
  for (int v = 0; v < view.height; ++v)
    for (int u = 0; u < view.width; ++u) {
      const int p = view.index(u, v);
      if (view.face[p] < 0) continue;
      const Eigen::Vector3f point = camera.unproject(u + 0.5, v + 0.5, view.depth[p]).cast<float>();
      const float lambert = std::abs(view.normal[p].dot((eye - point).normalized()));
      const Eigen::Vector3f lifted = (0.12f + 0.88f * view.rgb[p].array()).matrix();
      tile.set(u, v, lifted * (0.3f + 0.7f * lambert));
    }
  return tile;
}

// Links rigidly attached to the root (fixed joints only, e.g. PartNet's `base` -> body) are all "base" and get
// the first (grey) colour; every other link gets its own colour, in link order.
std::vector<Eigen::Vector3f> link_display_colours(const ArticulatedObject& obj) {
  std::vector<Eigen::Vector3f> colours(obj.links.size());
  int next = 1;
  for (size_t l = 0; l < obj.links.size(); ++l) {
    int link = static_cast<int>(l);
    bool on_base = true;
    while (link != obj.root_link && obj.links[link].parent_joint >= 0) {
      const Joint& joint = obj.joints[obj.links[link].parent_joint];
      if (joint.movable()) {
        on_base = false;
        break;
      }
      link = joint.parent_link;
    }
    colours[l] = link_color(on_base ? 0 : next++);
  }
  return colours;
}

}  // namespace

std::vector<double> opening_state(const ArticulatedObject& obj, double t) {
  std::vector<double> q = rest_state(obj);
  for (int j : obj.movable_joints()) {
    const Joint& joint = obj.joints[j];
    const double rest = q[j];
    const double open = (joint.upper - rest) >= (rest - joint.lower) ? joint.upper : joint.lower;
    q[j] = rest + t * (open - rest);
  }
  return q;
}

core::Image splat_points(const std::vector<Eigen::Vector3f>& xyz, const std::vector<Eigen::Vector3f>& colours,
                      const Camera& camera, int size) {
  core::Image tile(size, size, kBackground);
  const Eigen::Matrix3f rotation = camera.world_from_camera.linear().cast<float>();  // columns: right, down, fwd
  const float scale = size / 3.0f;                                                   // [-1.5, 1.5] across the tile
  std::vector<float> depth(static_cast<size_t>(size) * size, std::numeric_limits<float>::infinity());
  float d_min = std::numeric_limits<float>::infinity(), d_max = -d_min;
  for (const auto& p : xyz) {
    const float d = rotation.col(2).dot(p);
    d_min = std::min(d_min, d);
    d_max = std::max(d_max, d);
  }
  for (size_t i = 0; i < xyz.size(); ++i) {
    const Eigen::Vector3f c = rotation.transpose() * xyz[i];  // camera axes through the origin
    const int u0 = static_cast<int>(std::floor((c.x() + 1.5f) * scale));
    const int v0 = static_cast<int>(std::floor((c.y() + 1.5f) * scale));
    const float shade = d_max > d_min ? 1.0f - 0.45f * (c.z() - d_min) / (d_max - d_min) : 1.0f;
    for (int dv = 0; dv < 2; ++dv)
      for (int du = 0; du < 2; ++du) {
        const int u = u0 + du, v = v0 + dv;
        if (u < 0 || v < 0 || u >= size || v >= size) continue;
        float& z = depth[static_cast<size_t>(v) * size + u];
        if (c.z() >= z) continue;
        z = c.z();
        tile.set(u, v, colours[i] * shade);
      }
  }
  return tile;
}

InspectImage make_inspect_image(const ArticulatedObject& obj, int tile_size) {
  if (tile_size < 16) throw std::invalid_argument("inspect: --size must be at least 16, got " + std::to_string(tile_size));
  CameraRigConfig rig;
  rig.width = rig.height = tile_size;
  const std::vector<Camera> cameras = make_camera_rig_nominal(rig);
  const std::vector<Eigen::Vector3f> link_colours = link_display_colours(obj);
  const char* names[3] = {"closed", "half-open", "open"};
  std::vector<std::vector<RenderedView>> views(3);
  InspectImage out;
  for (int row = 0; row < 3; ++row) {
    InspectState state;
    state.name = names[row];
    state.q = opening_state(obj, 0.5 * row);
    views[row] = render_views(posed_soup(obj, state.q), cameras);
    out.states.push_back(std::move(state));
  }
  // Show the two cameras that see most of the moving links when open: objects face different ways.
  std::vector<std::pair<long, int>> moving_pixels;
  for (size_t c = 0; c < cameras.size(); ++c) {
    long count = 0;
    for (int32_t link : views[2][c].link) count += link >= 0 && link_colours[link] != link_color(0);
    moving_pixels.emplace_back(-count, static_cast<int>(c));
  }
  std::sort(moving_pixels.begin(), moving_pixels.end());
  const int first = moving_pixels[0].second, second = moving_pixels[1 % moving_pixels.size()].second;

  const int gap = std::max(2, tile_size / 32);
  out.image = core::Image(3 * tile_size + 2 * gap, 3 * tile_size + 2 * gap, Eigen::Vector3f(0.25f, 0.25f, 0.25f));
  out.cameras = {first, second};
  for (int row = 0; row < 3; ++row) {
    InspectState& state = out.states[row];
    const LabeledCloud cloud = fuse_views(views[row], cameras);
    if (cloud.empty())
      throw std::invalid_argument("inspect: object '" + obj.id + "' is not visible to any camera in state " +
                                  state.name);
    state.link_pixels.assign(obj.links.size(), 0);
    std::vector<Eigen::Vector3f> colours(cloud.size());
    for (size_t i = 0; i < cloud.size(); ++i) {
      ++state.link_pixels.at(cloud.link[i]);
      colours[i] = link_colours[cloud.link[i]];
    }
    const int y = row * (tile_size + gap);
    out.image.paste(shaded_rgb(views[row][first], cameras[first]), 0, y);
    out.image.paste(shaded_rgb(views[row][second], cameras[second]), tile_size + gap, y);
    out.image.paste(splat_points(cloud.xyz, colours, cameras[first], tile_size), 2 * (tile_size + gap), y);
  }
  return out;
}

}  // namespace sfa::datagen
