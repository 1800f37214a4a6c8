// The learned policy's push memory (infer/action_policy.h): a push that moved nothing is retried with the other
// sign at the same place, then that place is skipped; without memory the same push comes back.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "infer/action_policy.h"
#include "models/model_io.h"
#include "models/point_input.h"
#include "nn/init.h"
#include "tests/infer/tiny_weights.h"

using namespace sfa;
using namespace sfa::infer;

namespace {

struct Fixture {
  std::shared_ptr<models::HoldNet> hold;
  std::shared_ptr<models::PushNet> push;
  Frame frame;
  Tensor history;
};

Fixture make_fixture() {
  infer::testing::TinyPolicy t = infer::testing::tiny_policy("push_memory");
  Fixture f;
  f.hold = t.hold;
  f.push = t.push;
  f.frame = t.frame;
  f.history = Tensor::zeros({7, 48, 48, 48});
  return f;
}

Action act(const Fixture& f, const LearnedPolicyConfig& c, const std::vector<FailedPush>& failed) {
  nn::Rng rng(3);  // the same hold draw every time
  return learned_action(*f.hold, *f.push, f.frame, f.history, c, rng, failed);
}

}  // namespace

TEST(PushMemory, TheOtherSignThenAnotherPlace) {
  const Fixture f = make_fixture();
  LearnedPolicyConfig c;
  c.direction_memory_radius = 0;  // the point memory alone (no normals recorded: no face memory either)
  const Action first = act(f, c, {});
  ASSERT_GE(first.push_index, 0);
  // The same push failed: same point, opposite direction.
  const Action second = act(f, c, {{first.push_point, first.push_direction}});
  EXPECT_EQ(second.push_index, first.push_index);
  EXPECT_NEAR((second.push_direction + first.push_direction).norm(), 0.0, 1e-6);
  // Both signs failed there: a point farther than memory_radius from it.
  const Action third = act(f, c, {{first.push_point, first.push_direction}, {first.push_point, -first.push_direction}});
  EXPECT_GT((third.push_point - first.push_point).norm(), c.memory_radius);
  EXPECT_LE(third.push_score, first.push_score);
  // The paper's memoryless policy repeats the failed push.
  c.push_memory = false;
  const Action again = act(f, c, {{first.push_point, first.push_direction}, {first.push_point, -first.push_direction}});
  EXPECT_EQ(again.push_index, first.push_index);
  EXPECT_NEAR((again.push_direction - first.push_direction).norm(), 0.0, 1e-6);
}

TEST(PushDirection, NormalKeepsThePointAndTakesTheFlowsSide) {
  const Fixture f = make_fixture();
  LearnedPolicyConfig flow_config, normal_config;
  normal_config.push_direction = PushDirection::Normal;
  const Action by_flow = act(f, flow_config, {});
  const Action by_normal = act(f, normal_config, {});
  EXPECT_EQ(by_normal.push_index, by_flow.push_index);
  EXPECT_EQ(by_normal.hold_index, by_flow.hold_index);
  // Every fixture normal is +z: the push is +-z, on the side of the predicted flow.
  EXPECT_FLOAT_EQ(std::abs(by_normal.push_direction.z()), 1.0f);
  EXPECT_EQ(by_normal.push_direction.z() > 0, by_flow.push_direction.z() > 0);
  EXPECT_EQ(parse_push_direction("normal"), PushDirection::Normal);
  EXPECT_STREQ(push_direction_name(PushDirection::Flow), "flow");
  EXPECT_THROW(parse_push_direction("tangent"), std::invalid_argument);
}

TEST(FixedHold, HoldsTheGivenRowAndPushesElsewhere) {
  const Fixture f = make_fixture();
  const LearnedPolicyConfig c;
  nn::Rng rng(3);
  const Action a = learned_action(*f.hold, *f.push, f.frame, f.history, c, rng, {}, 17);
  EXPECT_EQ(a.hold_index, 17);
  EXPECT_FLOAT_EQ(a.hold_point.x(), f.frame.points.data<float>()[17 * 9]);
  EXPECT_GE(a.push_index, 0);
  EXPECT_NE(a.push_index, 17);
  EXPECT_THROW(learned_action(*f.hold, *f.push, f.frame, f.history, c, rng, {}, 300), std::out_of_range);
}

TEST(HoldRule, FarHoldsTheTopCandidateFarthestFromTheDrawnPush) {
  const Fixture f = make_fixture();
  LearnedPolicyConfig draw, far;
  far.hold_rule = HoldRule::Far;
  far.top_k = draw.top_k = 20;
  const Action first = act(f, draw, {});  // the same rng stream: Far starts from this hold and push
  const Action a = act(f, far, {});
  // The top 20 hold candidates, recomputed here.
  const Tensor at = models::sample_history(f.history, f.frame.points, f.hold->config().grid);
  const std::vector<float> logits = f.hold->forward(models::make_hold_input(f.frame.points, at)).to_vector<float>();
  std::vector<int> order(logits.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int x, int y) { return logits[x] > logits[y] || (logits[x] == logits[y] && x < y); });
  const float* p = f.frame.points.data<float>();
  auto dist = [&](int i) {
    return std::hypot(p[9 * i] - first.push_point.x(), p[9 * i + 1] - first.push_point.y(), p[9 * i + 2] - first.push_point.z());
  };
  ASSERT_NE(std::find(order.begin(), order.begin() + 20, a.hold_index), order.begin() + 20);
  for (int k = 0; k < 20; ++k) EXPECT_LE(dist(order[k]), dist(a.hold_index) + 1e-6) << order[k];
  EXPECT_NE(a.push_index, a.hold_index);
  EXPECT_EQ(parse_hold_rule("far"), HoldRule::Far);
  EXPECT_STREQ(hold_rule_name(HoldRule::Draw), "draw");
  EXPECT_THROW(parse_hold_rule("near"), std::invalid_argument);
}

namespace {

// A frame of two faces of a box: the top z = 0.5 (normal +z) and the front x = 0.5 (normal +x), 150 points each.
Frame two_faces() {
  nn::Rng rng(5);
  auto u = [&rng] { return static_cast<float>(rng.uniform(-0.5, 0.5)); };
  std::vector<float> p;
  for (int i = 0; i < 150; ++i) p.insert(p.end(), {u(), u(), 0.5f, 0, 0, 1, 0.5f, 0.5f, 0.5f});
  for (int i = 0; i < 150; ++i) p.insert(p.end(), {0.5f, u(), u(), 1, 0, 0, 0.5f, 0.5f, 0.5f});
  Frame f;
  f.points = Tensor::from_vector(p, {300, 9});
  return f;
}

}  // namespace

TEST(FaceMemory, AFailedPushRulesOutItsWholeFace) {
  Fixture f = make_fixture();
  f.frame = two_faces();
  LearnedPolicyConfig c;
  const Action first = act(f, c, {});
  ASSERT_GE(first.push_index, 0);
  const Eigen::Vector3f n = first.push_normal;
  ASSERT_NEAR(n.norm(), 1.0, 1e-6);  // the fixture's normal at the point
  // That push failed: the next one is on the other face, far beyond memory_radius.
  const Action second = act(f, c, {{first.push_point, first.push_direction, n}});
  EXPECT_LT(std::abs(second.push_normal.dot(n)), 0.5f) << "pushed the failed face again";
  // Without face memory: the other sign at the same point (the point memory).
  c.face_memory = false;
  c.direction_memory_radius = 0;
  const Action point_only = act(f, c, {{first.push_point, first.push_direction, n}});
  EXPECT_EQ(point_only.push_index, first.push_index);
  EXPECT_NEAR((point_only.push_direction + first.push_direction).norm(), 0.0, 1e-6);
  // A failed push with no normal recorded (zero) has no face.
  c.face_memory = true;
  const Action no_normal = act(f, c, {{first.push_point, first.push_direction}});
  EXPECT_EQ(no_normal.push_index, first.push_index);
  // Both faces failed: the memory rules out everything, and the best point comes back (no empty push).
  const FailedPush other{second.push_point, second.push_direction, second.push_normal};
  const Action last = act(f, c, {{first.push_point, first.push_direction, n}, other});
  EXPECT_GE(last.push_index, 0);
}

TEST(ScoreSmoothing, MeanOverTheRadiusByHand) {
  // Four points on the x axis at 0, 0.05, 0.1 and 1; scores 1, 0, 0.5 and 0.9.
  std::vector<float> p;
  for (float x : {0.0f, 0.05f, 0.1f, 1.0f}) p.insert(p.end(), {x, 0, 0, 0, 0, 1, 0, 0, 0});
  Frame f;
  f.points = Tensor::from_vector(p, {4, 9});
  const std::vector<double> scores{1.0, 0.0, 0.5, 0.9};
  const std::vector<double> s = smoothed_scores(f, scores, 0.07);
  EXPECT_NEAR(s[0], 0.5, 1e-12);           // {0, 0.05}
  EXPECT_NEAR(s[1], 0.5, 1e-12);           // {0, 0.05, 0.1}
  EXPECT_NEAR(s[2], 0.25, 1e-12);          // {0.05, 0.1}
  EXPECT_NEAR(s[3], 0.9, 1e-12);           // alone
  EXPECT_EQ(smoothed_scores(f, scores, 0), scores);  // off: the paper's per-point scores
  EXPECT_THROW(smoothed_scores(f, {1.0}, 0.1), std::invalid_argument);
}

TEST(DirectionMemory, NoPushNearbyTheWayAFailedOneWent) {
  Fixture f = make_fixture();
  LearnedPolicyConfig c;
  c.face_memory = false;  // the failed push below records no normal anyway
  const Action first = act(f, c, {});
  const std::vector<FailedPush> failed{{first.push_point, first.push_direction}};
  const Action second = act(f, c, failed);
  EXPECT_NE(second.push_index, first.push_index);  // not even with the other sign: its own flow went that way
  const bool far = (second.push_point - first.push_point).norm() > c.direction_memory_radius;
  const double angle = std::acos(std::clamp<double>(second.push_direction.dot(first.push_direction), -1, 1)) * 180 / M_PI;
  EXPECT_TRUE(far || angle > c.direction_memory_deg) << "distance " << (second.push_point - first.push_point).norm()
                                                     << ", angle " << angle;
  // Off: the other sign at the same point.
  c.direction_memory_radius = 0;
  const Action off = act(f, c, failed);
  EXPECT_EQ(off.push_index, first.push_index);
}

TEST(DirectionDiscount, ByHandOncePerFailedPushThatWentThatWay) {
  // Three points: flow +z, flow +x, no flow; failed pushes +z (twice) and -x.
  const std::vector<float> flow{0, 0, 2, 0.5f, 0, 0, 0, 0, 0};
  const std::vector<FailedPush> failed{{Eigen::Vector3f(5, 5, 5), Eigen::Vector3f::UnitZ()},
                                       {Eigen::Vector3f(-5, 0, 0), Eigen::Vector3f::UnitZ()},
                                       {Eigen::Vector3f(0, 0, 0), -Eigen::Vector3f::UnitX()}};
  std::vector<double> scores{1.0, 0.8, 0.6};
  discount_failed_directions(flow, failed, static_cast<float>(std::cos(30 * M_PI / 180)), 0.25, scores);
  EXPECT_DOUBLE_EQ(scores[0], 1.0 * 0.25 * 0.25);  // both +z failures, however far away
  EXPECT_DOUBLE_EQ(scores[1], 0.8);                 // +x: the failed -x push went the other way
  EXPECT_DOUBLE_EQ(scores[2], 0.6);                 // no predicted direction
  // 29 degrees off a failed push is within 30, 31 is not.
  const float c30 = static_cast<float>(std::cos(30 * M_PI / 180));
  for (const double deg : {29.0, 31.0}) {
    const double r = deg * M_PI / 180;
    std::vector<double> s{1.0};
    discount_failed_directions({static_cast<float>(std::sin(r)), 0, static_cast<float>(std::cos(r))},
                               {{Eigen::Vector3f::Zero(), Eigen::Vector3f::UnitZ()}}, c30, 0.5, s);
    EXPECT_DOUBLE_EQ(s[0], deg < 30 ? 0.5 : 1.0) << deg;
  }
  std::vector<double> two{1.0, 1.0};
  EXPECT_THROW(discount_failed_directions(flow, failed, c30, 0.5, two), std::invalid_argument);
}

TEST(DirectionDiscount, AFailedDirectionScoresLessEverywhere) {
  Fixture f = make_fixture();
  LearnedPolicyConfig c;
  const Action first = act(f, c, {});
  // The same direction failed far outside the frame: no point, face or direction memory reaches it.
  const std::vector<FailedPush> far_away{{Eigen::Vector3f(10, 10, 10), first.push_direction}};
  c.direction_discount = 0.25;
  const Action second = act(f, c, far_away);
  if (second.push_direction.dot(first.push_direction) >= std::cos(30 * M_PI / 180)) {
    // The tiny net's flows all point alike: every score is quartered, the same point wins at a quarter.
    EXPECT_EQ(second.push_index, first.push_index);
    EXPECT_NEAR(second.push_score, 0.25 * first.push_score, 1e-9 * first.push_score);
  } else {
    EXPECT_NE(second.push_index, first.push_index);  // a point whose flow goes another way won
  }
  // Off (1): the failed push far away changes nothing.
  c.direction_discount = 1;
  const Action off = act(f, c, far_away);
  EXPECT_EQ(off.push_index, first.push_index);
  EXPECT_DOUBLE_EQ(off.push_score, first.push_score);
}
