// The target history H_t^gt (SPEC §3, paper §III-B): every surface point the cameras have seen on each link at
// any step <= t, kept in that link's own frame, then re-posed with the link poses of step t and voxelised with
// the label each link has at step t. So a drawer that closes keeps its inside (now occluded) in the volume,
// labelled as the drawer, at the closed pose.
#pragma once
#include <Eigen/Geometry>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "datagen/dataset/schema.h"
#include "datagen/observe/labeled_cloud.h"
#include "datagen/observe/voxelize.h"

namespace sfa::datagen {

class SurfaceHistory {
 public:
  // `leaf`: seen points are kept once per cell of this size in the link frame, so the memory stays bounded
  // however often a surface is seen again.
  SurfaceHistory(size_t num_links, float leaf);
  // Adds the points of `cloud` (world frame, at link poses `poses`).
  void add(const LabeledCloud& cloud, const std::vector<Eigen::Isometry3d>& poses);
  // Label per occupied voxel: the label with the most points inside; ties go to the higher label (a thin
  // discovered part against the base). Voxels in lexicographic (i, j, k) order.
  dataset::SparseVolume volume(const std::vector<Eigen::Isometry3d>& poses, const std::vector<uint8_t>& link_label,
                               const core::VoxelGrid& grid) const;
  size_t points(size_t link) const { return local_.at(link).size(); }

 private:
  float leaf_;
  std::vector<std::vector<Eigen::Vector3f>> local_;  // per link, link frame
  std::vector<std::unordered_set<uint64_t>> cells_;
};

// V_t / any SparseVoxels as a dataset volume (ijk instead of linear indices).
dataset::SparseVolume to_dataset_volume(const SparseVoxels& voxels);

}  // namespace sfa::datagen
