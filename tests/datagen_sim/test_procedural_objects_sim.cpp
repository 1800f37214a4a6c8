// The simulator on objects of the procedural generator (all 17 categories, two seeds each, written to a temporary
// folder and read back with load_object): every movable part pushed at its point of largest motion, along that
// motion, moves the right way, stays within its limits, and counts as moved when the quasi-static rule of
// SimConfig predicts it clearly (prismatic; revolute pushed at >= 0.3 from the axis).
#include <gtest/gtest.h>

#include <unistd.h>

#include "datagen/objects/kinematics.h"
#include "datagen/objects/load_object.h"
#include "datagen/procedural/categories.h"
#include "datagen/sim/simulation.h"

namespace sfa::datagen {
namespace {

TEST(ProceduralObjectPhysics, EveryMovablePartFollowsAPush) {
  const auto out = std::filesystem::temp_directory_path() / ("sfa_sim_procedural_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  int pushed = 0, expected_moves = 0;
  for (const auto& category : procedural::categories()) {
    for (uint64_t seed : {1u, 2u}) {
      const ArticulatedObject obj = load_object(procedural::generate_object(category.name, seed, out, true));
      const auto rest = rest_state(obj);
      const auto poses = link_poses(obj, rest);
      for (int j : obj.movable_joints()) {
        const Joint& joint = obj.joints[j];
        const int link = joint.child_link;
        ASSERT_FALSE(obj.links[link].visual.faces.empty()) << category.name << " " << joint.name;
        const Eigen::Isometry3d frame = poses[joint.parent_link] * joint.origin;
        const Eigen::Vector3d axis = frame.linear() * joint.axis, pivot = frame.translation();
        const double sign = (joint.upper - rest[j] >= rest[j] - joint.lower) ? 1.0 : -1.0;
        Eigen::Vector3d point = Eigen::Vector3d::Zero(), direction = Eigen::Vector3d::Zero();
        double best = -1e9;
        for (const auto& v : obj.links[link].visual.vertices) {
          const Eigen::Vector3d p = poses[link] * v.cast<double>();
          const Eigen::Vector3d motion = joint.type == JointType::Revolute ? Eigen::Vector3d(axis.cross(p - pivot))
                                                                            : axis;
          const double score = joint.type == JointType::Revolute ? motion.norm() : sign * axis.dot(p);
          if (score > best) { best = score; point = p; direction = sign * motion.normalized(); }
        }
        Simulation sim(obj);
        const PushResult r = sim.push(link, point, direction);
        const std::string what = category.name + " seed " + std::to_string(seed) + " " + joint.name;
        EXPECT_GT(sign * r.dq[j], 0.0) << what;
        const double q = sim.joint_positions()[j];
        EXPECT_GE(q, joint.lower - 0.02) << what;
        EXPECT_LE(q, joint.upper + 0.02) << what;
        const bool clear = joint.type == JointType::Prismatic || best >= 0.3;
        const double threshold = joint.type == JointType::Revolute ? sim.config().moved_revolute
                                                                   : sim.config().moved_prismatic;
        if (clear && joint.upper - joint.lower > 2 * threshold) {
          ++expected_moves;
          EXPECT_EQ(r.moved_joints, std::vector<int>{j}) << what << " dq " << r.dq[j] << " lever " << best;
        }
        ++pushed;
      }
    }
  }
  std::filesystem::remove_all(out);
  EXPECT_GE(pushed, 17 * 2);
  EXPECT_GT(expected_moves, pushed / 2);
}

}  // namespace
}  // namespace sfa::datagen
