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
#include "tests/datagen_sim/joint_push.h"

namespace sfa::datagen {
namespace {

const std::filesystem::path kRealDir = std::filesystem::path(SFA_SHARED_DIR) / "partnet-mobility";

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
    const testing::JointPush push = testing::strongest_push(obj, rest, rest_poses, j);
    ASSERT_GE(push.link, 0) << joint.name;
    const double sign = push.sign;
    SimConfig config;
    config.push_force = push.force;
    Simulation sim(obj, config);
    const PushResult r = sim.push(push.link, push.point, push.dir);  // its speed: scripts/bench.sh real_objects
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
