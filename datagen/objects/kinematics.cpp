#include "datagen/objects/kinematics.h"

#include <algorithm>
#include <stdexcept>

namespace sfa::datagen {

namespace {

// Motion of a joint's child frame relative to the joint frame for joint value q.
Eigen::Isometry3d joint_motion(const Joint& joint, double q) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  if (joint.type == JointType::Revolute) m.linear() = Eigen::AngleAxisd(q, joint.axis.normalized()).toRotationMatrix();
  else if (joint.type == JointType::Prismatic) m.translation() = q * joint.axis.normalized();
  return m;
}

}  // namespace

std::vector<Eigen::Isometry3d> link_poses(const ArticulatedObject& obj, const std::vector<double>& q) {
  if (q.size() != obj.joints.size())
    throw std::invalid_argument("link_poses: object '" + obj.id + "' has " + std::to_string(obj.joints.size()) +
                                " joints but q has " + std::to_string(q.size()) + " entries");
  const size_t n_links = obj.links.size();
  std::vector<Eigen::Isometry3d> poses(n_links, Eigen::Isometry3d::Identity());
  std::vector<char> known(n_links, 0);
  if (n_links == 0) return poses;
  known.at(obj.root_link) = 1;
  // Joints are stored in topological order, so one pass suffices; the loop also copes with objects built in code
  // whose joints are not ordered (each pass resolves at least one joint of a valid tree).
  std::vector<char> done(obj.joints.size(), 0);
  for (size_t remaining = obj.joints.size(); remaining > 0;) {
    size_t resolved = 0;
    for (size_t j = 0; j < obj.joints.size(); ++j) {
      const Joint& joint = obj.joints[j];
      if (done[j] || !known.at(joint.parent_link)) continue;
      const double qj = joint.movable() ? q[j] : 0.0;
      poses.at(joint.child_link) = poses[joint.parent_link] * joint.origin * joint_motion(joint, qj);
      known[joint.child_link] = 1;
      done[j] = 1;
      ++resolved;
    }
    if (resolved == 0)
      throw std::invalid_argument("link_poses: object '" + obj.id + "' has joints not connected to the root link");
    remaining -= resolved;
  }
  return poses;
}

std::vector<double> rest_state(const ArticulatedObject& obj) {
  std::vector<double> q(obj.joints.size(), 0.0);
  for (size_t j = 0; j < obj.joints.size(); ++j)
    if (obj.joints[j].movable()) q[j] = std::clamp(0.0, obj.joints[j].lower, obj.joints[j].upper);
  return q;
}

}  // namespace sfa::datagen
