// Voxel observation V_t (SPEC §2-3): per occupied voxel of the fixed world grid, occupancy (1), the mean
// normal (3) and the mean colour (3) of the points inside, kept sparse.
//
// The grid is core::VoxelGrid (SPEC §2: centres, linear index, which voxel a point is in); points outside it
// are dropped (counted in `outside`). The mean normal is the plain average of unit normals (not re-normalised: its
// length says how consistent the normals in the voxel are).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/voxel_grid.h"
#include "datagen/observe/labeled_cloud.h"

namespace sfa::datagen {

inline constexpr int kVoxelFeatures = 7;  // occupancy, normal xyz, rgb

struct SparseVoxels {
  core::VoxelGrid grid;
  std::vector<int64_t> index;   // linear voxel indices, strictly increasing
  std::vector<float> features;  // [index.size(), 7]: 1, mean normal, mean rgb
  size_t outside = 0;           // input points that fell outside the grid

  size_t size() const { return index.size(); }
};

// Throws std::invalid_argument on a bad grid (resolution <= 0, extent <= 0), size mismatch or non-finite input.
SparseVoxels voxelize(const std::vector<Eigen::Vector3f>& xyz, const std::vector<Eigen::Vector3f>& normal,
                      const std::vector<Eigen::Vector3f>& rgb, const core::VoxelGrid& grid);
// A cloud with normals (see estimate_normals).
SparseVoxels voxelize(const LabeledCloud& cloud, const core::VoxelGrid& grid);

// The dense [v, v, v, 7] float array (zeros where empty), row-major in (i, j, k, feature).
std::vector<float> densify(const SparseVoxels& voxels);

}  // namespace sfa::datagen
