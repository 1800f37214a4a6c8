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

TEST(Augment, ScaleAndMirrorDrawsOnlyWhenOn) {
  AugmentConfig off, on;
  on.scale_xyz = 0.3;
  on.mirror_y = true;
  core::Rng a(5), b(5);
  int mirrored = 0;
  for (int i = 0; i < 400; ++i) {
    const PointAugment x = draw_point_augment(on, true, a), y = draw_point_augment(off, true, b);
    EXPECT_DOUBLE_EQ(x.angle, y.angle);  // the earlier draws are unchanged
    for (double s : x.scale) {
      EXPECT_GE(s, 1 / 1.3 - 1e-12);
      EXPECT_LE(s, 1.3 + 1e-12);
    }
    mirrored += x.mirror_y;
    EXPECT_EQ(y.scale, (std::array<double, 3>{1, 1, 1}));
    EXPECT_FALSE(y.mirror_y);
    b.uniform(-1, 1), b.uniform(-1, 1), b.uniform(-1, 1), b.uniform();  // keep the streams side by side
  }
  EXPECT_GT(mirrored, 150);
  EXPECT_LT(mirrored, 250);
}

TEST(Augment, ScaleAndMirrorMoveFlowsWithPointsAndNormalsByTheInverse) {
  PointAugment aug;
  aug.scale = {2, 1, 0.5};
  aug.mirror_y = true;
  const float r3 = 1.0f / std::sqrt(3.0f);
  std::vector<float> points = {1, 1, 1, r3, r3, r3, 0.2f, 0.4f, 0.6f};  // on the plane x + y + z = 3
  std::vector<float> flow = {1, -1, 0};                                  // along that plane
  core::Rng rng(1);
  augment_points(aug, points, {flow.data()}, 1, rng);
  EXPECT_FLOAT_EQ(points[0], 2);
  EXPECT_FLOAT_EQ(points[1], -1);
  EXPECT_FLOAT_EQ(points[2], 0.5f);
  // The mapped plane x/2 - y + 2z = 3 has the normal (0.5, -1, 2) / |.|.
  const float m = std::sqrt(0.25f + 1 + 4);
  EXPECT_NEAR(points[3], 0.5f / m, 1e-6);
  EXPECT_NEAR(points[4], -1 / m, 1e-6);
  EXPECT_NEAR(points[5], 2 / m, 1e-6);
  EXPECT_FLOAT_EQ(flow[0], 2);
  EXPECT_FLOAT_EQ(flow[1], 1);
  EXPECT_FLOAT_EQ(flow[2], 0);
  EXPECT_NEAR(flow[0] * points[3] + flow[1] * points[4] + flow[2] * points[5], 0, 1e-6);  // still along it
  EXPECT_FLOAT_EQ(points[6], 0.2f);  // colour untouched (no colour jitter drawn)
}

TEST(Augment, ScaleIsRejectedOnVolumesAndMirrorAccepted) {
  const std::string dir = std::string(SFA_TEST_DATA) + "/../../configs/train";
  const std::string head = "task: joint\nmodel: ../models/cpu-small.yaml\naugment:\n  rotate_z: false\n";
  try {
    parse_train_config(head + "  scale_xyz: 0.2\n", "t.yaml", dir);
    ADD_FAILURE() << "scale_xyz accepted on a volume task";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("scale_xyz"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(parse_train_config(head + "  mirror_y: true\n", "t.yaml", dir).augment.mirror_y);
  EXPECT_THROW(parse_train_config("task: action\nmodel: ../models/cpu-small.yaml\naugment:\n  scale_xyz: 2\n", "t.yaml",
                                  dir),
               std::exception);
}

TEST(Augment, VolumeMirrorFlipsYAndTheNormalsY) {
  datagen::dataset::SparseVolume in;
  in.resolution = 4;
  in.ijk = {1, 0, 2};
  in.features.assign(datagen::dataset::kVoxelChannels, 0.0f);
  in.features[0] = 1;                         // occupancy
  in.features[1] = 0.6f, in.features[2] = 0.8f;  // normal (0.6, 0.8, 0)
  VolumeAugment aug;
  aug.mirror_y = true;
  const datagen::dataset::SparseVolume out = augment_volume(aug, in);
  EXPECT_EQ(out.ijk, (std::vector<uint16_t>{1, 3, 2}));
  EXPECT_FLOAT_EQ(out.features[1], 0.6f);
  EXPECT_FLOAT_EQ(out.features[2], -0.8f);
  aug.quarter_turns = 1;  // then a quarter turn: (i, j) -> (v-1-j, i)
  EXPECT_EQ(augment_volume(aug, in).ijk, (std::vector<uint16_t>{0, 1, 2}));
}
