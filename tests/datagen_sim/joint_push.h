// The push that moves one joint the most, shared by tests/datagen_sim/test_real_objects_sim.cpp (which checks the
// joint follows it) and bench/bench_real_objects.cpp (which times it): at the vertex of the joint's part that the
// joint moves the most, along that vertex's direction of motion, with the force that makes the generalised force
// on the joint 1 (force x lever = 1).
#pragma once
#include <Eigen/Geometry>
#include <vector>

#include "datagen/objects/articulated_object.h"

namespace sfa::datagen::testing {

// The first link with geometry in the subtree below `link` (PartNet helper links have none), -1 when none.
inline int geometry_link_below(const ArticulatedObject& obj, int link) {
  if (!obj.links[link].visual.faces.empty()) return link;
  for (const auto& j : obj.joints)
    if (j.parent_link == link) {
      const int found = geometry_link_below(obj, j.child_link);
      if (found >= 0) return found;
    }
  return -1;
}

struct JointPush {
  int link = -1;     // the link pushed; -1: the joint's subtree has no geometry (then nothing else is set)
  double sign = 1;   // +1 pushes towards increasing q, -1 when the rest state sits nearer the upper limit
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), dir = Eigen::Vector3d::Zero();
  double force = 1;  // SimConfig::push_force for this push
};

// `rest` and `rest_poses`: the object's rest state and its link poses there.
inline JointPush strongest_push(const ArticulatedObject& obj, const std::vector<double>& rest,
                                const std::vector<Eigen::Isometry3d>& rest_poses, int j) {
  const Joint& joint = obj.joints[j];
  JointPush push;
  push.link = geometry_link_below(obj, joint.child_link);
  if (push.link < 0) return push;
  const Eigen::Isometry3d frame = rest_poses[joint.parent_link] * joint.origin;
  const Eigen::Vector3d axis = frame.linear() * joint.axis, pivot = frame.translation();
  // Direction of increasing q unless the rest state sits at the upper limit (scissors: [-0.6, 0]).
  push.sign = (joint.upper - rest[j] >= rest[j] - joint.lower) ? 1.0 : -1.0;
  double best = -1;
  for (const auto& v : obj.links[push.link].visual.vertices) {
    const Eigen::Vector3d p = rest_poses[push.link] * v.cast<double>();
    const Eigen::Vector3d motion =
        joint.type == JointType::Revolute ? Eigen::Vector3d(axis.cross(p - pivot)) : Eigen::Vector3d(axis);
    const double score = joint.type == JointType::Revolute ? motion.norm() : axis.dot(p) * push.sign;
    if (score > best) {
      best = score;
      push.point = p;
      push.dir = push.sign * motion.normalized();
    }
  }
  push.force = joint.type == JointType::Revolute ? 1.0 / best : 1.0;
  return push;
}

}  // namespace sfa::datagen::testing
