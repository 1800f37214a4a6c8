#include "datagen/observe/voxel_downsample.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace sfa::datagen {
namespace {

// Cell of each point, numbered by first appearance; returns the number of cells. Open addressing with linear
// probing: std::unordered_map's node allocations were most of this stage's time.
size_t assign_cells(const LabeledCloud& cloud, float leaf, std::vector<uint32_t>& cell_of_point) {
  int bits = 10;
  while ((size_t{1} << bits) < 2 * cloud.size()) ++bits;
  const size_t capacity = size_t{1} << bits;
  constexpr uint64_t kEmpty = ~uint64_t{0};
  std::vector<uint64_t> keys(capacity, kEmpty);
  std::vector<uint32_t> ids(capacity);
  cell_of_point.resize(cloud.size());
  const float inv_leaf = 1.0f / leaf;
  uint32_t cells = 0;
  for (size_t i = 0; i < cloud.size(); ++i) {
    // 21 bits per axis with an offset: exact for |coordinate| < 2^20 leaves, far beyond the scene.
    uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
      const int64_t c = static_cast<int64_t>(std::floor(cloud.xyz[i][a] * inv_leaf)) + (1 << 20);
      key = (key << 21) | (static_cast<uint64_t>(c) & 0x1FFFFF);
    }
    size_t slot = (key * 0x9E3779B97F4A7C15ull) >> (64 - bits);  // Fibonacci hashing: top bits
    while (keys[slot] != kEmpty && keys[slot] != key) slot = (slot + 1) & (capacity - 1);
    if (keys[slot] == kEmpty) {
      keys[slot] = key;
      ids[slot] = cells++;
    }
    cell_of_point[i] = ids[slot];
  }
  return cells;
}

}  // namespace

LabeledCloud voxel_downsample(const LabeledCloud& cloud, const DownsampleConfig& config, float* used_leaf) {
  cloud.validate("voxel_downsample");
  if (!(config.leaf_size > 0) || config.target_points <= 0)
    throw std::invalid_argument("voxel_downsample: leaf_size and target_points must be positive");
  float leaf = config.leaf_size;
  std::vector<uint32_t> cell_of_point;
  size_t cells = assign_cells(cloud, leaf, cell_of_point);
  // Surface samples: the cell count scales like 1/leaf^2. Two corrections land within a few % of the target.
  for (int attempt = 0; attempt < 2 && cells > 1.2 * config.target_points; ++attempt) {
    leaf *= std::sqrt(static_cast<float>(cells) / config.target_points);
    cells = assign_cells(cloud, leaf, cell_of_point);
  }
  if (used_leaf) *used_leaf = leaf;

  std::vector<Eigen::Vector3d> sum(cells, Eigen::Vector3d::Zero());
  std::vector<int> count(cells, 0);
  for (size_t i = 0; i < cloud.size(); ++i) {
    sum[cell_of_point[i]] += cloud.xyz[i].cast<double>();
    ++count[cell_of_point[i]];
  }
  std::vector<uint32_t> representative(cells, 0);
  std::vector<double> best(cells, std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < cloud.size(); ++i) {
    const uint32_t c = cell_of_point[i];
    const double d = (cloud.xyz[i].cast<double>() - sum[c] / count[c]).squaredNorm();
    if (d < best[c]) {  // strict: ties keep the earlier point
      best[c] = d;
      representative[c] = static_cast<uint32_t>(i);
    }
  }
  LabeledCloud out;
  out.reserve(cells);
  const bool has_normals = !cloud.normal.empty();
  if (has_normals) out.normal.reserve(cells);
  for (uint32_t r : representative) {
    out.push_back(cloud.xyz[r], cloud.rgb[r], cloud.link[r], cloud.camera[r]);
    if (has_normals) out.normal.push_back(cloud.normal[r]);
  }
  return out;
}

}  // namespace sfa::datagen
