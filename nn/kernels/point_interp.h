// k-NN inverse-distance interpolation (TransitionUp): features of a coarse cloud carried to a fine cloud.
// As pointops.interpolation: w_ij = (1 / (d_ij + 1e-8)) / sum_j' 1 / (d_ij' + 1e-8) over the k = 3 nearest
// coarse points (Euclidean d). Positions are data, not parameters: gradients reach the coarse features only.
#pragma once
#include <cstdint>

#include "nn/kernels/point_group.h"

namespace sfa::nn::kernels {

// weight [n, k] from the neighbour distances dist [n, k].
template <typename T>
void interpolation_weights(const T* dist, int64_t n, int64_t k, T* weight);

// out[i, :] = sum_j weight[i, j] * feat[idx[i, j], :]   (feat [m, C], out [n, C])
template <typename T>
void interpolate_forward(const T* feat, int64_t C, const int64_t* idx, const T* weight, int64_t n, int64_t k,
                         T* out);
// grad_feat[r, :] = sum over idx[i, j] == r of weight[i, j] * grad_out[i, :]   (overwrites grad_feat [m, C])
template <typename T>
void interpolate_backward(const T* grad_out, int64_t C, const T* weight, const ReverseIndex& rev, int64_t k,
                          int64_t m, T* grad_feat);

}  // namespace sfa::nn::kernels
