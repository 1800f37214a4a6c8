#include "infer/known_part_push.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace sfa::infer {

const char* known_part_push_name(KnownPartPush k) { return k == KnownPartPush::Net ? "net" : "joint"; }

KnownPartPush parse_known_part_push(const std::string& name) {
  if (name == "net") return KnownPartPush::Net;
  if (name == "joint") return KnownPartPush::Joint;
  throw std::invalid_argument("unknown known-part push '" + name + "' (net or joint)");
}

std::optional<Eigen::Vector3f> joint_push_direction(const PartJoint& joint, const Eigen::Vector3f& point,
                                                    const Eigen::Vector3f& net_direction, double small_turn,
                                                    double small_slide, double min_lever) {
  const Eigen::Vector3d axis = joint.axis.normalized();
  Eigen::Vector3d u = axis;
  if (joint.type == kRevolute) {
    const Eigen::Vector3d r = point.cast<double>() - joint.pivot;
    u = axis.cross(r);
    if (!(u.norm() > min_lever)) return std::nullopt;  // on the hinge line: no lever
  }
  u.normalize();
  const double small = joint.type == kRevolute ? small_turn : small_slide;
  // Positions relative to where the part was first seen: now `motion`, the observed range [lo, hi] around it.
  const double now = joint.motion, lo = joint.observed_lower + now, hi = joint.observed_upper + now;
  double sign;
  if (hi - lo < small && now != 0) {
    sign = now > 0 ? 1 : -1;  // it moved a little this way: go on
  } else if (std::abs(now) < 0.5 * small && hi - lo >= small) {
    sign = hi > -lo ? 1 : -1;  // back where it started (a limit, at rest): towards where it has been
  } else {
    sign = u.dot(net_direction.cast<double>()) >= 0 ? 1 : -1;  // the net's side, along the motion
  }
  return (u * sign).cast<float>();
}

}  // namespace sfa::infer
