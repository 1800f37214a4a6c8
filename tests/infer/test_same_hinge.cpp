// The same-hinge merge (infer/same_hinge.h): a new part that turns about a known part's hinge line and touches it
// is the known part; another hinge, another axis, no contact or a slide keep it a part of its own.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <vector>

#include "infer/articulated_model.h"
#include "infer/same_hinge.h"
#include "models/voxel_volume.h"

using namespace sfa;
using namespace sfa::infer;

namespace {

constexpr int64_t kV = 6, kVol = kV * kV * kV;

int64_t at(int i, int j, int k) { return (i * kV + j) * kV + k; }

models::VoxelGrid grid6() {
  models::VoxelGrid g;  // [-1.5, 1.5]^3 in 0.5 voxels
  g.resolution = kV;
  return g;
}

// One-hot history: base at k = 0, the known part 2 at (1, j, 3), the new part 3 at (`new_i`, j, 3), j = 0..3.
Tensor history_with_new_part_at(int new_i) {
  std::vector<int> labels(kVol, 0);
  for (int i = 0; i < kV; ++i)
    for (int j = 0; j < kV; ++j) labels[at(i, j, 0)] = 1;
  for (int j = 0; j < 4; ++j) labels[at(1, j, 3)] = 2, labels[at(new_i, j, 3)] = 3;
  Tensor h = Tensor::zeros({models::kHistoryChannels, kV, kV, kV});
  for (int64_t x = 0; x < kVol; ++x) h.data<float>()[labels[x] * kVol + x] = 1.0f;
  return h;
}

StepJoint hinge(const Eigen::Vector3d& axis, const Eigen::Vector3d& pivot, int type = kRevolute) {
  StepJoint j;
  j.type = type;
  j.axis = axis.normalized();
  j.pivot = pivot;
  return j;
}

// Part 2 turns about the y axis through (-0.75, 0, 0.25) (twice, as two steps).
std::map<int, std::vector<StepJoint>> known_part() {
  const StepJoint j = hinge({0, 1, 0}, {-0.75, 0, 0.25});
  return {{2, {j, j}}};
}

}  // namespace

TEST(SameHinge, ATouchingPartAboutTheSameHingeIsTheKnownOne) {
  const Tensor h = history_with_new_part_at(2);  // right beside part 2
  // 20 degrees off, the pivot 0.2 along x off the line and slid along it: still the same hinge.
  const double a = 20 * M_PI / 180;
  EXPECT_EQ(same_hinge_part(h, 3, hinge({std::sin(a), std::cos(a), 0}, {-0.55, 0.7, 0.25}), known_part(), grid6()), 2);
  EXPECT_EQ(same_hinge_part(h, 3, hinge({0, -1, 0}, {-0.75, 0, 0.25}), known_part(), grid6()), 2);  // the axis' sign
}

TEST(SameHinge, AnotherHingeOrNoContactIsANewPart) {
  const Tensor beside = history_with_new_part_at(2), apart = history_with_new_part_at(4);
  const double a = 40 * M_PI / 180;
  EXPECT_EQ(same_hinge_part(beside, 3, hinge({std::sin(a), std::cos(a), 0}, {-0.75, 0, 0.25}), known_part(), grid6()),
            -1);                                                                                      // 40 degrees off
  EXPECT_EQ(same_hinge_part(beside, 3, hinge({0, 1, 0}, {-0.35, 0, 0.25}), known_part(), grid6()), -1);  // 0.4 off
  EXPECT_EQ(same_hinge_part(apart, 3, hinge({0, 1, 0}, {-0.75, 0, 0.25}), known_part(), grid6()), -1);   // no contact
  EXPECT_EQ(same_hinge_part(beside, 3, hinge({0, 1, 0}, {-0.75, 0, 0.25}, kPrismatic), known_part(), grid6()), -1);
  std::map<int, std::vector<StepJoint>> slide = {{2, {hinge({0, 1, 0}, {-0.75, 0, 0.25}, kPrismatic)}}};
  EXPECT_EQ(same_hinge_part(beside, 3, hinge({0, 1, 0}, {-0.75, 0, 0.25}), slide, grid6()), -1);  // a drawer
  EXPECT_EQ(same_hinge_part(beside, 3, hinge({0, 1, 0}, {-0.75, 0, 0.25}), {}, grid6()), -1);
  EXPECT_THROW(same_hinge_part(Tensor::zeros({7, 4, 4, 4}), 3, hinge({0, 1, 0}, {0, 0, 0}), known_part(), grid6()),
               std::invalid_argument);
}

TEST(SameHinge, MergeAddsTheChannelAndEmptiesIt) {
  Tensor h = Tensor::zeros({models::kHistoryChannels, kV, kV, kV});
  float* p = h.data<float>();
  p[2 * kVol + 5] = 0.25f, p[3 * kVol + 5] = 0.5f, p[1 * kVol + 5] = 0.25f;
  p[3 * kVol + 9] = 1.0f;
  const Tensor before = h;
  merge_part_channel(h, 3, 2);
  const float* q = h.data<float>();
  EXPECT_FLOAT_EQ(q[2 * kVol + 5], 0.75f);
  EXPECT_FLOAT_EQ(q[3 * kVol + 5], 0.0f);
  EXPECT_FLOAT_EQ(q[1 * kVol + 5], 0.25f);
  EXPECT_FLOAT_EQ(q[2 * kVol + 9], 1.0f);
  EXPECT_FLOAT_EQ(before.data<float>()[3 * kVol + 9], 1.0f);  // a copy: the caller's tensor is untouched
  EXPECT_THROW(merge_part_channel(h, 3, 3), std::invalid_argument);
  EXPECT_THROW(merge_part_channel(h, 7, 2), std::invalid_argument);
}
