// Area, volume, centre of mass and inertia against the analytic values of a cube and a sphere, and the fallback.
#include "infer/mesh_properties.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "tests/infer/test_meshes.h"

namespace sfa::infer {
namespace {

using testing::box_mesh;
using testing::icosphere;
constexpr double kPi = 3.14159265358979323846;

TEST(MeshProperties, UnitCube) {
  const TriangleMesh cube = box_mesh(Eigen::Vector3f(2, 3, 4), Eigen::Vector3f(3, 4, 5));
  EXPECT_TRUE(is_closed(cube));
  EXPECT_NEAR(surface_area(cube), 6.0, 1e-12);
  EXPECT_NEAR(enclosed_volume(cube), 1.0, 1e-12);
  const MassProperties m = mass_properties(cube, 2.0, 0.01);
  EXPECT_TRUE(m.from_mesh);
  EXPECT_NEAR(m.mass, 2.0, 1e-12);
  EXPECT_LT((m.center_of_mass - Eigen::Vector3d(2.5, 3.5, 4.5)).norm(), 1e-12);
  // Solid cube of side 1, mass 2: I = m (1 + 1) / 12 on the diagonal, no products.
  EXPECT_LT((m.inertia - Eigen::Matrix3d::Identity() * (2.0 * 2.0 / 12.0)).norm(), 1e-12);
}

TEST(MeshProperties, RotatedBoxInertiaRotatesWithIt) {
  TriangleMesh box = box_mesh(Eigen::Vector3f(-0.5f, -0.25f, -0.1f), Eigen::Vector3f(0.5f, 0.25f, 0.1f));
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (auto& p : box.vertices) p = (r * p.cast<double>() + Eigen::Vector3d(0.3, -0.2, 0.1)).cast<float>();
  const MassProperties m = mass_properties(box, 1.0, 0.01);
  const double mass = 1.0 * 0.5 * 0.2;
  const Eigen::Matrix3d local = (mass / 12 * Eigen::Vector3d(0.5 * 0.5 + 0.2 * 0.2, 1 + 0.2 * 0.2, 1 + 0.5 * 0.5))
                                    .asDiagonal();
  EXPECT_NEAR(m.mass, mass, 1e-6);
  EXPECT_LT((m.center_of_mass - Eigen::Vector3d(0.3, -0.2, 0.1)).norm(), 1e-6);
  EXPECT_LT((m.inertia - r * local * r.transpose()).norm(), 1e-6);
}

TEST(MeshProperties, SphereMatchesTheBall) {
  const double r = 0.7;
  const TriangleMesh sphere = icosphere(static_cast<float>(r), 5, Eigen::Vector3f(0.1f, 0.2f, -0.3f));
  EXPECT_TRUE(is_closed(sphere));
  EXPECT_NEAR(surface_area(sphere) / (4 * kPi * r * r), 1.0, 1e-3);
  const double ball = 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_NEAR(enclosed_volume(sphere) / ball, 1.0, 1e-3);
  const MassProperties m = mass_properties(sphere, 3.0, 0.01);
  EXPECT_NEAR(m.mass / (3.0 * ball), 1.0, 1e-3);
  EXPECT_LT((m.center_of_mass - Eigen::Vector3d(0.1, 0.2, -0.3)).norm(), 1e-5);
  const double moment = 0.4 * 3.0 * ball * r * r;  // 2/5 m r^2
  EXPECT_LT((m.inertia / moment - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 3e-3);
}

TEST(MeshProperties, OpenOrEmptyMeshFallsBackToTheBoundingBox) {
  TriangleMesh open = box_mesh(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0.5f, 0.25f));
  open.triangles.pop_back();
  EXPECT_FALSE(is_closed(open));
  const MassProperties m = mass_properties(open, 2.0, 0.01);
  EXPECT_FALSE(m.from_mesh);
  EXPECT_NEAR(m.mass, 2.0 * 0.125, 1e-12);
  EXPECT_LT((m.center_of_mass - Eigen::Vector3d(0.5, 0.25, 0.125)).norm(), 1e-12);
  EXPECT_NEAR(m.inertia(0, 0), 0.25 / 12 * (0.25 + 0.0625), 1e-12);

  // A flat closed-looking mesh (zero volume) and an empty one: boxes of the minimum side, still positive definite.
  const MassProperties empty = mass_properties(TriangleMesh{}, 1.0, 0.1);
  EXPECT_NEAR(empty.mass, 1e-3, 1e-15);
  EXPECT_NEAR(empty.inertia(2, 2), 1e-3 * 0.02 / 12, 1e-15);
  TriangleMesh flat = box_mesh(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 1, 0));
  const MassProperties thin = mass_properties(flat, 1.0, 0.1);
  EXPECT_FALSE(thin.from_mesh);
  EXPECT_NEAR(thin.mass, 0.1, 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(thin.inertia).eigenvalues().minCoeff(), 0.0);
  EXPECT_THROW(mass_properties(flat, 0.0, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace sfa::infer
