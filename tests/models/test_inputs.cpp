// Input helpers: voxel of a point, history sampling, hold/push point inputs, batching, dense volumes, record inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/point_input.h"
#include "models/record_input.h"
#include "models/voxel_volume.h"
#include "tensor/ops.h"
#include "tests/common/helpers.h"

using namespace sfa;
using namespace sfa::models;

namespace {

VoxelGrid grid4() {  // [-1.5, 1.5]^3 at v = 4: voxel size 0.75, boundaries -1.5, -0.75, 0, 0.75, 1.5
  VoxelGrid g;
  g.resolution = 4;
  return g;
}

using sfa::testing::error_of;

}  // namespace

TEST(PointVoxelIndex, HandComputedIndices) {
  // (x, y, z) → (i, j, k) = floor((p + 1.5) / 0.75); linear (i * 4 + j) * 4 + k.
  const Tensor xyz = Tensor::from_vector<float>({-1.5f, -1.5f, -1.5f,    // (0, 0, 0) → 0
                                                 0.1f, -0.8f, 1.49f,     // (2, 0, 3) → 35
                                                 -0.7f, 0.0f, 0.74f,     // (1, 2, 2) → 26
                                                 1.5f, 0.0f, 0.0f,       // x on the upper face: outside
                                                 0.0f, -1.6f, 0.0f},     // outside
                                                {5, 3});
  EXPECT_EQ(point_voxel_index(xyz, grid4()).to_vector<int64_t>(), (std::vector<int64_t>{0, 35, 26, -1, -1}));
  VoxelGrid shifted = grid4();
  shifted.min = {0.0f, 0.0f, 0.0f};
  shifted.extent = 1.0f;  // voxel size 0.25
  const Tensor p = Tensor::from_vector<float>({0.3f, 0.6f, 0.9f}, {1, 3});  // (1, 2, 3) → 27
  EXPECT_EQ(point_voxel_index(p, shifted).to_vector<int64_t>(), (std::vector<int64_t>{27}));
  const Tensor nan = Tensor::from_vector<float>({0.0f, NAN, 0.0f}, {1, 3});
  EXPECT_EQ(error_of([&] { point_voxel_index(nan, grid4()); }),
            "point_voxel_index: point 0 has a non-finite coordinate");
}

TEST(SampleHistory, LabelsBecomeOneHotAndOutsideIsFreeSpace) {
  Tensor labels = Tensor::zeros({4, 4, 4}, DType::I64);
  labels.data<int64_t>()[35] = 3;
  labels.data<int64_t>()[26] = 1;
  const Tensor xyz = Tensor::from_vector<float>({0.1f, -0.8f, 1.49f, -0.7f, 0.0f, 0.74f, 9.0f, 0.0f, 0.0f,
                                                 -1.4f, -1.4f, -1.4f},
                                                {4, 3});
  const Tensor h = sample_history(labels, xyz, grid4());
  ASSERT_EQ(h.shape(), (Shape{4, 7}));
  std::vector<float> want(28, 0.0f);
  want[0 * 7 + 3] = 1;  // voxel 35 → label 3
  want[1 * 7 + 1] = 1;  // voxel 26 → label 1
  want[2 * 7 + 0] = 1;  // outside → free space
  want[3 * 7 + 0] = 1;  // voxel 0 → label 0
  EXPECT_EQ(h.to_vector<float>(), want);
  labels.data<int64_t>()[0] = 7;
  EXPECT_EQ(error_of([&] { sample_history(labels, xyz, grid4()); }),
            "sample_history: label 7 at voxel 0 is outside [0, 7)");
}

TEST(SampleHistory, ProbabilitiesAreReadAtTheVoxelAndDifferentiable) {
  const int64_t vol = 64;
  std::vector<float> probs(7 * vol);
  for (size_t i = 0; i < probs.size(); ++i) probs[i] = 0.001f * static_cast<float>(i);
  Tensor history = Tensor::from_vector<float>(probs, {7, 4, 4, 4});
  history.set_requires_grad();
  const Tensor xyz = Tensor::from_vector<float>({0.1f, -0.8f, 1.49f, 9.0f, 0.0f, 0.0f, 0.1f, -0.8f, 1.49f}, {3, 3});
  const Tensor h = sample_history(history, xyz, grid4());
  ASSERT_EQ(h.shape(), (Shape{3, 7}));
  for (int c = 0; c < 7; ++c) {
    EXPECT_FLOAT_EQ(h.at({0, c}), 0.001f * static_cast<float>(c * vol + 35));
    EXPECT_EQ(h.at({1, c}), c == 0 ? 1.0f : 0.0f);  // outside → free space
    EXPECT_FLOAT_EQ(h.at({2, c}), h.at({0, c}));
  }
  // d/dH of sum(h * w): voxel 35 of channel c collects w[0, c] + w[2, c]; the outside point contributes nothing.
  std::vector<float> w(21);
  for (int i = 0; i < 21; ++i) w[i] = static_cast<float>(i + 1);
  sum(h * Tensor::from_vector<float>(w, {3, 7})).backward();
  const std::vector<float> g = history.grad().to_vector<float>();
  double total = 0;
  for (float x : g) total += x;
  for (int c = 0; c < 7; ++c) EXPECT_FLOAT_EQ(g[c * vol + 35], w[c] + w[14 + c]);
  double expected = 0;
  for (int c = 0; c < 7; ++c) expected += w[c] + w[14 + c];
  EXPECT_DOUBLE_EQ(total, expected);
}

TEST(PointInputs, HoldAndPushChannels) {
  // Two points: xyz, normal, rgb.
  const Tensor pts = Tensor::from_vector<float>({0.f, 0.f, 0.f, 0.f, 0.f, 1.f, .1f, .2f, .3f,  //
                                                 3.f, 4.f, 0.f, 1.f, 0.f, 0.f, .4f, .5f, .6f},
                                                {2, 9});
  Tensor hist = Tensor::zeros({2, 7});
  hist.data<float>()[1] = 1;       // point 0: label 1
  hist.data<float>()[7 + 2] = 1;   // point 1: label 2
  const PointInput hold = make_hold_input(pts, hist);
  EXPECT_EQ(hold.p.to_vector<float>(), (std::vector<float>{0, 0, 0, 3, 4, 0}));
  ASSERT_EQ(hold.x.shape(), (Shape{2, 13}));
  EXPECT_EQ(hold.channels(), 16);
  EXPECT_EQ(hold.x.to_vector<float>(), (std::vector<float>{0, 0, 1, .1f, .2f, .3f, 0, 1, 0, 0, 0, 0, 0,  //
                                                           1, 0, 0, .4f, .5f, .6f, 0, 0, 1, 0, 0, 0, 0}));
  const PointInput push = make_push_input(pts, hist, {0.f, 0.f, 0.f});
  ASSERT_EQ(push.x.shape(), (Shape{2, 14}));
  EXPECT_EQ(push.channels(), 17);
  EXPECT_FLOAT_EQ(push.x.at({0, 13}), 0.0f);
  EXPECT_FLOAT_EQ(push.x.at({1, 13}), 5.0f);  // |(3, 4, 0)|
  EXPECT_FLOAT_EQ(push.x.at({1, 12}), 0.0f);

  const PointBatch b = batch_points({hold, hold, hold});
  EXPECT_EQ(b.offsets, (nn::Offsets{2, 4, 6}));
  EXPECT_EQ(b.p.shape(), (Shape{6, 3}));
  EXPECT_EQ(b.x.shape(), (Shape{6, 13}));
  EXPECT_EQ(b.x.at({5, 0}), 1.0f);
  EXPECT_NE(error_of([&] { batch_points({hold, push}); }).find("batch_points: cloud 1"), std::string::npos);

  Tensor bad = pts.clone();
  bad.data<float>()[9 + 4] = NAN;
  EXPECT_EQ(error_of([&] { make_hold_input(bad, hist); }), "make_hold_input: point 1, channel 4 is not finite");
  EXPECT_NE(error_of([&] { make_hold_input(Tensor::zeros({2, 6}), hist); })
                .find("make_hold_input: points must be float32 [n, 9]"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_hold_input(pts, Tensor::zeros({2, 6})); })
                .find("make_hold_input: history at points must be float32 [2, 7]"),
            std::string::npos);
}

TEST(VoxelVolumes, DensifyFeaturesAndLabels) {
  // Two voxels of a 3^3 grid: (0, 1, 2) → linear 5, (2, 2, 2) → 26.
  const std::vector<uint16_t> ijk{0, 1, 2, 2, 2, 2};
  const std::vector<float> feats{1, 2, 10, 20};  // 2 channels
  const Tensor d = densify_features_ijk(ijk, feats, 2, 3);
  ASSERT_EQ(d.shape(), (Shape{2, 3, 3, 3}));
  EXPECT_EQ(d.at({0, 0, 1, 2}), 1.0f);
  EXPECT_EQ(d.at({1, 0, 1, 2}), 2.0f);
  EXPECT_EQ(d.at({0, 2, 2, 2}), 10.0f);
  EXPECT_EQ(d.at({1, 2, 2, 2}), 20.0f);
  double total = 0;
  for (float x : d.to_vector<float>()) total += x;
  EXPECT_EQ(total, 33.0);
  const Tensor l = densify_features_linear({5, 26}, feats, 2, 3);
  EXPECT_EQ(l.to_vector<float>(), d.to_vector<float>());

  const Tensor labels = densify_labels_ijk(ijk, {4, 1}, 3);
  ASSERT_EQ(labels.shape(), (Shape{3, 3, 3}));
  EXPECT_EQ(labels.at({0, 1, 2}), 4);
  EXPECT_EQ(labels.at({2, 2, 2}), 1);
  EXPECT_EQ(labels.at({1, 1, 1}), 0);
  const Tensor onehot = one_hot_labels(labels);
  ASSERT_EQ(onehot.shape(), (Shape{7, 3, 3, 3}));
  EXPECT_EQ(onehot.at({4, 0, 1, 2}), 1.0f);
  EXPECT_EQ(onehot.at({0, 0, 1, 2}), 0.0f);
  EXPECT_EQ(onehot.at({0, 1, 1, 1}), 1.0f);
  const Tensor batched = one_hot_labels(reshape(labels, {1, 3, 3, 3}));
  EXPECT_EQ(batched.shape(), (Shape{1, 7, 3, 3, 3}));
  EXPECT_EQ(batched.to_vector<float>(), onehot.to_vector<float>());

  EXPECT_EQ(error_of([&] { densify_features_ijk({0, 3, 0}, {1, 2}, 2, 3); }),
            "densify_features_ijk: voxel 0 (0, 3, 0) is outside a grid of 3^3");
  EXPECT_EQ(error_of([&] { densify_features_linear({27}, {1, 2}, 2, 3); }),
            "densify_features_linear: voxel index 27 (entry 0) is outside a grid of 3^3");
  EXPECT_EQ(error_of([&] { densify_features_ijk(ijk, {1, 2, 3}, 2, 3); }),
            "densify_features_ijk: 3 feature values for 2 voxels of 2 channels");
  EXPECT_EQ(error_of([&] { densify_labels_ijk(ijk, {9, 1}, 3); }),
            "densify_labels_ijk: label 9 of voxel 0 is outside [0, 7)");
}

TEST(VoxelVolumes, InitialHistoryAndNetInputs) {
  Tensor v0 = Tensor::zeros({7, 2, 2, 2});
  v0.data<float>()[3] = 1;  // voxel (0, 1, 1) occupied
  v0.data<float>()[8 + 3] = 0.5f;  // its normal x
  const Tensor h0 = initial_history(v0);
  ASSERT_EQ(h0.shape(), (Shape{7, 2, 2, 2}));
  EXPECT_EQ(h0.at({1, 0, 1, 1}), 1.0f);
  EXPECT_EQ(h0.at({0, 0, 1, 1}), 0.0f);
  EXPECT_EQ(h0.at({0, 1, 0, 0}), 1.0f);
  double total = 0;
  for (float x : h0.to_vector<float>()) total += x;
  EXPECT_EQ(total, 8.0);  // one-hot everywhere

  const Tensor agg = make_aggregation_input(h0, v0, v0);
  ASSERT_EQ(agg.shape(), (Shape{21, 2, 2, 2}));
  EXPECT_EQ(agg.at({7 + 1, 0, 1, 1}), 0.5f);
  EXPECT_EQ(agg.at({14 + 1, 0, 1, 1}), 0.5f);
  EXPECT_EQ(agg.at({1, 0, 1, 1}), 1.0f);
  const Tensor joint = make_joint_input(reshape(v0, {1, 7, 2, 2, 2}), reshape(v0, {1, 7, 2, 2, 2}));
  EXPECT_EQ(joint.shape(), (Shape{1, 14, 2, 2, 2}));
  EXPECT_EQ(error_of([&] { make_joint_input(v0, Tensor::zeros({7, 2, 2, 3})); }),
            "make_joint_input: grids differ: [7, 2, 2, 3] vs [7, 2, 2, 2]");
  EXPECT_NE(error_of([&] { make_aggregation_input(Tensor::zeros({5, 2, 2, 2}), v0, v0); })
                .find("input 0 must have 7 channels"),
            std::string::npos);
}

TEST(RecordInputs, ActionInputsFromPointsAndLabels) {
  // Two points; labels 1 and 3 become one-hot rows; the push input adds the distance to point 1 (the hold point).
  const std::vector<float> points{0, 0, 0, 0, 0, 1, 0.1f, 0.2f, 0.3f,  //
                                  3, 4, 0, 1, 0, 0, 0.4f, 0.5f, 0.6f};
  const ActionInputs in = record_action_inputs(points, {1, 3}, 1);
  EXPECT_EQ(in.hold.p.to_vector<float>(), (std::vector<float>{0, 0, 0, 3, 4, 0}));
  EXPECT_EQ(in.hold.x.shape(), (Shape{2, 13}));
  EXPECT_EQ(in.push.x.shape(), (Shape{2, 14}));
  const std::vector<float> x = in.push.x.to_vector<float>();
  const std::vector<float> row0{0, 0, 1, 0.1f, 0.2f, 0.3f, 0, 1, 0, 0, 0, 0, 0, 5};
  const std::vector<float> row1{1, 0, 0, 0.4f, 0.5f, 0.6f, 0, 0, 0, 1, 0, 0, 0, 0};
  EXPECT_EQ(std::vector<float>(x.begin(), x.begin() + 14), row0);
  EXPECT_EQ(std::vector<float>(x.begin() + 14, x.end()), row1);
  EXPECT_EQ(error_of([&] { record_action_inputs(points, {1, 7}, 0); }),
            "record_action_inputs: point 1 has history label 7 outside 0..6");
  EXPECT_EQ(error_of([&] { record_action_inputs(points, {1, 3}, 2); }),
            "record_action_inputs: hold point 2 of 2 points");
  EXPECT_EQ(error_of([&] { record_action_inputs(points, {1}, 0); }),
            "record_action_inputs: 18 point values for 1 point labels (9 per point)");
}

TEST(RecordInputs, VolumeInputsFromSparseVolumes) {
  // v = 2: voxel (1, 0, 1) is linear index (1 * 2 + 0) * 2 + 1 = 5.
  core::SparseVolume history, voxels;
  history.resolution = voxels.resolution = 2;
  history.ijk = voxels.ijk = {1, 0, 1};
  history.labels = {4};
  voxels.features = {1, 0, 0, 1, 0.5f, 0.25f, 0.125f};
  const Tensor agg = record_aggregation_input(history, voxels, voxels);
  ASSERT_EQ(agg.shape(), (Shape{21, 2, 2, 2}));
  const float* a = agg.data<float>();
  for (int e = 0; e < 8; ++e) {
    EXPECT_EQ(a[0 * 8 + e], e == 5 ? 0.0f : 1.0f) << e;  // free space everywhere but the listed voxel
    EXPECT_EQ(a[4 * 8 + e], e == 5 ? 1.0f : 0.0f) << e;
    EXPECT_EQ(a[(7 + 6) * 8 + e], e == 5 ? 0.125f : 0.0f) << e;   // V_{t-1}'s blue
    EXPECT_EQ(a[(14 + 3) * 8 + e], e == 5 ? 1.0f : 0.0f) << e;    // V_t's normal z
  }
  EXPECT_EQ(record_labels(history).to_vector<int64_t>(), (std::vector<int64_t>{0, 0, 0, 0, 0, 4, 0, 0}));
  const Tensor joint = record_joint_input(voxels, voxels);
  ASSERT_EQ(joint.shape(), (Shape{14, 2, 2, 2}));
  EXPECT_EQ(joint.data<float>()[(7 + 4) * 8 + 5], 0.5f);
}
