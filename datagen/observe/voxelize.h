// Voxel observation V_t (SPEC §2-3): per occupied voxel of the fixed world grid, occupancy (1), the mean
// normal (3) and the mean colour (3) of the points inside, kept sparse.
//
// Grid: world box [min, min + extent]^3 (default [-1.5, 1.5]^3), resolution v per axis, voxel size
// extent / v. Voxel (i, j, k) has world centre min + (idx + 0.5) * size; i runs along x, j along y, k along z,
// and the linear index is (i * v + j) * v + k (k fastest), which is also the row-major order of the dense
// [v, v, v, 7] array. A point belongs to voxel floor((p - min) / size); points outside the box are dropped
// (counted in `outside`). The mean normal is the plain average of unit normals (not re-normalised: its length
// says how consistent the normals in the voxel are).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "datagen/observe/labeled_cloud.h"

namespace sfa::datagen {

struct VoxelGridSpec {
  Eigen::Vector3f min = Eigen::Vector3f::Constant(-1.5f);
  float extent = 3.0f;
  int resolution = 48;  // paper: 96

  float voxel_size() const { return extent / static_cast<float>(resolution); }
  int64_t linear_index(int i, int j, int k) const {
    return (static_cast<int64_t>(i) * resolution + j) * resolution + k;
  }
  Eigen::Vector3i ijk(int64_t linear) const;
  Eigen::Vector3f centre(int i, int j, int k) const {
    return min + (Eigen::Vector3f(i, j, k).array() + 0.5f).matrix() * voxel_size();
  }
  // Voxel of a world point; false when it lies outside the grid.
  bool locate(const Eigen::Vector3f& p, Eigen::Vector3i& ijk_out) const;
};

inline constexpr int kVoxelFeatures = 7;  // occupancy, normal xyz, rgb

struct SparseVoxels {
  VoxelGridSpec grid;
  std::vector<int64_t> index;   // linear voxel indices, strictly increasing
  std::vector<float> features;  // [index.size(), 7]: 1, mean normal, mean rgb
  size_t outside = 0;           // input points that fell outside the grid

  size_t size() const { return index.size(); }
};

// Throws std::invalid_argument on a bad grid (resolution <= 0, extent <= 0), size mismatch or non-finite input.
SparseVoxels voxelize(const std::vector<Eigen::Vector3f>& xyz, const std::vector<Eigen::Vector3f>& normal,
                      const std::vector<Eigen::Vector3f>& rgb, const VoxelGridSpec& grid);
// A cloud with normals (see estimate_normals).
SparseVoxels voxelize(const LabeledCloud& cloud, const VoxelGridSpec& grid);

// The dense [v, v, v, 7] float array (zeros where empty), row-major in (i, j, k, feature).
std::vector<float> densify(const SparseVoxels& voxels);

}  // namespace sfa::datagen
