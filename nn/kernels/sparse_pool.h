// 2×2×2 max pool of a sparse tensor over its downsampling map (nn/kernel_map.h): each coarse row takes, per
// channel, the maximum over its active children (inactive children do not count, so a window of negative values
// stays negative). Taps are visited in order and a later tap wins only when strictly larger, i.e. the first
// maximum in the dense window order wins, as nn::max_pool3d; on a fully active grid the two agree exactly.
#pragma once
#include <cstdint>

#include "nn/kernel_map.h"

namespace sfa::nn::kernels {

// y [coarse, C], argmax [coarse, C] = the fine row that won.
template <class T>
void sparse_max_pool_forward(const KernelMap& down, const T* x, int64_t C, T* y, int64_t* argmax);
// gx [fine, C] (fully written): gy routed to the winners; every fine row is in one window, so no collisions.
template <class T>
void sparse_max_pool_backward(const KernelMap& down, const T* gy, const int64_t* argmax, int64_t C, T* gx);

}  // namespace sfa::nn::kernels
