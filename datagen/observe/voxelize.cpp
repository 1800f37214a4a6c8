#include "datagen/observe/voxelize.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sfa::datagen {

SparseVoxels voxelize(const std::vector<Eigen::Vector3f>& xyz, const std::vector<Eigen::Vector3f>& normal,
                      const std::vector<Eigen::Vector3f>& rgb, const core::VoxelGrid& grid) {
  if (grid.resolution <= 0 || !(grid.extent > 0) || !grid.min.allFinite())
    throw std::invalid_argument("voxelize: grid needs resolution > 0 and extent > 0, got resolution " +
                                std::to_string(grid.resolution) + ", extent " + std::to_string(grid.extent));
  if (normal.size() != xyz.size() || rgb.size() != xyz.size())
    throw std::invalid_argument("voxelize: " + std::to_string(xyz.size()) + " points but " +
                                std::to_string(normal.size()) + " normals and " + std::to_string(rgb.size()) +
                                " colours");
  SparseVoxels out;
  out.grid = grid;
  // (voxel, point) pairs sorted by voxel then point: sums run in input order, so results are deterministic.
  std::vector<std::pair<int64_t, uint32_t>> keyed;
  keyed.reserve(xyz.size());
  for (size_t p = 0; p < xyz.size(); ++p) {
    if (!xyz[p].allFinite() || !normal[p].allFinite() || !rgb[p].allFinite())
      throw std::invalid_argument("voxelize: point " + std::to_string(p) + " has a non-finite value");
    Eigen::Vector3i c;
    if (!grid.locate(xyz[p], c)) {
      ++out.outside;
      continue;
    }
    keyed.emplace_back(grid.linear_index(c[0], c[1], c[2]), static_cast<uint32_t>(p));
  }
  std::sort(keyed.begin(), keyed.end());
  for (size_t begin = 0; begin < keyed.size();) {
    size_t end = begin;
    Eigen::Vector3d normal_sum = Eigen::Vector3d::Zero(), rgb_sum = Eigen::Vector3d::Zero();
    for (; end < keyed.size() && keyed[end].first == keyed[begin].first; ++end) {
      normal_sum += normal[keyed[end].second].cast<double>();
      rgb_sum += rgb[keyed[end].second].cast<double>();
    }
    const double n = static_cast<double>(end - begin);
    out.index.push_back(keyed[begin].first);
    out.features.push_back(1.0f);
    for (int a = 0; a < 3; ++a) out.features.push_back(static_cast<float>(normal_sum[a] / n));
    for (int a = 0; a < 3; ++a) out.features.push_back(static_cast<float>(rgb_sum[a] / n));
    begin = end;
  }
  return out;
}

SparseVoxels voxelize(const LabeledCloud& cloud, const core::VoxelGrid& grid) {
  if (cloud.normal.size() != cloud.size())
    throw std::invalid_argument("voxelize: the cloud has no normals (run estimate_normals first)");
  return voxelize(cloud.xyz, cloud.normal, cloud.rgb, grid);
}

std::vector<float> densify(const SparseVoxels& voxels) {
  const int64_t v = voxels.grid.resolution;
  if (voxels.features.size() != voxels.index.size() * kVoxelFeatures)
    throw std::invalid_argument("densify: " + std::to_string(voxels.index.size()) + " voxels but " +
                                std::to_string(voxels.features.size()) + " feature values");
  std::vector<float> dense(static_cast<size_t>(v * v * v * kVoxelFeatures), 0.0f);
  for (size_t e = 0; e < voxels.index.size(); ++e) {
    if (voxels.index[e] < 0 || voxels.index[e] >= v * v * v)
      throw std::invalid_argument("densify: voxel index " + std::to_string(voxels.index[e]) + " outside the " +
                                  std::to_string(v) + "^3 grid");
    std::copy_n(voxels.features.begin() + e * kVoxelFeatures, kVoxelFeatures,
                dense.begin() + voxels.index[e] * kVoxelFeatures);
  }
  return dense;
}

}  // namespace sfa::datagen
