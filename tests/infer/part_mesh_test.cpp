// extract_part_mesh on analytic volumes: a ball, a thin shell, stray voxels and a part touching the grid border.
#include "infer/part_mesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "infer/mesh_properties.h"

namespace sfa::infer {
namespace {

models::VoxelGrid grid48() {
  models::VoxelGrid g;  // [-1.5, 1.5]^3, 48^3: the cpu-small grid
  g.resolution = 48;
  return g;
}

// H[..., i] from a signed distance d(x) (negative inside): a linear ramp two voxels wide across the surface, so the
// 0.5 level sits on d = 0.
std::vector<float> probability_field(const models::VoxelGrid& g, const std::function<double(const Eigen::Vector3d&)>& d) {
  const int64_t v = g.resolution;
  const double size = g.voxel_size();
  std::vector<float> h(v * v * v);
  for (int64_t i = 0; i < v; ++i)
    for (int64_t j = 0; j < v; ++j)
      for (int64_t k = 0; k < v; ++k) {
        const Eigen::Vector3d x(g.min[0] + (i + 0.5) * size, g.min[1] + (j + 0.5) * size, g.min[2] + (k + 0.5) * size);
        h[(i * v + j) * v + k] = static_cast<float>(std::clamp(0.5 - d(x) / (2 * size), 0.0, 1.0));
      }
  return h;
}

constexpr double kPi = 3.14159265358979323846;

// Radius 0.6 ball (9.6 voxels of 48^3), upsampled x3 (the cpu-small setting) -> 144^3 over the grid.
TEST(PartMesh, BallAreaAndVolumeWithinTwoPercent) {
  const models::VoxelGrid g = grid48();
  const double r = 0.6;
  const auto h = probability_field(g, [&](const Eigen::Vector3d& x) { return x.norm() - r; });
  const TriangleMesh mesh = extract_part_mesh(h.data(), g);
  ASSERT_FALSE(mesh.empty());
  const double area = surface_area(mesh), volume = enclosed_volume(mesh);
  EXPECT_NEAR(area / (4 * kPi * r * r), 1.0, 0.02);
  EXPECT_NEAR(volume / (4.0 / 3.0 * kPi * r * r * r), 1.0, 0.02);  // positive: faces point outward
  EXPECT_TRUE(is_closed(mesh));
  for (const auto& p : mesh.vertices) EXPECT_NEAR(p.norm(), r, 0.02);  // world frame, centred at the origin
}

// The history is a shell; its mesh is an outer and an inner surface enclosing the shell's volume.
TEST(PartMesh, ShellGivesTwoSurfacesAroundTheShellVolume) {
  const models::VoxelGrid g = grid48();
  const double outer = 0.6, inner = 0.45;
  const auto h = probability_field(g, [&](const Eigen::Vector3d& x) {
    return std::max(x.norm() - outer, inner - x.norm());
  });
  const TriangleMesh mesh = extract_part_mesh(h.data(), g);
  EXPECT_TRUE(is_closed(mesh));
  const double shell = 4.0 / 3.0 * kPi * (std::pow(outer, 3) - std::pow(inner, 3));
  EXPECT_NEAR(enclosed_volume(mesh) / shell, 1.0, 0.02);
  EXPECT_NEAR(surface_area(mesh) / (4 * kPi * (outer * outer + inner * inner)), 1.0, 0.02);
  int near_inner = 0;
  for (const auto& p : mesh.vertices) near_inner += std::abs(p.norm() - inner) < 0.02;
  EXPECT_GT(near_inner, 100);  // the inner surface is kept, not dropped as an island
}

TEST(PartMesh, StrayVoxelsBelowTheIslandThresholdAreDropped) {
  const models::VoxelGrid g = grid48();
  auto h = probability_field(g, [](const Eigen::Vector3d& x) { return x.norm() - 0.6; });
  const int64_t v = g.resolution;
  h[(40 * v + 40) * v + 40] = 1.0f;  // one stray voxel, centre (1.03, 1.03, 1.03)
  const Eigen::Vector3f stray(1.03125f, 1.03125f, 1.03125f);
  auto count_near_stray = [&](const TriangleMesh& m) {
    int n = 0;
    for (const auto& p : m.vertices) n += (p - stray).norm() < 0.1f;
    return n;
  };
  PartMeshConfig keep_all;
  keep_all.min_island_area_fraction = 0.0;
  const TriangleMesh with_island = extract_part_mesh(h.data(), g, keep_all);
  EXPECT_GT(count_near_stray(with_island), 0);
  const TriangleMesh dropped = extract_part_mesh(h.data(), g);
  EXPECT_EQ(count_near_stray(dropped), 0);
  EXPECT_TRUE(is_closed(dropped));
  EXPECT_NEAR(surface_area(dropped), surface_area(with_island) - surface_area([&] {
    TriangleMesh island;  // what was dropped: the island alone
    for (const auto& t : with_island.triangles)
      if ((with_island.vertices[t[0]] - stray).norm() < 0.1f) island.triangles.push_back(t);
    island.vertices = with_island.vertices;
    return island;
  }()), 1e-4);
}

// An oracle history is binary: a box carcass one voxel thick (0/1 probabilities) gives a closed shell whose volume
// is the voxels' (to the rounding of edges and corners) and whose mass properties come from the mesh itself.
TEST(PartMesh, BinaryOneVoxelShellIsClosed) {
  const models::VoxelGrid g = grid48();
  const int64_t v = g.resolution;
  std::vector<float> h(v * v * v, 0.0f);
  int64_t voxels = 0;
  for (int64_t i = 10; i <= 30; ++i)
    for (int64_t j = 14; j <= 34; ++j)
      for (int64_t k = 8; k <= 40; ++k)
        if (i == 10 || i == 30 || j == 14 || j == 34 || k == 8 || k == 40) {
          h[(i * v + j) * v + k] = 1.0f;
          ++voxels;
        }
  const TriangleMesh mesh = extract_part_mesh(h.data(), g);
  EXPECT_TRUE(is_closed(mesh));
  const double voxel_volume = std::pow(g.voxel_size(), 3);
  EXPECT_NEAR(enclosed_volume(mesh) / (voxels * voxel_volume), 1.0, 0.15);
  EXPECT_TRUE(mass_properties(mesh, 1.0, 0.02).from_mesh);
}

// A part filling the voxel layer at the grid's x = min border still closes (one voxel of outside padding).
TEST(PartMesh, SurfaceTouchingTheGridBorderCloses) {
  models::VoxelGrid g;
  g.resolution = 8;
  const int64_t v = g.resolution;
  std::vector<float> h(v * v * v, 0.0f);
  for (int64_t j = 2; j < 6; ++j)
    for (int64_t k = 2; k < 6; ++k) h[(0 * v + j) * v + k] = 1.0f;
  const TriangleMesh mesh = extract_part_mesh(h.data(), g);
  ASSERT_FALSE(mesh.empty());
  EXPECT_TRUE(is_closed(mesh));
  EXPECT_GT(enclosed_volume(mesh), 0.0);
  float min_x = std::numeric_limits<float>::infinity();
  for (const auto& p : mesh.vertices) min_x = std::min(min_x, p.x());
  // The 0.5 level lies halfway between the border voxel's centre and the padding's: exactly on the grid boundary.
  EXPECT_NEAR(min_x, g.min[0], 1e-5);
}

TEST(PartMesh, EmptyFieldGivesEmptyMeshAndBadInputThrows) {
  models::VoxelGrid g;
  g.resolution = 4;
  std::vector<float> h(64, 0.2f);
  EXPECT_TRUE(extract_part_mesh(h.data(), g).empty());
  h[5] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(extract_part_mesh(h.data(), g), std::invalid_argument);
  h[5] = 1.0f;
  PartMeshConfig bad;
  bad.upsample = 0;
  EXPECT_THROW(extract_part_mesh(h.data(), g, bad), std::invalid_argument);
}

}  // namespace
}  // namespace sfa::infer
