// Every procedural category, 50 seeds each: written to disk, read back with the project's loader, and checked for
// its kinematic structure (joint types, axes, part counts), the cube at rest, the grid box at every reachable
// state, visible joint ranges and hollow containers. Expectations are written here by hand, per category.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "datagen/objects/kinematics.h"
#include "datagen/objects/load_object.h"
#include "datagen/procedural/categories.h"
#include "datagen/procedural/writer.h"

namespace sfa::datagen {
namespace {
namespace fs = std::filesystem;

enum class Axis { X, Y, Z };  // the joint axis is +-this unit axis

struct PartExpectation {
  JointType type;
  Axis axis;
};

struct CategoryExpectation {
  int min_parts, max_parts;
  std::map<std::string, std::vector<PartExpectation>> parts;  // semantics label -> allowed (type, axis)
  bool hollow;  // doors/lids/drawers close an empty inside
};

const std::map<std::string, CategoryExpectation>& expectations() {
  using J = JointType;
  static const std::map<std::string, CategoryExpectation> e = {
      {"StorageFurniture", {1, 5, {{"drawer", {{J::Prismatic, Axis::X}}}, {"door", {{J::Revolute, Axis::Z}}}}, true}},
      {"Scissors", {1, 1, {{"blade", {{J::Revolute, Axis::Z}}}}, false}},
      {"FoldingChair", {1, 2, {{"seat", {{J::Revolute, Axis::Y}}}, {"leg", {{J::Revolute, Axis::Y}}}}, false}},
      {"KitchenPot", {1, 1, {{"lid", {{J::Prismatic, Axis::Z}}}}, true}},
      {"Refrigerator", {1, 3, {{"door", {{J::Revolute, Axis::Z}}}, {"freezer_drawer", {{J::Prismatic, Axis::X}}}}, true}},
      {"Safe", {1, 2, {{"door", {{J::Revolute, Axis::Z}}}}, true}},
      {"Knife", {1, 2, {{"blade", {{J::Revolute, Axis::Z}}}}, false}},
      {"TrashCan", {1, 3, {{"lid", {{J::Revolute, Axis::Y}, {J::Revolute, Axis::X}}}, {"pedal", {{J::Revolute, Axis::Y}}}},
                   true}},
      {"Laptop", {1, 1, {{"screen", {{J::Revolute, Axis::Y}}}}, false}},
      {"Box", {1, 3, {{"lid", {{J::Revolute, Axis::Y}}}, {"flap", {{J::Revolute, Axis::Y}}},
                      {"drawer", {{J::Prismatic, Axis::X}}}}, true}},
      {"Dishwasher", {2, 3, {{"door", {{J::Revolute, Axis::Y}}}, {"rack", {{J::Prismatic, Axis::X}}}}, true}},
      {"Kettle", {1, 2, {{"lid", {{J::Revolute, Axis::Y}, {J::Prismatic, Axis::Z}}}, {"handle", {{J::Revolute, Axis::Y}}}},
                  true}},
      {"Eyeglasses", {2, 2, {{"temple", {{J::Revolute, Axis::Z}}}}, false}},
      {"Lighter", {1, 1, {{"lid", {{J::Revolute, Axis::X}}}}, false}},
      {"Microwave", {1, 1, {{"door", {{J::Revolute, Axis::Z}}}}, true}},
      {"Pliers", {1, 1, {{"leg", {{J::Revolute, Axis::Z}}}}, false}},
      {"Table", {1, 4, {{"drawer", {{J::Prismatic, Axis::X}}}}, true}},
  };
  return e;
}

bool axis_matches(const Eigen::Vector3d& a, Axis want) {
  const double tol = 1e-9;
  switch (want) {
    case Axis::X: return std::abs(std::abs(a.x()) - 1) < tol;
    case Axis::Y: return std::abs(std::abs(a.y()) - 1) < tol;
    case Axis::Z: return std::abs(std::abs(a.z()) - 1) < tol;
  }
  return false;
}

// link name -> (kind, label) from semantics.txt ("link_0 slider drawer").
std::map<std::string, std::pair<std::string, std::string>> read_semantics(const fs::path& file) {
  std::ifstream in(file);
  std::map<std::string, std::pair<std::string, std::string>> out;
  std::string link, kind, label;
  while (in >> link >> kind >> label) out[link] = {kind, label};
  return out;
}

Eigen::AlignedBox3d world_box(const ArticulatedObject& obj, const std::vector<Eigen::Isometry3d>& poses) {
  Eigen::AlignedBox3d box;
  for (size_t l = 0; l < obj.links.size(); ++l)
    for (const auto& v : obj.links[l].visual.vertices) box.extend(poses[l] * v.cast<double>());
  return box;
}

// Exact point-in-convex-piece test (faces wound counter-clockwise from outside, as the generator writes them).
bool inside_piece(const Mesh& m, const Eigen::Isometry3d& pose, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = pose.inverse() * p;
  for (const auto& f : m.faces) {
    const Eigen::Vector3d a = m.vertices[f[0]].cast<double>();
    const Eigen::Vector3d n = (m.vertices[f[1]].cast<double>() - a).cross(m.vertices[f[2]].cast<double>() - a);
    if (n.dot(q - a) > 1e-12) return false;
  }
  return true;
}

bool inside_any_piece(const ArticulatedObject& obj, const std::vector<Eigen::Isometry3d>& poses,
                      const Eigen::Vector3d& p) {
  for (size_t l = 0; l < obj.links.size(); ++l)
    for (const Mesh& m : obj.links[l].collision)
      if (inside_piece(m, poses[l], p)) return true;
  return false;
}

Eigen::AlignedBox3d link_box(const Link& link, const Eigen::Isometry3d& pose) {
  Eigen::AlignedBox3d b;
  for (const auto& v : link.visual.vertices) b.extend(pose * v.cast<double>());
  return b;
}

class ProceduralObjects : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("sfa_procedural_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path root_;
};
fs::path ProceduralObjects::root_;

TEST_F(ProceduralObjects, RegistryHasThePapersSeventeenCategoriesAndSplits) {
  const std::set<std::string> train = {"StorageFurniture", "Scissors", "FoldingChair", "KitchenPot", "Refrigerator",
                                        "Safe", "Knife", "TrashCan", "Laptop", "Box"};
  const std::set<std::string> unseen = {"Dishwasher", "Kettle", "Eyeglasses", "Lighter", "Microwave", "Pliers",
                                         "Table"};
  std::set<std::string> got_train, got_unseen;
  for (const auto* c : procedural::categories_of_split("train")) got_train.insert(c->name);
  for (const auto* c : procedural::categories_of_split("unseen")) got_unseen.insert(c->name);
  EXPECT_EQ(got_train, train);
  EXPECT_EQ(got_unseen, unseen);
  EXPECT_EQ(procedural::categories_of_split("all").size(), 17u);
  EXPECT_EQ(expectations().size(), 17u);
  try {
    procedural::find_category("Toaster");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown object category 'Toaster'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("Microwave"), std::string::npos);  // lists the known ones
  }
  EXPECT_THROW(procedural::categories_of_split("test"), std::invalid_argument);
}

TEST_F(ProceduralObjects, EveryCategoryGivesAValidObjectFor50Seeds) {
  const int seeds = 50;
  for (const auto& [name, expect] : expectations()) {
    int hollow_checks = 0;
    for (int seed = 0; seed < seeds; ++seed) {
      SCOPED_TRACE(name + " seed " + std::to_string(seed));
      const fs::path dir = procedural::generate_object(name, seed, root_, true);
      ASSERT_EQ(dir.filename().string(), name + "_" + std::to_string(seed));
      ArticulatedObject obj;
      ASSERT_NO_THROW(obj = load_object(dir));
      EXPECT_EQ(obj.category, name);
      EXPECT_EQ(obj.source, "procedural");
      // Generated already normalised: the loader's normalisation is (nearly) the identity.
      EXPECT_NEAR(obj.scale, 1.0, 1e-5);
      EXPECT_LT(obj.offset.norm(), 1e-5);

      const auto semantics = read_semantics(dir / "semantics.txt");
      const std::vector<int> movable = obj.movable_joints();
      ASSERT_GE((int)movable.size(), expect.min_parts);
      ASSERT_LE((int)movable.size(), expect.max_parts);
      for (int j : movable) {
        const Joint& joint = obj.joints[j];
        const std::string& link = obj.links[joint.child_link].name;
        ASSERT_TRUE(semantics.count(link)) << link;
        const auto& [kind, label] = semantics.at(link);
        EXPECT_EQ(kind, joint.type == JointType::Revolute ? "hinge" : "slider");
        ASSERT_TRUE(expect.parts.count(label)) << "unexpected part " << label;
        bool ok = false;
        for (const PartExpectation& pe : expect.parts.at(label))
          ok = ok || (pe.type == joint.type && axis_matches(joint.axis, pe.axis));
        EXPECT_TRUE(ok) << label << " joint type " << (int)joint.type << " axis " << joint.axis.transpose();
        EXPECT_LE(joint.lower, 0.0);
        EXPECT_GE(joint.upper, 0.0);
        EXPECT_GE(joint.upper - joint.lower, joint.type == JointType::Revolute ? 0.35 : 0.12) << label;
        EXPECT_FALSE(obj.links[joint.child_link].collision.empty());
      }

      // Rest state inside the cube, touching it along the longest side.
      const std::vector<double> rest = rest_state(obj);
      const Eigen::AlignedBox3d rest_box = world_box(obj, link_poses(obj, rest));
      EXPECT_GE(rest_box.min().minCoeff(), -1.0 - 1e-6);
      EXPECT_LE(rest_box.max().maxCoeff(), 1.0 + 1e-6);
      EXPECT_NEAR(rest_box.sizes().maxCoeff(), 2.0, 1e-5);

      // Inside the grid box [-1.5,1.5]^3 at every reachable state: each joint alone over 9 samples of its
      // range, all at their upper limits, all at their lower limits, and mid-range.
      std::vector<std::vector<double>> states;
      for (int j : movable)
        for (int k = 0; k <= 8; ++k) {
          std::vector<double> q = rest;
          q[j] = obj.joints[j].lower + (obj.joints[j].upper - obj.joints[j].lower) * k / 8.0;
          states.push_back(q);
        }
      for (double f : {0.0, 0.5, 1.0}) {
        std::vector<double> q = rest;
        for (int j : movable) q[j] = obj.joints[j].lower + f * (obj.joints[j].upper - obj.joints[j].lower);
        states.push_back(q);
      }
      for (const auto& q : states) {
        const Eigen::AlignedBox3d b = world_box(obj, link_poses(obj, q));
        ASSERT_GE(b.min().minCoeff(), -1.5);
        ASSERT_LE(b.max().maxCoeff(), 1.5);
      }

      // Hollow containers: the space just behind a closed door / under a lid / inside a drawer is empty, and it
      // lies inside the body's box, at rest and (for drawers) when pulled out.
      if (expect.hollow) {
        const auto poses = link_poses(obj, rest);
        const int body = obj.joints[movable.at(0)].parent_link;  // every part hangs off the body
        const Eigen::AlignedBox3d body_box = link_box(obj.links[body], poses[body]);
        for (int j : movable) {
          const int l = obj.joints[j].child_link;
          const std::string& label = semantics.at(obj.links[l].name).second;
          const Eigen::AlignedBox3d b = link_box(obj.links[l], poses[l]);
          Eigen::Vector3d p = b.center();
          if (label == "door") p.x() = b.min().x() - 0.05;
          else if (label == "lid" || label == "flap") p.z() = b.min().z() - 0.05;
          else if (label == "drawer" || label == "freezer_drawer" || label == "rack") p.x() = b.min().x() + 0.25 * b.sizes().x();
          else continue;
          EXPECT_TRUE(body_box.contains(p)) << label << " probe " << p.transpose();
          EXPECT_FALSE(inside_any_piece(obj, poses, p)) << label << " probe " << p.transpose() << " is not empty";
          if (obj.joints[j].type == JointType::Prismatic && label != "lid") {
            // Everything open (a dishwasher rack slides out through where the closed door is).
            std::vector<double> q = rest;
            for (int k : movable) q[k] = obj.joints[k].upper;
            const Eigen::Vector3d moved = p + obj.joints[j].upper * obj.joints[j].axis;
            EXPECT_FALSE(inside_any_piece(obj, link_poses(obj, q), moved)) << label << " opened";
          }
          ++hollow_checks;
        }
      }
    }
    if (expect.hollow) {
      EXPECT_GE(hollow_checks, seeds) << name;
    }
  }
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(ProceduralObjects, SameSeedGivesIdenticalFilesAndOtherSeedsDiffer) {
  const fs::path a = root_ / "det_a", b = root_ / "det_b";
  const fs::path da = procedural::generate_object("StorageFurniture", 7, a, true);
  const fs::path db = procedural::generate_object("StorageFurniture", 7, b, true);
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(da)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), da);
    ASSERT_TRUE(fs::exists(db / rel)) << rel;
    EXPECT_EQ(read_file(e.path()), read_file(db / rel)) << rel;
    ++files;
  }
  EXPECT_GE(files, 10u);
  const fs::path dc = procedural::generate_object("StorageFurniture", 8, a, true);
  EXPECT_NE(read_file(da / "mobility.urdf"), read_file(dc / "mobility.urdf"));
  EXPECT_FALSE(fs::exists(da.string() + ".tmp"));  // the temporary folder was renamed into place
}

TEST_F(ProceduralObjects, UrdfFollowsThePartNetMobilityConventions) {
  const fs::path dir = procedural::generate_object("Microwave", 3, root_ / "conv", true);
  const std::string urdf = read_file(dir / "mobility.urdf");
  EXPECT_NE(urdf.find("<link name=\"base\"/>"), std::string::npos);
  // One movable part (the door) is link_0/joint_0; the body is the last link, fixed to base with identity.
  EXPECT_NE(urdf.find("<joint name=\"joint_0\" type=\"revolute\">"), std::string::npos);
  EXPECT_NE(urdf.find("<joint name=\"joint_1\" type=\"fixed\">\n\t\t<origin rpy=\"0 0 0\" xyz=\"0 0 0\"/>\n\t\t<child "
                      "link=\"link_1\"/>\n\t\t<parent link=\"base\"/>"),
            std::string::npos);
  EXPECT_NE(urdf.find("filename=\"textured_objs/link_0_0.obj\""), std::string::npos);
  EXPECT_EQ(read_file(dir / "semantics.txt").substr(0, 17), "link_0 hinge door");
  const std::string meta = read_file(dir / "meta.json");
  EXPECT_NE(meta.find("\"model_cat\": \"Microwave\""), std::string::npos);
  EXPECT_NE(meta.find("\"source\": \"procedural\""), std::string::npos);
  EXPECT_NE(meta.find("\"seed\": 3"), std::string::npos);
  const std::string obj = read_file(dir / "textured_objs" / "link_0_0.obj");
  EXPECT_NE(obj.find("mtllib materials.mtl"), std::string::npos);
  EXPECT_NE(obj.find("usemtl "), std::string::npos);
  EXPECT_NE(read_file(dir / "textured_objs" / "materials.mtl").find("Kd "), std::string::npos);
  // The door panel (first piece of link_0) is coloured with the Kd of its material "shell" through the loader.
  const std::string mtl = read_file(dir / "textured_objs" / "materials.mtl");
  std::istringstream kd(mtl.substr(mtl.find("Kd ", mtl.find("newmtl shell")) + 3));
  Eigen::Vector3f shell;
  kd >> shell.x() >> shell.y() >> shell.z();
  const ArticulatedObject o = load_object(dir);
  const Link* door = nullptr;
  for (const Link& l : o.links) if (l.name == "link_0") door = &l;
  ASSERT_NE(door, nullptr);
  ASSERT_FALSE(door->visual.face_colors.empty());
  EXPECT_LT((door->visual.face_colors[0] - shell).norm(), 1e-6);
}

TEST_F(ProceduralObjects, ExistingFolderIsKeptUnlessOverwriting) {
  const fs::path out = root_ / "keep";
  const fs::path d = procedural::generate_object("Laptop", 1, out, true);
  std::ofstream(d / "marker.txt") << "x";
  procedural::generate_object("Laptop", 1, out, false);
  EXPECT_TRUE(fs::exists(d / "marker.txt"));
  procedural::generate_object("Laptop", 1, out, true);
  EXPECT_FALSE(fs::exists(d / "marker.txt"));
  EXPECT_TRUE(fs::exists(d / "mobility.urdf"));
}

}  // namespace
}  // namespace sfa::datagen
