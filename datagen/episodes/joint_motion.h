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

// The push net's target motion of one part (dataset field push_flow, docs/dataset.md): the instantaneous motion
// of a move by a fixed amount — kPushFlowRevolute radians about the axis, kPushFlowPrismatic along it — towards
// the farther limit (the side GT-Act pushes to). Fixed, so a point's target magnitude is its lever arm, not a
// drawn amount; `reversible` when both sides have at least min_move of room (either sign is then a good push).
inline constexpr double kPushFlowRevolute = 0.5;   // radians
inline constexpr double kPushFlowPrismatic = 0.3;  // normalised units (the object spans 2)
struct PushMove {
  bool revolute = true;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  // signed: includes the direction towards the farther limit
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();
  double amount = 0.0;
  bool reversible = false;
  // The motion of world point p: amount * (axis x (p - pivot)) for a revolute joint, amount * axis for a prismatic.
  Eigen::Vector3d flow_at(const Eigen::Vector3d& p) const {
    return amount * (revolute ? Eigen::Vector3d(axis.cross(p - pivot)) : axis);
  }
};
PushMove push_flow_move(const Joint& joint, const WorldAxis& axis, double q, double min_move);

}  // namespace sfa::datagen
