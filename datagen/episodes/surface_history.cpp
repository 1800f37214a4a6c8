#include "datagen/episodes/surface_history.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace sfa::datagen {

SurfaceHistory::SurfaceHistory(size_t num_links, float leaf) : leaf_(leaf), local_(num_links), cells_(num_links) {
  if (!(leaf > 0)) throw std::invalid_argument("surface history: leaf must be > 0");
}

void SurfaceHistory::add(const LabeledCloud& cloud, const std::vector<Eigen::Isometry3d>& poses) {
  std::vector<Eigen::Isometry3f> inverse(poses.size());
  for (size_t l = 0; l < poses.size(); ++l) inverse[l] = poses[l].inverse().cast<float>();
  const float inv_leaf = 1.0f / leaf_;
  for (size_t i = 0; i < cloud.size(); ++i) {
    const size_t l = static_cast<size_t>(cloud.link[i]);
    if (l >= local_.size()) throw std::invalid_argument("surface history: point link outside the object");
    const Eigen::Vector3f p = inverse[l] * cloud.xyz[i];
    uint64_t key = 0;
    for (int a = 0; a < 3; ++a)  // 21 bits per axis: exact for |p| < 2^20 leaves
      key = (key << 21) | (static_cast<uint64_t>(static_cast<int64_t>(std::floor(p[a] * inv_leaf)) + (1 << 20)) & 0x1FFFFF);
    if (cells_[l].insert(key).second) local_[l].push_back(p);
  }
}

dataset::SparseVolume SurfaceHistory::volume(const std::vector<Eigen::Isometry3d>& poses,
                                             const std::vector<uint8_t>& link_label,
                                             const core::VoxelGrid& grid) const {
  std::vector<std::pair<int64_t, uint8_t>> hits;
  for (size_t l = 0; l < local_.size(); ++l) {
    const Eigen::Isometry3f pose = poses.at(l).cast<float>();
    Eigen::Vector3i ijk;
    for (const Eigen::Vector3f& p : local_[l])
      if (grid.locate(pose * p, ijk)) hits.emplace_back(grid.linear_index(ijk[0], ijk[1], ijk[2]), link_label.at(l));
  }
  std::sort(hits.begin(), hits.end());
  dataset::SparseVolume out;
  out.resolution = grid.resolution;
  for (size_t b = 0; b < hits.size();) {
    size_t e = b;
    std::array<int, 256> votes{};
    while (e < hits.size() && hits[e].first == hits[b].first) ++votes[hits[e++].second];
    int best = 0;
    for (int k = 1; k < 256; ++k)
      if (votes[k] > 0 && votes[k] >= votes[best]) best = k;
    const Eigen::Vector3i ijk = grid.ijk(hits[b].first);
    for (int a = 0; a < 3; ++a) out.ijk.push_back(static_cast<uint16_t>(ijk[a]));
    out.labels.push_back(static_cast<uint8_t>(best));
    b = e;
  }
  return out;
}

dataset::SparseVolume to_dataset_volume(const SparseVoxels& voxels) {
  dataset::SparseVolume out;
  out.resolution = voxels.grid.resolution;
  out.ijk.reserve(voxels.size() * 3);
  for (int64_t idx : voxels.index) {
    const Eigen::Vector3i ijk = voxels.grid.ijk(idx);
    for (int a = 0; a < 3; ++a) out.ijk.push_back(static_cast<uint16_t>(ijk[a]));
  }
  out.features = voxels.features;
  return out;
}

}  // namespace sfa::datagen
