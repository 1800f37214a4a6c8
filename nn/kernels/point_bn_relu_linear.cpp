#include "nn/kernels/point_bn_relu_linear.h"

#include <algorithm>
#include <vector>

#include "nn/kernels/point_bn_relu.h"  // kRowBlock
#include "nn/kernels/point_parallel.h"

namespace sfa::nn::kernels {

namespace {

// Per-channel affine of the normalisation: z = x * scale + shift.
template <typename T>
void affine(int64_t C, const T* mean, const T* invstd, const T* gamma, const T* beta, std::vector<T>& scale,
            std::vector<T>& shift) {
  scale.resize(C);
  shift.resize(C);
  for (int64_t c = 0; c < C; ++c) {
    scale[c] = invstd[c] * gamma[c];
    shift[c] = beta[c] - mean[c] * scale[c];
  }
}

}  // namespace

template <typename T>
void bn_relu_linear_forward(const T* x, int64_t N, int64_t C, const T* mean, const T* invstd, const T* gamma,
                            const T* beta, const T* W, const T* bias, int64_t M, T* y) {
  std::vector<T> scale, shift, wt(C * M);  // wt [C, M]: contiguous over the outputs
  affine(C, mean, invstd, gamma, beta, scale, shift);
  for (int64_t m = 0; m < M; ++m)
    for (int64_t c = 0; c < C; ++c) wt[c * M + m] = W[m * C + c];
#pragma omp parallel if (N * C >= kParallelWork)
  {
    std::vector<T> r(C);
#pragma omp for schedule(static)
    for (int64_t row = 0; row < N; ++row) {
      const T* xr = x + row * C;
      for (int64_t c = 0; c < C; ++c) r[c] = std::max(T(0), xr[c] * scale[c] + shift[c]);
      T* yr = y + row * M;
      if (bias) std::copy_n(bias, M, yr);
      else std::fill_n(yr, M, T(0));
      for (int64_t c = 0; c < C; ++c) {
        const T rc = r[c];
        const T* w = wt.data() + c * M;
        for (int64_t m = 0; m < M; ++m) yr[m] += rc * w[m];
      }
    }
  }
}

template <typename T>
void bn_relu_linear_backward(const T* x, const T* gy, int64_t N, int64_t C, const T* mean, const T* invstd,
                             const T* gamma, const T* beta, const T* W, int64_t M, bool batch_stats, T* gx,
                             T* ggamma, T* gbeta, T* gW, T* gbias) {
  std::vector<T> scale, shift;
  affine(C, mean, invstd, gamma, beta, scale, shift);
  // Pass 1, per block: gz = (W^T gy) * [z > 0]; sums of gz and gz * xhat per channel; gW += gy r^T; gbias += gy.
  const int64_t blocks = (N + kRowBlock - 1) / kRowBlock, width = 2 * C + M * C + M;
  std::vector<double> part(blocks * width, 0.0);
#pragma omp parallel if (N * C >= kParallelWork)
  {
    std::vector<T> acc(width), gr(C);
#pragma omp for schedule(static)
    for (int64_t b = 0; b < blocks; ++b) {
      std::fill(acc.begin(), acc.end(), T(0));
      T* sg = acc.data();
      T* sgx = sg + C;
      T* aw = sgx + C;
      T* ab = aw + M * C;
      const int64_t r1 = std::min(N, (b + 1) * kRowBlock);
      for (int64_t row = b * kRowBlock; row < r1; ++row) {
        const T* xr = x + row * C;
        const T* g = gy + row * M;
        std::fill(gr.begin(), gr.end(), T(0));
        for (int64_t m = 0; m < M; ++m) {
          const T gm = g[m];
          const T* w = W + m * C;
          T* awm = aw + m * C;
          for (int64_t c = 0; c < C; ++c) {
            gr[c] += gm * w[c];
            awm[c] += gm * std::max(T(0), xr[c] * scale[c] + shift[c]);
          }
          ab[m] += gm;
        }
        for (int64_t c = 0; c < C; ++c) {
          const T gz = xr[c] * scale[c] + shift[c] > T(0) ? gr[c] : T(0);
          sg[c] += gz;
          sgx[c] += gz * ((xr[c] - mean[c]) * invstd[c]);
        }
      }
      for (int64_t e = 0; e < width; ++e) part[b * width + e] = acc[e];
    }
  }
  std::vector<double> s(width, 0.0);
  for (int64_t b = 0; b < blocks; ++b)
    for (int64_t e = 0; e < width; ++e) s[e] += part[b * width + e];
  for (int64_t c = 0; c < C; ++c) {
    if (gbeta) gbeta[c] = T(s[c]);
    if (ggamma) ggamma[c] = T(s[C + c]);
  }
  if (gW)
    for (int64_t e = 0; e < M * C; ++e) gW[e] = T(s[2 * C + e]);
  if (gbias)
    for (int64_t m = 0; m < M; ++m) gbias[m] = T(s[2 * C + M * C + m]);
  if (!gx) return;
  // Pass 2: gx = gamma * invstd * (gz - mean(gz) - xhat * mean(gz * xhat)) (eval: without the means).
  std::vector<T> k(C), mg(C), mgx(C);
  for (int64_t c = 0; c < C; ++c) {
    k[c] = scale[c];
    mg[c] = batch_stats ? T(s[c] / double(N)) : T(0);
    mgx[c] = batch_stats ? T(s[C + c] / double(N)) : T(0);
  }
#pragma omp parallel if (N * C >= kParallelWork)
  {
    std::vector<T> gr(C);
#pragma omp for schedule(static)
    for (int64_t row = 0; row < N; ++row) {
      const T* xr = x + row * C;
      const T* g = gy + row * M;
      std::fill(gr.begin(), gr.end(), T(0));
      for (int64_t m = 0; m < M; ++m) {
        const T gm = g[m];
        const T* w = W + m * C;
        for (int64_t c = 0; c < C; ++c) gr[c] += gm * w[c];
      }
      T* gxr = gx + row * C;
      for (int64_t c = 0; c < C; ++c) {
        const T gz = xr[c] * scale[c] + shift[c] > T(0) ? gr[c] : T(0);
        const T xhat = (xr[c] - mean[c]) * invstd[c];
        gxr[c] = k[c] * (gz - mg[c] - xhat * mgx[c]);
      }
    }
  }
}

#define SFA_INSTANTIATE(T)                                                                                       \
  template void bn_relu_linear_forward<T>(const T*, int64_t, int64_t, const T*, const T*, const T*, const T*,    \
                                          const T*, const T*, int64_t, T*);                                      \
  template void bn_relu_linear_backward<T>(const T*, const T*, int64_t, int64_t, const T*, const T*, const T*,   \
                                           const T*, const T*, int64_t, bool, T*, T*, T*, T*, T*);
SFA_INSTANTIATE(float)
SFA_INSTANTIATE(double)
#undef SFA_INSTANTIATE

}  // namespace sfa::nn::kernels
