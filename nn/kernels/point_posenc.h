// The last Linear of the Point Transformer's position encoding, Linear(3 -> C) applied to all n * k neighbour
// rows: with 3 inputs a GEMM is all overhead (packing for K = 3, a separate bias pass and output), so this is a
// direct kernel for a Linear with few inputs (in <= 8): one pass writes y, one pass over the gradient gives all
// three gradients. Weight in PyTorch layout W [C, in].
#pragma once
#include <cstdint>

namespace sfa::nn::kernels {

constexpr int64_t kMaxNarrowInputs = 8;

// y[r, :] = bias + sum_i x[r, i] * W[:, i]   (x [N, in], y [N, C], bias may be null)
template <typename T>
void narrow_linear_forward(const T* x, int64_t N, int64_t in, const T* W, const T* bias, int64_t C, T* y);

// gx [N, in] = gy W; gW [C, in] = gy^T x; gbias [C] = sum over rows of gy. Null outputs are skipped. Row blocks
// are reduced in double and combined in block order (thread-count independent).
template <typename T>
void narrow_linear_backward(const T* x, const T* gy, int64_t N, int64_t in, const T* W, int64_t C, T* gx, T* gW,
                            T* gbias);

}  // namespace sfa::nn::kernels
