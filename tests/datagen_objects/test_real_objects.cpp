// The five real PartNet-Mobility objects in ../shared/partnet-mobility (never committed): each loads, has the
// joint types of its URDF, keeps its joints in topological order and lies in [-1,1]^3 at rest.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "datagen/objects/kinematics.h"
#include "datagen/objects/load_object.h"
#include "datagen/objects/normalize.h"

namespace sfa::datagen {
namespace {

const std::filesystem::path kRealDir = std::filesystem::path(SFA_SHARED_DIR) / "partnet-mobility";

struct Expected {
  std::string id, category;
  int links, revolute, continuous, prismatic, fixed;
};

// Counts read off each mobility.urdf by hand.
const Expected kObjects[] = {
    {"40147", "StorageFurniture", 4, 1, 0, 1, 1},
    {"179", "Chair", 19, 0, 16, 1, 1},
    {"10495", "Scissors", 3, 1, 0, 0, 1},
    {"100032", "KitchenPot", 3, 0, 0, 1, 1},
    {"7236", "Microwave", 3, 1, 0, 0, 1},
};

class RealObjects : public ::testing::TestWithParam<Expected> {};

TEST_P(RealObjects, LoadsWithJointTypesAndFitsTheCube) {
  const Expected& e = GetParam();
  const auto dir = kRealDir / e.id;
  if (!std::filesystem::exists(dir / "mobility.urdf")) GTEST_SKIP() << "real object folder absent: " << dir;
  const ArticulatedObject obj = load_object(dir);  // its speed: scripts/bench.sh real_objects

  EXPECT_EQ(obj.id, e.id);
  EXPECT_EQ(obj.category, e.category);
  EXPECT_EQ(obj.source, "partnet-mobility");
  ASSERT_EQ((int)obj.links.size(), e.links);
  ASSERT_EQ((int)obj.joints.size(), e.links - 1);
  int revolute = 0, continuous = 0, prismatic = 0, fixed = 0;
  for (const auto& j : obj.joints) {
    if (j.type == JointType::Fixed) ++fixed;
    else if (j.type == JointType::Prismatic) ++prismatic;
    else if (j.continuous) ++continuous;
    else ++revolute;
    if (j.movable()) {
      EXPECT_NEAR(j.axis.norm(), 1.0, 1e-12) << j.name;
      EXPECT_LE(j.lower, j.upper) << j.name;
      EXPECT_FALSE(std::signbit(j.lower) && j.lower == 0.0) << j.name << ": -0.0 limit kept";
    }
  }
  EXPECT_EQ(revolute, e.revolute);
  EXPECT_EQ(continuous, e.continuous);
  EXPECT_EQ(prismatic, e.prismatic);
  EXPECT_EQ(fixed, e.fixed);

  // Topological order: every joint's parent link is the root or the child of an earlier joint.
  std::vector<char> reached(obj.links.size(), 0);
  reached[obj.root_link] = 1;
  for (const auto& j : obj.joints) {
    EXPECT_TRUE(reached[j.parent_link]) << j.name << " listed before its parent link";
    reached[j.child_link] = 1;
  }
  for (size_t l = 0; l < obj.links.size(); ++l)
    if ((int)l != obj.root_link) {
      EXPECT_EQ(obj.joints[obj.links[l].parent_joint].child_link, (int)l);
    }

  // Rest state fits [-1,1]^3, centred, with the longest side spanning the cube.
  const Eigen::AlignedBox3d box = object_bounds(obj, rest_state(obj));
  EXPECT_GE(box.min().minCoeff(), -1.0);
  EXPECT_LE(box.max().maxCoeff(), 1.0);
  EXPECT_NEAR(box.sizes().maxCoeff(), 2.0, 1e-4);
  EXPECT_LT(box.center().norm(), 1e-4);
  int faces = 0;
  for (const auto& l : obj.links) {
    ASSERT_EQ(l.visual.faces.size(), l.visual.face_colors.size());
    faces += (int)l.visual.faces.size();
    for (const auto& c : l.visual.face_colors) EXPECT_TRUE((c.array() >= 0).all() && (c.array() <= 1).all());
  }
  EXPECT_GT(faces, 100);
}

INSTANTIATE_TEST_SUITE_P(PartNetMobility, RealObjects, ::testing::ValuesIn(kObjects),
                         [](const auto& info) { return "object_" + info.param.id; });

// 40147 is a cabinet whose base joint turns the Y-up file into Z-up: its height (file Y) becomes world Z.
TEST(RealObjects, BaseJointTurnsYUpIntoZUp) {
  const auto dir = kRealDir / "40147";
  if (!std::filesystem::exists(dir / "mobility.urdf")) GTEST_SKIP() << "real object folder absent: " << dir;
  const ArticulatedObject obj = load_object(dir);
  // The fixed base joint's rotation maps file y to world z and file x to world -y.
  const auto& base_joint = obj.joints.front();
  ASSERT_EQ(base_joint.type, JointType::Fixed);
  EXPECT_TRUE((base_joint.origin.linear() * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-9));
  EXPECT_TRUE((base_joint.origin.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY(), 1e-9));
}

// 179's seat: a prismatic joint to a geometry-less link_15_helper, then a continuous joint to link_15; the helper
// joint is written after the joint hanging from it, so the loader must reorder.
TEST(RealObjects, HelperLinkIsOrderedBeforeItsChild) {
  const auto dir = kRealDir / "179";
  if (!std::filesystem::exists(dir / "mobility.urdf")) GTEST_SKIP() << "real object folder absent: " << dir;
  const ArticulatedObject obj = load_object(dir);
  std::map<std::string, int> joint_index;
  for (size_t j = 0; j < obj.joints.size(); ++j) joint_index[obj.joints[j].name] = (int)j;
  ASSERT_TRUE(joint_index.count("joint_15") && joint_index.count("joint_17"));
  EXPECT_LT(joint_index["joint_17"], joint_index["joint_15"]);
  const Link& helper = obj.links[obj.joints[joint_index["joint_17"]].child_link];
  EXPECT_EQ(helper.name, "link_15_helper");
  EXPECT_TRUE(helper.visual.faces.empty());
  EXPECT_TRUE(obj.joints[joint_index["joint_15"]].continuous);
  EXPECT_DOUBLE_EQ(obj.joints[joint_index["joint_15"]].lower, -M_PI);
}

}  // namespace
}  // namespace sfa::datagen
