// Recorded observations (`sfa infer --observations DIR`, infer/recorded_clouds.h): PLY files read through PCL with
// their colours, the folder's order and its errors, and the perception-only run writing every file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "infer/infer_job.h"
#include "infer/recorded_clouds.h"
#include "tests/infer/tiny_weights.h"
#include "tests/common/helpers.h"

using namespace sfa::infer;

namespace {

// An ASCII PLY of the surface of an axis-aligned box (points on a regular grid of each face), colour (200, 120, 80).
void write_box_ply(const std::filesystem::path& file, Eigen::Vector3f centre, Eigen::Vector3f half, int per_side,
                   const std::string& first_x = "") {
  std::vector<Eigen::Vector3f> pts;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = -1; side <= 1; side += 2)
      for (int a = 0; a < per_side; ++a)
        for (int b = 0; b < per_side; ++b) {
          Eigen::Vector3f u;
          u[axis] = static_cast<float>(side);
          u[(axis + 1) % 3] = -1 + 2 * (a + 0.5f) / per_side;
          u[(axis + 2) % 3] = -1 + 2 * (b + 0.5f) / per_side;
          pts.push_back(centre + half.cwiseProduct(u));
        }
  std::ofstream f(file);
  f << "ply\nformat ascii 1.0\nelement vertex " << pts.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
       "property uchar blue\nend_header\n";
  for (size_t i = 0; i < pts.size(); ++i)
    f << (i == 0 && !first_x.empty() ? first_x : std::to_string(pts[i].x())) << " " << pts[i].y() << " " << pts[i].z()
      << " 200 120 80\n";
}

}  // namespace

TEST(RecordedClouds, PlyPointsAndColoursAreRead) {
  const auto dir = sfa::testing::fresh_temp_dir("recorded", "read");
  write_box_ply(dir / "a.ply", {0.1f, 0.2f, 0.3f}, {0.5f, 0.4f, 0.3f}, 10);
  const RecordedCloud c = read_recorded_cloud(dir / "a.ply");
  ASSERT_EQ(c.xyz.size(), 600u);
  EXPECT_TRUE(c.normal.empty());
  EXPECT_NEAR(c.rgb[7].x(), 200 / 255.0, 1e-6);
  EXPECT_NEAR(c.rgb[7].y(), 120 / 255.0, 1e-6);
  EXPECT_NEAR(c.rgb[7].z(), 80 / 255.0, 1e-6);
  float max_x = -10;
  for (const auto& p : c.xyz) max_x = std::max(max_x, p.x());
  EXPECT_NEAR(max_x, 0.6f, 1e-5);
}

TEST(RecordedClouds, FolderOrderAndErrors) {
  const auto dir = sfa::testing::fresh_temp_dir("recorded", "folder");
  write_box_ply(dir / "step_001.ply", {0, 0, 0}, {0.5f, 0.5f, 0.5f}, 8);
  EXPECT_THROW(list_recorded_clouds(dir), std::runtime_error);  // one cloud is not an episode
  write_box_ply(dir / "step_000.ply", {0, 0, 0}, {0.5f, 0.5f, 0.5f}, 8);
  std::ofstream(dir / "notes.txt") << "ignored";
  const auto files = list_recorded_clouds(dir);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "step_000.ply");
  std::ofstream(dir / "broken.ply") << "ply\nformat ascii 1.0\nelement vertex 3\n";
  EXPECT_THROW(read_recorded_cloud(dir / "broken.ply"), std::runtime_error);
  std::ofstream(dir / "gray.ply") << "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                     "property float z\nend_header\n0 0 0\n";
  try {
    read_recorded_cloud(dir / "gray.ply");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gray.ply: no colour field"), std::string::npos) << e.what();
  }
}

TEST(RecordedClouds, PerceptionOnlyRunWritesEveryFileAndRejectsNan) {
  const auto dir = sfa::testing::fresh_temp_dir("recorded", "run");
  const auto obs = dir / "obs";
  std::filesystem::create_directories(obs);
  write_box_ply(obs / "step_000.ply", {0, 0, 0}, {0.8f, 0.8f, 0.6f}, 30);
  write_box_ply(obs / "step_001.ply", {0, 0, 0.2f}, {0.8f, 0.8f, 0.6f}, 30);
  InferJob job;
  job.observations_dir = obs;
  job.weights_dir = sfa::infer::testing::write_tiny_weights(dir / "weights");
  job.out_dir = dir / "out";
  job.quiet = true;
  const InferOutcome out = run_infer_job(job);
  EXPECT_FALSE(out.has_truth);
  ASSERT_EQ(out.result.steps.size(), 1u);
  EXPECT_TRUE(out.result.steps[0].perceived_motion);  // the box rose by 0.2: its top and bottom moved
  for (const char* f : {"model.urdf", "steps.json", "result.png"})
    EXPECT_TRUE(std::filesystem::is_regular_file(job.out_dir / f)) << f;
  write_box_ply(obs / "step_001.ply", {0, 0, 0.2f}, {0.8f, 0.8f, 0.6f}, 30, "nan");
  try {
    run_infer_job(job);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step_001.ply: point 0 has a non-finite"), std::string::npos) << e.what();
  }
}
