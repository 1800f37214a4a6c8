// The voxel grid convention of SPEC §2, one type for datagen (voxels, history), models (net inputs, joint
// read-back), train (targets) and infer (meshes).
//
// Grid: world box [min, min + extent]^3 (default [-1.5, 1.5]^3), resolution v per axis, voxel size extent / v.
// Voxel (i, j, k) has world centre min + (idx + 0.5) * size; i runs along x, j along y, k along z, and the linear
// index is (i * v + j) * v + k (k fastest), also the row-major order of a dense [v, v, v, ...] array. A point
// belongs to voxel floor((p - min) / size) (float arithmetic); points outside the box belong to none.
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace sfa::core {

struct VoxelGrid {
  Eigen::Vector3f min = Eigen::Vector3f::Constant(-1.5f);
  float extent = 3.0f;
  int resolution = 48;  // v (paper: 96)

  float voxel_size() const { return extent / static_cast<float>(resolution); }
  int64_t num_voxels() const { return static_cast<int64_t>(resolution) * resolution * resolution; }
  int64_t linear_index(int i, int j, int k) const {
    return (static_cast<int64_t>(i) * resolution + j) * resolution + k;
  }
  Eigen::Vector3i ijk(int64_t linear) const;
  // The centre in float arithmetic (datagen's voxels and history) ...
  Eigen::Vector3f centre(int i, int j, int k) const {
    return min + (Eigen::Vector3f(i, j, k).array() + 0.5f).matrix() * voxel_size();
  }
  // ... and in double (the joint targets and their read-back, whose distances are accumulated in double).
  std::array<double, 3> centre_double(int64_t i, int64_t j, int64_t k) const {
    const float size = voxel_size();
    return {min[0] + (i + 0.5) * size, min[1] + (j + 0.5) * size, min[2] + (k + 0.5) * size};
  }
  // The voxel of a world point; false when it lies outside the grid (or is not finite).
  bool locate(const Eigen::Vector3f& p, Eigen::Vector3i& ijk_out) const;

  bool operator==(const VoxelGrid& o) const {
    return min == o.min && extent == o.extent && resolution == o.resolution;
  }
};

}  // namespace sfa::core
