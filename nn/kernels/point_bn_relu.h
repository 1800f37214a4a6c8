// BatchNorm over the rows of x [N, C] (per channel, PyTorch semantics) with an optional ReLU fused in: the
// Point Transformer applies BN -> ReLU to [n * k, C] neighbour rows, where a channel-strided BatchNorm and a
// separate ReLU would each stream (and allocate) the whole tensor again. Row blocks of kRowBlock rows are
// reduced in T and their totals combined in double in block order, so results do not depend on the thread count.
#pragma once
#include <cstdint>

namespace sfa::nn::kernels {

constexpr int64_t kRowBlock = 512;

// Batch mean and biased variance per channel (two passes: mean, then centred squares).
template <typename T>
void row_batch_stats(const T* x, int64_t N, int64_t C, T* mean, T* var);

// y = [relu]((x - mean) * invstd * gamma + beta); gamma/beta may be null (1 / 0).
template <typename T>
void row_bn_apply(const T* x, int64_t N, int64_t C, const T* mean, const T* invstd, const T* gamma, const T* beta,
                  bool relu, T* y);

// Gradients from gy through the ReLU (mask y > 0, when relu) and the normalisation. batch_stats: mean/invstd came
// from this x (training) and their dependence on x is included; otherwise they are constants (eval).
// Writes gx [N, C] (may be null), ggamma and gbeta [C] (may be null).
template <typename T>
void row_bn_backward(const T* x, const T* y, const T* gy, int64_t N, int64_t C, const T* mean, const T* invstd,
                     const T* gamma, bool relu, bool batch_stats, T* gx, T* ggamma, T* gbeta);

}  // namespace sfa::nn::kernels
