// Chamfer distance and surface sampling (infer/chamfer_distance.h).
#include <gtest/gtest.h>

#include "infer/chamfer_distance.h"
#include "tests/infer/test_meshes.h"

using namespace sfa::infer;

using sfa::infer::testing::box_mesh;

TEST(ChamferDistance, PointSetsByHand) {
  // a -> b: (0.1² + (1 + 0.1²)) / 2 = 0.51; b -> a: 0.1² = 0.01; × 1000.
  const std::vector<Eigen::Vector3f> a = {{0, 0, 0}, {1, 0, 0}}, b = {{0, 0, 0.1f}};
  EXPECT_NEAR(chamfer_distance(a, b), 520.0, 1e-3);
  EXPECT_NEAR(chamfer_distance(a, a), 0.0, 1e-12);
  EXPECT_THROW(chamfer_distance(a, {}), std::invalid_argument);
}

TEST(SurfaceSampling, AreaWeightedOnTheSurfaceAndSeeded) {
  // Two triangles in z = 0, areas 0.5 (x < 0) and 1.5 (x > 0): a quarter of the samples on the first.
  TriangleMesh m;
  m.vertices = {{-1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {0, 0, 0}, {3, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};
  const auto p = sample_surface(m, 20000, 11);
  ASSERT_EQ(p.size(), 20000u);
  int left = 0;
  for (const auto& q : p) {
    ASSERT_FLOAT_EQ(q.z(), 0.0f);
    ASSERT_GE(q.y(), 0.0f);
    left += q.x() < 0;
  }
  EXPECT_NEAR(left / 20000.0, 0.25, 0.01);  // binomial sd 0.003
  EXPECT_EQ(sample_surface(m, 100, 11), sample_surface(m, 100, 11));
  EXPECT_NE(sample_surface(m, 100, 11), sample_surface(m, 100, 12));
  EXPECT_TRUE(sample_surface(TriangleMesh{}, 100, 1).empty());
}

TEST(ChamferDistance, UnitCubeAgainstItselfShiftedByATenth) {
  // Continuous value, A = [0,1]^3, B = A + (0.1, 0, 0), per unit of area of A's surface (total 6):
  //  face x=0: 0.1 to B's face x=0.1 everywhere -> 0.01;
  //  faces y=0/1, z=0/1: 0 where x >= 0.1, else (0.1 - x) -> ∫0^0.1 (0.1-x)² dx = 0.001/3 each;
  //  face x=1 (inside B): min(0.1, distance to the square's edge) m; the band m < 0.1 has density 4(1-2m):
  //  0.8² · 0.01 + ∫0^0.1 m² 4(1-2m) dm = 0.0064 + 4 (0.001/3 − 0.0001/2) = 0.00753333;
  //  mean = (0.01 + 4·0.001/3 + 0.00753333) / 6 = 0.00314444; B -> A is the same by symmetry:
  //  CD = 2 · 0.00314444 · 1000 = 6.2889.
  // 10k samples add the nearest-sample gap where the surfaces coincide (2D spacing of 10k points over an area
  // of 6: E d² = 1/(π·1667) ≈ 1.9e-4 on ~60 % of the area, ≈ +0.11 per direction), so the sampled value sits a
  // little above the continuous one.
  const TriangleMesh a = box_mesh({0, 0, 0}, {1, 1, 1}), b = box_mesh({0.1f, 0, 0}, {1.1f, 1, 1});
  const double cd = mesh_chamfer_distance(a, b, 10000, 3);
  RecordProperty("chamfer_x1000", std::to_string(cd));
  EXPECT_GT(cd, 6.2889);
  EXPECT_LT(cd, 6.2889 + 0.5);
  EXPECT_NEAR(mesh_chamfer_distance(a, a, 10000, 3), 0.0, 0.6);  // only the sampling gap, both directions
  EXPECT_DOUBLE_EQ(cd, mesh_chamfer_distance(a, b, 10000, 3));   // seeded
}
