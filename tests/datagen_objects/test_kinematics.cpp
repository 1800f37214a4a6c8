// Forward kinematics, vertex-exact: a prismatic joint moved by d shifts every vertex of its subtree by d * axis
// (world axis); a revolute joint moved by theta rotates them about the world axis line through the joint origin.
// Checked on the hinge fixture (with one hand-computed vertex) and on every movable joint of the real objects.
#include <gtest/gtest.h>

#include "datagen/objects/kinematics.h"
#include "datagen/objects/load_object.h"

namespace sfa::datagen {
namespace {

// True when `link` is `ancestor` or hangs below it.
bool in_subtree(const ArticulatedObject& obj, int link, int ancestor) {
  for (int l = link; l >= 0;) {
    if (l == ancestor) return true;
    const int j = obj.links[l].parent_joint;
    if (j < 0) return false;
    l = obj.joints[j].parent_link;
  }
  return false;
}

// Moves joint j by `delta` from q0 and checks every vertex of every link against the analytic motion.
void check_joint_motion(const ArticulatedObject& obj, const std::vector<double>& q0, int j, double delta) {
  const Joint& joint = obj.joints[j];
  std::vector<double> q1 = q0;
  q1[j] += delta;
  const auto before = link_poses(obj, q0), after = link_poses(obj, q1);
  // The joint frame in the world does not depend on the joint's own value.
  const Eigen::Isometry3d frame = before[joint.parent_link] * joint.origin;
  const Eigen::Vector3d axis = frame.linear() * joint.axis;
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  if (joint.type == JointType::Prismatic) {
    motion.translation() = delta * axis;
  } else {
    motion = Eigen::Translation3d(frame.translation()) * Eigen::AngleAxisd(delta, axis) *
             Eigen::Translation3d(-frame.translation());
  }
  double worst = 0;
  for (size_t l = 0; l < obj.links.size(); ++l) {
    const bool moves = in_subtree(obj, (int)l, joint.child_link);
    for (const auto& v : obj.links[l].visual.vertices) {
      const Eigen::Vector3d p0 = before[l] * v.cast<double>();
      const Eigen::Vector3d expected = moves ? Eigen::Vector3d(motion * p0) : p0;
      worst = std::max(worst, (after[l] * v.cast<double>() - expected).norm());
    }
  }
  EXPECT_LT(worst, 1e-5) << obj.id << " joint " << joint.name << " delta " << delta;
}

TEST(Kinematics, FixtureHandComputedVertex) {
  const ArticulatedObject obj = load_object(std::filesystem::path(SFA_TEST_DATA) / "objects" / "hinge_fixture");
  const double s = obj.scale;
  // Plate vertex (0,2,0) of the flap sits at world (-s, 0, 2s) at rest; opening the hinge by pi/2 turns it about
  // the world axis -x through (-s,0,0), to (-s, 2s, 0).
  std::vector<double> q = rest_state(obj);
  const Eigen::Vector3d v = obj.links[2].visual.vertices[1].cast<double>();
  EXPECT_LT((link_poses(obj, q)[2] * v - Eigen::Vector3d(-s, 0, 2 * s)).norm(), 1e-6);
  q[1] = M_PI / 2;
  EXPECT_LT((link_poses(obj, q)[2] * v - Eigen::Vector3d(-s, 2 * s, 0)).norm(), 1e-6);
  // The slider's world axis is the base rotation of (0, 0.6, 0.8): (-0.8, 0, 0.6).
  q = rest_state(obj);
  q[2] = -0.2;
  const Eigen::Vector3d knob = link_poses(obj, q)[3].translation();
  EXPECT_LT((knob - (Eigen::Vector3d(0, 0, -s) - 0.2 * Eigen::Vector3d(-0.8, 0, 0.6))).norm(), 1e-9);
}

TEST(Kinematics, FixtureEveryVertexFollowsTheJoint) {
  const ArticulatedObject obj = load_object(std::filesystem::path(SFA_TEST_DATA) / "objects" / "hinge_fixture");
  const auto rest = rest_state(obj);
  for (double d : {0.3, -0.7, 1.2}) check_joint_motion(obj, rest, 1, d);
  for (double d : {0.1, -0.2}) check_joint_motion(obj, rest, 2, d);
  // From a non-rest state too: the hinge open, then the slider moved.
  std::vector<double> q = rest;
  q[1] = 0.9;
  check_joint_motion(obj, q, 2, 0.15);
}

TEST(Kinematics, RestStateClampsZeroIntoTheLimits) {
  ArticulatedObject obj;
  obj.links.resize(3);
  obj.joints.resize(2);
  obj.joints[0] = Joint{"a", JointType::Prismatic, false, 0, 1, Eigen::Isometry3d::Identity(),
                        Eigen::Vector3d::UnitX(), 0.2, 0.5};
  obj.joints[1] = Joint{"b", JointType::Revolute, false, 1, 2, Eigen::Isometry3d::Identity(),
                        Eigen::Vector3d::UnitZ(), -1.0, -0.3};
  EXPECT_EQ(rest_state(obj), (std::vector<double>{0.2, -0.3}));
  EXPECT_THROW(link_poses(obj, {0.0}), std::invalid_argument);
}

TEST(Kinematics, RealObjectsEveryMovableJoint) {
  const auto root = std::filesystem::path(SFA_SHARED_DIR) / "partnet-mobility";
  int checked = 0;
  for (const char* id : {"40147", "179", "10495", "100032", "7236"}) {
    if (!std::filesystem::exists(root / id / "mobility.urdf")) continue;
    const ArticulatedObject obj = load_object(root / id);
    const auto rest = rest_state(obj);
    for (int j : obj.movable_joints()) {
      const Joint& joint = obj.joints[j];
      const double delta = joint.type == JointType::Prismatic ? 0.5 * (joint.upper - joint.lower)
                                                              : (joint.continuous ? 1.0 : joint.upper - joint.lower);
      check_joint_motion(obj, rest, j, delta);
      ++checked;
    }
  }
  if (checked == 0) GTEST_SKIP() << "real objects absent under " << root;
  EXPECT_EQ(checked, 2 + 17 + 1 + 1 + 1);
}

}  // namespace
}  // namespace sfa::datagen
