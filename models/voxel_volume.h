// Dense network volumes from the sparse voxel lists of the datasets and of datagen (SPEC §2-3), channel first as
// the 3D nets take them: features [C, v, v, v], labels int64 [v, v, v], probabilities [d, v, v, v]; voxel (i, j, k)
// is element [.., i, j, k], i.e. linear index (i * v + j) * v + k. Every builder checks indices against v and
// throws std::invalid_argument naming the bad entry.
#pragma once
#include <cstdint>
#include <vector>

#include "models/model_config.h"
#include "tensor/tensor.h"

namespace sfa::models {

// ijk [m, 3] (the dataset's COO form), features [m, channels] → float32 [channels, v, v, v], zeros elsewhere.
Tensor densify_features_ijk(const std::vector<uint16_t>& ijk, const std::vector<float>& features, int64_t channels,
                            int64_t v);
// Linear voxel indices [m] (datagen's SparseVoxels) and features [m, channels] → float32 [channels, v, v, v].
Tensor densify_features_linear(const std::vector<int64_t>& index, const std::vector<float>& features,
                               int64_t channels, int64_t v);
// ijk [m, 3] and labels [m] → int64 [v, v, v]; voxels not listed are free space (label 0).
Tensor densify_labels_ijk(const std::vector<uint16_t>& ijk, const std::vector<uint8_t>& labels, int64_t v);

// int64 labels [v, v, v] (or [N, v, v, v]) in [0, classes) → float32 one-hot [classes, v, v, v] ([N, classes, ...]).
Tensor one_hot_labels(const Tensor& labels, int64_t classes = kHistoryChannels);

// H_0 from V_0 [7, v, v, v] (paper §III-B): every occupied voxel is the base (label 1) with probability one, every
// other voxel free space (label 0). float32 [7, v, v, v].
Tensor initial_history(const Tensor& voxels);

// Channel concatenation of the nets' volume inputs, for single samples [C, v, v, v] or batches [N, C, v, v, v]
// (all of the same rank): aggregation H_{t-1} ⊕ V_{t-1} ⊕ V_t → 21 channels, joint V_{t-1} ⊕ V_t → 14.
Tensor make_aggregation_input(const Tensor& history_prev, const Tensor& voxels_prev, const Tensor& voxels);
Tensor make_joint_input(const Tensor& voxels_prev, const Tensor& voxels);

}  // namespace sfa::models
