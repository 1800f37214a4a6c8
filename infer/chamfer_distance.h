// Per-part Chamfer distance between two triangle meshes, the convention of Ditto / PARIS / DTA / ArtGS
// (docs/eval.md): `samples` area-weighted random surface points on each mesh, for every point the squared
// distance to the nearest point of the other sample set, the mean in each direction, the two means added, ×1000.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "infer/articulated_model.h"

namespace sfa::infer {

// `count` points uniformly distributed over the surface area of `mesh` (a triangle picked with probability
// proportional to its area, a uniform point inside it); deterministic for a seed. Empty for a mesh without area.
std::vector<Eigen::Vector3f> sample_surface(const TriangleMesh& mesh, int count, uint64_t seed);

// 1000 · (mean_a min_b |a−b|² + mean_b min_a |a−b|²). Throws std::invalid_argument when a set is empty.
double chamfer_distance(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b);

// Both meshes sampled with `samples` points (seeds `seed` and `seed + 1`). Throws when a mesh has no area.
double mesh_chamfer_distance(const TriangleMesh& a, const TriangleMesh& b, int samples, uint64_t seed);

}  // namespace sfa::infer
