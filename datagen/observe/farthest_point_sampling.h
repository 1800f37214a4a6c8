// Farthest point sampling: a fixed-size, evenly spread subset, in two implementations that pick the same points:
// PCL's pcl::FarthestPointSampling (the reference, O(n·m) with a square root per pair) and ours, which skips
// the blocks of a Morton-ordered cloud that a new sample cannot change; ~8x less CPU time on the ~10k-point
// clouds of an observation (bench_observe prints both). The observation uses ours by default
// (ObservationConfig::fps); tests check the two agree.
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

// Same contract and the same indices as farthest_point_sampling: the same first point (std::mt19937(seed) and
// std::uniform_int_distribution, as PCL draws it), then each time the point with the largest distance to the
// picked set, the lowest index on ties. We compare squared distances, PCL square roots computed its own way, so
// two candidates whose distances agree to ~7 significant digits can be ranked differently (seen once in 6 runs
// of 2048 picks from 9200 random points; never on the test clouds).
std::vector<int> farthest_point_sampling_fast(const std::vector<Eigen::Vector3f>& xyz, int count, uint32_t seed);

enum class FpsBackend { Fast, Pcl };

}  // namespace sfa::datagen
