// The final joint of a part from all its moves. The type is the majority's (infer/joint_fusion.h); each step
// reading of that type (axis, pivot) is tried on every move of the part — its amount there re-fitted
// (infer/motion_amount.h) and scored by how much of that move's changed surface its motion explains
// (HeuristicPerception::surface_explained_fraction) — and the reading that explains the most over all moves wins;
// the readings that agree with it (same type, axes within kConsensusAxisDeg) are fused (fuse_step_joints), and
// the moves whose reading disagrees get their amount re-fitted about the fused joint. A drawer registered
// as a 100 deg flip in one of its moves, or a hinge registered 40 deg off in one, then no longer pulls the median.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "infer/articulated_model.h"
#include "infer/heuristic_perception.h"
#include "infer/perception.h"

namespace sfa::infer {

constexpr double kConsensusAxisDeg = 15.0;

// What one move of a part left to check a joint against.
struct MoveEvidence {
  ChangeRegion change;                        // HeuristicPerception::change_region(prev, cur)
  std::vector<Eigen::Vector3f> moved_points;  // the part's points at t in voxels newly occupied at t
  std::vector<uint8_t> occupied_prev;         // V_{t-1} occupancy [v^3]
};

// labels_t: argmax H_t [v^3]; the part is `label`.
MoveEvidence move_evidence(const HeuristicPerception& geometric, const Frame& prev, const Frame& cur,
                           const std::vector<int32_t>& labels_t, int label, const models::VoxelGrid& grid);

// The reading `j` with its amount re-fitted on `move`, and the share of the move's change that explains.
StepJoint refit_amount(const StepJoint& j, const MoveEvidence& move, const models::VoxelGrid& grid);

// readings[i] is the estimate of move i (same length as moves); throws std::invalid_argument otherwise or on none.
PartJoint consensus_joint(const HeuristicPerception& geometric, const std::vector<StepJoint>& readings,
                          const std::vector<MoveEvidence>& moves, const models::VoxelGrid& grid);

}  // namespace sfa::infer
