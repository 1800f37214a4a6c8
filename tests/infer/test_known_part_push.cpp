// The known-part push (infer/known_part_push.h): a push on a part with a joint estimate goes along the joint's
// motion at the point, with the sign rule of joint_push_direction; in the policy only the direction changes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "infer/action_policy.h"
#include "infer/known_part_push.h"
#include "models/model_io.h"
#include "nn/init.h"
#include "tests/infer/tiny_weights.h"

using namespace sfa;
using namespace sfa::infer;

namespace {

// A hinge along +z through the origin; `motion` and the observed range relative to the final state as
// fuse_step_joints gives them.
PartJoint hinge(double motion, double lower, double upper) {
  PartJoint j;
  j.type = kRevolute;
  j.axis = Eigen::Vector3d(0, 0, 2);  // not unit: the function normalises
  j.pivot = Eigen::Vector3d(0, 0, 0.7);
  j.motion = motion;
  j.observed_lower = lower;
  j.observed_upper = upper;
  return j;
}

void expect_vec(const Eigen::Vector3f& got, const Eigen::Vector3f& want) {
  EXPECT_NEAR(got.x(), want.x(), 1e-6f);
  EXPECT_NEAR(got.y(), want.y(), 1e-6f);
  EXPECT_NEAR(got.z(), want.z(), 1e-6f);
}

}  // namespace

TEST(JointPushDirection, ASmallTurnCarriesOn) {
  const Eigen::Vector3f p(2, 0, 1), net(0, -1, 0);  // z × (2, 0, 0.3) = (0, 2, 0): +y turns it positively
  // Turned +0.1 rad from where it was first seen (range [-0.1, 0] about the final state): carry on, +y,
  // whatever the net says.
  std::optional<Eigen::Vector3f> d = joint_push_direction(hinge(0.1, -0.1, 0), p, net, 0.3, 0.1, 0.05);
  ASSERT_TRUE(d.has_value());
  expect_vec(*d, Eigen::Vector3f(0, 1, 0));
  d = joint_push_direction(hinge(-0.1, 0, 0.1), p, Eigen::Vector3f(0, 1, 0), 0.3, 0.1, 0.05);
  ASSERT_TRUE(d.has_value());
  expect_vec(*d, Eigen::Vector3f(0, -1, 0));
}

TEST(JointPushDirection, BackAtTheStartGoesWhereItHasBeen) {
  const Eigen::Vector3f p(0, -1, 0);  // z × (0, -1, -0.7) = (1, 0, 0)
  // Opened to -1.0 rad and closed again to -0.02 -> positions from the start: now -0.02, range [-1.0, -0.02]
  // (final-relative [-0.98, 0]). The net says +x; the part has been on the negative side: -x.
  std::optional<Eigen::Vector3f> d = joint_push_direction(hinge(-0.02, -0.98, 0), p, Eigen::Vector3f(1, 0, 0),
                                                          0.3, 0.1, 0.05);
  ASSERT_TRUE(d.has_value());
  expect_vec(*d, Eigen::Vector3f(-1, 0, 0));
}

TEST(JointPushDirection, ALargeTurnTakesTheNetsSide) {
  const Eigen::Vector3f p(2, 0, 1);  // motion direction ±y
  // Opened by 1 rad (range [0, 1] from the start, now at 1): the net's side, projected onto the motion.
  std::optional<Eigen::Vector3f> d =
      joint_push_direction(hinge(1.0, -1.0, 0), p, Eigen::Vector3f(0.9, 0.2, 0.3), 0.3, 0.1, 0.05);
  ASSERT_TRUE(d.has_value());
  expect_vec(*d, Eigen::Vector3f(0, 1, 0));
  d = joint_push_direction(hinge(1.0, -1.0, 0), p, Eigen::Vector3f(0.9, -0.2, 0.3), 0.3, 0.1, 0.05);
  ASSERT_TRUE(d.has_value());
  expect_vec(*d, Eigen::Vector3f(0, -1, 0));
}

TEST(JointPushDirection, OnTheHingeLineThereIsNoLever) {
  EXPECT_FALSE(joint_push_direction(hinge(0.1, -0.1, 0), Eigen::Vector3f(0.02, 0.01, 3), Eigen::Vector3f(1, 0, 0),
                                    0.3, 0.1, 0.05)
                   .has_value());
}

TEST(JointPushDirection, ASlideGoesAlongItsAxis) {
  PartJoint j;
  j.type = kPrismatic;
  j.axis = Eigen::Vector3d(3, 0, 0);
  j.pivot = Eigen::Vector3d(5, 5, 5);  // a slide's pivot does not matter
  j.motion = -0.04;                    // slid 0.04 the negative way: under small_slide, carry on
  j.observed_lower = 0;
  j.observed_upper = 0.04;
  std::optional<Eigen::Vector3f> d =
      joint_push_direction(j, Eigen::Vector3f(0, 1, 0), Eigen::Vector3f(1, 0, 0), 0.3, 0.1, 0.05);
  ASSERT_TRUE(d.has_value());
  expect_vec(*d, Eigen::Vector3f(-1, 0, 0));
}

TEST(KnownPartPush, FailedWaysCountOnThePartSinceItLastMoved) {
  KnownPart part{2, hinge(1.0, -1.0, 0), 2};  // last moved at step 2
  const Eigen::Vector3f p(2, 0, 1);            // the positive way there is +y
  auto fail = [&](const Eigen::Vector3f& d, int label, int step) {
    FailedPush f;
    f.point = p;
    f.direction = d;
    f.label = label;
    f.step = step;
    return f;
  };
  EXPECT_EQ(failed_ways(part, {fail({0, 1, 0}, 2, 3)}, 0.05), 1);
  EXPECT_EQ(failed_ways(part, {fail({0.3f, -1, 0.2f}, 2, 3)}, 0.05), 2);      // within 60 deg of -y
  EXPECT_EQ(failed_ways(part, {fail({0, 1, 0}, 3, 3)}, 0.05), 0);             // on another part
  EXPECT_EQ(failed_ways(part, {fail({0, 1, 0}, 2, 2)}, 0.05), 0);             // before its last move
  EXPECT_EQ(failed_ways(part, {fail({1, 0.5f, 0}, 2, 3)}, 0.05), 0);          // 63 deg off the motion
  EXPECT_EQ(failed_ways(part, {fail({0, 1, 0}, 2, 3), fail({0, -1, 0}, 2, 4)}, 0.05), 3);
  // The large turn takes the net's side (+y here); +y failed on the part since: -y; both failed: the net's push.
  const Eigen::Vector3f net(0.2f, 0.9f, 0.1f);
  std::optional<Eigen::Vector3f> d = known_part_direction(part, p, net, {}, 0.3, 0.1, 0.05);
  ASSERT_TRUE(d.has_value());
  expect_vec(*d, Eigen::Vector3f(0, 1, 0));
  d = known_part_direction(part, p, net, {fail({0, 1, 0}, 2, 3)}, 0.3, 0.1, 0.05);
  ASSERT_TRUE(d.has_value());
  expect_vec(*d, Eigen::Vector3f(0, -1, 0));
  EXPECT_FALSE(known_part_direction(part, p, net, {fail({0, 1, 0}, 2, 3), fail({0, -1, 0}, 2, 4)}, 0.3, 0.1, 0.05)
                   .has_value());
}

TEST(JointPushDirection, Names) {
  EXPECT_EQ(parse_known_part_push("net"), KnownPartPush::Net);
  EXPECT_EQ(parse_known_part_push("joint"), KnownPartPush::Joint);
  EXPECT_STREQ(known_part_push_name(KnownPartPush::Joint), "joint");
  EXPECT_THROW(parse_known_part_push("along"), std::invalid_argument);
}

TEST(KnownPartPush, InThePolicyOnlyTheDirectionChanges) {
  const infer::testing::TinyPolicy t = infer::testing::tiny_policy("known_part_push");
  const auto& hold = t.hold;
  const auto& push = t.push;
  const Frame& frame = t.frame;
  // Every voxel is part 2 (channel 2), so every point is on the known part.
  std::vector<float> h(7 * 48 * 48 * 48, 0.0f);
  std::fill(h.begin() + 2 * 48 * 48 * 48, h.begin() + 3 * 48 * 48 * 48, 1.0f);
  const Tensor history = Tensor::from_vector(h, {7, 48, 48, 48});
  const PartJoint j = hinge(1.0, -1.0, 0);  // a large turn: the net's side along the motion
  auto act = [&](const LearnedPolicyConfig& c, const std::vector<KnownPart>& known,
                 const std::vector<FailedPush>& failed) {
    nn::Rng r(3);
    return learned_action(*hold, *push, frame, history, c, r, failed, -1, known);
  };
  LearnedPolicyConfig c;
  c.known_part_push = KnownPartPush::Net;
  const Action net = act(c, {{2, j}}, {});
  c.known_part_push = KnownPartPush::Joint;
  const Action along = act(c, {{2, j}}, {});
  EXPECT_EQ(along.hold_index, net.hold_index);
  EXPECT_EQ(along.push_index, net.push_index);
  EXPECT_DOUBLE_EQ(along.push_score, net.push_score);
  const std::optional<Eigen::Vector3f> want = joint_push_direction(j, net.push_point, net.push_direction, 0.3, 0.1, 0.05);
  ASSERT_TRUE(want.has_value());
  expect_vec(along.push_direction, *want);
  EXPECT_GE(along.push_direction.dot(net.push_direction), 0.0f);  // the net's side
  EXPECT_NEAR(along.push_direction.z(), 0.0f, 1e-6f);             // about a z hinge: no z component
  // A known part of another label: the push stays the net's.
  const Action other = act(c, {{3, j}}, {});
  expect_vec(other.push_direction, net.push_direction);
  // That very push failed there before: the other way along the joint (the push memory's other sign). With a
  // small turn the sign does not depend on the net's, which the point memory may flip too. The failed point is
  // outside the frame's box so that no face or direction memory rules the place out; the memory radius is
  // widened to reach it.
  const PartJoint small = hinge(0.1, -0.1, 0);
  const Action carry = act(c, {{2, small}}, {});
  c.memory_radius = 100;
  c.direction_memory_radius = 0;
  c.direction_discount = 1;
  const Action flipped = act(c, {{2, small}}, {{Eigen::Vector3f(30, 30, 30), carry.push_direction}});
  ASSERT_EQ(flipped.push_index, carry.push_index);
  expect_vec(flipped.push_direction, -carry.push_direction);
}
