// Training losses on hand-computed examples (with masks: the joint loss sees only the moved part's voxels), the
// joint-target geometry (pivot distance, reading a pivot back, canonical axis) and the augmentation transforms.
#include <gtest/gtest.h>

#include <cmath>

#include "models/voxel_volume.h"
#include "tensor/ops.h"
#include "train/augment.h"
#include "models/joint_geometry.h"
#include "train/losses.h"

using namespace sfa;
using namespace sfa::train;
using namespace sfa::models;

TEST(TrainLosses, HoldBceWithPositiveWeight) {
  // x = 0, y = 1, pw = 2: 2 ln 2; x = 2, y = 0: 2 + log1p(e^-2). Mean of the two.
  const Tensor logits = Tensor::from_vector<float>({0, 2}, {2});
  const Tensor target = Tensor::from_vector<float>({1, 0}, {2});
  const double expected = (2 * std::log(2.0) + 2 + std::log1p(std::exp(-2.0))) / 2;
  EXPECT_NEAR(hold_loss(logits, target, 2.0).item(), expected, 1e-6);
  EXPECT_NEAR(expected, 1.7566110, 1e-6);
}

TEST(TrainLosses, PushMse) {
  const Tensor flow = Tensor::from_vector<float>({1, 0, 0, 0, 2, 0}, {2, 3});
  const Tensor gt = Tensor::from_vector<float>({0, 0, 0, 0, 1, 0}, {2, 3});
  const Tensor moving = Tensor::from_vector<float>({0, 1}, {2, 1});
  EXPECT_NEAR(push_loss(flow, gt, moving, 1.0).item(), 2.0 / 6.0, 1e-7);
}

TEST(TrainLosses, PushMseWeightsMovingPoints) {
  // Point 0 still (squared error 1), point 1 moving (squared error 1 + 4 = 5), weight 4 on the moving one:
  // (1 * 1 + 4 * 5) / (3 * (1 + 4)) = 21 / 15.
  const Tensor flow = Tensor::from_vector<float>({1, 0, 0, 0, 2, 2}, {2, 3});
  const Tensor gt = Tensor::from_vector<float>({0, 0, 0, 0, 1, 0}, {2, 3});
  const Tensor moving = Tensor::from_vector<float>({0, 1}, {2, 1});
  EXPECT_NEAR(push_loss(flow, gt, moving, 4.0).item(), 21.0 / 15.0, 1e-6);
  // Gradient of the weighted loss at point 1, x: 2 * 4 * (0 - 0) / 15 = 0; y: 2 * 4 * (2 - 1) / 15.
  Tensor f = flow.detach();
  f.set_requires_grad(true);
  push_loss(f, gt, moving, 4.0).backward();
  EXPECT_NEAR(f.grad().data<float>()[4], 8.0 / 15.0, 1e-6);
  EXPECT_NEAR(f.grad().data<float>()[0], 2.0 / 15.0, 1e-6);
}

TEST(TrainLosses, SignedPushTargetTakesTheNearerSignOnlyWhereReversible) {
  // Rows: reversible and pointing away (turned), reversible and along (kept), one-way and pointing away (kept).
  const Tensor flow = Tensor::from_vector<float>({-1, 0, 0, 1, 0, 0, -1, 0, 0}, {3, 3});
  const Tensor gt = Tensor::from_vector<float>({0.5f, 0.5f, 0, 0.5f, 0, 0, 0.5f, 0, 0}, {3, 3});
  const Tensor reversible = Tensor::from_vector<float>({1, 1, 0}, {3});
  const Tensor t = signed_push_target(flow, gt, reversible);
  const std::vector<float> expected{-0.5f, -0.5f, 0, 0.5f, 0, 0, 0.5f, 0, 0};
  ASSERT_EQ(t.numel(), 9);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(t.data<float>()[i], expected[i]) << i;
  // The MSE against it is the min over ±g on the reversible rows: (0.25 + 0.25 + 0.25 + 0 + 2.25) / 9.
  const Tensor moving = Tensor::from_vector<float>({1, 1, 1}, {3, 1});
  EXPECT_NEAR(push_loss(flow, t, moving, 1.0).item(), 3.0 / 9.0, 1e-7);
  EXPECT_THROW(signed_push_target(flow, gt, Tensor::from_vector<float>({1, 1}, {2})), std::invalid_argument);
}

TEST(TrainLosses, PushDirectionLossCountsOnlyMovingRows) {
  // Row 0 moving, at 90 degrees (1 - cos = 1); row 1 moving, same direction (0); row 2 still, opposite (ignored).
  const Tensor flow = Tensor::from_vector<float>({1, 0, 0, 0, 2, 0, -1, 0, 0}, {3, 3});
  const Tensor gt = Tensor::from_vector<float>({0, 1, 0, 0, 0.5f, 0, 1, 0, 0}, {3, 3});
  const Tensor moving = Tensor::from_vector<float>({1, 1, 0}, {3, 1});
  EXPECT_NEAR(push_direction_loss(flow, gt, moving).item(), 0.5, 1e-6);
  const Tensor none = Tensor::from_vector<float>({0, 0, 0}, {3, 1});
  EXPECT_EQ(push_direction_loss(flow, gt, none).item(), 0.0);
}

TEST(TrainLosses, AggregationClassWeights) {
  // Voxel 0: uniform logits, target 0 (weight 0.5): ln 7. Voxel 1: logit ln 6 on class 2, target 2: ln 2.
  std::vector<float> l(7 * 2, 0.0f);
  l[2 * 2 + 1] = static_cast<float>(std::log(6.0));  // [1, 7, 1, 1, 2]: channel 2, voxel 1
  const Tensor logits = Tensor::from_vector(l, {1, 7, 1, 1, 2});
  const Tensor target = Tensor::from_vector<int64_t>({0, 2}, {1, 1, 1, 2});
  const std::array<double, 7> w{0.5, 1, 1, 1, 1, 1, 1};
  const double expected = (0.5 * std::log(7.0) + std::log(2.0)) / 1.5;
  EXPECT_NEAR(aggregation_loss(logits, target, w).item(), expected, 1e-6);
  EXPECT_NEAR(expected, 1.1107346, 1e-6);
}

TEST(TrainLosses, OccupancyCountsOnlyCreatableChildren) {
  // Level 1: logits 0 (BCE ln 2 each, positives × kOccupancyPosWeight); masked-out entries hold logit 5 vs
  // target 0 and must not count. Level 2: one creatable child, logit 2, target 1: pw · log1p(e^-2). The loss is
  // the mean of the two levels.
  SparseDecoderAux aux;
  aux.child_logits = {Tensor::from_vector<float>({0, 0, 5, 5, 0, 0, 5, 5}, {1, 8}),
                      Tensor::from_vector<float>({2, 9, 9, 9, 9, 9, 9, 9}, {1, 8})};
  aux.child_targets = {Tensor::from_vector<float>({1, 0, 0, 0, 1, 1, 0, 0}, {1, 8}),
                       Tensor::from_vector<float>({1, 0, 0, 0, 0, 0, 0, 0}, {1, 8})};
  aux.child_masks = {Tensor::from_vector<float>({1, 1, 0, 0, 1, 1, 0, 0}, {1, 8}),
                     Tensor::from_vector<float>({1, 0, 0, 0, 0, 0, 0, 0}, {1, 8})};
  const double pw = kOccupancyPosWeight;
  const double expected = ((3 * pw + 1) * std::log(2.0) / 4 + pw * std::log1p(std::exp(-2.0))) / 2;
  EXPECT_NEAR(occupancy_loss(aux).item(), expected, 1e-5);
  EXPECT_NEAR(occupancy_loss(SparseDecoderAux{}).item(), 0.0, 0.0);
  aux.child_targets.pop_back();
  EXPECT_THROW(occupancy_loss(aux), std::invalid_argument);
}

namespace {

// Two voxels; voxel 0 is the moved part, voxel 1 is not (its outputs are arbitrary).
Tensor joint_output(float garbage) {
  // channels: type logit, axis x, y, z, pivot distance
  std::vector<float> o = {0, garbage, 1, -garbage, 1, 0, 0, garbage, 0.5f, 9 * garbage};
  return Tensor::from_vector(o, {1, 5, 1, 1, 2});
}

JointTargets joint_targets() {
  JointTargets t;
  t.type = Tensor::from_vector<float>({1, 0}, {1, 1, 1, 1, 2});
  t.axis = Tensor::from_vector<float>({1, 0, 0, 1, 0, 0}, {1, 3, 1, 1, 2});
  t.distance = Tensor::from_vector<float>({0.2f, 0}, {1, 1, 1, 1, 2});
  t.part_mask = Tensor::from_vector<float>({1, 0}, {1, 1, 1, 1, 2});
  t.pivot_mask = Tensor::from_vector<float>({1, 0}, {1, 1, 1, 1, 2});
  return t;
}

}  // namespace

TEST(TrainLosses, JointLossOnlyOnTheMovedPart) {
  JointLossConfig w;
  w.type_weight = 1, w.axis_weight = 2, w.pivot_weight = 3;
  // type: BCE(0, 1) = ln 2; axis: 1 - cos((1,1,0), (1,0,0)) = 1 - 1/sqrt(2); pivot: (0.5 - 0.2)^2.
  const double type = std::log(2.0), axis = 1 - 1 / std::sqrt(2.0), pivot = 0.09;
  Tensor out = joint_output(5.0f);
  out.set_requires_grad();
  const JointLoss l = joint_loss(out, joint_targets(), w);
  EXPECT_NEAR(l.type.item(), type, 1e-6);
  EXPECT_NEAR(l.axis.item(), axis, 1e-6);
  EXPECT_NEAR(l.pivot.item(), pivot, 1e-6);
  EXPECT_NEAR(l.total.item(), type + 2 * axis + 3 * pivot, 1e-6);
  // Other values outside the part change nothing, and no gradient reaches them.
  EXPECT_NEAR(joint_loss(joint_output(-7.0f), joint_targets(), w).total.item(), l.total.item(), 1e-6);
  l.total.backward();
  const Tensor g = out.grad();
  for (int c = 0; c < 5; ++c) EXPECT_EQ(g.at({0, c, 0, 0, 1}), 0.0) << "channel " << c;
  EXPECT_NEAR(g.at({0, 0, 0, 0, 0}), -0.5, 1e-6);  // d BCE / dx = sigmoid(0) - 1
  EXPECT_NEAR(g.at({0, 4, 0, 0, 0}), 3 * 2 * 0.3, 1e-5);
}

TEST(TrainLosses, JointLossPivotOnlyForRevolute) {
  JointTargets t = joint_targets();
  t.pivot_mask = Tensor::zeros({1, 1, 1, 1, 2});  // a prismatic move
  const JointLoss l = joint_loss(joint_output(1.0f), t, JointLossConfig{});
  EXPECT_EQ(l.pivot.item(), 0.0);
  EXPECT_NEAR(l.total.item(), std::log(2.0) + 1 - 1 / std::sqrt(2.0), 1e-6);
}

TEST(JointGeometry, DistanceToLineAndCanonicalAxis) {
  EXPECT_NEAR(distance_to_line({1, 0, 5}, {0, 0, 0}, {0, 0, 1}), 1.0, 1e-12);
  EXPECT_NEAR(distance_to_line({0.4, 1.4, 0}, {0.4, 0.4, 0}, {0, 0, 1}), 1.0, 1e-12);
  const Vec3 up = canonical_axis({0, 0, -2});
  EXPECT_DOUBLE_EQ(up[2], 1.0);
  EXPECT_DOUBLE_EQ(canonical_axis({-1, 0, 0})[0], 1.0);
  EXPECT_DOUBLE_EQ(canonical_axis({0, -3, 0})[1], 1.0);
  EXPECT_THROW(canonical_axis({0, 0, 0}), std::invalid_argument);
}

TEST(JointGeometry, LineDistanceAndAxisAngle) {
  EXPECT_NEAR(line_distance({0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {0, 0, -1}), 1.0, 1e-12);  // parallel
  EXPECT_NEAR(line_distance({0, 0, 0}, {1, 0, 0}, {0, 0, 2}, {0, 1, 0}), 2.0, 1e-12);   // skew
  EXPECT_NEAR(axis_angle_deg({0, 0, 1}, {0, 0, -1}), 0.0, 1e-6);
  EXPECT_NEAR(axis_angle_deg({1, 0, 0}, {1, 1, 0}), 45.0, 1e-9);
}

TEST(JointGeometry, PivotFromDistancesRecoversTheAxis) {
  // Vertical axis through (0.3, -0.2): voxels spread in 3D.
  std::vector<Vec3> centres = {{1, 0, 0}, {0, 1, 0.5}, {-0.5, -0.5, -1}, {0.2, 0.7, 0.1}, {0.9, -0.8, 0.3}};
  std::vector<double> d;
  for (const Vec3& c : centres) d.push_back(distance_to_line(c, {0.3, -0.2, 0}, {0, 0, 1}));
  const auto p = pivot_from_distances(centres, d, {0, 0, 1});
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR((*p)[0], 0.3, 1e-9);
  EXPECT_NEAR((*p)[1], -0.2, 1e-9);
  EXPECT_NEAR((*p)[2], 0.0, 1e-9);
  // A tilted axis: the recovered point lies on the true line.
  const Vec3 a = canonical_axis({1, 1, 1});
  d.clear();
  for (const Vec3& c : centres) d.push_back(distance_to_line(c, {0.2, 0, 0}, a));
  const auto q = pivot_from_distances(centres, d, a);
  ASSERT_TRUE(q.has_value());
  EXPECT_LT(distance_to_line(*q, {0.2, 0, 0}, a), 1e-9);
  // A flat door in the plane y = 0.4 hinged at x = 0.4: the voxels' projections are collinear.
  centres.clear();
  d.clear();
  for (double s : {0.1, 0.3, 0.5, 0.7}) {
    centres.push_back({0.4 - s, 0.4, 0.2 * s});
    d.push_back(s);
  }
  const auto h = pivot_from_distances(centres, d, {0, 0, 1});
  ASSERT_TRUE(h.has_value());
  EXPECT_NEAR((*h)[0], 0.4, 1e-6);
  EXPECT_NEAR((*h)[1], 0.4, 1e-6);
  EXPECT_FALSE(pivot_from_distances({{0, 0, 0}}, {1.0}, {0, 0, 1}).has_value());
}

TEST(TrainAugment, QuarterTurnPermutesVoxelsExactly) {
  namespace ds = datagen::dataset;
  ds::SparseVolume v;
  v.resolution = 4;
  v.ijk = {0, 1, 2, 3, 3, 0};
  v.features = {1, 1, 0, 0, 0.5f, 0.5f, 0.5f, 1, 0, 1, 0, 0.2f, 0.4f, 0.6f};
  VolumeAugment aug;
  aug.quarter_turns = 1;
  const ds::SparseVolume r = augment_volume(aug, v);
  // (i, j, k) -> (v - 1 - j, i, k); normal (nx, ny) -> (-ny, nx).
  EXPECT_EQ(std::vector<uint16_t>(r.ijk.begin(), r.ijk.end()), (std::vector<uint16_t>{2, 0, 2, 0, 3, 0}));
  EXPECT_FLOAT_EQ(r.features[1], 0);
  EXPECT_FLOAT_EQ(r.features[2], 1);
  EXPECT_FLOAT_EQ(r.features[7 + 1], -1);
  EXPECT_FLOAT_EQ(r.features[7 + 2], 0);
  // Every voxel centre moves as rotate_z moves points (grid [-1.5, 1.5]^3).
  const float size = 3.0f / 4;
  for (size_t e = 0; e < v.size(); ++e) {
    const std::array<float, 3> c{-1.5f + (v.ijk[3 * e] + 0.5f) * size, -1.5f + (v.ijk[3 * e + 1] + 0.5f) * size, 0};
    const std::array<float, 3> t = rotate_z(c, M_PI / 2);
    EXPECT_NEAR(-1.5f + (r.ijk[3 * e] + 0.5f) * size, t[0], 1e-5);
    EXPECT_NEAR(-1.5f + (r.ijk[3 * e + 1] + 0.5f) * size, t[1], 1e-5);
  }
  aug.quarter_turns = 0;
  aug.color.scale = {2, 1, 1};
  aug.color.shift = {0, 0.1f, 0};
  const ds::SparseVolume c = augment_volume(aug, v);
  EXPECT_FLOAT_EQ(c.features[4], 1.0f);  // 0.5 * 2, clamped at 1
  EXPECT_FLOAT_EQ(c.features[5], 0.6f);
  EXPECT_FLOAT_EQ(c.features[7 + 4], 0.4f);
}

TEST(TrainAugment, PointRotationTurnsPointsNormalsAndFlow) {
  std::vector<float> pts = {1, 0, 0.5f, 1, 0, 0, 0.2f, 0.4f, 0.6f};
  std::vector<float> flow = {0, 1, 0};
  PointAugment aug;
  aug.angle = M_PI / 2;
  nn::Rng rng(0);
  augment_points(aug, pts, {flow.data()}, 1, rng);
  EXPECT_NEAR(pts[0], 0, 1e-6);
  EXPECT_NEAR(pts[1], 1, 1e-6);
  EXPECT_FLOAT_EQ(pts[2], 0.5f);
  EXPECT_NEAR(pts[3], 0, 1e-6);
  EXPECT_NEAR(pts[4], 1, 1e-6);
  EXPECT_NEAR(flow[0], -1, 1e-6);
  EXPECT_NEAR(flow[1], 0, 1e-6);
  EXPECT_FLOAT_EQ(pts[6], 0.2f);  // identity colour jitter
}

TEST(TrainLosses, JointTypePositiveWeight) {
  // The moved part is prismatic (target 1) at logit 0: pos_weight 3 gives 3 ln 2 and gradient 3 (sigmoid(0) - 1).
  JointLossConfig w;
  w.type_pos_weight = 3;
  Tensor out = joint_output(5.0f);
  out.set_requires_grad();
  const JointLoss l = joint_loss(out, joint_targets(), w);
  EXPECT_NEAR(l.type.item(), 3 * std::log(2.0), 1e-6);
  l.type.backward();
  EXPECT_NEAR(out.grad().at({0, 0, 0, 0, 0}), -1.5, 1e-6);
  EXPECT_EQ(out.grad().at({0, 0, 0, 0, 1}), 0.0);
}
