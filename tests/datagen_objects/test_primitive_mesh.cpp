// URDF <box>, <cylinder>, <sphere>: tessellated vertices, face counts, enclosed volume (divergence theorem over
// the triangles, positive only when every face winds outward) and the <origin> applied through the loader.
#include <gtest/gtest.h>

#include <cmath>

#include "datagen/objects/load_object.h"
#include "datagen/objects/obj_mesh.h"
#include "datagen/objects/primitive_mesh.h"
#include "object_test_files.h"

namespace sfa::datagen {
namespace {

const Eigen::Vector3f kRed(1, 0, 0);

// Signed volume: sum of v0 . (v1 x v2) / 6 over the faces.
double signed_volume(const Mesh& m) {
  double v = 0;
  for (const auto& f : m.faces) {
    const Eigen::Vector3d a = m.vertices[f[0]].cast<double>(), b = m.vertices[f[1]].cast<double>(),
                          c = m.vertices[f[2]].cast<double>();
    v += a.dot(b.cross(c)) / 6;
  }
  return v;
}

// Every face normal points away from `centre` (true for these convex shapes when winding is outward).
bool normals_outward(const Mesh& m, const Eigen::Vector3d& centre) {
  for (const auto& f : m.faces) {
    const Eigen::Vector3d a = m.vertices[f[0]].cast<double>(), b = m.vertices[f[1]].cast<double>(),
                          c = m.vertices[f[2]].cast<double>();
    if ((b - a).cross(c - a).dot((a + b + c) / 3 - centre) <= 0) return false;
  }
  return true;
}

TEST(PrimitiveMesh, BoxHasItsCornersTwelveFacesAndExactVolume) {
  const Mesh m = box_mesh(Eigen::Vector3d(2, 4, 6), kRed);
  ASSERT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.faces.size(), 12u);
  EXPECT_EQ(m.face_colors.size(), 12u);
  for (const auto& v : m.vertices) {
    EXPECT_FLOAT_EQ(std::abs(v.x()), 1.0f);
    EXPECT_FLOAT_EQ(std::abs(v.y()), 2.0f);
    EXPECT_FLOAT_EQ(std::abs(v.z()), 3.0f);
  }
  EXPECT_NEAR(signed_volume(m), 48.0, 1e-9);
  EXPECT_TRUE(normals_outward(m, Eigen::Vector3d::Zero()));
  EXPECT_EQ(m.face_colors[5], kRed);
}

TEST(PrimitiveMesh, CylinderVolumeIsThePolygonAreaTimesLength) {
  const int n = kCylinderSegments;
  const double r = 0.5, len = 2.0;
  const Mesh m = cylinder_mesh(r, len, kRed);
  ASSERT_EQ(m.vertices.size(), size_t(2 * n + 2));
  EXPECT_EQ(m.faces.size(), size_t(4 * n));
  for (int i = 0; i < 2 * n; ++i) {  // rim vertices on the circle, at z = +-len/2
    EXPECT_NEAR(std::hypot(m.vertices[i].x(), m.vertices[i].y()), r, 1e-6);
    EXPECT_NEAR(std::abs(m.vertices[i].z()), len / 2, 1e-6);
  }
  // A regular n-gon of circumradius r has area n/2 r^2 sin(2 pi / n): 32 segments give 0.99359 of pi r^2.
  const double expected = n / 2.0 * r * r * std::sin(2 * M_PI / n) * len;
  EXPECT_NEAR(signed_volume(m), expected, 1e-6);
  EXPECT_NEAR(expected / (M_PI * r * r * len), 0.99359, 1e-5);
  EXPECT_TRUE(normals_outward(m, Eigen::Vector3d::Zero()));
}

TEST(PrimitiveMesh, SphereVerticesLieOnTheSphereAndVolumeIsJustBelowTheBall) {
  const double r = 0.25;
  const Mesh m = sphere_mesh(r, kRed);
  ASSERT_EQ(m.vertices.size(), size_t(kSphereSlices * (kSphereStacks - 1) + 2));
  EXPECT_EQ(m.faces.size(), size_t(2 * kSphereSlices * (kSphereStacks - 1)));
  for (const auto& v : m.vertices) EXPECT_NEAR(v.cast<double>().norm(), r, 1e-7);
  // An inscribed polyhedron, below 4/3 pi r^3: 32 x 16 give 0.984041 of it (computed independently in Python
  // from the same vertex layout).
  const double ball = 4.0 / 3.0 * M_PI * r * r * r, volume = signed_volume(m);
  EXPECT_LT(volume, ball);
  EXPECT_NEAR(volume / ball, 0.984041, 1e-5);
  EXPECT_TRUE(normals_outward(m, Eigen::Vector3d::Zero()));
}

TEST(PrimitiveMesh, UrdfPrimitivesLoadWithOriginAndMaterialColour) {
  testing::TempObjectDir d;
  d.write("mobility.urdf",
          "<robot name=\"p\"><material name=\"blue\"><color rgba=\"0 0 1 1\"/></material>"
          "<link name=\"base\"><visual><origin xyz=\"1 0 0\"/><geometry><box size=\"2 2 2\"/></geometry>"
          "<material name=\"blue\"/></visual>"
          "<collision><origin xyz=\"1 0 0\"/><geometry><box size=\"2 2 2\"/></geometry></collision></link>"
          "<link name=\"handle\"><visual><origin xyz=\"0 0 3\" rpy=\"1.5707963267948966 0 0\"/>"
          "<geometry><cylinder radius=\"0.5\" length=\"2\"/></geometry></visual>"
          "<visual><origin xyz=\"0 0 -3\"/><geometry><sphere radius=\"1\"/></geometry></visual></link>"
          "<joint name=\"j\" type=\"revolute\"><parent link=\"base\"/><child link=\"handle\"/><axis xyz=\"0 0 1\"/>"
          "<limit lower=\"0\" upper=\"1\"/></joint></robot>");
  const ArticulatedObject obj = load_urdf(d.path() / "mobility.urdf", /*normalize=*/false);
  ASSERT_EQ(obj.links.size(), 2u);
  const Mesh& box = obj.links[0].visual;
  ASSERT_EQ(box.vertices.size(), 8u);
  for (const auto& v : box.vertices) EXPECT_FLOAT_EQ(std::abs(v.x() - 1.0f), 1.0f);  // x in {0, 2}
  EXPECT_NEAR(signed_volume(box), 8.0, 1e-6);
  EXPECT_EQ(box.face_colors[0], Eigen::Vector3f(0, 0, 1));
  ASSERT_EQ(obj.links[0].collision.size(), 1u);
  EXPECT_NEAR(signed_volume(obj.links[0].collision[0]), 8.0, 1e-6);
  // The cylinder turned by roll pi/2: its axis is along y, centred at (0, 0, 3); then the sphere at (0, 0, -3).
  const Mesh& handle = obj.links[1].visual;
  const size_t cyl = 2 * kCylinderSegments + 2;
  ASSERT_EQ(handle.vertices.size(), cyl + kSphereSlices * (kSphereStacks - 1) + 2);
  for (size_t i = 0; i < 2 * kCylinderSegments; ++i) {
    EXPECT_NEAR(std::abs(handle.vertices[i].y()), 1.0, 1e-6);
    EXPECT_NEAR(std::hypot(handle.vertices[i].x(), handle.vertices[i].z() - 3.0), 0.5, 1e-6);
  }
  for (size_t i = cyl; i < handle.vertices.size(); ++i)
    EXPECT_NEAR((handle.vertices[i].cast<double>() - Eigen::Vector3d(0, 0, -3)).norm(), 1.0, 1e-6);
  EXPECT_EQ(handle.face_colors[0], kDefaultMeshColor);
  EXPECT_GT(signed_volume(handle), 0);
}

}  // namespace
}  // namespace sfa::datagen
