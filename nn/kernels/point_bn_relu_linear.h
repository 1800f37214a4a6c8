// The first stage of the Point Transformer's weight encoding, BN(C) -> ReLU -> Linear(C, M) over the n * k
// relation rows, as one kernel pair: the [n * k, C] normalised-and-rectified rows are never stored (the forward
// writes only the [n * k, M] output, M = C / share_planes; the backward recomputes each row from x). Saves two
// [n * k, C] tensors and their passes per layer. Statistics as point_bn_relu.h; W [M, C] in PyTorch layout.
#pragma once
#include <cstdint>

namespace sfa::nn::kernels {

// y[r, :] = bias + W relu((x[r, :] - mean) * invstd * gamma + beta)   (x [N, C], y [N, M]; bias may be null)
template <typename T>
void bn_relu_linear_forward(const T* x, int64_t N, int64_t C, const T* mean, const T* invstd, const T* gamma,
                            const T* beta, const T* W, const T* bias, int64_t M, T* y);

// From gy [N, M]: gx [N, C] (may be null), ggamma, gbeta [C], gW [M, C], gbias [M] (may be null). batch_stats as
// in row_bn_backward (training: mean/invstd depend on x).
template <typename T>
void bn_relu_linear_backward(const T* x, const T* gy, int64_t N, int64_t C, const T* mean, const T* invstd,
                             const T* gamma, const T* beta, const T* W, int64_t M, bool batch_stats, T* gx,
                             T* ggamma, T* gbeta, T* gW, T* gbias);

}  // namespace sfa::nn::kernels
