// In-memory form of one sfa dataset file (docs/dataset.md is the on-disk schema): a header of root attributes,
// then episodes, each with T+1 steps (observations 0..T; steps 0..T-1 also carry the move t -> t+1).
// Plain arrays only, so the trainers (train/) read datasets without the generator's object model.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/sparse_volume.h"

namespace sfa::datagen::dataset {

// 2: metadata and data checksummed (HDF5 1.10 file format + Fletcher-32 chunks).
// 3: + push_flow / push_reversible (the push net's canonical target); older files are refused.
inline constexpr int kFormatVersion = 3;
inline constexpr int kPointChannels = 9;   // xyz, normal, rgb
inline constexpr int kVoxelChannels = 7;   // occupancy, mean normal (3), mean rgb (3): V_t of SPEC §3
inline constexpr int kNumLabels = 7;       // d of SPEC §2: 0 free, 1 base + undiscovered, 2..6 discovered
inline constexpr int kBaseLabel = 1;

// Root attributes (one per file).
struct DatasetHeader {
  int format_version = kFormatVersion;
  int resolution = 0;                          // v
  std::array<float, 3> grid_min = {-1.5f, -1.5f, -1.5f};
  float grid_extent = 3.0f;                    // the grid covers [min, min + extent]^3
  int num_points = 0;                          // n
  int num_cameras = 0;                         // K
  int num_steps = 0;                           // T (moves per episode; T + 1 observations)
  float hold_epsilon = 0.0f;                   // hold = |flow| < epsilon
  std::string config_yaml;                     // the full generator config
  std::string git_revision;

  float voxel_size() const { return grid_extent / static_cast<float>(resolution); }
};

// V_t and H_t^gt in COO form (core/sparse_volume.h: the record's volume type, shared with train and models).
using SparseVolume = core::SparseVolume;

// The move t -> t+1 done after observation t.
struct MoveRecord {
  int joint = -1;                       // index into the episode's joint table
  int link = -1;                        // the joint's child link
  int label = 0;                        // the part's label after the move (2..6, or 1 beyond 5 tracked parts)
  int joint_type = 0;                   // 0 revolute, 1 prismatic
  bool first_move = false;              // the part was undiscovered before this move
  std::array<float, 3> axis = {0, 0, 1};   // unit, world frame at step t
  std::array<float, 3> pivot = {0, 0, 0};  // world point on the axis at step t (prismatic: the joint frame origin)
  double amount = 0.0;                  // q_after - q_before (radians / normalised length)
  double q_before = 0.0, q_after = 0.0;
};

struct StepRecord {
  std::vector<float> points;     // P_t [n, 9]
  std::vector<int16_t> link;     // [n] ground-truth link of each point
  std::vector<uint8_t> label;    // [n] history label of each point at step t
  SparseVolume voxels;           // V_t
  SparseVolume history;          // H_t^gt
  bool has_move = false;         // false only for the last observation T
  MoveRecord move;
  std::vector<float> flow;       // [n, 3] motion of each point under the move t -> t+1
  std::vector<uint8_t> hold;     // [n] 1 where |flow| < hold_epsilon
  std::vector<float> flow_all;   // [n, 3] flow under a move of the point's own undiscovered part (docs/dataset.md)
  std::vector<float> push_flow;  // [n, 3] that part's motion under the canonical move (datagen/episodes/joint_motion.h)
  std::vector<uint8_t> push_reversible;  // [n] 1 where that part has room to move both ways
};

struct EpisodeRecord {
  std::string object_id, category, source, split;
  uint64_t seed = 0;
  int num_links = 0;
  // Joint table of the object (every joint, fixed ones included): type 0 revolute, 1 prismatic, 2 fixed.
  std::vector<int32_t> joint_type, joint_parent_link, joint_child_link;
  std::vector<double> joint_lower, joint_upper;
  std::vector<double> q;                 // [(T+1), J] joint state of every observation
  std::vector<int32_t> discovery_order;  // joints in the order they were first moved
  std::vector<StepRecord> steps;         // T + 1

  int num_joints() const { return static_cast<int>(joint_type.size()); }
};

}  // namespace sfa::datagen::dataset
