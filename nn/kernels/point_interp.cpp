#include "nn/kernels/point_interp.h"
#include "nn/kernels/point_parallel.h"

#include <algorithm>

namespace sfa::nn::kernels {

template <typename T>
void interpolation_weights(const T* dist, int64_t n, int64_t k, T* weight) {
  for (int64_t i = 0; i < n; ++i) {
    T norm = 0;
    for (int64_t j = 0; j < k; ++j) {
      weight[i * k + j] = T(1) / (dist[i * k + j] + T(1e-8));
      norm += weight[i * k + j];
    }
    for (int64_t j = 0; j < k; ++j) weight[i * k + j] /= norm;
  }
}

template <typename T>
void interpolate_forward(const T* feat, int64_t C, const int64_t* idx, const T* weight, int64_t n, int64_t k,
                         T* out) {
#pragma omp parallel for schedule(static) if (n * k * C >= kParallelWork)
  for (int64_t i = 0; i < n; ++i) {
    T* o = out + i * C;
    std::fill_n(o, C, T(0));
    for (int64_t j = 0; j < k; ++j) {
      const T w = weight[i * k + j];
      const T* f = feat + idx[i * k + j] * C;
      for (int64_t c = 0; c < C; ++c) o[c] += w * f[c];
    }
  }
}

template <typename T>
void interpolate_backward(const T* grad_out, int64_t C, const T* weight, const ReverseIndex& rev, int64_t k,
                          int64_t m, T* grad_feat) {
#pragma omp parallel for schedule(static) if (int64_t(rev.entries.size()) * C >= kParallelWork)
  for (int64_t r = 0; r < m; ++r) {
    T* g = grad_feat + r * C;
    std::fill_n(g, C, T(0));
    for (int64_t e = rev.offsets[r]; e < rev.offsets[r + 1]; ++e) {
      const int64_t p = rev.entries[e];  // p = i * k + j
      const T w = weight[p];
      const T* go = grad_out + (p / k) * C;
      for (int64_t c = 0; c < C; ++c) g[c] += w * go[c];
    }
  }
}

#define SFA_INSTANTIATE(T)                                                                                   \
  template void interpolation_weights<T>(const T*, int64_t, int64_t, T*);                                   \
  template void interpolate_forward<T>(const T*, int64_t, const int64_t*, const T*, int64_t, int64_t, T*);  \
  template void interpolate_backward<T>(const T*, int64_t, const T*, const ReverseIndex&, int64_t, int64_t, T*);
SFA_INSTANTIATE(float)
SFA_INSTANTIATE(double)
#undef SFA_INSTANTIATE

}  // namespace sfa::nn::kernels
