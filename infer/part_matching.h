// One-to-one matching of predicted parts to ground-truth parts (SPEC §6 "Part IoU"): the IoU of every
// (predicted label, GT part) pair over the voxel grid, then the assignment that maximises the summed IoU
// (Hungarian method). Every other per-part metric (Chamfer distance, joint errors) goes through this matching.
#pragma once
#include <cstdint>
#include <vector>

namespace sfa::infer {

// Minimum-cost assignment of a rows x cols cost matrix (row-major, any shape): assignment[r] = the column of row
// r, or -1 when there are more rows than columns and r got none. O(n^2 m) with n = min(rows, cols).
std::vector<int> hungarian_min_cost(const std::vector<double>& cost, int rows, int cols);

struct PartMatch {
  int truth_id = 1;           // GT part id (1 = base, 2.. movable parts)
  int predicted_label = -1;   // matched predicted label (>= 1), -1 when unmatched
  double iou = 0;             // IoU of the matched pair, 0 when unmatched
  int64_t truth_voxels = 0;   // voxels of the GT part
};

// predicted / truth: one label per voxel of the same grid (0 = free; predicted >= 1 parts, truth >= 1 GT parts).
// One entry per GT part id present in `truth`, ascending. A pair with zero intersection is never matched.
// Throws std::invalid_argument when the sizes differ.
std::vector<PartMatch> match_parts(const std::vector<int32_t>& predicted, const std::vector<int32_t>& truth);

}  // namespace sfa::infer
