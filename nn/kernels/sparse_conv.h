// Gather–GEMM–scatter kernels of sparse convolution over a KernelMap (nn/kernel_map.h), weight [taps, Cin, Cout].
// `transposed` reads the map backwards (sources = the map's output rows, targets = its input rows): the transposed
// conv from a coarse level back to the fine level's sites runs on the downsampling map.
// Per tap: gather the source rows into a [n, Cin] block, one GEMM with W_t, add the [n, Cout] result into the
// target rows. Taps run in a fixed order and inside a tap every target row appears once (parallel over pairs, no
// atomics); the GEMM accumulates in a fixed order: results are bit-identical for any thread count. A tap whose
// pairs are the identity (the submanifold centre) is one GEMM straight on the features, with no gather or scatter.
#pragma once
#include <cstdint>

#include "nn/kernel_map.h"

namespace sfa::nn::kernels {

// y [targets, Cout] = Σ_t scatter(gather(x) · W_t) (+ bias).
template <class T>
void sparse_conv_forward(const KernelMap& m, bool transposed, const T* x, int64_t cin, const T* w, const T* bias,
                         int64_t cout, T* y);
// gx [sources, Cin] = Σ_t scatter(gather(gy) · W_tᵀ).
template <class T>
void sparse_conv_backward_input(const KernelMap& m, bool transposed, const T* gy, int64_t cout, const T* w,
                                int64_t cin, T* gx);
// gw_t = gather(x)ᵀ · gather(gy); gb = Σ_rows gy (summed in double, row order). gb may be null.
template <class T>
void sparse_conv_backward_weight(const KernelMap& m, bool transposed, const T* x, const T* gy, int64_t cin,
                                 int64_t cout, T* gw, T* gb);

}  // namespace sfa::nn::kernels
