// Bullet simulation of one ArticulatedObject (SPEC §3 "Simulation"): a btMultiBody with a fixed base, one Bullet
// link per object link, revolute/prismatic/fixed joints with limits, damping and friction, one convex hull per
// collision mesh piece, gravity off and no collisions between the object's own links. Datagen sets joint states
// directly; inference acts physically with hold() and push(). Joint indices are those of ArticulatedObject::joints
// and link indices those of ArticulatedObject::links everywhere. Deterministic: the same object, config and call
// sequence give bit-identical results. Bullet headers stay inside simulation.cpp.
#pragma once
#include <memory>
#include <optional>
#include <vector>

#include "datagen/objects/articulated_object.h"
#include "datagen/sim/nearest_surface.h"
#include "datagen/sim/sim_config.h"

namespace sfa::datagen {

struct PushResult {
  int link = -1;                   // link that was pushed
  std::vector<double> dq;          // per joint: position after settling minus before (0 for fixed joints)
  std::vector<int> moved_joints;   // joints whose |dq| exceeds the config's moved_revolute / moved_prismatic
  std::vector<int> moved_links;    // the child link of each moved joint (the part that moved)
  bool any_moved() const { return !moved_joints.empty(); }
};

struct RayHit {
  int link = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // on the link's convex hull (world)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

class Simulation {
 public:
  // Throws std::invalid_argument if the object has no links or its joints do not form a tree below root_link.
  explicit Simulation(const ArticulatedObject& object, const SimConfig& config = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const ArticulatedObject& object() const;
  const SimConfig& config() const;

  // q: one entry per joint (fixed joints ignored). Velocities are zeroed and every hold is released (holds pin
  // points of the old state). Values are not clamped to the limits; the limit constraints push them back in.
  void set_joint_positions(const std::vector<double>& q);
  std::vector<double> joint_positions() const;   // one per joint, 0 for fixed joints
  std::vector<double> joint_velocities() const;
  // World pose of every link frame (the frames of ArticulatedObject, = link_poses(object(), joint_positions())).
  std::vector<Eigen::Isometry3d> link_poses() const;

  // Closest link surface to a world point at the current state.
  SurfacePoint nearest_surface(const Eigen::Vector3d& world_point) const;
  // First convex-hull hit along the segment from -> to, if any.
  std::optional<RayHit> ray_test(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  // Pins the link whose surface is nearest to `point` (within max_contact_distance, else std::invalid_argument)
  // to the world at `point` with a point-to-point constraint. Returns the link. Holding the fixed base is allowed
  // and changes nothing.
  int hold(const Eigen::Vector3d& point);
  void hold(int link, const Eigen::Vector3d& point);
  void release_holds();
  int num_holds() const;

  // Applies config().push_force along `direction` (normalised here; zero throws) at `point` on the link nearest to
  // it, for push_steps steps (force and torque (p - com) x F on that link, p following the link), then
  // settle_steps steps without force; velocities are zeroed at the end.
  PushResult push(const Eigen::Vector3d& point, const Eigen::Vector3d& direction);
  PushResult push(int link, const Eigen::Vector3d& point, const Eigen::Vector3d& direction);

  // Advances the simulation by n steps with no external force (damping, friction, limits and holds act).
  void step(int n = 1);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sfa::datagen
