#include <algorithm>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "datagen/observe/farthest_point_sampling.h"

namespace sfa::datagen {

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
  // Structure of arrays so the distance update vectorises.
  std::vector<float> x(size), y(size), z(size), dist(size, std::numeric_limits<float>::max());
  for (int i = 0; i < size; ++i) x[i] = xyz[i].x(), y[i] = xyz[i].y(), z[i] = xyz[i].z();
  std::mt19937 random_gen(seed);  // exactly PCL's draw of the first point
  std::uniform_int_distribution<int> first(0, size - 1);
  constexpr int kBlock = 256;
  const int blocks = (size + kBlock - 1) / kBlock;
  std::vector<float> block_max(blocks);
  std::vector<int> picked;
  picked.reserve(count);
  int current = first(random_gen);
  for (int k = 0;; ++k) {
    picked.push_back(current);
    dist[current] = -1.0f;  // picked points stay at -1: min(-1, d) = -1, never the maximum again
    if (k + 1 == count) break;
    const float cx = x[current], cy = y[current], cz = z[current];
    float best = -2.0f;
    float* d = dist.data();
    // Blocks remember their maximum so that finding the (first) arg-max scans one block, not the whole cloud.
    for (int b = 0; b < blocks; ++b) {
      const int begin = b * kBlock, end = std::min(size, begin + kBlock);
      float block_best = -2.0f;
#pragma omp simd reduction(max : block_best)
      for (int i = begin; i < end; ++i) {
        const float dx = x[i] - cx, dy = y[i] - cy, dz = z[i] - cz;
        const float nd = std::min(d[i], dx * dx + dy * dy + dz * dz);
        d[i] = nd;
        block_best = std::max(block_best, nd);
      }
      block_max[b] = block_best;
      best = std::max(best, block_best);
    }
    const int b = static_cast<int>(std::find(block_max.begin(), block_max.end(), best) - block_max.begin());
    current = static_cast<int>(std::find(dist.begin() + b * kBlock, dist.end(), best) - dist.begin());
  }
  return picked;
}

}  // namespace sfa::datagen
