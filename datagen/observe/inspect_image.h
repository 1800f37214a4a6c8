// The picture `sfa inspect` writes, so a person can check an object: a grid with one row per joint state
// (closed = rest, half-open = midway to the open limit, open = the limit farther from rest, for every movable
// joint at once) and three columns: the RGB renders of the two rig cameras that see the most of the moving
// links in the open state, and the fused cloud of all cameras splatted orthographically (seen from the first of
// those cameras) and coloured by ground-truth link (links fixed to the root share the grey base colour). RGB
// tiles are shaded with a head-light on the renderer's normals so that flat-coloured faces stay
// distinguishable; Z is up in every tile.
#pragma once
#include <string>
#include <vector>

#include "datagen/objects/articulated_object.h"
#include "datagen/render/camera_rig.h"
#include "core/image.h"

namespace sfa::datagen {

struct InspectState {
  std::string name;          // "closed", "half-open", "open"
  std::vector<double> q;     // one entry per joint
  std::vector<int> link_pixels;  // per link: pixels of the fused cloud carrying that link (all cameras)
};

struct InspectImage {
  core::Image image;
  std::vector<InspectState> states;
  std::vector<int> cameras;  // rig cameras of the two RGB columns
};

// Joint state where every movable joint is at fraction t of the way from its rest value to its open limit.
std::vector<double> opening_state(const ArticulatedObject& obj, double t);

// Throws std::invalid_argument when tile_size < 16 or the object shows nothing to any camera.
InspectImage make_inspect_image(const ArticulatedObject& obj, int tile_size);

// Orthographic splat of coloured points onto a size x size tile covering [-1.5, 1.5] around the origin, viewed
// along `camera`'s direction (nearest point wins per pixel, 2x2 pixel splats, darker with depth).
core::Image splat_points(const std::vector<Eigen::Vector3f>& xyz, const std::vector<Eigen::Vector3f>& colours,
                      const Camera& camera, int size);

}  // namespace sfa::datagen
