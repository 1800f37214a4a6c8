// Physics on the five real PartNet-Mobility objects (skipped where ../shared/partnet-mobility is absent): every
// movable joint, pushed at the point of its part that the joint moves the most, along that point's direction of
// motion, moves by more than the "moved" threshold (or to its limit when the whole range is smaller), stays within
// its limits, and leaves the other limited joints where they were. The force is chosen so that the generalised
// force on the joint is 1 (force x lever = 1): pushes are quasi-static (SimConfig), so a caster wheel with a
// 0.05 lever would turn 20x less than a door under the same force.
#include <gtest/gtest.h>

#include "datagen/objects/kinematics.h"
#include "datagen/objects/load_object.h"
#include "datagen/sim/simulation.h"

namespace sfa::datagen {
namespace {

const std::filesystem::path kRealDir = std::filesystem::path(SFA_SHARED_DIR) / "partnet-mobility";

// The first link with geometry in the subtree below `link` (PartNet helper links have none).
int geometry_link_below(const ArticulatedObject& obj, int link) {
  if (!obj.links[link].visual.faces.empty()) return link;
  for (const auto& j : obj.joints)
    if (j.parent_link == link) {
      const int found = geometry_link_below(obj, j.child_link);
      if (found >= 0) return found;
    }
  return -1;
}

class RealObjectPhysics : public ::testing::TestWithParam<const char*> {};

TEST_P(RealObjectPhysics, EveryMovableJointFollowsAPush) {
  const auto dir = kRealDir / GetParam();
  if (!std::filesystem::exists(dir / "mobility.urdf")) GTEST_SKIP() << "real object folder absent: " << dir;
  const ArticulatedObject obj = load_object(dir);
  const auto rest = rest_state(obj);
  const auto rest_poses = link_poses(obj, rest);
  int pushed = 0;
  for (int j : obj.movable_joints()) {
    const Joint& joint = obj.joints[j];
    const int link = geometry_link_below(obj, joint.child_link);
    ASSERT_GE(link, 0) << joint.name;
    const Eigen::Isometry3d frame = rest_poses[joint.parent_link] * joint.origin;
    const Eigen::Vector3d axis = frame.linear() * joint.axis, pivot = frame.translation();
    // Direction of increasing q unless the rest state sits at the upper limit (scissors: [-0.6, 0]).
    const double sign = (joint.upper - rest[j] >= rest[j] - joint.lower) ? 1.0 : -1.0;
    Eigen::Vector3d best_point = Eigen::Vector3d::Zero(), best_dir = Eigen::Vector3d::Zero();
    double best = -1;
    for (const auto& v : obj.links[link].visual.vertices) {
      const Eigen::Vector3d p = rest_poses[link] * v.cast<double>();
      const Eigen::Vector3d motion = joint.type == JointType::Revolute ? Eigen::Vector3d(axis.cross(p - pivot))
                                                                        : Eigen::Vector3d(axis);
      const double score = joint.type == JointType::Revolute ? motion.norm() : axis.dot(p) * sign;
      if (score > best) { best = score; best_point = p; best_dir = sign * motion.normalized(); }
    }
    SimConfig config;
    config.push_force = joint.type == JointType::Revolute ? 1.0 / best : 1.0;
    Simulation sim(obj, config);
    const PushResult r = sim.push(link, best_point, best_dir);  // its speed: scripts/bench.sh real_objects
    const double threshold = joint.type == JointType::Revolute ? sim.config().moved_revolute
                                                               : sim.config().moved_prismatic;
    const double range = joint.continuous ? 1e9 : joint.upper - joint.lower;
    EXPECT_GT(sign * r.dq[j], std::min(1.05 * threshold, 0.5 * range))
        << obj.id << " " << joint.name << " dq " << r.dq[j] << " range " << range;
    const auto q = sim.joint_positions();
    for (int k : obj.movable_joints()) {
      ASSERT_TRUE(std::isfinite(q[k])) << obj.id << " " << obj.joints[k].name;
      if (obj.joints[k].continuous) continue;
      const double tol = 0.02 * std::max(1.0, obj.joints[k].upper - obj.joints[k].lower);
      EXPECT_GE(q[k], obj.joints[k].lower - tol) << obj.joints[k].name;
      EXPECT_LE(q[k], obj.joints[k].upper + tol) << obj.joints[k].name;
      if (k != j) {
        EXPECT_LT(std::abs(r.dq[k]), 1e-3) << "pushing " << joint.name << " moved " << obj.joints[k].name;
      }
    }
    ++pushed;
  }
  EXPECT_EQ(pushed, (int)obj.movable_joints().size());
}

INSTANTIATE_TEST_SUITE_P(PartNetMobility, RealObjectPhysics,
                         ::testing::Values("40147", "179", "10495", "100032", "7236"),
                         [](const auto& info) { return std::string("object_") + info.param; });

}  // namespace
}  // namespace sfa::datagen
