// The evaluation metrics (infer/metrics.h) on hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>

#include "infer/metrics.h"

using namespace sfa::infer;
using Eigen::Vector3d;

TEST(AxisAngle, FlippedSignIsZero) {
  EXPECT_NEAR(axis_angle_error_deg({0, 0, 1}, {0, 0, -1}), 0.0, 1e-9);
  EXPECT_NEAR(axis_angle_error_deg({1, 1, 0}, {-2, -2, 0}), 0.0, 1e-12);  // not unit, parallel
}

TEST(AxisAngle, NeverAboveNinetyNorNaN) {
  EXPECT_NEAR(axis_angle_error_deg({1, 0, 0}, {0, 1, 0}), 90.0, 1e-9);
  EXPECT_NEAR(axis_angle_error_deg({1, 0, 0}, {-1, 1, 0}), 45.0, 1e-9);  // 135° folds to 45°
  // Cosine rounding just above 1 must not give NaN.
  const Vector3d a = Vector3d(0.3, 0.4, 0.5).normalized();
  EXPECT_FALSE(std::isnan(axis_angle_error_deg(a, a)));
  EXPECT_NEAR(axis_angle_error_deg(a, a), 0.0, 1e-5);
  // A zero or NaN axis is the worst answer, not a silent 0.
  EXPECT_DOUBLE_EQ(axis_angle_error_deg({0, 0, 0}, {0, 0, 1}), 90.0);
  EXPECT_DOUBLE_EQ(axis_angle_error_deg({NAN, 0, 0}, {0, 0, 1}), 90.0);
}

TEST(AxisPosition, ParallelLines) {
  // Both along z, 0.3 apart in x; opposite signs and different points along the line change nothing.
  EXPECT_NEAR(axis_position_error({0.3, 0, 5}, {0, 0, -1}, {0, 0, 0}, {0, 0, 1}), 0.3, 1e-12);
  // Non-unit axes are normalised first.
  EXPECT_NEAR(axis_position_error({0, 0.3, 0}, {2, 0, 0}, {7, 0, 0}, {-3, 0, 0}), 0.3, 1e-12);
}

TEST(AxisPosition, SkewLines) {
  // Line 1: origin along x. Line 2: through (0.5, 2, 0.7) along (0, 1, 1). Common normal n = x × (0,1,1) =
  // (0, -1, 1); distance = |(0.5, 2, 0.7)·n| / |n| = |−2 + 0.7| / √2 = 1.3 / √2.
  EXPECT_NEAR(axis_position_error({0, 0, 0}, {1, 0, 0}, {0.5, 2, 0.7}, Vector3d(0, 1, 1).normalized()),
              1.3 / std::sqrt(2.0), 1e-12);
  // Crossing lines: 0.
  EXPECT_NEAR(axis_position_error({0, 0, 0}, {1, 0, 0}, {4, -1, 0}, {0, 1, 0}), 0.0, 1e-12);
}

TEST(JointState, AlignsAxisSignBeforeComparing) {
  // -0.5 rad about -z is +0.5 rad about +z.
  EXPECT_NEAR(joint_state_error({0, 0, -1}, -0.5, {0, 0, 1}, 0.5), 0.0, 1e-12);
  EXPECT_NEAR(joint_state_error({0, 0, 1}, -0.5, {0, 0, 1}, 0.5), 1.0, 1e-12);
  EXPECT_NEAR(joint_state_error({1, 0, 0}, 0.3, {1, 0.1, 0}, 0.2), 0.1, 1e-12);
}

namespace {
StepRecord step_moving(std::vector<int> joints) {
  StepRecord s;
  s.moved_joints = std::move(joints);
  return s;
}
}  // namespace

TEST(OptimalActions, ScriptedEpisode) {
  // Two movable joints (3 and 5). Step 1 moves 3 (new: optimal), step 2 nothing (never optimal), step 3 moves 3
  // again while 5 is undiscovered (not optimal), step 4 moves 5 (new), step 5 moves 3 with all discovered
  // (optimal). 3 of 5.
  const std::vector<StepRecord> steps = {step_moving({3}), step_moving({}), step_moving({3}), step_moving({5}),
                                         step_moving({3})};
  EXPECT_EQ(optimal_actions(steps, 2), (std::vector<bool>{true, false, false, true, true}));
  EXPECT_DOUBLE_EQ(optimal_action_ratio(steps, 2), 0.6);
  // A step that moves a known and a new joint at once is optimal.
  EXPECT_EQ(optimal_actions({step_moving({3}), step_moving({3, 5})}, 2), (std::vector<bool>{true, true}));
  EXPECT_DOUBLE_EQ(optimal_action_ratio({}, 2), 0.0);
}

TEST(MeanPartIou, UnmatchedAndUnseenPartsCountZero) {
  // Base IoU 1, part 2 IoU 0.5 (intersection 1, union 2), part 3 not in the volumes at all: (1 + 0.5 + 0) / 3.
  EXPECT_DOUBLE_EQ(mean_part_iou({1, 1, 2, 0}, {1, 1, 2, 2}, {1, 2, 3}), 0.5);
  EXPECT_DOUBLE_EQ(mean_part_iou({1}, {1}, {}), 0.0);
}

TEST(ScoreEpisode, HandMadeEpisode) {
  EpisodeResult r;
  r.object_id = "obj";
  r.category = "Safe";
  r.policy = "sfa";
  r.resolution = 2;
  // Same volumes as PartMatching.SwappedPartOrder: GT 2 <-> predicted 3, GT 3 <-> predicted 2, IoU 2/3 each.
  r.truth_labels = {0, 1, 1, 2, 2, 2, 3, 3};
  r.predicted_labels = {0, 1, 1, 3, 3, 2, 2, 2};
  r.truth_parts.resize(3);
  r.truth_parts[0].part_id = 1;
  r.truth_parts[1].part_id = 2, r.truth_parts[1].joint = 0, r.truth_parts[1].joint_type = kRevolute;
  r.truth_parts[1].axis = {0, 0, 1}, r.truth_parts[1].pivot = {0, 0, 0}, r.truth_parts[1].motion = 0.5;
  r.truth_parts[2].part_id = 3, r.truth_parts[2].joint = 2, r.truth_parts[2].joint_type = kPrismatic;
  r.truth_parts[2].axis = {1, 0, 0}, r.truth_parts[2].motion = 0.2;
  r.model.parts.resize(3);
  r.model.parts[0].label = 1;
  r.model.parts[1].label = 2, r.model.parts[1].has_joint = true;          // predicted revolute for GT prismatic
  r.model.parts[1].joint.type = kRevolute, r.model.parts[1].joint.axis = Vector3d(1, 1, 0).normalized();
  r.model.parts[2].label = 3, r.model.parts[2].has_joint = true;
  r.model.parts[2].joint.type = kRevolute, r.model.parts[2].joint.axis = {0, 0, -1};
  r.model.parts[2].joint.pivot = {0.3, 0, 0};
  r.model.parts[2].joint.motion = -0.4;  // about -z: +0.4 about z
  r.steps.resize(2);
  r.steps[0].moved_joints = {0}, r.steps[0].part_label = 3, r.steps[0].joint_type = kRevolute;
  r.steps[0].joint_axis = {0, 0, -1}, r.steps[0].joint_amount = -0.4, r.steps[0].part_iou_after = 0.5;
  r.steps[1].moved_joints = {0}, r.steps[1].part_iou_after = 0.7;   // moved joint 0 again: not optimal
  // Action diagnosis: step 1 pushed the undiscovered door 30° off its motion holding the base; step 2 pushed the
  // base (no direction error) holding the drawer.
  r.steps[0].push_joint = 0, r.steps[0].push_on_target = true, r.steps[0].push_direction_error_deg = 30;
  r.steps[1].hold_joint = 2;
  // No per-step label volumes: the curve is the loop's part_iou_after.

  const EpisodeScore s = score_episode(r);
  EXPECT_EQ(s.movable_joints, 2);
  EXPECT_EQ(s.optimal_steps, 1);
  EXPECT_DOUBLE_EQ(s.optimal_action_ratio, 0.5);
  EXPECT_DOUBLE_EQ(s.push_on_target_ratio, 0.5);
  EXPECT_DOUBLE_EQ(s.hold_on_base_ratio, 0.5);
  EXPECT_DOUBLE_EQ(s.push_direction_error_deg, 30.0);   // the mean over the one step on a movable part
  EXPECT_NEAR(s.mean_part_iou, (1.0 + 2.0 / 3.0 + 2.0 / 3.0) / 3.0, 1e-12);
  EXPECT_EQ(s.iou_after_step, (std::vector<double>{0.5, 0.7}));
  ASSERT_EQ(s.parts.size(), 3u);
  EXPECT_TRUE(std::isnan(s.parts[0].chamfer));   // no meshes
  EXPECT_EQ(s.parts[0].truth_type, -1);
  EXPECT_FALSE(s.parts[0].joint_found);
  const PartScore& door = s.parts[1];
  EXPECT_EQ(door.predicted_label, 3);
  EXPECT_TRUE(door.joint_found);
  EXPECT_TRUE(door.type_correct);
  EXPECT_NEAR(door.axis_angle_deg, 0.0, 1e-9);
  EXPECT_NEAR(door.axis_position_error, 0.3, 1e-12);
  EXPECT_NEAR(door.state_error, (0.5 - 0.4) * 180 / M_PI, 1e-9);   // -0.4 about -z = 0.4 about z
  const PartScore& drawer = s.parts[2];
  EXPECT_EQ(drawer.predicted_label, 2);
  EXPECT_FALSE(drawer.type_correct);
  EXPECT_EQ(drawer.predicted_type, kRevolute);
  EXPECT_NEAR(drawer.axis_angle_deg, 45.0, 1e-9);  // a wrong type still reports its axis error
  EXPECT_TRUE(std::isnan(drawer.axis_position_error));  // prismatic GT: no position error
  EXPECT_NEAR(drawer.state_error, 0.2, 1e-12);    // predicted motion 0

  // With per-step volumes (t = 0..T) the curve is recomputed: after step 1 only the base is right.
  r.step_predicted_labels = {r.predicted_labels, {0, 1, 1, 0, 0, 0, 0, 0}, r.predicted_labels};
  r.step_truth_labels = {r.truth_labels, r.truth_labels, r.truth_labels};
  const EpisodeScore curve = score_episode(r);
  ASSERT_EQ(curve.iou_after_step.size(), 2u);
  EXPECT_NEAR(curve.iou_after_step[0], 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(curve.iou_after_step[1], s.mean_part_iou, 1e-12);
}
