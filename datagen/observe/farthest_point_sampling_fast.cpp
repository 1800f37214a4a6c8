// Farthest point sampling over spatially sorted blocks: points are ordered along a Morton (z-order) curve and cut
// into blocks of 128 with a bounding box and the largest current distance of the block. A new sample can only
// lower distances in blocks whose box is nearer to it than that largest distance; once the samples spread out,
// most blocks are skipped, so each pick touches a small part of the cloud instead of all of it.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "datagen/observe/farthest_point_sampling.h"

namespace sfa::datagen {
namespace {

// 10 bits of v spread to every third bit.
uint32_t spread_bits(uint32_t v) {
  v &= 0x3FF;
  v = (v | (v << 16)) & 0x030000FF;
  v = (v | (v << 8)) & 0x0300F00F;
  v = (v | (v << 4)) & 0x030C30C3;
  v = (v | (v << 2)) & 0x09249249;
  return v;
}

}  // namespace

std::vector<int> farthest_point_sampling_fast(const std::vector<Eigen::Vector3f>& xyz, int count, uint32_t seed) {
  if (count <= 0) throw std::invalid_argument("farthest_point_sampling: count must be positive");
  if (xyz.empty()) throw std::invalid_argument("farthest_point_sampling: the point cloud is empty");
  for (size_t i = 0; i < xyz.size(); ++i)
    if (!xyz[i].allFinite())
      throw std::invalid_argument("farthest_point_sampling: point " + std::to_string(i) + " is not finite");
  const int size = static_cast<int>(xyz.size());
  if (size <= count) {
    std::vector<int> all(count);
    for (int i = 0; i < count; ++i) all[i] = i % size;
    return all;
  }

  // Morton order of the points (ties by index, so the order is deterministic).
  Eigen::Vector3f lo = xyz[0], hi = xyz[0];
  for (const auto& p : xyz) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3f scale = (1023.0f / (hi - lo).cwiseMax(1e-12f).array()).matrix();
  std::vector<std::pair<uint32_t, int>> keyed(size);
  for (int i = 0; i < size; ++i) {
    const Eigen::Vector3f c = (xyz[i] - lo).cwiseProduct(scale);
    keyed[i] = {spread_bits(static_cast<uint32_t>(c.x())) | spread_bits(static_cast<uint32_t>(c.y())) << 1 |
                    spread_bits(static_cast<uint32_t>(c.z())) << 2,
                i};
  }
  std::sort(keyed.begin(), keyed.end());

  // Structure of arrays in Morton order so the distance update vectorises.
  std::vector<float> x(size), y(size), z(size), dist(size, std::numeric_limits<float>::max());
  std::vector<int> original(size), position(size);
  for (int s = 0; s < size; ++s) {
    const int i = keyed[s].second;
    original[s] = i;
    position[i] = s;
    x[s] = xyz[i].x(), y[s] = xyz[i].y(), z[s] = xyz[i].z();
  }
  constexpr int kBlock = 128;
  const int blocks = (size + kBlock - 1) / kBlock;
  std::vector<Eigen::Vector3f> box_lo(blocks), box_hi(blocks);
  std::vector<float> block_max(blocks, std::numeric_limits<float>::max());
  for (int b = 0; b < blocks; ++b) {
    box_lo[b] = box_hi[b] = Eigen::Vector3f(x[b * kBlock], y[b * kBlock], z[b * kBlock]);
    for (int s = b * kBlock; s < std::min(size, (b + 1) * kBlock); ++s) {
      box_lo[b] = box_lo[b].cwiseMin(Eigen::Vector3f(x[s], y[s], z[s]));
      box_hi[b] = box_hi[b].cwiseMax(Eigen::Vector3f(x[s], y[s], z[s]));
    }
  }

  std::mt19937 random_gen(seed);  // exactly PCL's draw of the first point
  std::uniform_int_distribution<int> first(0, size - 1);
  std::vector<int> picked;
  picked.reserve(count);
  int current = position[first(random_gen)];  // Morton position of the current sample
  for (int k = 0;; ++k) {
    picked.push_back(original[current]);
    dist[current] = -1.0f;  // picked points stay at -1: min(-1, d) = -1, never the maximum again
    if (k + 1 == count) break;
    const Eigen::Vector3f c(x[current], y[current], z[current]);
    float best = -2.0f;
    float* d = dist.data();
    for (int b = 0; b < blocks; ++b) {
      // Squared distance from the sample to the block's box bounds every point's distance from below.
      const Eigen::Vector3f gap = (box_lo[b] - c).cwiseMax(c - box_hi[b]).cwiseMax(0.0f);
      if (gap.squaredNorm() < block_max[b] || (b * kBlock <= current && current < (b + 1) * kBlock)) {
        const int begin = b * kBlock, end = std::min(size, begin + kBlock);
        float block_best = -2.0f;
#pragma omp simd reduction(max : block_best)
        for (int s = begin; s < end; ++s) {
          const float dx = x[s] - c.x(), dy = y[s] - c.y(), dz = z[s] - c.z();
          const float nd = std::min(d[s], dx * dx + dy * dy + dz * dz);
          d[s] = nd;
          block_best = std::max(block_best, nd);
        }
        block_max[b] = block_best;
      }
      best = std::max(best, block_max[b]);
    }
    // Among the points at the largest distance, the lowest original index (PCL's tie rule).
    int winner = -1;
    for (int b = 0; b < blocks; ++b) {
      if (block_max[b] != best) continue;
      for (int s = b * kBlock; s < std::min(size, (b + 1) * kBlock); ++s)
        if (d[s] == best && (winner < 0 || original[s] < original[winner])) winner = s;
    }
    current = winner;
  }
  return picked;
}

}  // namespace sfa::datagen
