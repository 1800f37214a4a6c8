// Exact rigid motion of a move: per-point flow from forward kinematics, and the moved joint's axis and pivot in
// the world frame. A move changes one joint's state; every link whose FK pose changes moves rigidly with
// p' = T_after * T_before^-1 * p. Links whose pose is bit-identical before and after get exactly zero flow.
#pragma once
#include <Eigen/Geometry>
#include <vector>

#include "datagen/objects/articulated_object.h"

namespace sfa::datagen {

// flow [n, 3] of points xyz [n, 9-or-3 strided by `stride`] on links `link` between two sets of link poses.
std::vector<float> rigid_flow(const std::vector<float>& xyz, int stride, const std::vector<int16_t>& link,
                              const std::vector<Eigen::Isometry3d>& before, const std::vector<Eigen::Isometry3d>& after);

struct WorldAxis {
  Eigen::Vector3d axis;   // unit
  Eigen::Vector3d pivot;  // joint frame origin: a point on a revolute axis
};
// The joint's axis line at link poses `poses` (the joint frame is parent pose * origin).
WorldAxis joint_axis_world(const ArticulatedObject& obj, const std::vector<Eigen::Isometry3d>& poses, int joint);

// A new state for a joint at q inside [lower, upper], at least `min_move` away, uniform over the allowed set
// [lower, q - min] U [q + min, upper]; when that set is empty, the farther limit. `u` is uniform in [0, 1).
double draw_joint_target(double q, double lower, double upper, double min_move, double u);

}  // namespace sfa::datagen
