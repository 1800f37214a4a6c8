// Loader on the hand-written fixture tests/data/objects/hinge_fixture, whose numbers are worked out by hand:
// the body cube (file [-1,1]x[0,2]x[-1,1] in the body frame) is turned Y-up -> Z-up by the base joint
// (file (x,y,z) -> world (-z,-x,y)), so it spans world [-1,1]^2 x [0,2]; the flap plate above it spans z in
// [2,4]. The rest-state box is therefore [-1,1]x[-1,1]x[0,4]: scale s = 2/4 (times 1-1e-6), offset (0,0,-2s).
#include <gtest/gtest.h>

#include <cmath>

#include "datagen/objects/kinematics.h"
#include "datagen/objects/load_object.h"
#include "datagen/objects/normalize.h"
#include "datagen/objects/obj_mesh.h"
#include "datagen/objects/object_meta.h"

namespace sfa::datagen {
namespace {

const std::filesystem::path kFixture = std::filesystem::path(SFA_TEST_DATA) / "objects" / "hinge_fixture";
constexpr double kS = 0.5 * (1.0 - 1e-6);

void expect_vec(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tol, const char* what) {
  EXPECT_LT((got - want).norm(), tol) << what << ": got " << got.transpose() << " want " << want.transpose();
}

TEST(LoadObject, FixtureStructureAndOrder) {
  const ArticulatedObject obj = load_object(kFixture);
  EXPECT_EQ(obj.id, "hinge_fixture");
  EXPECT_EQ(obj.category, "HingeFixture");  // top-level key, not the nested one
  EXPECT_EQ(obj.source, "partnet-mobility");
  ASSERT_EQ(obj.links.size(), 4u);
  ASSERT_EQ(obj.joints.size(), 3u);
  // File order is hinge, slider, mount; topological order puts the base joint first.
  EXPECT_EQ(obj.links[0].name, "base");
  EXPECT_EQ(obj.links[1].name, "body");
  EXPECT_EQ(obj.links[2].name, "flap");
  EXPECT_EQ(obj.links[3].name, "knob");
  EXPECT_EQ(obj.joints[0].name, "mount");
  EXPECT_EQ(obj.joints[1].name, "hinge");
  EXPECT_EQ(obj.joints[2].name, "slider");
  EXPECT_EQ(obj.root_link, 0);
  EXPECT_EQ(obj.links[0].parent_joint, -1);
  EXPECT_EQ(obj.links[2].parent_joint, 1);
  EXPECT_EQ(obj.joints[1].parent_link, 1);
  EXPECT_EQ(obj.joints[1].child_link, 2);
  EXPECT_EQ(obj.movable_joints(), (std::vector<int>{1, 2}));
}

TEST(LoadObject, FixtureJointsAndNormalisation) {
  const ArticulatedObject obj = load_object(kFixture);
  EXPECT_NEAR(obj.scale, kS, 1e-12);
  expect_vec(obj.offset, Eigen::Vector3d(0, 0, -2 * kS), 1e-12, "offset");

  const Joint& mount = obj.joints[0];
  EXPECT_EQ(mount.type, JointType::Fixed);
  Eigen::Matrix3d r;  // columns: images of file x, y, z
  r << 0, 0, -1,  //
      -1, 0, 0,   //
      0, 1, 0;
  EXPECT_TRUE(mount.origin.linear().isApprox(r, 1e-9)) << mount.origin.linear();
  expect_vec(mount.origin.translation(), Eigen::Vector3d(0, 0, -2 * kS), 1e-12, "mount origin");

  const Joint& hinge = obj.joints[1];
  EXPECT_EQ(hinge.type, JointType::Revolute);
  EXPECT_FALSE(hinge.continuous);
  expect_vec(hinge.axis, Eigen::Vector3d(0, 0, 1), 1e-12, "hinge axis");
  expect_vec(hinge.origin.translation(), kS * Eigen::Vector3d(0, 2, 1), 1e-12, "hinge origin");
  EXPECT_EQ(hinge.lower, 0.0);
  EXPECT_FALSE(std::signbit(hinge.lower));  // "-0.0" in the file
  EXPECT_DOUBLE_EQ(hinge.upper, M_PI / 2);

  const Joint& slider = obj.joints[2];
  EXPECT_EQ(slider.type, JointType::Prismatic);
  expect_vec(slider.axis, Eigen::Vector3d(0, 0.6, 0.8), 1e-12, "slider axis");
  // Written reversed (lower 0.25, upper -0.5) and scaled with the object.
  EXPECT_NEAR(slider.lower, -0.5 * kS, 1e-12);
  EXPECT_NEAR(slider.upper, 0.25 * kS, 1e-12);

  const auto rest = rest_state(obj);
  EXPECT_EQ(rest, (std::vector<double>{0, 0, 0}));
  const auto poses = link_poses(obj, rest);
  expect_vec(poses[2].translation(), Eigen::Vector3d(-kS, 0, 0), 1e-12, "flap frame");
  expect_vec(poses[3].translation(), Eigen::Vector3d(0, 0, -kS), 1e-12, "knob frame");  // file (0,0,1)
  const Eigen::AlignedBox3d box = object_bounds(obj, rest);
  expect_vec(box.min(), Eigen::Vector3d(-kS, -kS, -2 * kS), 1e-6, "box min");
  expect_vec(box.max(), Eigen::Vector3d(kS, kS, 2 * kS), 1e-6, "box max");
}

TEST(LoadObject, FixtureMeshesAndColours) {
  const ArticulatedObject obj = load_object(kFixture);
  const Link& base = obj.links[0];
  EXPECT_TRUE(base.visual.vertices.empty());
  const Mesh& cube = obj.links[1].visual;
  ASSERT_EQ(cube.vertices.size(), 8u);
  ASSERT_EQ(cube.faces.size(), 12u);
  ASSERT_EQ(cube.face_colors.size(), 12u);
  // Two usemtl groups: first six triangles red, last six green.
  for (int f = 0; f < 12; ++f)
    EXPECT_TRUE(cube.face_colors[f].isApprox(f < 6 ? Eigen::Vector3f(1, 0, 0) : Eigen::Vector3f(0, 1, 0))) << f;
  // File vertex 7 (1,1,1) plus the visual origin (0,1,0), scaled: (s, 2s, s) in the body frame.
  expect_vec(cube.vertices[6].cast<double>(), kS * Eigen::Vector3d(1, 2, 1), 1e-6, "cube vertex 7");
  ASSERT_EQ(obj.links[1].collision.size(), 1u);
  EXPECT_EQ(obj.links[1].collision[0].vertices.size(), 8u);

  const Mesh& plate = obj.links[2].visual;
  ASSERT_EQ(plate.faces.size(), 2u);  // the quad is triangulated
  // Kd (1, 0.5, 1) times the checker texture's mean (red, green, blue, white pixels -> 0.5 each).
  for (const auto& c : plate.face_colors) EXPECT_TRUE(c.isApprox(Eigen::Vector3f(0.5f, 0.25f, 0.5f), 1e-6f)) << c;
  for (const auto& c : obj.links[3].visual.face_colors) EXPECT_TRUE(c.isApprox(Eigen::Vector3f(0.7f, 0.7f, 0.7f)));
  EXPECT_TRUE(obj.links[3].collision.empty());
}

TEST(LoadObject, TextureMeanColour) {
  const Eigen::Vector3f mean = texture_mean_color(kFixture / "images" / "checker.png");
  EXPECT_TRUE(mean.isApprox(Eigen::Vector3f(0.5f, 0.5f, 0.5f), 1e-6f)) << mean;
}

TEST(ObjectMeta, JsonStringLookup) {
  const std::string j = R"({"a": {"model_cat": "x"}, "b": [1, -2.5e3, true, null], "model_cat": "Safe\"1\\"})";
  EXPECT_EQ(json_string_value(j, "model_cat", "m.json").value(), "Safe\"1\\");
  EXPECT_FALSE(json_string_value(j, "missing", "m.json").has_value());
  EXPECT_THROW(json_string_value(R"({"model_cat": 3})", "model_cat", "m.json"), std::runtime_error);
  EXPECT_THROW(json_string_value(R"(["model_cat"])", "model_cat", "m.json"), std::runtime_error);
}

}  // namespace
}  // namespace sfa::datagen

namespace sfa::datagen {
namespace {

// load_urdf reads any URDF file; without normalisation the file's own numbers come back (hinge origin (0,2,1),
// slider limits [-0.5, 0.25], the cube vertex (1,1,1) + visual origin (0,1,0)).
TEST(LoadUrdf, FileWithAndWithoutNormalisation) {
  const auto urdf = kFixture / "mobility.urdf";
  const ArticulatedObject raw = load_urdf(urdf, /*normalize=*/false);
  EXPECT_EQ(raw.id, "mobility");
  EXPECT_EQ(raw.category, "HingeFixture");
  EXPECT_EQ(raw.scale, 1.0);
  EXPECT_EQ(raw.offset, Eigen::Vector3d::Zero());
  EXPECT_TRUE(raw.joints[1].origin.translation().isApprox(Eigen::Vector3d(0, 2, 1)));
  EXPECT_DOUBLE_EQ(raw.joints[2].lower, -0.5);
  EXPECT_DOUBLE_EQ(raw.joints[2].upper, 0.25);
  EXPECT_TRUE(raw.links[1].visual.vertices[6].isApprox(Eigen::Vector3f(1, 2, 1)));

  const ArticulatedObject normalised = load_urdf(urdf);
  const ArticulatedObject folder = load_object(kFixture);
  EXPECT_EQ(normalised.scale, folder.scale);
  EXPECT_EQ(normalised.links[2].visual.vertices, folder.links[2].visual.vertices);
  EXPECT_THROW(load_urdf(kFixture / "missing.urdf"), std::runtime_error);
}

}  // namespace
}  // namespace sfa::datagen
