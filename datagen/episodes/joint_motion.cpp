#include "datagen/episodes/joint_motion.h"

#include <algorithm>

namespace sfa::datagen {

std::vector<float> rigid_flow(const std::vector<float>& xyz, int stride, const std::vector<int16_t>& link,
                              const std::vector<Eigen::Isometry3d>& before, const std::vector<Eigen::Isometry3d>& after) {
  std::vector<Eigen::Isometry3d> motion(before.size());
  std::vector<char> moves(before.size());
  for (size_t l = 0; l < before.size(); ++l) {
    moves[l] = before[l].matrix() != after[l].matrix();
    motion[l] = after[l] * before[l].inverse();
  }
  const size_t n = link.size();
  std::vector<float> flow(n * 3, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    const int l = link[i];
    if (!moves.at(l)) continue;
    const Eigen::Vector3d p(xyz[i * stride], xyz[i * stride + 1], xyz[i * stride + 2]);
    const Eigen::Vector3d f = motion[l] * p - p;
    for (int a = 0; a < 3; ++a) flow[i * 3 + a] = static_cast<float>(f[a]);
  }
  return flow;
}

WorldAxis joint_axis_world(const ArticulatedObject& obj, const std::vector<Eigen::Isometry3d>& poses, int joint) {
  const Joint& j = obj.joints.at(joint);
  const Eigen::Isometry3d frame = poses.at(j.parent_link) * j.origin;
  return {(frame.linear() * j.axis.normalized()).normalized(), frame.translation()};
}

double draw_joint_target(double q, double lower, double upper, double min_move, double u) {
  const double below = std::max(0.0, (q - min_move) - lower);  // length of [lower, q - min]
  const double above = std::max(0.0, upper - (q + min_move));  // length of [q + min, upper]
  if (below + above <= 0.0) return (q - lower) > (upper - q) ? lower : upper;
  const double x = u * (below + above);
  return x < below ? lower + x : q + min_move + (x - below);
}

PushMove push_flow_move(const Joint& joint, const WorldAxis& axis, double q, double min_move) {
  PushMove m;
  m.revolute = joint.type == JointType::Revolute;
  const double sign = (joint.upper - q) >= (q - joint.lower) ? 1.0 : -1.0;
  m.axis = sign * axis.axis;
  m.pivot = axis.pivot;
  m.amount = m.revolute ? kPushFlowRevolute : kPushFlowPrismatic;
  m.reversible = (q - joint.lower) >= min_move && (joint.upper - q) >= min_move;
  return m;
}

}  // namespace sfa::datagen
