// Normalisation kernels on raw buffers (BatchNorm, LayerNorm, GroupNorm), forward and backward, PyTorch semantics.
// Statistics and reductions accumulate in double, in a fixed order (batch index, then position), so results do
// not depend on the thread count. gamma/beta may be null (no affine transform: gamma = 1, beta = 0); the matching
// gradient outputs are then ignored (may be null too).
#pragma once
#include <cstdint>

namespace sfa::nn::kernels {

// ---- BatchNorm over x viewed as [N, C, S] (S = 1 for BatchNorm1d on [N, C], S = D*H*W for BatchNorm3d) ----

// Per-channel batch mean and biased variance over N*S values.
template <typename T>
void batch_norm_stats(int64_t N, int64_t C, int64_t S, const T* x, T* mean, T* var);
// y = (x - mean) * invstd * gamma + beta, with invstd per channel (from batch stats in training, running stats in
// eval).
template <typename T>
void batch_norm_apply(int64_t N, int64_t C, int64_t S, const T* x, const T* mean, const T* invstd, const T* gamma,
                      const T* beta, T* y);
// Gradients of batch_norm_apply. batch_stats = true: mean/invstd were computed from this x (training), so their
// dependence on x is included; false: they are constants (eval). Overwrites gx, ggamma, gbeta.
template <typename T>
void batch_norm_backward(int64_t N, int64_t C, int64_t S, const T* x, const T* gy, const T* mean, const T* invstd,
                         const T* gamma, bool batch_stats, T* gx, T* ggamma, T* gbeta);
// running = (1 - momentum) * running + momentum * batch, with the unbiased batch variance (count / (count - 1)).
template <typename T>
void batch_norm_update_running(int64_t C, int64_t count, const T* mean, const T* var, double momentum,
                               T* running_mean, T* running_var);

// ---- LayerNorm over the last D values of x viewed as [M, D]; gamma, beta [D]; mean, invstd [M] ----
template <typename T>
void layer_norm_forward(int64_t M, int64_t D, const T* x, const T* gamma, const T* beta, double eps, T* y, T* mean,
                        T* invstd);
template <typename T>
void layer_norm_backward(int64_t M, int64_t D, const T* x, const T* gy, const T* mean, const T* invstd,
                         const T* gamma, T* gx, T* ggamma, T* gbeta);

// ---- GroupNorm over x viewed as [N, C, S] with G groups of C/G channels; gamma, beta [C]; mean, invstd [N*G] ----
template <typename T>
void group_norm_forward(int64_t N, int64_t C, int64_t S, int64_t G, const T* x, const T* gamma, const T* beta,
                        double eps, T* y, T* mean, T* invstd);
template <typename T>
void group_norm_backward(int64_t N, int64_t C, int64_t S, int64_t G, const T* x, const T* gy, const T* mean,
                         const T* invstd, const T* gamma, T* gx, T* ggamma, T* gbeta);

}  // namespace sfa::nn::kernels
