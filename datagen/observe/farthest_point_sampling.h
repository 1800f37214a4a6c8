// Farthest point sampling with PCL (pcl::FarthestPointSampling): a fixed-size, evenly spread subset.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace sfa::datagen {

// Indices of `count` points of `xyz` in the order FPS picks them. The first point is drawn with std::mt19937
// seeded by `seed` (PCL's behaviour: its default seed is std::random_device, so we always set one), so the
// result is deterministic. When the cloud has fewer than `count` points, every point is taken once and the
// list is filled up by cycling through them again (index i -> i % size), so the output always has `count`
// entries. Throws std::invalid_argument on an empty / non-finite cloud or count <= 0.
std::vector<int> farthest_point_sampling(const std::vector<Eigen::Vector3f>& xyz, int count, uint32_t seed);

}  // namespace sfa::datagen
