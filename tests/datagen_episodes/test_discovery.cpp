// Discovery order and part labels over whole episodes (SPEC §2: 1 base + undiscovered, 2..6 discovered).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "datagen/episodes/episode.h"
#include "datagen/episodes/part_labels.h"
#include "test_objects.h"

namespace sfa::datagen {
namespace {

TEST(EpisodePlan, UndiscoveredPartsFirstThenDiscoveredOnesWithLargeEnoughMoves) {
  const ArticulatedObject obj = testing::three_part_cabinet();
  EpisodeConfig config;
  std::set<int> first_orders;
  for (uint64_t seed = 0; seed < 12; ++seed) {
    const EpisodePlan plan = plan_episode(obj, config, seed);
    ASSERT_EQ(plan.moves.size(), 5u);
    EXPECT_EQ(plan.q0, std::vector<double>({0.0, 0.0}));
    EXPECT_NE(plan.moves[0].joint, plan.moves[1].joint) << "both parts before any repeat";
    first_orders.insert(plan.moves[0].joint);
    std::vector<double> q = plan.q0;
    for (const PlannedMove& m : plan.moves) {
      const Joint& j = obj.joints[m.joint];
      EXPECT_GE(m.q_after, j.lower);
      EXPECT_LE(m.q_after, j.upper);
      const double min = j.type == JointType::Revolute ? config.min_move_revolute : config.min_move_prismatic;
      EXPECT_GE(std::abs(m.q_after - q[m.joint]), min - 1e-12);
      q[m.joint] = m.q_after;
    }
    const EpisodePlan again = plan_episode(obj, config, seed);
    EXPECT_EQ(again.moves.size(), plan.moves.size());
    for (size_t t = 0; t < plan.moves.size(); ++t) EXPECT_EQ(again.moves[t].q_after, plan.moves[t].q_after);
  }
  EXPECT_EQ(first_orders.size(), 2u) << "the order of undiscovered parts is random";
}

TEST(EpisodeLabels, ThreePartObjectOverFiveSteps) {
  const ArticulatedObject obj = testing::three_part_cabinet();
  const DatagenConfig config = testing::tiny_config(5);
  const EpisodePlan plan = plan_episode(obj, config.episode, 21);
  const dataset::EpisodeRecord ep = simulate_episode(obj, plan, config, 21);
  ASSERT_EQ(ep.steps.size(), 6u);
  const int first = plan.moves[0].joint, second = plan.moves[1].joint;
  EXPECT_EQ(ep.discovery_order, std::vector<int32_t>({first, second}));
  // Label of link l at step t: 1 until its joint's first move, then 2 / 3 in discovery order.
  const auto expected = [&](int link, int t) {
    const int joint = obj.links[link].parent_joint;
    if (joint == first && t >= 1) return 2;
    if (joint == second && t >= 2) return 3;
    return 1;
  };
  for (int t = 0; t <= 5; ++t) {
    const dataset::StepRecord& s = ep.steps[t];
    std::set<int> seen;
    for (int i = 0; i < config.observation.num_points; ++i) {
      EXPECT_EQ(s.label[i], expected(s.link[i], t)) << "t " << t << " point " << i;
      seen.insert(s.label[i]);
    }
    EXPECT_EQ(*seen.rbegin(), std::min(t, 2) + 1) << "highest label present at step " << t;
    for (uint8_t l : s.history.labels) EXPECT_LE(l, std::min(t, 2) + 1);
    if (t < 5) {
      EXPECT_EQ(s.move.first_move, t < 2);
      EXPECT_EQ(s.move.label, s.move.joint == first ? 2 : 3);
      EXPECT_EQ(s.move.joint, plan.moves[t].joint);
    }
  }
}

TEST(EpisodeLabels, PartsBeyondTheFifthDiscoveredStayAtLabelOne) {
  const ArticulatedObject obj = testing::block_with_sliders(7);
  const DatagenConfig config = testing::tiny_config(7);
  const EpisodePlan plan = plan_episode(obj, config.episode, 4);
  std::set<int> distinct;
  for (const PlannedMove& m : plan.moves) distinct.insert(m.joint);
  ASSERT_EQ(distinct.size(), 7u) << "seven undiscovered parts, seven first moves";
  const dataset::EpisodeRecord ep = simulate_episode(obj, plan, config, 4);
  const dataset::StepRecord& last = ep.steps[7];
  for (int t = 0; t < 7; ++t) EXPECT_EQ(ep.steps[t].move.label, t < 5 ? 2 + t : 1) << t;
  std::vector<int> label_of_joint(7);
  for (int k = 0; k < 7; ++k) label_of_joint[plan.moves[k].joint] = k < 5 ? 2 + k : 1;
  std::set<int> labels;
  for (int i = 0; i < config.observation.num_points; ++i) {
    const int link = last.link[i];
    EXPECT_EQ(last.label[i], link == 0 ? 1 : label_of_joint[link - 1]);
    labels.insert(last.label[i]);
  }
  EXPECT_EQ(labels, std::set<int>({1, 2, 3, 4, 5, 6}));
  for (uint8_t l : last.history.labels) EXPECT_LE(l, 6);

  PartLabels direct(obj);
  for (int k = 0; k < 7; ++k) EXPECT_TRUE(direct.discover(plan.moves[k].joint));
  EXPECT_FALSE(direct.discover(plan.moves[0].joint));
  EXPECT_EQ(direct.joint_label(plan.moves[4].joint), 6);
  EXPECT_EQ(direct.joint_label(plan.moves[5].joint), 1);
  EXPECT_EQ(direct.link_label(0), 1);
}

TEST(EpisodePlan, ObjectWithoutMovableJointIsAClearError) {
  ArticulatedObject obj = testing::three_part_cabinet();
  for (Joint& j : obj.joints) j.upper = j.lower;
  try {
    plan_episode(obj, EpisodeConfig{}, 0);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("test_cabinet"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no movable joint"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace sfa::datagen
