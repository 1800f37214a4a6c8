#include "nn/kernels/point_bn_relu.h"
#include "nn/kernels/point_parallel.h"

#include <algorithm>
#include <vector>

namespace sfa::nn::kernels {

namespace {

// Per-channel sums over all rows of f's per-row contributions. Each block of kRowBlock rows accumulates in T
// (vectorises at full width), block totals are added in double in block order: deterministic for any thread
// count, and the float rounding stays that of a 512-term sum.
template <typename T, typename F>
std::vector<double> block_sums(int64_t N, int64_t C, int per_channel, F f) {
  const int64_t blocks = (N + kRowBlock - 1) / kRowBlock, width = per_channel * C;
  std::vector<double> part(blocks * width, 0.0);
#pragma omp parallel if (N * width >= kParallelWork)
  {
    std::vector<T> acc(width);
#pragma omp for schedule(static)
    for (int64_t b = 0; b < blocks; ++b) {
      std::fill(acc.begin(), acc.end(), T(0));
      f(b * kRowBlock, std::min(N, (b + 1) * kRowBlock), acc.data());
      for (int64_t e = 0; e < width; ++e) part[b * width + e] = acc[e];
    }
  }
  std::vector<double> total(width, 0.0);
  for (int64_t b = 0; b < blocks; ++b)
    for (int64_t e = 0; e < width; ++e) total[e] += part[b * width + e];
  return total;
}

}  // namespace

template <typename T>
void row_batch_stats(const T* x, int64_t N, int64_t C, T* mean, T* var) {
  const std::vector<double> s = block_sums<T>(N, C, 1, [&](int64_t r0, int64_t r1, T* acc) {
    for (int64_t r = r0; r < r1; ++r)
      for (int64_t c = 0; c < C; ++c) acc[c] += x[r * C + c];
  });
  std::vector<T> m(C);
  for (int64_t c = 0; c < C; ++c) m[c] = T(s[c] / double(N));
  const std::vector<double> q = block_sums<T>(N, C, 1, [&](int64_t r0, int64_t r1, T* acc) {
    for (int64_t r = r0; r < r1; ++r)
      for (int64_t c = 0; c < C; ++c) {
        const T d = x[r * C + c] - m[c];
        acc[c] += d * d;
      }
  });
  for (int64_t c = 0; c < C; ++c) {
    mean[c] = m[c];
    var[c] = T(q[c] / double(N));
  }
}

template <typename T>
void row_bn_apply(const T* x, int64_t N, int64_t C, const T* mean, const T* invstd, const T* gamma, const T* beta,
                  bool relu, T* y) {
  std::vector<T> scale(C), shift(C);
  for (int64_t c = 0; c < C; ++c) {
    scale[c] = invstd[c] * (gamma ? gamma[c] : T(1));
    shift[c] = (beta ? beta[c] : T(0)) - mean[c] * scale[c];
  }
  const T* sc = scale.data();
  const T* sh = shift.data();
#pragma omp parallel for schedule(static) if (N * C >= kParallelWork)
  for (int64_t r = 0; r < N; ++r) {
    const T* xr = x + r * C;
    T* yr = y + r * C;
    if (relu)
      for (int64_t c = 0; c < C; ++c) yr[c] = std::max(T(0), xr[c] * sc[c] + sh[c]);
    else
      for (int64_t c = 0; c < C; ++c) yr[c] = xr[c] * sc[c] + sh[c];
  }
}

template <typename T>
void row_bn_backward(const T* x, const T* y, const T* gy, int64_t N, int64_t C, const T* mean, const T* invstd,
                     const T* gamma, bool relu, bool batch_stats, T* gx, T* ggamma, T* gbeta) {
  // gz = gy * [y > 0]; sums of gz and gz * xhat per channel.
  const std::vector<double> s = block_sums<T>(N, C, 2, [&](int64_t r0, int64_t r1, T* acc) {
    T* sg = acc;
    T* sgx = acc + C;
    for (int64_t r = r0; r < r1; ++r)
      for (int64_t c = 0; c < C; ++c) {
        const int64_t e = r * C + c;
        const T gz = (!relu || y[e] > T(0)) ? gy[e] : T(0);
        sg[c] += gz;
        sgx[c] += gz * ((x[e] - mean[c]) * invstd[c]);
      }
  });
  for (int64_t c = 0; c < C; ++c) {
    if (gbeta) gbeta[c] = T(s[c]);
    if (ggamma) ggamma[c] = T(s[C + c]);
  }
  if (!gx) return;
  // train: gx = gamma * invstd * (gz - mean(gz) - xhat * mean(gz * xhat)); eval: gx = gamma * invstd * gz
  std::vector<T> k(C), mg(C), mgx(C);
  for (int64_t c = 0; c < C; ++c) {
    k[c] = invstd[c] * (gamma ? gamma[c] : T(1));
    mg[c] = batch_stats ? T(s[c] / double(N)) : T(0);
    mgx[c] = batch_stats ? T(s[C + c] / double(N)) : T(0);
  }
#pragma omp parallel for schedule(static) if (N * C >= kParallelWork)
  for (int64_t r = 0; r < N; ++r)
    for (int64_t c = 0; c < C; ++c) {
      const int64_t e = r * C + c;
      const T gz = (!relu || y[e] > T(0)) ? gy[e] : T(0);
      const T xhat = (x[e] - mean[c]) * invstd[c];
      gx[e] = k[c] * (gz - mg[c] - xhat * mgx[c]);
    }
}

#define SFA_INSTANTIATE(T)                                                                                    \
  template void row_batch_stats<T>(const T*, int64_t, int64_t, T*, T*);                                       \
  template void row_bn_apply<T>(const T*, int64_t, int64_t, const T*, const T*, const T*, const T*, bool, T*); \
  template void row_bn_backward<T>(const T*, const T*, const T*, int64_t, int64_t, const T*, const T*,         \
                                   const T*, bool, bool, T*, T*, T*);
SFA_INSTANTIATE(float)
SFA_INSTANTIATE(double)
#undef SFA_INSTANTIATE

}  // namespace sfa::nn::kernels
