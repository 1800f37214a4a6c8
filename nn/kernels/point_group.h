// Neighbourhood gathers on raw arrays: an index idx [n, k] names, for each of n centres, k rows of a source
// [m, C]. Forward kernels gather; backward kernels scatter-add through a ReverseIndex, so every source row is
// summed by one thread in a fixed order (deterministic, no atomics).
#pragma once
#include <cstdint>
#include <vector>

namespace sfa::nn::kernels {

// CSR inverse of idx: for source row r, the flat positions p = i*k + j with idx[p] == r are
// entries[offsets[r] .. offsets[r+1]), in increasing order.
struct ReverseIndex {
  std::vector<int64_t> offsets;  // [m + 1]
  std::vector<int64_t> entries;  // [n * k]
};
// Throws std::out_of_range naming the first index outside [0, m).
ReverseIndex build_reverse_index(const int64_t* idx, int64_t n, int64_t k, int64_t m);

// out[i, j, :] = src[idx[i, j], :]          (src [m, C], out [n, k, C])
template <typename T>
void group_forward(const T* src, int64_t C, const int64_t* idx, int64_t n, int64_t k, T* out);
// grad_src[r, :] = sum over (i, j) with idx[i, j] == r of grad_out[i, j, :]   (overwrites grad_src [m, C])
template <typename T>
void group_backward(const T* grad_out, int64_t C, const ReverseIndex& rev, int64_t m, T* grad_src);

// out[i, j, :] = xyz[idx[i, j], :] - centre[i, :]   (xyz [m, 3], centre [n, 3], out [n, k, 3])
template <typename T>
void relative_xyz_forward(const T* xyz, const T* centre, const int64_t* idx, int64_t n, int64_t k, T* out);

// Vector-attention relation: out[i, j, :] = key[idx[i, j], :] - query[i, :] + pos[i, j, :]
// (key [m, C], query [n, C], pos [n, k, C] or null).
template <typename T>
void grouped_subtract_forward(const T* key, const T* query, const T* pos, int64_t C, const int64_t* idx,
                              int64_t n, int64_t k, T* out);
// grad_query[i, :] = -sum_j grad_out[i, j, :]; grad_key by scatter-add; grad_pos is grad_out itself.
template <typename T>
void grouped_subtract_backward(const T* grad_out, int64_t C, const ReverseIndex& rev, int64_t n, int64_t k,
                               int64_t m, T* grad_key, T* grad_query);

// Max over the k neighbours: out[i, c] = max_j x[i, j, c]; argmax[i, c] = the first j reaching it.
template <typename T>
void neighbour_max_forward(const T* x, int64_t n, int64_t k, int64_t C, T* out, int32_t* argmax);
// grad_x[i, argmax[i, c], c] = grad_out[i, c], zero elsewhere (overwrites grad_x [n, k, C]).
template <typename T>
void neighbour_max_backward(const T* grad_out, const int32_t* argmax, int64_t n, int64_t k, int64_t C, T* grad_x);

}  // namespace sfa::nn::kernels
