// Hand-built meshes for the render/observe tests (no loader needed).
#pragma once
#include "datagen/objects/articulated_object.h"
#include "datagen/render/triangle_soup.h"

namespace sfa::testing {

// Axis-aligned box [lo, hi] as 12 triangles (6 faces), one colour.
inline datagen::Mesh box_mesh(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, const Eigen::Vector3f& colour) {
  datagen::Mesh m;
  for (int c = 0; c < 8; ++c)
    m.vertices.emplace_back(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z());
  // Faces as quads of corner ids (bit 0 = x, bit 1 = y, bit 2 = z), outward counter-clockwise.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.faces.emplace_back(q[0], q[1], q[2]);
    m.faces.emplace_back(q[0], q[2], q[3]);
  }
  m.face_colors.assign(m.faces.size(), colour);
  return m;
}

inline datagen::TriangleSoup box_soup(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, int link = 0,
                                      const Eigen::Vector3f& colour = Eigen::Vector3f(0.8f, 0.4f, 0.2f)) {
  datagen::TriangleSoup soup;
  soup.append(box_mesh(lo, hi, colour), Eigen::Isometry3d::Identity(), link);
  return soup;
}

// Distance of p from the surface of the box [lo, hi].
inline float box_surface_distance(const Eigen::Vector3f& p, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  const Eigen::Vector3f centre = 0.5f * (lo + hi), half = 0.5f * (hi - lo);
  const Eigen::Vector3f d = (p - centre).cwiseAbs() - half;
  const float outside = d.cwiseMax(0.0f).norm();
  return outside > 0 ? outside : -d.maxCoeff();
}

}  // namespace sfa::testing

namespace sfa::testing {

// A box [-0.6,0.6]^2 x [-0.6,0.4] and a lid slab hinged along its -X edge (axis -Y, so positive q lifts the
// lid), limits [0, pi/2]. A fixed `base` root link without geometry
// sits above the box link, as in PartNet-Mobility files.
inline datagen::ArticulatedObject box_with_lid() {
  datagen::ArticulatedObject obj;
  obj.id = "box_with_lid";
  obj.links.resize(3);
  obj.links[0].name = "base";
  obj.links[1].name = "box";
  obj.links[1].visual = box_mesh({-0.6f, -0.6f, -0.6f}, {0.6f, 0.6f, 0.4f}, {0.3f, 0.5f, 0.8f});
  obj.links[2].name = "lid";
  obj.links[2].visual = box_mesh({0.0f, -0.6f, 0.0f}, {1.2f, 0.6f, 0.1f}, {0.9f, 0.6f, 0.1f});
  datagen::Joint fixed;
  fixed.parent_link = 0;
  fixed.child_link = 1;
  datagen::Joint hinge;
  hinge.type = datagen::JointType::Revolute;
  hinge.parent_link = 1;
  hinge.child_link = 2;
  hinge.origin.translation() = Eigen::Vector3d(-0.6, 0.0, 0.4);
  hinge.axis = -Eigen::Vector3d::UnitY();
  hinge.lower = 0.0;
  hinge.upper = M_PI / 2;
  obj.joints = {fixed, hinge};
  obj.links[1].parent_joint = 0;
  obj.links[2].parent_joint = 1;
  return obj;
}

}  // namespace sfa::testing
