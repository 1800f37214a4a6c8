// One interaction episode (SPEC §3, paper §III-A): T moves of single parts, set directly on the joint state (no
// physics), each observation rendered by the K-camera rig, with every supervision target of the step.
//   plan_episode:     the random choices (initial state, which part, by how much), from a seed;
//   simulate_episode: a plan -> EpisodeRecord (observations, labels, flow, hold, flow_all, V_t, H_t^gt, moves).
// Tests build plans by hand to check the targets against analytic motion.
#pragma once
#include <cstdint>
#include <vector>

#include "datagen/dataset/schema.h"
#include "datagen/episodes/datagen_config.h"
#include "datagen/objects/articulated_object.h"

namespace sfa::datagen {

struct PlannedMove {
  int joint = -1;
  double q_after = 0.0;
};

struct EpisodePlan {
  std::vector<double> q0;          // one entry per joint
  std::vector<PlannedMove> moves;  // T
};

// Joints a plan may move: movable with a non-empty range (upper > lower).
std::vector<int> plannable_joints(const ArticulatedObject& obj);

// Initial state closed (rest) or uniform in the limits; then per step an undiscovered joint (in a random order)
// while any is left, else a uniformly chosen discovered one, moved by draw_joint_target with the config minimum.
// Throws std::invalid_argument naming the object when it has no plannable joint.
EpisodePlan plan_episode(const ArticulatedObject& obj, const EpisodeConfig& config, uint64_t seed);

// Renders and labels every step of `plan`. `seed` drives the camera jitter, depth noise, FPS start points and the
// hypothetical moves of flow_all. Throws on an invalid plan or an empty observation.
dataset::EpisodeRecord simulate_episode(const ArticulatedObject& obj, const EpisodePlan& plan,
                                        const DatagenConfig& config, uint64_t seed);

}  // namespace sfa::datagen
