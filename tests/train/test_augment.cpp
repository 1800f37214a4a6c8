// Training augmentation: the turn about Z stays within augment.rotate_z_max_deg, and 180 keeps the draws of the
// weights trained before the key existed.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "train/augment.h"
#include "train/train_config.h"

using namespace sfa;
using namespace sfa::train;

TEST(Augment, PointTurnStaysWithinTheLargestAngle) {
  AugmentConfig c;
  c.rotate_z_max_deg = 30;
  core::Rng rng(7), raw(7);
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 2000; ++i) {
    const PointAugment a = draw_point_augment(c, true, rng);
    const double u = raw.uniform(0.0, 2.0 * M_PI);  // the same draw, then the colour jitter's six
    for (int k = 0; k < 6; ++k) raw.uniform(-1, 1);
    EXPECT_NEAR(a.angle, (u / M_PI - 1.0) * M_PI / 6, 1e-12);
    lo = std::min(lo, a.angle), hi = std::max(hi, a.angle);
  }
  EXPECT_GE(lo, -M_PI / 6);
  EXPECT_LE(hi, M_PI / 6);
  EXPECT_LT(lo, -0.9 * M_PI / 6);  // the whole range is used
  EXPECT_GT(hi, 0.9 * M_PI / 6);
}

TEST(Augment, AnyAngleKeepsTheRawDraw) {
  AugmentConfig c;  // rotate_z, 180 degrees
  core::Rng rng(3), raw(3);
  for (int i = 0; i < 100; ++i) {
    const PointAugment a = draw_point_augment(c, true, rng);
    EXPECT_DOUBLE_EQ(a.angle, raw.uniform(0.0, 2.0 * M_PI));
    for (int k = 0; k < 6; ++k) raw.uniform(-1, 1);
  }
  c.rotate_z = false;
  EXPECT_EQ(draw_point_augment(c, true, rng).angle, 0.0);
  EXPECT_EQ(draw_point_augment(AugmentConfig{}, false, rng).angle, 0.0);  // validation: no augmentation
}

TEST(Augment, VolumeQuarterTurnsWithinTheLargestAngle) {
  auto turns_seen = [](double max_deg) {
    AugmentConfig c;
    c.rotate_z_max_deg = max_deg;
    core::Rng rng(11);
    std::set<int> seen;
    for (int i = 0; i < 400; ++i) seen.insert(draw_volume_augment(c, true, rng).quarter_turns);
    return seen;
  };
  EXPECT_EQ(turns_seen(180), (std::set<int>{0, 1, 2, 3}));
  EXPECT_EQ(turns_seen(90), (std::set<int>{0, 1, 3}));  // +90 and -90 (3 quarter turns), never 180
  EXPECT_EQ(turns_seen(30), (std::set<int>{0}));
}

TEST(Augment, ConfigRejectsATurnBeyond180) {
  const std::string base = "task: action\nmodel: ../models/cpu-small.yaml\naugment:\n  rotate_z_max_deg: ";
  const std::string dir = std::string(SFA_TEST_DATA) + "/../../configs/train";
  EXPECT_EQ(parse_train_config(base + "45\n", "t.yaml", dir).augment.rotate_z_max_deg, 45);
  for (const char* bad : {"200", "-1", "nan"}) {
    try {
      parse_train_config(base + bad + "\n", "t.yaml", dir);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("rotate_z_max_deg"), std::string::npos) << e.what();
    }
  }
}
