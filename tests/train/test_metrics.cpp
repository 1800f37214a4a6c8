// Validation metrics on hand-computed examples.
#include <gtest/gtest.h>

#include <cmath>

#include "models/joint_geometry.h"
#include "train/metrics.h"

using namespace sfa;
using namespace sfa::train;
using namespace sfa::models;

TEST(TrainMetrics, TopKHoldPrecision) {
  const float scores[] = {0.9f, 0.1f, 0.8f, 0.7f};
  const float labels[] = {1, 0, 0, 1};
  EXPECT_DOUBLE_EQ(topk_hold_precision(scores, labels, 4, 2), 0.5);       // points 0, 2
  EXPECT_DOUBLE_EQ(topk_hold_precision(scores, labels, 4, 3), 2.0 / 3);   // points 0, 2, 3
  EXPECT_DOUBLE_EQ(topk_hold_precision(scores, labels, 4, 100), 0.5);     // k = n
}

TEST(TrainMetrics, BestPushAngle) {
  const float flow[] = {0, 0, 0.1f, 2, 0, 0, 0, 1, 0};
  const float gt[] = {0, 0, 0, 1, 1, 0, 0, 0, 0};
  const PushOutcome o = best_push(flow, gt, 3, 1e-4);
  EXPECT_TRUE(o.on_moving_point);
  EXPECT_NEAR(o.angle_deg, 45.0, 1e-5);
  const float flow2[] = {0, 0, 0.1f, 0.5f, 0, 0, 0, 1, 0};  // best = point 2, which does not move
  const PushOutcome s = best_push(flow2, gt, 3, 1e-4);
  EXPECT_FALSE(s.on_moving_point);
  EXPECT_EQ(s.angle_deg, 90.0);
}

TEST(TrainMetrics, BestPushAcceptsEitherSignWhereThePartMovesBothWays) {
  // Best push = point 1, predicted (-2, 0, 0) against a target (1, 1, 0): 135 degrees signed, 45 either sign.
  const float flow[] = {0, 0, 0.1f, -2, 0, 0};
  const float gt[] = {0, 0, 0, 1, 1, 0};
  const float one_way[] = {0, 0}, both_ways[] = {0, 1};
  EXPECT_NEAR(best_push(flow, gt, 2, 1e-4, one_way).angle_deg, 135.0, 1e-5);
  EXPECT_NEAR(best_push(flow, gt, 2, 1e-4, both_ways).angle_deg, 45.0, 1e-5);
  EXPECT_NEAR(best_push(flow, gt, 2, 1e-4).angle_deg, 135.0, 1e-5);
}

TEST(TrainMetrics, PartIoU) {
  const int64_t pred[] = {0, 1, 1, 2, 2, 2};
  const int64_t gt[] = {0, 1, 2, 2, 2, 1};
  const auto iou = part_ious(pred, gt, 6);
  ASSERT_EQ(iou.size(), 2u);
  EXPECT_DOUBLE_EQ(iou.at(1), 1.0 / 3);
  EXPECT_DOUBLE_EQ(iou.at(2), 0.5);
}

TEST(TrainMetrics, EstimateJointFromVoxelOutputs) {
  models::VoxelGrid grid;
  grid.resolution = 8;
  const int64_t v = 8, vol = v * v * v;
  std::vector<float> out(5 * vol, 0.0f), mask(vol, 0.0f);
  const float size = grid.voxel_size();
  for (int64_t x : {10, 77, 130, 200, 333, 411}) {
    mask[x] = 1;
    out[x] = 3;                // type logit
    out[3 * vol + x] = 2;      // axis (0, 0, 2)
    const int64_t i = x / 64, j = (x / 8) % 8, k = x % 8;
    const Vec3 c{-1.5 + (i + 0.5) * size, -1.5 + (j + 0.5) * size, -1.5 + (k + 0.5) * size};
    out[4 * vol + x] = static_cast<float>(distance_to_line(c, {0.3, 0.3, 0}, {0, 0, 1}));
  }
  const JointEstimate e = estimate_joint(out.data(), mask.data(), grid);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.prismatic_probability, 1 / (1 + std::exp(-3.0)), 1e-9);
  EXPECT_NEAR(e.axis[2], 1.0, 1e-12);
  EXPECT_NEAR(e.pivot[0], 0.3, 1e-4);  // float distances
  EXPECT_NEAR(e.pivot[1], 0.3, 1e-4);
  std::vector<float> none(vol, 0.0f);
  EXPECT_FALSE(estimate_joint(out.data(), none.data(), grid).valid);
}

TEST(TrainMetrics, MetricTableMeansInOrder) {
  MetricTable t;
  t.add("b", 1);
  t.add("a", 2);
  t.add("b", 3);
  const auto m = t.means();
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].first, "b");
  EXPECT_DOUBLE_EQ(m[0].second, 2.0);
  EXPECT_DOUBLE_EQ(m[1].second, 2.0);
}
