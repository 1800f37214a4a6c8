// A tiny dataset (v = 8, n = 4 points, T = 1) with hand-chosen values, shared by the dataset tests.
#pragma once
#include "datagen/dataset/schema.h"

namespace sfa::datagen::dataset {

inline DatasetHeader small_header(int resolution = 8) {
  DatasetHeader h;
  h.resolution = resolution;
  h.num_points = 4;
  h.num_cameras = 2;
  h.num_steps = 1;
  h.hold_epsilon = 1e-3f;
  h.config_yaml = "episode: {steps: 1}\n";
  h.git_revision = "abc1234";
  return h;
}

// Two links, joint 0 prismatic along +x moving link 1 by 0.25; points 0, 1 on the base, 2, 3 on link 1.
inline EpisodeRecord small_episode(int resolution = 8) {
  EpisodeRecord e;
  e.object_id = "Box_7";
  e.category = "Box";
  e.source = "procedural";
  e.split = "train";
  e.seed = 1234567890123ull;
  e.num_links = 2;
  e.joint_type = {1};
  e.joint_parent_link = {0};
  e.joint_child_link = {1};
  e.joint_lower = {0.0};
  e.joint_upper = {0.5};
  e.q = {0.0, 0.25};
  e.discovery_order = {0};
  for (int t = 0; t < 2; ++t) {
    StepRecord s;
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < kPointChannels; ++c) s.points.push_back(0.1f * i + 0.01f * c + t);
    s.link = {0, 0, 1, 1};
    s.label = {1, 1, static_cast<uint8_t>(t == 0 ? 1 : 2), static_cast<uint8_t>(t == 0 ? 1 : 2)};
    s.voxels.resolution = s.history.resolution = resolution;
    s.voxels.ijk = {0, 1, 2, static_cast<uint16_t>(resolution - 1), 3, 4};
    s.voxels.features = {1, 0.5f, -0.5f, 0.25f, 0.1f, 0.2f, 0.3f, 1, 0, 0, 1, 0.9f, 0.8f, 0.7f};
    s.history.ijk = {0, 1, 2, 1, 1, 1, static_cast<uint16_t>(resolution - 1), 3, 4};
    s.history.labels = {1, static_cast<uint8_t>(2 + t), 1};
    s.has_move = t == 0;
    if (s.has_move) {
      s.flow = {0, 0, 0, 0, 0, 0, 0.25f, 0, 0, 0.25f, 0, 0};
      s.hold = {1, 1, 0, 0};
      s.flow_all = s.flow;
      s.push_flow = {0, 0, 0, 0, 0, 0, 0.3f, 0, 0, 0.3f, 0, 0};
      s.push_reversible = {0, 0, 1, 1};
      s.move.joint = 0;
      s.move.link = 1;
      s.move.label = 2;
      s.move.joint_type = 1;
      s.move.first_move = true;
      s.move.axis = {1, 0, 0};
      s.move.pivot = {0.5f, -0.25f, 0.125f};
      s.move.amount = 0.25;
      s.move.q_before = 0.0;
      s.move.q_after = 0.25;
    }
    e.steps.push_back(s);
  }
  return e;
}

}  // namespace sfa::datagen::dataset
