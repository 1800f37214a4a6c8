#include "infer/joint_consensus.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "infer/joint_fit.h"
#include "infer/joint_fusion.h"
#include "infer/motion_amount.h"

namespace sfa::infer {

MoveEvidence move_evidence(const HeuristicPerception& geometric, const Frame& prev, const Frame& cur,
                           const std::vector<int32_t>& labels_t, int label, const models::VoxelGrid& grid) {
  const int64_t vol = grid.num_voxels();
  if (static_cast<int64_t>(labels_t.size()) != vol)
    throw std::invalid_argument("move_evidence: " + std::to_string(labels_t.size()) + " labels for a grid of " +
                                std::to_string(vol) + " voxels");
  MoveEvidence m;
  m.change = geometric.change_region(prev, cur);
  const float* occ_prev = prev.voxels.data<float>();
  const float* occ_cur = cur.voxels.data<float>();
  m.occupied_prev.resize(vol);
  for (int64_t x = 0; x < vol; ++x) m.occupied_prev[x] = occ_prev[x] > 0;
  m.moved_points = points_in_voxels(cur.points, grid, [&](int64_t x) {
    return labels_t[x] == label && occ_cur[x] > 0 && occ_prev[x] <= 0;
  });
  return m;
}

StepJoint refit_amount(const StepJoint& j, const MoveEvidence& move, const models::VoxelGrid& grid) {
  StepJoint out = j;
  out.amount = estimate_motion_amount(move.moved_points, move.occupied_prev, grid, j.type, j.axis, j.pivot).amount;
  return out;
}

PartJoint consensus_joint(const HeuristicPerception& geometric, const std::vector<StepJoint>& readings,
                          const std::vector<MoveEvidence>& moves, const models::VoxelGrid& grid) {
  if (readings.empty() || readings.size() != moves.size())
    throw std::invalid_argument("consensus_joint: " + std::to_string(readings.size()) + " readings for " +
                                std::to_string(moves.size()) + " moves");
  if (readings.size() == 1) return fuse_step_joints(readings);
  // The type stays the majority's (fuse_step_joints); the readings of that type are the candidates.
  const int type = fuse_step_joints(readings).type;
  size_t best = 0;
  double best_total = -1;
  for (size_t c = 0; c < readings.size(); ++c) {
    if (readings[c].type != type) continue;
    double total = 0;
    for (size_t s = 0; s < moves.size(); ++s) {
      const StepJoint j = s == c ? readings[s] : refit_amount(readings[c], moves[s], grid);
      total += geometric.surface_explained_fraction(moves[s].change, motion_of_step_joint(j));
    }
    if (total > best_total) best_total = total, best = c;
  }
  const double cos_min = std::cos(kConsensusAxisDeg * M_PI / 180.0);
  auto agrees = [&](const StepJoint& r) {
    return r.type == readings[best].type &&
           std::abs(r.axis.normalized().dot(readings[best].axis.normalized())) >= cos_min;
  };
  std::vector<StepJoint> agree;
  for (const StepJoint& r : readings)
    if (agrees(r)) agree.push_back(r);
  const PartJoint fused = fuse_step_joints(agree);
  // The moves whose reading disagrees keep their evidence: their amount about the fused joint.
  std::vector<StepJoint> all;
  for (size_t s = 0; s < moves.size(); ++s) {
    if (agrees(readings[s])) {
      all.push_back(readings[s]);
      continue;
    }
    StepJoint j = readings[s];
    j.type = fused.type;
    j.axis = fused.axis;
    j.pivot = fused.type == kRevolute ? fused.pivot : readings[best].pivot;
    all.push_back(refit_amount(j, moves[s], grid));
  }
  return fuse_step_joints(all);
}

}  // namespace sfa::infer
