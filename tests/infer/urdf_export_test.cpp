// URDF round trip: a hand-built cabinet (box base, revolute door, prismatic drawer) is written, checked with
// check_urdf, parsed with urdfdom, loaded into sfa's own simulator and driven to its limits.
#include "infer/urdf_export.h"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "datagen/objects/kinematics.h"
#include "datagen/objects/load_object.h"
#include "datagen/sim/simulation.h"
#include "tests/datagen_objects/object_test_files.h"
#include "tests/infer/test_meshes.h"

namespace sfa::infer {
namespace {

namespace fs = std::filesystem;
using testing::box_mesh;

using TempDir = datagen::testing::TempObjectDir;  // a fresh temporary folder, removed afterwards

// Base carcass, a door hinged at its front edge (seen up to 0.8 rad open, finally closed) and a drawer (seen from
// 0.2 further in to 0.1 further out than its final position).
ArticulatedModel cabinet() {
  ArticulatedModel m;
  m.object_id = "cabinet_test";
  m.scale = 0.5;
  m.offset = Eigen::Vector3d(0.1, 0, -0.2);
  ModelPart base;
  base.label = 1;
  base.name = "base";
  base.mesh = box_mesh({-0.5f, -0.4f, -0.6f}, {0.5f, 0.4f, 0.6f});
  ModelPart door;
  door.label = 2;
  door.name = "part_2";
  door.mesh = box_mesh({0.5f, -0.4f, 0.0f}, {0.55f, 0.4f, 0.6f});
  door.has_joint = true;
  door.joint.type = kRevolute;
  door.joint.axis = Eigen::Vector3d(0, 0, 2);  // not unit: the export normalises
  door.joint.pivot = Eigen::Vector3d(0.55, -0.4, 0.3);
  door.joint.observed_lower = 0.0;
  door.joint.observed_upper = 0.8;
  ModelPart drawer;
  drawer.label = 3;
  drawer.name = "part_3";
  drawer.mesh = box_mesh({0.2f, -0.35f, -0.55f}, {0.75f, 0.35f, -0.05f});
  drawer.has_joint = true;
  drawer.joint.type = kPrismatic;
  drawer.joint.axis = Eigen::Vector3d(1, 0, 0);
  drawer.joint.pivot = Eigen::Vector3d(0.475, 0, -0.3);
  drawer.joint.observed_lower = -0.2;
  drawer.joint.observed_upper = 0.1;
  m.parts = {base, door, drawer};
  return m;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Positive definite, and physical: the principal moments satisfy the triangle inequality (MuJoCo rejects others).
bool positive_definite(const urdf::Inertial& i) {
  Eigen::Matrix3d m;
  m << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
  const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues();  // ascending
  return e[0] > 0 && e[0] + e[1] >= e[2] * (1 - 1e-9);
}

TEST(UrdfExport, PassesCheckUrdf) {
  if (std::system("command -v check_urdf > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "check_urdf not installed (liburdfdom-tools; scripts/setup.sh installs it)";
  TempDir dir;
  write_urdf(cabinet(), dir.path());
  const fs::path log = dir.path() / "check.log";
  const std::string cmd = "check_urdf '" + (dir.path() / "model.urdf").string() + "' > '" + log.string() + "' 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << read(log);
  EXPECT_NE(read(log).find("Successfully Parsed XML"), std::string::npos) << read(log);
}

TEST(UrdfExport, ParsesWithUrdfdomWithLimitsInertiaAndRelativeMeshes) {
  TempDir dir;
  const UrdfExportConfig config;
  write_urdf(cabinet(), dir.path(), config);
  const std::string xml = read(dir.path() / "model.urdf");
  EXPECT_NE(xml.find("<!-- sfa:normalization scale=\"0.5\" offset=\"0.1 0 -0.2\" -->"), std::string::npos);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  ASSERT_TRUE(model);
  EXPECT_EQ(model->getRoot()->name, "base");
  ASSERT_EQ(model->links_.size(), 3u);
  for (const auto& [name, link] : model->links_) {
    ASSERT_TRUE(link->inertial) << name;
    EXPECT_GT(link->inertial->mass, 0) << name;
    EXPECT_TRUE(positive_definite(*link->inertial)) << name;
    ASSERT_TRUE(link->visual && link->collision) << name;
    const auto& mesh = static_cast<const urdf::Mesh&>(*link->visual->geometry);
    EXPECT_EQ(mesh.filename, "meshes/" + name + ".obj");
    EXPECT_TRUE(fs::is_regular_file(dir.path() / mesh.filename));
  }
  // The base box 1 x 0.8 x 1.2 at density 1, centred on the base frame's origin.
  EXPECT_NEAR(model->getLink("base")->inertial->mass, 0.96, 1e-6);
  EXPECT_NEAR(model->getLink("base")->inertial->ixx, 0.96 / 12 * (0.64 + 1.44), 1e-6);

  const auto door = model->getJoint("part_2_joint");
  ASSERT_TRUE(door && door->limits);
  EXPECT_EQ(door->type, urdf::Joint::REVOLUTE);
  EXPECT_NEAR(door->axis.z, 1.0, 1e-12);
  EXPECT_NEAR(door->parent_to_joint_origin_transform.position.x, 0.55, 1e-9);  // on the pivot
  EXPECT_NEAR(door->limits->lower, 0.0 - config.revolute_margin, 1e-9);
  EXPECT_NEAR(door->limits->upper, 0.8 + config.revolute_margin, 1e-9);
  const auto drawer = model->getJoint("part_3_joint");
  ASSERT_TRUE(drawer && drawer->limits);
  EXPECT_EQ(drawer->type, urdf::Joint::PRISMATIC);
  EXPECT_NEAR(drawer->limits->lower, -0.2 - config.prismatic_margin, 1e-9);
  EXPECT_NEAR(drawer->limits->upper, 0.1 + config.prismatic_margin, 1e-9);
  // Prismatic link frame at the mesh's bounding-box centre.
  EXPECT_NEAR(drawer->parent_to_joint_origin_transform.position.x, 0.475, 1e-6);
  EXPECT_NEAR(drawer->parent_to_joint_origin_transform.position.z, -0.3, 1e-6);
}

// Driving each joint to its limits in sfa's simulator moves the part's mesh exactly as the estimated joint says.
TEST(UrdfExport, LoadsIntoTheSimulatorAndMovesAsEstimated) {
  TempDir dir;
  const ArticulatedModel model = cabinet();
  write_urdf(model, dir.path());
  const datagen::ArticulatedObject obj = datagen::load_urdf(dir.path() / "model.urdf", false);
  ASSERT_EQ(obj.links.size(), 3u);
  datagen::Simulation sim(obj);
  for (size_t p = 1; p < model.parts.size(); ++p) {
    const ModelPart& part = model.parts[p];
    int link = -1;
    for (size_t l = 0; l < obj.links.size(); ++l)
      if (obj.links[l].name == part.name) link = static_cast<int>(l);
    ASSERT_GE(link, 0) << part.name;
    const int joint = obj.links[link].parent_joint;
    ASSERT_GE(joint, 0);
    const datagen::Joint& j = obj.joints[joint];
    const double margin = part.joint.type == kRevolute ? 0.1 : 0.05;
    EXPECT_NEAR(j.lower, part.joint.observed_lower - margin, 1e-9);
    EXPECT_NEAR(j.upper, part.joint.observed_upper + margin, 1e-9);

    // At zero the loaded mesh lies where the model's mesh is (the final observed state).
    std::vector<double> q(obj.joints.size(), 0.0);
    sim.set_joint_positions(q);
    const Eigen::Isometry3d rest = sim.link_poses()[link];
    // The loader renumbers vertices in order of first use; faces keep their order, so compare corner by corner.
    const datagen::Mesh& loaded = obj.links[link].visual;
    ASSERT_EQ(loaded.faces.size(), part.mesh.triangles.size());
    std::vector<Eigen::Vector3d> local, world;
    for (size_t f = 0; f < loaded.faces.size(); ++f)
      for (int c = 0; c < 3; ++c) {
        local.push_back(loaded.vertices[loaded.faces[f][c]].cast<double>());
        world.push_back(part.mesh.vertices[part.mesh.triangles[f][c]].cast<double>());
      }
    for (size_t v = 0; v < local.size(); ++v) EXPECT_LT((rest * local[v] - world[v]).norm(), 1e-5);

    for (const double value : {j.lower, j.upper}) {
      q[joint] = value;
      sim.set_joint_positions(q);
      const Eigen::Isometry3d pose = sim.link_poses()[link];
      const Eigen::Vector3d axis = part.joint.axis.normalized();
      for (size_t v = 0; v < local.size(); ++v) {
        const Eigen::Vector3d& p0 = world[v];
        const Eigen::Vector3d expected =
            part.joint.type == kRevolute
                ? Eigen::Vector3d(Eigen::AngleAxisd(value, axis) * (p0 - part.joint.pivot) + part.joint.pivot)
                : Eigen::Vector3d(p0 + value * axis);
        EXPECT_LT((pose * local[v] - expected).norm(), 1e-5) << part.name << " at " << value;
      }
      q[joint] = 0.0;
    }
  }
}

TEST(UrdfExport, EmptyPartGetsALinkWithoutGeometryAndAWarning) {
  TempDir dir;
  ArticulatedModel model = cabinet();
  model.parts[2].mesh = TriangleMesh{};
  ::testing::internal::CaptureStderr();
  write_urdf(model, dir.path());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("part 'part_3' has an empty mesh"), std::string::npos) << err;
  const urdf::ModelInterfaceSharedPtr parsed = urdf::parseURDFFile((dir.path() / "model.urdf").string());
  ASSERT_TRUE(parsed);
  const auto link = parsed->getLink("part_3");
  EXPECT_FALSE(link->visual);
  ASSERT_TRUE(link->inertial);
  EXPECT_GT(link->inertial->mass, 0);
  EXPECT_TRUE(positive_definite(*link->inertial));
  EXPECT_FALSE(fs::exists(dir.path() / "meshes" / "part_3.obj"));
  // Prismatic without a mesh: the link frame falls back to the joint's pivot.
  EXPECT_NEAR(parsed->getJoint("part_3_joint")->parent_to_joint_origin_transform.position.z, -0.3, 1e-9);
}

TEST(UrdfExport, NonFiniteJointAndBadNamesAreErrorsNamingThePart) {
  TempDir dir;
  ArticulatedModel model = cabinet();
  model.parts[1].joint.pivot.x() = std::nan("");
  try {
    write_urdf(model, dir.path());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("part 'part_2'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path() / "model.urdf"));
  model = cabinet();
  model.parts[2].joint.observed_upper = INFINITY;
  EXPECT_THROW(write_urdf(model, dir.path()), std::invalid_argument);
  model = cabinet();
  model.parts[2].name = "../escape";
  EXPECT_THROW(write_urdf(model, dir.path()), std::invalid_argument);
  model = cabinet();
  model.parts[2].name = "part_2";
  EXPECT_THROW(write_urdf(model, dir.path()), std::invalid_argument);
}

}  // namespace
}  // namespace sfa::infer
