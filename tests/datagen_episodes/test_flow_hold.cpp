// Flow and hold targets against the analytic motion of the cabinet's joints.
#include <gtest/gtest.h>

#include "datagen/episodes/episode.h"
#include "datagen/episodes/joint_motion.h"
#include "test_objects.h"

namespace sfa::datagen {
namespace {

using testing::three_part_cabinet;
using testing::tiny_config;

Eigen::Vector3d point(const dataset::StepRecord& s, int i) {
  return {s.points[i * 9], s.points[i * 9 + 1], s.points[i * 9 + 2]};
}
Eigen::Vector3d flow(const std::vector<float>& f, int i) { return {f[3 * i], f[3 * i + 1], f[3 * i + 2]}; }

TEST(EpisodeFlow, PrismaticMoveIsAmountTimesAxisOnTheDrawerAndZeroElsewhere) {
  const ArticulatedObject obj = three_part_cabinet();
  const DatagenConfig config = tiny_config(1);
  EpisodePlan plan{{0.0, 0.0}, {{0, 0.5}}};
  const dataset::EpisodeRecord ep = simulate_episode(obj, plan, config, 7);
  ASSERT_EQ(ep.steps.size(), 2u);
  const dataset::StepRecord& s = ep.steps[0];
  int on_drawer = 0;
  for (int i = 0; i < config.observation.num_points; ++i) {
    if (s.link[i] == 1) {
      ++on_drawer;
      EXPECT_NEAR((flow(s.flow, i) - Eigen::Vector3d(0.5, 0, 0)).norm(), 0.0, 1e-6) << i;
      EXPECT_EQ(s.hold[i], 0);
    } else {
      EXPECT_EQ(flow(s.flow, i), Eigen::Vector3d::Zero()) << "static point " << i << " on link " << s.link[i];
      EXPECT_EQ(s.hold[i], 1);
    }
  }
  EXPECT_GT(on_drawer, 10);
  EXPECT_EQ(s.move.joint, 0);
  EXPECT_EQ(s.move.link, 1);
  EXPECT_EQ(s.move.joint_type, 1);
  EXPECT_DOUBLE_EQ(s.move.amount, 0.5);
  EXPECT_FLOAT_EQ(s.move.axis[0], 1.0f);
  EXPECT_FALSE(ep.steps[1].has_move);
  EXPECT_TRUE(ep.steps[1].flow.empty());
}

TEST(EpisodeFlow, RevoluteMoveIsTheRotationAboutTheHingeLine) {
  const ArticulatedObject obj = three_part_cabinet();
  const DatagenConfig config = tiny_config(1);
  const double angle = 1.1;
  EpisodePlan plan{{0.0, 0.0}, {{1, angle}}};
  const dataset::EpisodeRecord ep = simulate_episode(obj, plan, config, 3);
  const dataset::StepRecord& s = ep.steps[0];
  // The hinge of three_part_cabinet: the line through (0.6, -0.78, 0) along -Z.
  const Eigen::Vector3d pivot(0.6, -0.78, 0.0), axis(0, 0, -1);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  int on_door = 0;
  for (int i = 0; i < config.observation.num_points; ++i) {
    const Eigen::Vector3d p = point(s, i);
    if (s.link[i] == 2) {
      ++on_door;
      const Eigen::Vector3d expected = pivot + R * (p - pivot) - p;
      EXPECT_NEAR((flow(s.flow, i) - expected).norm(), 0.0, 1e-5) << i;
    } else {
      EXPECT_EQ(flow(s.flow, i), Eigen::Vector3d::Zero()) << i;
    }
    // hold is exactly |flow| < epsilon; every static point is a hold point.
    EXPECT_EQ(s.hold[i], flow(s.flow, i).norm() < config.episode.hold_epsilon ? 1 : 0);
    if (s.link[i] != 2) {
      EXPECT_EQ(s.hold[i], 1);
    }
  }
  EXPECT_GT(on_door, 10);
  EXPECT_EQ(s.move.joint_type, 0);
  EXPECT_NEAR((Eigen::Vector3d(s.move.axis[0], s.move.axis[1], s.move.axis[2]) - axis).norm(), 0.0, 1e-6);
  EXPECT_NEAR((Eigen::Vector3d(s.move.pivot[0], s.move.pivot[1], s.move.pivot[2]) - pivot).norm(), 0.0, 1e-6);
}

TEST(EpisodeFlow, FlowAllMovesEveryUndiscoveredPartAndMatchesTheRealMoveOnTheChosenOne) {
  const ArticulatedObject obj = three_part_cabinet();
  const DatagenConfig config = tiny_config(2);
  EpisodePlan plan{{0.0, 0.0}, {{1, 0.9}, {1, 0.3}}};
  const dataset::EpisodeRecord ep = simulate_episode(obj, plan, config, 11);
  const dataset::StepRecord& s0 = ep.steps[0];
  for (int i = 0; i < config.observation.num_points; ++i) {
    const Eigen::Vector3d fa = flow(s0.flow_all, i);
    if (s0.link[i] == 0) {
      EXPECT_EQ(fa, Eigen::Vector3d::Zero());
    }
    if (s0.link[i] == 2) {
      EXPECT_NEAR((fa - flow(s0.flow, i)).norm(), 0.0, 1e-6);  // the real move
    }
    if (s0.link[i] == 1) {  // the drawer, undiscovered: a hypothetical slide along +X by >= the minimum
      EXPECT_NEAR(fa.y(), 0.0, 1e-6);
      EXPECT_NEAR(fa.z(), 0.0, 1e-6);
      EXPECT_GE(std::abs(fa.x()), config.episode.min_move_prismatic - 1e-6);
      EXPECT_LE(std::abs(fa.x()), 0.8 + 1e-6);
      EXPECT_EQ(flow(s0.flow, i), Eigen::Vector3d::Zero());
    }
  }
  // Step 1: the door is discovered, so only the drawer (still undiscovered) has flow_all.
  const dataset::StepRecord& s1 = ep.steps[1];
  for (int i = 0; i < config.observation.num_points; ++i) {
    if (s1.link[i] != 1) {
      EXPECT_EQ(flow(s1.flow_all, i), Eigen::Vector3d::Zero()) << i;
    } else {
      EXPECT_GT(flow(s1.flow_all, i).norm(), 0.09);
    }
  }
}

TEST(EpisodeFlow, PushFlowIsTheCanonicalMoveTowardsTheFartherLimit) {
  const ArticulatedObject obj = three_part_cabinet();
  const DatagenConfig config = tiny_config(2);
  // Drawer half open at 0.5 of [0, 0.8] (room both ways, farther limit below), door closed at 0 of [0, 1.6].
  EpisodePlan plan{{0.5, 0.0}, {{1, 0.9}, {0, 0.1}}};
  const dataset::EpisodeRecord ep = simulate_episode(obj, plan, config, 5);
  const dataset::StepRecord& s0 = ep.steps[0];
  const Eigen::Vector3d pivot(0.6, -0.78, 0.0), axis(0, 0, -1);
  int door = 0, drawer = 0;
  for (int i = 0; i < config.observation.num_points; ++i) {
    const Eigen::Vector3d g = flow(s0.push_flow, i);
    if (s0.link[i] == 0) {
      EXPECT_EQ(g, Eigen::Vector3d::Zero()) << i;
      EXPECT_EQ(s0.push_reversible[i], 0) << i;
    } else if (s0.link[i] == 1) {  // 0.3 along -X: 0.5 - 0 > 0.8 - 0.5
      ++drawer;
      EXPECT_NEAR((g - Eigen::Vector3d(-0.3, 0, 0)).norm(), 0.0, 1e-6) << i;
      EXPECT_EQ(s0.push_reversible[i], 1) << i;
    } else {  // 0.5 rad about the hinge towards the upper limit, at the closed limit: one way only
      ++door;
      const Eigen::Vector3d expected = 0.5 * axis.cross(point(s0, i) - pivot);
      EXPECT_NEAR((g - expected).norm(), 0.0, 1e-5) << i;
      EXPECT_EQ(s0.push_reversible[i], 0) << i;
      // The tangent of the real opening move at the start: the flow of a small move points the same way.
      EXPECT_GT(g.normalized().dot(flow(s0.flow, i).normalized()), 0.85) << i;
    }
  }
  EXPECT_GT(door, 10);
  EXPECT_GT(drawer, 10);
  // Step 1: the door is discovered; only the drawer has a push target.
  const dataset::StepRecord& s1 = ep.steps[1];
  for (int i = 0; i < config.observation.num_points; ++i)
    if (s1.link[i] != 1) {
      EXPECT_EQ(flow(s1.push_flow, i), Eigen::Vector3d::Zero()) << i;
    }
}

TEST(JointTarget, DrawsFromTheAllowedSetOrTheFartherLimit) {
  // q = 0.5 in [0, 1], min 0.1: allowed [0, 0.4] U [0.6, 1], total length 0.8.
  EXPECT_DOUBLE_EQ(draw_joint_target(0.5, 0.0, 1.0, 0.1, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(draw_joint_target(0.5, 0.0, 1.0, 0.1, 0.25), 0.2);
  EXPECT_DOUBLE_EQ(draw_joint_target(0.5, 0.0, 1.0, 0.1, 0.5), 0.6);
  EXPECT_DOUBLE_EQ(draw_joint_target(0.5, 0.0, 1.0, 0.1, 0.75), 0.8);
  // At the closed limit only [q + min, upper] remains.
  EXPECT_DOUBLE_EQ(draw_joint_target(0.0, 0.0, 1.0, 0.1, 0.0), 0.1);
  // Range shorter than the minimum: the farther limit.
  EXPECT_DOUBLE_EQ(draw_joint_target(0.02, 0.0, 0.05, 0.1, 0.3), 0.05);
  EXPECT_DOUBLE_EQ(draw_joint_target(0.04, 0.0, 0.05, 0.1, 0.3), 0.0);
}

}  // namespace
}  // namespace sfa::datagen
