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

namespace {

// The positive way along the joint at `point` (unit), or nullopt within `min_lever` of a hinge line.
std::optional<Eigen::Vector3d> positive_way(const PartJoint& joint, const Eigen::Vector3f& point, double min_lever) {
  const Eigen::Vector3d axis = joint.axis.normalized();
  if (joint.type != kRevolute) return axis;
  const Eigen::Vector3d u = axis.cross(Eigen::Vector3d(point.cast<double>() - joint.pivot));
  if (!(u.norm() > min_lever)) return std::nullopt;  // on the hinge line: no lever
  return u.normalized();
}

}  // namespace

std::optional<Eigen::Vector3f> joint_push_direction(const PartJoint& joint, const Eigen::Vector3f& point,
                                                    const Eigen::Vector3f& net_direction, double small_turn,
                                                    double small_slide, double min_lever) {
  const std::optional<Eigen::Vector3d> way = positive_way(joint, point, min_lever);
  if (!way) return std::nullopt;
  const Eigen::Vector3d u = *way;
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

int failed_ways(const KnownPart& part, const std::vector<FailedPush>& failed, double min_lever) {
  int ways = 0;
  for (const FailedPush& f : failed) {
    if (f.label != part.label || f.step <= part.last_moved_step) continue;
    const std::optional<Eigen::Vector3d> u = positive_way(part.joint, f.point, min_lever);
    if (!u) continue;
    const double c = u->dot(f.direction.cast<double>().normalized());
    if (c >= 0.5) ways |= 1;
    if (c <= -0.5) ways |= 2;
  }
  return ways;
}

std::optional<Eigen::Vector3f> known_part_direction(const KnownPart& part, const Eigen::Vector3f& point,
                                                    const Eigen::Vector3f& net_direction,
                                                    const std::vector<FailedPush>& failed, double small_turn,
                                                    double small_slide, double min_lever) {
  std::optional<Eigen::Vector3f> d =
      joint_push_direction(part.joint, point, net_direction, small_turn, small_slide, min_lever);
  if (!d) return d;
  const std::optional<Eigen::Vector3d> u = positive_way(part.joint, point, min_lever);
  const int ways = failed_ways(part, failed, min_lever);
  const int way = u->dot(d->cast<double>()) >= 0 ? 1 : 2;
  if (!(ways & way)) return d;
  if (ways & (3 - way)) return std::nullopt;  // both ways failed since it last moved: the net's push
  return Eigen::Vector3f(-*d);
}

}  // namespace sfa::infer
