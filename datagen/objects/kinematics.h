// Forward kinematics of an ArticulatedObject, independent of the physics engine.
#pragma once
#include <vector>

#include "datagen/objects/articulated_object.h"

namespace sfa::datagen {

// q has one entry per joint (index = joint index; fixed joints' entries are ignored): radians for revolute,
// normalised length units for prismatic. Returns the world pose of every link (root link = identity).
std::vector<Eigen::Isometry3d> link_poses(const ArticulatedObject& obj, const std::vector<double>& q);

// The rest ("closed") state: 0 clamped into each joint's [lower, upper]. Normalisation uses this state.
std::vector<double> rest_state(const ArticulatedObject& obj);

}  // namespace sfa::datagen
