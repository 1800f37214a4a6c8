// The rod rules of the learned policy (infer/action_policy.h, LearnedPolicyConfig::rod_hold / rod_push): a rod-like
// point is held only when too few others are left (and not at all where most points are rods), and a push on it
// goes horizontally across it, on the net's side.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "infer/action_policy.h"
#include "nn/init.h"
#include "tests/infer/tiny_weights.h"

using namespace sfa;
using namespace sfa::infer;

namespace {

// 100 points of a rod along x (y = 0.6, z = 0, spaced 0.01 from x = -0.5) and 400 drawn on a square plate in the
// plane z = 0 around the origin (|x|, |y| <= 0.4), normals +z: a fifth of the points rod-like.
Frame rod_and_plate() {
  nn::Rng rng(7);
  std::vector<float> p;
  for (int i = 0; i < 100; ++i) p.insert(p.end(), {-0.5f + 0.01f * i, 0.6f, 0.0f, 0, 0, 1, 0.5f, 0.5f, 0.5f});
  for (int i = 0; i < 400; ++i) {
    const float x = rng.uniform(-0.4, 0.4), y = rng.uniform(-0.4, 0.4);
    p.insert(p.end(), {x, y, 0.0f, 0, 0, 1, 0.5f, 0.5f, 0.5f});
  }
  Frame f;
  f.points = Tensor::from_vector(p, {500, 9});
  return f;
}

}  // namespace

TEST(RodGeometry, ALineIsARodAPlateIsNot) {
  const Frame f = rod_and_plate();
  const RodGeometry g = rod_geometry(f, 0.15, 5.0);
  ASSERT_EQ(g.rod.size(), 500u);
  for (int i = 0; i < 100; ++i) {
    EXPECT_TRUE(g.rod[i]) << i;
    EXPECT_NEAR(std::abs(g.axis[i].x()), 1.0, 1e-4) << i;  // the line's direction, either sign
  }
  // Inside the plate (a full disc of neighbours) no point is a rod; along its border a half disc of a few random
  // points may spread enough to read as one.
  const float* p = f.points.data<float>();
  int inside = 0;
  for (int i = 100; i < 500; ++i)
    if (std::abs(p[9 * i]) <= 0.25f && std::abs(p[9 * i + 1]) <= 0.25f) {
      ++inside;
      EXPECT_FALSE(g.rod[i]) << "plate point " << i;
    }
  EXPECT_GT(inside, 50);
  // A point with fewer than 5 points within the radius (itself included) is not scored.
  const RodGeometry sparse = rod_geometry(f, 0.015, 5.0);
  EXPECT_FALSE(sparse.rod[50]);  // the rod's 3 points within 0.015
  EXPECT_FLOAT_EQ(sparse.axis[50].norm(), 0.0f);
}

TEST(RodRules, NoHoldOnTheRodAndAPushAcrossIt) {
  infer::testing::TinyPolicy t = infer::testing::tiny_policy("rod_rules");
  const Frame f = rod_and_plate();
  const Tensor history = Tensor::zeros({7, 48, 48, 48});
  LearnedPolicyConfig off, on;
  off.rod_hold = off.rod_push = false;
  off.top_k = on.top_k = 50;  // fewer than the plate's 400 points
  // Holds over many draws: with the rules, never on the rod; without them, the tiny net holds it sometimes.
  int rod_holds_off = 0;
  for (int seed = 0; seed < 20; ++seed) {
    nn::Rng r1(seed), r2(seed);
    EXPECT_GE(learned_action(*t.hold, *t.push, f, history, on, r1).hold_index, 100) << "held the rod, seed " << seed;
    rod_holds_off += learned_action(*t.hold, *t.push, f, history, off, r2).hold_index < 100;
  }
  EXPECT_GT(rod_holds_off, 0) << "the fixture does not test the rule: the net never holds the rod";
  // A cloud of the rod alone: every point is rod-like (over rod_hold_max_share), so the hold is the net's.
  std::vector<float> rod_points(f.points.data<float>(), f.points.data<float>() + 9 * 100);
  Frame rod_only;
  rod_only.points = Tensor::from_vector(rod_points, {100, 9});
  for (int seed = 0; seed < 5; ++seed) {
    nn::Rng r1(seed), r2(seed);
    EXPECT_EQ(learned_action(*t.hold, *t.push, rod_only, history, on, r1).hold_index,
              learned_action(*t.hold, *t.push, rod_only, history, off, r2).hold_index);
  }
  // The push on it, with a fixed hold at its end: the same point as the net's, the direction turned horizontally
  // across the rod (+-y), on the side of the net's.
  for (int seed = 0; seed < 5; ++seed) {
    nn::Rng r1(seed), r2(seed);
    const Action net = learned_action(*t.hold, *t.push, rod_only, history, off, r1, {}, 0);
    const Action rod = learned_action(*t.hold, *t.push, rod_only, history, on, r2, {}, 0);
    EXPECT_EQ(rod.push_index, net.push_index);  // the rules change the direction, not the point
    EXPECT_NEAR(std::abs(rod.push_direction.y()), 1.0, 1e-5);
    EXPECT_EQ(rod.push_direction.y() > 0, net.push_direction.y() > 0);
    EXPECT_GT(std::abs(net.push_direction.x()) + std::abs(net.push_direction.z()), 1e-3);  // the net's was not
  }
}
