// Hand-built articulated objects with known geometry and joints for the episode tests, plus a tiny datagen
// config (v = 24, n = 256, 64x64 images) so that a whole episode takes a few tens of milliseconds.
#pragma once
#include <Eigen/Geometry>

#include "datagen/episodes/datagen_config.h"
#include "datagen/objects/articulated_object.h"

namespace sfa::datagen::testing {

inline void add_box(Mesh& m, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Eigen::Vector3f& colour) {
  const int base = static_cast<int>(m.vertices.size());
  for (int c = 0; c < 8; ++c)
    m.vertices.emplace_back(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z());
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.faces.emplace_back(base + q[0], base + q[1], base + q[2]);
    m.faces.emplace_back(base + q[0], base + q[2], base + q[3]);
    m.face_colors.push_back(colour);
    m.face_colors.push_back(colour);
  }
}

// Drawer geometry of the cabinet below (link 1, closed pose = link frame): an open box.
inline constexpr float kDrawerBottomZ = 0.08f, kDrawerWall = 0.04f;

// Cabinet open at +X (the bench_observe object): link 0 hollow carcass, link 1 drawer in the upper bay sliding
// along +X (joint 0, prismatic, [0, 0.8]), link 2 door of the lower bay hinged at (0.6, -0.78, z) about -Z
// (joint 1, revolute, [0, 1.6]).
inline ArticulatedObject three_part_cabinet() {
  ArticulatedObject obj;
  obj.id = "test_cabinet";
  obj.category = "StorageFurniture";
  obj.source = "test";
  obj.links.resize(3);
  const float t = kDrawerWall;
  const Eigen::Vector3f wood(0.55f, 0.4f, 0.3f), front(0.8f, 0.75f, 0.6f), handle(0.2f, 0.2f, 0.2f);
  Mesh& carcass = obj.links[0].visual;
  add_box(carcass, {-0.6f, -0.8f, -1.0f}, {0.6f, 0.8f, -1.0f + t}, wood);
  add_box(carcass, {-0.6f, -0.8f, 1.0f - t}, {0.6f, 0.8f, 1.0f}, wood);
  add_box(carcass, {-0.6f, -0.8f, -1.0f}, {0.6f, -0.8f + t, 1.0f}, wood);
  add_box(carcass, {-0.6f, 0.8f - t, -1.0f}, {0.6f, 0.8f, 1.0f}, wood);
  add_box(carcass, {-0.6f, -0.8f, -1.0f}, {-0.6f + t, 0.8f, 1.0f}, wood);
  add_box(carcass, {-0.6f, -0.8f, 0.0f}, {0.6f, 0.8f, t}, wood);
  Mesh& drawer = obj.links[1].visual;
  add_box(drawer, {-0.5f, -0.74f, kDrawerBottomZ}, {0.6f, 0.74f, kDrawerBottomZ + t}, front);
  add_box(drawer, {-0.5f, -0.74f, 0.08f}, {0.6f, -0.74f + t, 0.9f}, front);
  add_box(drawer, {-0.5f, 0.74f - t, 0.08f}, {0.6f, 0.74f, 0.9f}, front);
  add_box(drawer, {-0.5f, -0.74f, 0.08f}, {-0.5f + t, 0.74f, 0.9f}, front);
  add_box(drawer, {0.6f - t, -0.76f, 0.06f}, {0.6f, 0.76f, 0.94f}, front);
  add_box(drawer, {0.6f, -0.2f, 0.45f}, {0.66f, 0.2f, 0.53f}, handle);
  Mesh& door = obj.links[2].visual;
  add_box(door, {0.0f, 0.0f, -0.96f}, {t, 1.56f, -0.04f}, front);
  add_box(door, {t, 1.3f, -0.6f}, {t + 0.06f, 1.38f, -0.4f}, handle);
  const char* names[] = {"carcass", "drawer", "door"};
  for (int l = 0; l < 3; ++l) obj.links[l].name = names[l];
  Joint slide;
  slide.name = "slide";
  slide.type = JointType::Prismatic;
  slide.parent_link = 0;
  slide.child_link = 1;
  slide.axis = Eigen::Vector3d::UnitX();
  slide.upper = 0.8;
  Joint hinge;
  hinge.name = "hinge";
  hinge.type = JointType::Revolute;
  hinge.parent_link = 0;
  hinge.child_link = 2;
  hinge.origin.translation() = Eigen::Vector3d(0.6, -0.78, 0.0);
  hinge.axis = -Eigen::Vector3d::UnitZ();
  hinge.upper = 1.6;
  obj.joints = {slide, hinge};
  obj.links[1].parent_joint = 0;
  obj.links[2].parent_joint = 1;
  return obj;
}

// A block with `parts` small sliding boxes on its top, each its own prismatic joint along +X ([0, 0.4]).
inline ArticulatedObject block_with_sliders(int parts) {
  ArticulatedObject obj;
  obj.id = "test_sliders";
  obj.category = "Test";
  obj.source = "test";
  obj.links.resize(1 + parts);
  add_box(obj.links[0].visual, {-0.8f, -0.9f, -0.6f}, {0.4f, 0.9f, 0.0f}, {0.5f, 0.5f, 0.5f});
  for (int p = 0; p < parts; ++p) {
    const float y0 = -0.9f + 1.8f * p / parts;
    add_box(obj.links[1 + p].visual, {-0.3f, y0 + 0.03f, 0.0f}, {0.1f, y0 + 1.8f / parts - 0.03f, 0.25f},
            {0.2f + 0.1f * p, 0.8f, 0.3f});
    Joint j;
    j.type = JointType::Prismatic;
    j.parent_link = 0;
    j.child_link = 1 + p;
    j.axis = Eigen::Vector3d::UnitX();
    j.upper = 0.4;
    obj.joints.push_back(j);
    obj.links[1 + p].parent_joint = p;
  }
  return obj;
}

inline DatagenConfig tiny_config(int steps = 5) {
  DatagenConfig c;
  c.episode.steps = steps;
  c.cameras.width = c.cameras.height = 64;
  c.observation.num_points = 256;
  c.observation.downsample.leaf_size = 0.04f;
  c.observation.downsample.target_points = 3000;
  c.grid.resolution = 24;
  c.history_leaf = 0.02f;
  return c;
}

}  // namespace sfa::datagen::testing
