#include "models/record_input.h"

#include <stdexcept>
#include <string>

#include "models/voxel_volume.h"

namespace sfa::models {

ActionInputs record_action_inputs(const std::vector<float>& points, const std::vector<uint8_t>& point_labels,
                                  size_t hold_index) {
  const size_t n = point_labels.size();
  if (points.size() != n * kPointChannels)
    throw std::invalid_argument("record_action_inputs: " + std::to_string(points.size()) + " point values for " +
                                std::to_string(n) + " point labels (9 per point)");
  if (hold_index >= n)
    throw std::invalid_argument("record_action_inputs: hold point " + std::to_string(hold_index) + " of " +
                                std::to_string(n) + " points");
  std::vector<float> history(n * kHistoryChannels, 0.0f);
  for (size_t i = 0; i < n; ++i) {
    if (point_labels[i] >= kHistoryChannels)
      throw std::invalid_argument("record_action_inputs: point " + std::to_string(i) + " has history label " +
                                  std::to_string(point_labels[i]) + " outside 0.." +
                                  std::to_string(kHistoryChannels - 1));
    history[i * kHistoryChannels + point_labels[i]] = 1.0f;
  }
  const Tensor p = Tensor::from_vector(points, {static_cast<int64_t>(n), kPointChannels});
  const Tensor h = Tensor::from_vector(history, {static_cast<int64_t>(n), kHistoryChannels});
  const float* hold = &points[hold_index * kPointChannels];
  return {make_hold_input(p, h), make_push_input(p, h, {hold[0], hold[1], hold[2]})};
}

Tensor record_voxels(const core::SparseVolume& voxels) {
  return densify_features_ijk(voxels.ijk, voxels.features, kVoxelChannels, voxels.resolution);
}

Tensor record_labels(const core::SparseVolume& history) {
  return densify_labels_ijk(history.ijk, history.labels, history.resolution);
}

Tensor record_aggregation_input(const core::SparseVolume& history_prev, const core::SparseVolume& voxels_prev,
                                const core::SparseVolume& voxels) {
  return make_aggregation_input(one_hot_labels(record_labels(history_prev)), record_voxels(voxels_prev),
                                record_voxels(voxels));
}

Tensor record_joint_input(const core::SparseVolume& voxels_prev, const core::SparseVolume& voxels) {
  return make_joint_input(record_voxels(voxels_prev), record_voxels(voxels));
}

}  // namespace sfa::models
