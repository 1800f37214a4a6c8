#include "core/voxel_grid.h"

#include <cmath>

namespace sfa::core {

Eigen::Vector3i VoxelGrid::ijk(int64_t linear) const {
  const int64_t v = resolution;
  return {static_cast<int>(linear / (v * v)), static_cast<int>((linear / v) % v), static_cast<int>(linear % v)};
}

bool VoxelGrid::locate(const Eigen::Vector3f& p, Eigen::Vector3i& ijk_out) const {
  const float size = voxel_size();
  for (int a = 0; a < 3; ++a) {
    const float t = std::floor((p[a] - min[a]) / size);
    if (!(t >= 0 && t < resolution)) return false;  // also false for NaN
    ijk_out[a] = static_cast<int>(t);
  }
  return true;
}

}  // namespace sfa::core
