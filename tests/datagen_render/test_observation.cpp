// Fusion, downsampling, PCL normals, FPS, voxelisation and the whole observation on hand-built boxes.
#include <gtest/gtest.h>
#include <omp.h>

#include <set>

#include "datagen/observe/estimate_normals.h"
#include "datagen/observe/farthest_point_sampling.h"
#include "datagen/observe/fuse_views.h"
#include "datagen/observe/observation.h"
#include "datagen/observe/voxel_downsample.h"
#include "datagen/observe/voxelize.h"
#include "datagen/render/camera_rig.h"
#include "tests/datagen_render/test_helpers.h"

using namespace sfa::datagen;
using sfa::testing::box_soup;
using sfa::testing::box_surface_distance;

namespace {
const Eigen::Vector3f kLo(-0.5f, -0.5f, -0.5f), kHi(0.5f, 0.5f, 0.5f);

// Unit cube seen by the default 4-camera rig.
struct CubeScene {
  std::vector<Camera> cameras = make_camera_rig_nominal(CameraRigConfig{});
  std::vector<RenderedView> views = render_views(box_soup(kLo, kHi, 0), cameras);
};

// Outward normal of the cube face a point lies on (the axis of its largest |coordinate|).
Eigen::Vector3f face_normal(const Eigen::Vector3f& p) {
  int axis;
  p.cwiseAbs().maxCoeff(&axis);
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  n[axis] = p[axis] > 0 ? 1.0f : -1.0f;
  return n;
}
}  // namespace

TEST(FuseViews, UnitCubePointsLieOnItsFacesWithinAPixelFootprint) {
  CubeScene scene;
  const LabeledCloud cloud = fuse_views(scene.views, scene.cameras);
  ASSERT_GT(cloud.size(), 10000u);
  std::set<std::pair<int, int>> faces_seen;  // (axis, sign)
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Camera& cam = scene.cameras[cloud.camera[i]];
    const double depth = (cam.world_from_camera.inverse() * cloud.xyz[i].cast<double>()).z();
    EXPECT_LE(box_surface_distance(cloud.xyz[i], kLo, kHi), cam.pixel_footprint(depth)) << i;
    EXPECT_EQ(cloud.link[i], 0);
    const Eigen::Vector3f n = face_normal(cloud.xyz[i]);
    int axis;
    n.cwiseAbs().maxCoeff(&axis);
    faces_seen.insert({axis, n[axis] > 0 ? 1 : -1});
  }
  // Cameras look down from 20-35 degrees: the four sides and the top are seen, the bottom is not.
  EXPECT_EQ(faces_seen.size(), 5u);
  EXPECT_EQ(faces_seen.count({2, -1}), 0u);
}

TEST(FuseViews, RejectsMismatchedCameras) {
  CubeScene scene;
  scene.cameras.pop_back();
  EXPECT_THROW(fuse_views(scene.views, scene.cameras), std::invalid_argument);
}

TEST(VoxelDownsample, KeepsOneRealPointPerCellAndMeetsTheTarget) {
  CubeScene scene;
  const LabeledCloud cloud = fuse_views(scene.views, scene.cameras);
  DownsampleConfig config;
  config.leaf_size = 0.01f;
  config.target_points = 3000;
  float leaf = 0;
  const LabeledCloud down = voxel_downsample(cloud, config, &leaf);
  EXPECT_GT(leaf, 0.01f);
  EXPECT_LE(down.size(), 3600u);
  EXPECT_GE(down.size(), 2400u);
  std::set<std::tuple<int, int, int>> cells;
  for (size_t i = 0; i < down.size(); ++i) {
    EXPECT_LT(box_surface_distance(down.xyz[i], kLo, kHi), 0.01f);  // a real surface point, not a mean
    const Eigen::Vector3i c = (down.xyz[i] / leaf).array().floor().cast<int>();
    EXPECT_TRUE(cells.insert({c.x(), c.y(), c.z()}).second) << "two points in one cell";
  }
  // Hand-made: two points in one cell of size 1 keep the one nearer their mean, the lone point stays.
  LabeledCloud tiny;
  tiny.push_back({0.1f, 0.1f, 0.1f}, {1, 0, 0}, 3, 0);
  tiny.push_back({0.5f, 0.5f, 0.5f}, {0, 1, 0}, 4, 0);
  tiny.push_back({0.8f, 0.8f, 0.8f}, {0, 0, 1}, 5, 0);  // cell (0,0,0) mean 0.4667: nearest is 0.5
  tiny.push_back({1.5f, 0.2f, 0.2f}, {1, 1, 1}, 6, 1);
  const LabeledCloud kept = voxel_downsample(tiny, {1.0f, 100});
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept.link[0], 4);
  EXPECT_EQ(kept.link[1], 6);
  EXPECT_EQ(kept.camera[1], 1);
}

TEST(EstimateNormals, CubeNormalsPointOutwardAndTowardsTheCamera) {
  CubeScene scene;
  LabeledCloud cloud = voxel_downsample(fuse_views(scene.views, scene.cameras), {0.02f, 10000});
  estimate_normals(cloud, scene.cameras, {16});
  ASSERT_EQ(cloud.normal.size(), cloud.size());
  int away_from_edges = 0;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& n = cloud.normal[i];
    EXPECT_NEAR(n.norm(), 1.0f, 1e-5f);
    const Eigen::Vector3f to_camera = scene.cameras[cloud.camera[i]].position().cast<float>() - cloud.xyz[i];
    EXPECT_GT(n.dot(to_camera), 0.0f) << i;
    // Away from the cube's edges the kNN patch is planar: the normal is the face normal.
    const Eigen::Vector3f a = cloud.xyz[i].cwiseAbs();
    std::vector<float> coords = {a.x(), a.y(), a.z()};
    std::sort(coords.begin(), coords.end());
    if (coords[1] < 0.4f) {
      EXPECT_GT(n.dot(face_normal(cloud.xyz[i])), 0.99f) << i;
      ++away_from_edges;
    }
  }
  EXPECT_GT(away_from_edges, 1000);
}

TEST(EstimateNormals, RejectsEmptyAndNonFiniteClouds) {
  const std::vector<Camera> cams = make_camera_rig_nominal(CameraRigConfig{});
  LabeledCloud empty;
  try {
    estimate_normals(empty, cams);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
  LabeledCloud bad;
  for (int i = 0; i < 5; ++i) bad.push_back({float(i), 0, 0}, {0, 0, 0}, 0, 0);
  bad.xyz[3].y() = NAN;
  try {
    estimate_normals(bad, cams);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("point 3"), std::string::npos) << e.what();
  }
}

TEST(FarthestPointSampling, DistinctDeterministicAndSpread) {
  // 8 cube corners among 500 points clustered near the centre: 9 samples must contain all 8 corners.
  std::vector<Eigen::Vector3f> xyz;
  for (int i = 0; i < 500; ++i) xyz.emplace_back(0.01f * (i % 7), 0.01f * (i % 11), 0.01f * (i % 13));
  for (int c = 0; c < 8; ++c) xyz.emplace_back(c & 1 ? 1.f : -1.f, c & 2 ? 1.f : -1.f, c & 4 ? 1.f : -1.f);
  const std::vector<int> picked = farthest_point_sampling(xyz, 9, 3);
  ASSERT_EQ(picked.size(), 9u);
  const std::set<int> unique(picked.begin(), picked.end());
  EXPECT_EQ(unique.size(), 9u);
  for (int c = 500; c < 508; ++c) EXPECT_EQ(unique.count(c), 1u) << "corner " << c - 500;
  EXPECT_EQ(farthest_point_sampling(xyz, 9, 3), picked);

  // Each pick after the first is the point farthest from those already picked.
  const std::vector<int> many = farthest_point_sampling(xyz, 100, 9);
  EXPECT_EQ(std::set<int>(many.begin(), many.end()).size(), 100u);
  for (size_t k = 1; k < many.size(); ++k) {
    auto dist_to_set = [&](int p) {
      float d = 1e30f;
      for (size_t j = 0; j < k; ++j) d = std::min(d, (xyz[p] - xyz[many[j]]).norm());
      return d;
    };
    const float chosen = dist_to_set(many[k]);
    for (int p = 0; p < static_cast<int>(xyz.size()); p += 17) ASSERT_LE(dist_to_set(p), chosen + 1e-6f);
  }

  // Fewer points than requested: every point once, then cycling.
  const std::vector<int> padded = farthest_point_sampling({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, 7, 1);
  EXPECT_EQ(padded, (std::vector<int>{0, 1, 2, 0, 1, 2, 0}));
  EXPECT_THROW(farthest_point_sampling({}, 4, 1), std::invalid_argument);
}

TEST(FarthestPointSampling, FastImplementationPicksWhatPclPicks) {
  CubeScene scene;
  const LabeledCloud cloud = voxel_downsample(fuse_views(scene.views, scene.cameras), {0.02f, 10000});
  for (uint32_t seed : {0u, 17u}) {
    const std::vector<int> pcl = farthest_point_sampling(cloud.xyz, 2048, seed);
    const std::vector<int> fast = farthest_point_sampling_fast(cloud.xyz, 2048, seed);
    ASSERT_EQ(fast.size(), 2048u);
    // A float tie between two candidate distances may be resolved differently (PCL compares square roots);
    // on this cloud there is none, so the sequences agree entirely.
    EXPECT_EQ(fast, pcl) << "seed " << seed;
  }
  EXPECT_EQ(farthest_point_sampling_fast({{0, 0, 0}, {1, 0, 0}}, 3, 1), (std::vector<int>{0, 1, 0}));
  EXPECT_THROW(farthest_point_sampling_fast({{0, 0, NAN}}, 1, 1), std::invalid_argument);
}

TEST(Voxelize, HandMadeCloudGivesHandComputedVoxels) {
  // Grid [-1.5, 1.5]^3 at v = 3: unit voxels, voxel i covers [-1.5 + i, -0.5 + i).
  sfa::core::VoxelGrid grid;
  grid.resolution = 3;
  const std::vector<Eigen::Vector3f> xyz = {
      {-1.0f, -1.0f, -1.0f},  // (0,0,0) -> linear 0
      {0.2f, 0.3f, 1.2f},     // (1,1,2) -> (1*3+1)*3+2 = 14
      {0.4f, -0.4f, 0.6f},    // (1,1,2)
      {1.6f, 0.0f, 0.0f},     // outside
      {1.5f, 0.0f, 0.0f},     // on the max face: outside (half-open cells)
      {1.4f, -1.5f, 0.0f},    // (2,0,1) -> (2*3+0)*3+1 = 19
  };
  const std::vector<Eigen::Vector3f> normal = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 0, 0}, {0, -1, 0}};
  const std::vector<Eigen::Vector3f> rgb = {{1, 0, 0}, {0.2f, 0.4f, 0.6f}, {0.4f, 0.0f, 1.0f},
                                            {0, 0, 0}, {0, 0, 0},          {0.5f, 0.5f, 0.5f}};
  const SparseVoxels vox = voxelize(xyz, normal, rgb, grid);
  ASSERT_EQ(vox.index, (std::vector<int64_t>{0, 14, 19}));
  EXPECT_EQ(vox.outside, 2u);
  const std::vector<float> expected = {1, 0, 0, 1, 1, 0, 0,                  // voxel 0
                                       1, 0.5f, 0.5f, 0, 0.3f, 0.2f, 0.8f,   // voxel 14: means of two points
                                       1, 0, -1, 0, 0.5f, 0.5f, 0.5f};       // voxel 19
  ASSERT_EQ(vox.features.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(vox.features[i], expected[i], 1e-6f) << i;

  EXPECT_EQ(grid.ijk(14), Eigen::Vector3i(1, 1, 2));
  EXPECT_TRUE(grid.centre(1, 1, 2).isApprox(Eigen::Vector3f(0, 0, 1)));
  const std::vector<float> dense = densify(vox);
  ASSERT_EQ(dense.size(), 27u * 7u);
  EXPECT_FLOAT_EQ(dense[14 * 7 + 0], 1.0f);
  EXPECT_FLOAT_EQ(dense[14 * 7 + 6], 0.8f);
  EXPECT_FLOAT_EQ(dense[19 * 7 + 2], -1.0f);
  float occupied = 0;
  for (int v = 0; v < 27; ++v) occupied += dense[v * 7];
  EXPECT_EQ(occupied, 3.0f);
}

TEST(Observation, ThreePartObjectGivesLabelledDeterministicPoints) {
  TriangleSoup soup;
  soup.append(sfa::testing::box_mesh({-0.8f, -0.8f, -0.8f}, {0.8f, 0.8f, 0.2f}, {0.6f, 0.6f, 0.6f}),
              Eigen::Isometry3d::Identity(), 0);
  soup.append(sfa::testing::box_mesh({-0.7f, -0.7f, 0.2f}, {0.0f, 0.7f, 0.3f}, {0.9f, 0.1f, 0.1f}),
              Eigen::Isometry3d::Identity(), 1);
  soup.append(sfa::testing::box_mesh({0.1f, -0.4f, 0.2f}, {0.5f, 0.4f, 0.9f}, {0.1f, 0.2f, 0.9f}),
              Eigen::Isometry3d::Identity(), 2);
  const std::vector<Camera> cams = make_camera_rig(CameraRigConfig{}, 42);
  const std::vector<RenderedView> views = render_views(soup, cams);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const Observation one = make_observation(views, cams, ObservationConfig{}, 5);
  omp_set_num_threads(2);
  const Observation two = make_observation(views, cams, ObservationConfig{}, 5);
  omp_set_num_threads(saved);
  ASSERT_EQ(one.num_points, 2048);
  ASSERT_EQ(one.points.size(), 2048u * 9u);
  EXPECT_EQ(one.points, two.points);
  EXPECT_EQ(one.link, two.link);
  EXPECT_EQ(std::set<int>(one.sampled.begin(), one.sampled.end()).size(), 2048u);
  int per_link[3] = {0, 0, 0};
  for (int i = 0; i < 2048; ++i) {
    const float* row = one.points.data() + i * 9;
    ASSERT_GE(one.link[i], 0);
    ASSERT_LE(one.link[i], 2);
    ++per_link[one.link[i]];
    EXPECT_NEAR(Eigen::Vector3f(row[3], row[4], row[5]).norm(), 1.0f, 1e-5f);
    const Eigen::Vector3f colour(row[6], row[7], row[8]);
    EXPECT_TRUE(colour.isApprox(one.link[i] == 0   ? Eigen::Vector3f(0.6f, 0.6f, 0.6f)
                                : one.link[i] == 1 ? Eigen::Vector3f(0.9f, 0.1f, 0.1f)
                                                   : Eigen::Vector3f(0.1f, 0.2f, 0.9f)));
  }
  for (int l = 0; l < 3; ++l) EXPECT_GT(per_link[l], 100) << "link " << l;
  // V_t from the same dense cloud: inside the grid, sorted indices.
  const SparseVoxels vox = voxelize(one.dense, sfa::core::VoxelGrid{});
  EXPECT_GT(vox.size(), 500u);
  EXPECT_EQ(vox.outside, 0u);
  EXPECT_TRUE(std::is_sorted(vox.index.begin(), vox.index.end()));
}

TEST(Observation, NothingInViewIsAClearError) {
  std::vector<Camera> cams = {look_at({3, 0, 0}, {6, 0, 0}, CameraIntrinsics::from_fov(32, 32, 40))};
  const auto views = render_views(box_soup(kLo, kHi), cams);
  try {
    make_observation(views, cams, ObservationConfig{}, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
}
