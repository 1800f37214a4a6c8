// Per-point inputs of the hold and push nets (SPEC §4): P_t [n, 9] (xyz, normal, rgb) ⊕ the history H_t read
// at each point's voxel (7) [⊕ the distance to the chosen hold point (1)], split the way nn::PointTransformerSeg
// takes it: positions p = xyz [n, 3] and features x = [normal, rgb, H, (distance)] [n, 13 | 14]. Several clouds
// become one batch with their offsets.
//
// Voxel of a point (SPEC §2, the float arithmetic of core::VoxelGrid::locate):
// idx_a = floor((p_a - min_a) / size), size = extent / v, linear index (i * v + j) * v + k (i along x).
#pragma once
#include <array>
#include <vector>

#include "models/model_config.h"
#include "nn/point_ops.h"
#include "tensor/tensor.h"

namespace sfa::models {

// Linear voxel index of every point of xyz [n, >= 3] (columns 0..2 are read), int64 [n]; -1 for a point outside
// the grid. Throws on a non-finite coordinate (naming the row).
Tensor point_voxel_index(const Tensor& xyz, const VoxelGrid& grid);

// H at each point's voxel: [n, C] in H's dtype.
//  * history float [C, v, v, v] (probabilities, e.g. softmax of the aggregation net's logits): differentiable
//    w.r.t. history;
//  * history int64 [v, v, v] (labels in [0, kHistoryChannels)): one-hot rows, float32, C = kHistoryChannels.
// A point outside the grid reads free space (one-hot label 0): the grid knows nothing of it.
Tensor sample_history(const Tensor& history, const Tensor& points, const VoxelGrid& grid);

struct PointInput {
  Tensor p;  // [n, 3]
  Tensor x;  // [n, 13] (hold) or [n, 14] (push)
  int64_t channels() const { return 3 + (x.defined() ? x.size(1) : 0); }  // counts xyz, as PointTransformerConfig
};

// points [n, 9] float32 (finite), history_at_points [n, 7] (from sample_history). Throws naming the bad shape.
PointInput make_hold_input(const Tensor& points, const Tensor& history_at_points);
// The hold input ⊕ |p - hold_point| per point.
PointInput make_push_input(const Tensor& points, const Tensor& history_at_points,
                           const std::array<float, 3>& hold_point);

// Several clouds as one batch: rows concatenated, offsets = cumulative ends (nn/point_ops.h).
struct PointBatch {
  Tensor p, x;
  nn::Offsets offsets;
  int64_t channels() const { return 3 + (x.defined() ? x.size(1) : 0); }
};
PointBatch batch_points(const std::vector<PointInput>& clouds);

}  // namespace sfa::models
