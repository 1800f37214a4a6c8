// Voxel-grid downsampling of the fused cloud, so farthest point sampling (O(n·m)) runs on ~10k points instead
// of the ~60k pixels of four views (SPEC §9). Each occupied cell keeps one real point, the one nearest the
// cell's mean, rather than the mean itself (what pcl::VoxelGrid returns): a cell straddling two parts would
// otherwise yield a point floating between them with an averaged colour and no valid link id.
#pragma once
#include "datagen/observe/labeled_cloud.h"

namespace sfa::datagen {

struct DownsampleConfig {
  float leaf_size = 0.02f;    // cubic cell edge, world units (the object spans 2)
  int target_points = 10000;  // if more cells than ~1.2x this are occupied, the leaf grows to meet it
};

// Output order: cells in the order their first point appears in the input, so the result is deterministic.
// Returns the leaf size used through `used_leaf` when given. Throws std::invalid_argument on an empty or
// non-finite cloud, or a non-positive leaf / target.
LabeledCloud voxel_downsample(const LabeledCloud& cloud, const DownsampleConfig& config, float* used_leaf = nullptr);

}  // namespace sfa::datagen
