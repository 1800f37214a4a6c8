// A dataset record's fields → one sample's network input (SPEC §4): the one place where a record becomes what a
// net takes. The direction is one way: train/batches.cpp reads a record (datagen/dataset), augments its fields in
// place (train/augment.h), builds each sample's input here, then only augments that input (the aggregation
// history noise) and stacks the samples; bench/ builds its inputs the same way. Inference builds its inputs from
// live frames, not records, with the helpers below these (point_input.h, voxel_volume.h).
// Per sample, unbatched; bad fields throw std::invalid_argument naming the entry.
#pragma once
#include <cstdint>
#include <vector>

#include "core/sparse_volume.h"
#include "models/point_input.h"
#include "tensor/tensor.h"

namespace sfa::models {

struct ActionInputs {
  PointInput hold;  // P_t ⊕ H_t at the points: x [n, 13]
  PointInput push;  // the same ⊕ the distance to the hold point: x [n, 14]
};

// points: the record's P_t, flat [n, 9] (xyz, normal, rgb); point_labels [n]: the record's history label of each
// point (the value of H_t^gt at the point, one-hot here: exact for points turned by any angle); the hold point is
// points[hold_index].
ActionInputs record_action_inputs(const std::vector<float>& points, const std::vector<uint8_t>& point_labels,
                                  size_t hold_index);

Tensor record_voxels(const core::SparseVolume& voxels);   // V_t → float32 [7, v, v, v]
Tensor record_labels(const core::SparseVolume& history);  // H_t^gt → int64 [v, v, v] (unlisted voxels free, 0)

// one-hot H_{t-1}^gt ⊕ V_{t-1} ⊕ V_t → [21, v, v, v]
Tensor record_aggregation_input(const core::SparseVolume& history_prev, const core::SparseVolume& voxels_prev,
                                const core::SparseVolume& voxels);
// V_{t-1} ⊕ V_t → [14, v, v, v]
Tensor record_joint_input(const core::SparseVolume& voxels_prev, const core::SparseVolume& voxels);

}  // namespace sfa::models
