// Camera model and the K-camera rig: projection round trip, Z up in the image, seeded jitter.
#include <gtest/gtest.h>

#include "datagen/render/camera_rig.h"

using namespace sfa::datagen;

TEST(Camera, ProjectUnprojectRoundTrip) {
  const Camera cam = look_at({2, -1, 1.5}, {0.1, 0.2, -0.1}, CameraIntrinsics::from_fov(200, 100, 40));
  const Eigen::Vector3d p(0.3, -0.2, 0.4);
  const Eigen::Vector3d uvz = cam.project(p);
  EXPECT_TRUE(cam.unproject(uvz.x(), uvz.y(), uvz.z()).isApprox(p, 1e-12));
  // The look-at target projects to the image centre.
  const Eigen::Vector3d c = cam.project({0.1, 0.2, -0.1});
  EXPECT_NEAR(c.x(), 100, 1e-9);
  EXPECT_NEAR(c.y(), 50, 1e-9);
  // fov 40 deg over 100 rows: fy = 50 / tan(20 deg).
  EXPECT_NEAR(cam.intrinsics.fy, 50 / std::tan(20 * M_PI / 180), 1e-9);
}

TEST(Camera, WorldZIsImageUp) {
  const Camera cam = look_at({3, 0, 1}, {0, 0, 0}, CameraIntrinsics::from_fov(64, 64, 60));
  EXPECT_LT(cam.project({0, 0, 0.5}).y(), cam.project({0, 0, 0}).y());  // higher in the world = smaller row
  EXPECT_NEAR(cam.project({0, 0, 0.5}).x(), 32, 1e-9);                // and straight above
  EXPECT_THROW(look_at({0, 0, 3}, {0, 0, 0}, cam.intrinsics), std::invalid_argument);
}

TEST(CameraRig, NominalRigCirclesTheObject) {
  CameraRigConfig config;
  const auto cams = make_camera_rig_nominal(config);
  ASSERT_EQ(cams.size(), 4u);
  for (size_t c = 0; c < cams.size(); ++c) {
    EXPECT_NEAR(cams[c].position().norm(), config.distance, 1e-9);
    const double elevation = std::asin(cams[c].position().z() / config.distance) * 180 / M_PI;
    EXPECT_NEAR(elevation, config.elevations_deg[c % 2], 1e-9);
    const double azimuth = std::atan2(cams[c].position().y(), cams[c].position().x()) * 180 / M_PI;
    EXPECT_NEAR(std::remainder(azimuth - (30.0 + 90.0 * c), 360.0), 0.0, 1e-9);
    const Eigen::Vector3d centre = cams[c].project(Eigen::Vector3d::Zero());
    EXPECT_NEAR(centre.x(), 128, 1e-9);
    EXPECT_NEAR(centre.y(), 128, 1e-9);
  }
}

TEST(CameraRig, JitterIsSeededAndBounded) {
  CameraRigConfig config;
  const auto a = make_camera_rig(config, 11), b = make_camera_rig(config, 11), c = make_camera_rig(config, 12);
  const auto nominal = make_camera_rig_nominal(config);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i].world_from_camera.isApprox(b[i].world_from_camera, 0));
    EXPECT_FALSE(a[i].world_from_camera.isApprox(c[i].world_from_camera, 1e-6));
    // 10 deg azimuth + 5 deg elevation at distance 4.5, +-0.3 distance, +-0.05 target per axis: < 1.3.
    EXPECT_LE((a[i].position() - nominal[i].position()).norm(), 1.3);
  }
  config.num_cameras = 0;
  EXPECT_THROW(make_camera_rig(config, 1), std::invalid_argument);
}
