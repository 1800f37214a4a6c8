#include "nn/kernels/point_posenc.h"
#include "nn/kernels/point_parallel.h"

#include <algorithm>
#include <vector>

#include "nn/kernels/point_bn_relu.h"  // kRowBlock

namespace sfa::nn::kernels {

template <typename T>
void narrow_linear_forward(const T* x, int64_t N, int64_t in, const T* W, const T* bias, int64_t C, T* y) {
  std::vector<T> wt(in * C);  // [in, C]: contiguous over the output channels
  for (int64_t c = 0; c < C; ++c)
    for (int64_t i = 0; i < in; ++i) wt[i * C + c] = W[c * in + i];
  const T* w = wt.data();
#pragma omp parallel for schedule(static) if (N * C >= kParallelWork)
  for (int64_t r = 0; r < N; ++r) {
    T* yr = y + r * C;
    const T* xr = x + r * in;
    if (bias) std::copy_n(bias, C, yr);
    else std::fill_n(yr, C, T(0));
    for (int64_t i = 0; i < in; ++i) {
      const T xi = xr[i];
      const T* wi = w + i * C;
      for (int64_t c = 0; c < C; ++c) yr[c] += xi * wi[c];
    }
  }
}

template <typename T>
void narrow_linear_backward(const T* x, const T* gy, int64_t N, int64_t in, const T* W, int64_t C, T* gx, T* gW,
                            T* gbias) {
  const int64_t blocks = (N + kRowBlock - 1) / kRowBlock;
  const int64_t per = C * (in + 1);  // per block: gW^T [in, C] then gbias [C]
  std::vector<double> part(blocks * per, 0.0);
#pragma omp parallel if (N * C >= kParallelWork)
  {
    std::vector<T> acc(per);
#pragma omp for schedule(static)
    for (int64_t b = 0; b < blocks; ++b) {
      std::fill(acc.begin(), acc.end(), T(0));
      const int64_t r1 = std::min(N, (b + 1) * kRowBlock);
      for (int64_t r = b * kRowBlock; r < r1; ++r) {
        const T* g = gy + r * C;
        const T* xr = x + r * in;
        for (int64_t i = 0; i < in; ++i) {
          T* a = acc.data() + i * C;
          const T xi = xr[i];
          for (int64_t c = 0; c < C; ++c) a[c] += g[c] * xi;
        }
        T* ab = acc.data() + in * C;
        for (int64_t c = 0; c < C; ++c) ab[c] += g[c];
        if (gx)
          for (int64_t i = 0; i < in; ++i) {
            T s = 0;
            for (int64_t c = 0; c < C; ++c) s += g[c] * W[c * in + i];
            gx[r * in + i] = s;
          }
      }
      for (int64_t e = 0; e < per; ++e) part[b * per + e] = acc[e];
    }
  }
  std::vector<double> total(per, 0.0);
  for (int64_t b = 0; b < blocks; ++b)
    for (int64_t e = 0; e < per; ++e) total[e] += part[b * per + e];
  if (gW)
    for (int64_t c = 0; c < C; ++c)
      for (int64_t i = 0; i < in; ++i) gW[c * in + i] = T(total[i * C + c]);
  if (gbias)
    for (int64_t c = 0; c < C; ++c) gbias[c] = T(total[in * C + c]);
}

#define SFA_INSTANTIATE(T)                                                                                      \
  template void narrow_linear_forward<T>(const T*, int64_t, int64_t, const T*, const T*, int64_t, T*);          \
  template void narrow_linear_backward<T>(const T*, const T*, int64_t, int64_t, const T*, int64_t, T*, T*, T*);
SFA_INSTANTIATE(float)
SFA_INSTANTIATE(double)
#undef SFA_INSTANTIATE

}  // namespace sfa::nn::kernels
