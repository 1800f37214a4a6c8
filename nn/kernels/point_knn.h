// k-nearest-neighbour query and farthest point sampling on raw xyz arrays ([n, 3] row-major).
// Plain functions templated on the scalar (float for the product, double for finite-difference tests).
#pragma once
#include <cstdint>

namespace sfa::nn::kernels {

// For every query point, the k nearest reference points (Euclidean), sorted by distance, ties broken by the
// lower reference index; a query that is also a reference point finds itself first (distance 0).
// Blocked brute force: at n = 2048 it beats PCL's KdTreeFLANN (figures in nn/README.md, `bench_pt --knn`).
// idx: [n_query, k] indices into ref; dist: [n_query, k] Euclidean distances (may be null).
// Throws std::invalid_argument unless 1 <= k <= n_ref.
template <typename T>
void knn_query(const T* ref, int64_t n_ref, const T* query, int64_t n_query, int k, int64_t* idx, T* dist);

// Farthest point sampling of m of the n points: starts at point 0, then repeatedly takes the point whose
// squared distance to the chosen set is largest (ties: lower index), as pointops' furthestsampling does.
// Throws std::invalid_argument unless 1 <= m <= n.
template <typename T>
void farthest_point_sampling(const T* xyz, int64_t n, int64_t m, int64_t* idx);

}  // namespace sfa::nn::kernels
