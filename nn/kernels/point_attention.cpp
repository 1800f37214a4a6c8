#include "nn/kernels/point_attention.h"
#include "nn/kernels/point_parallel.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sfa::nn::kernels {

template <typename T>
void attention_aggregate_forward(const T* value, const T* pos, const T* logits, const int64_t* idx, int64_t n,
                                 int64_t k, int64_t C, int64_t Cw, T* out, T* attention) {
  const int64_t s = C / Cw;
#pragma omp parallel if (n * k * C >= kParallelWork)
  {
    std::vector<T> mx(Cw), sum(Cw);
#pragma omp for schedule(static)
    for (int64_t i = 0; i < n; ++i) {
      const T* l = logits + i * k * Cw;
      T* a = attention + i * k * Cw;
      std::copy_n(l, Cw, mx.data());
      for (int64_t j = 1; j < k; ++j)
        for (int64_t b = 0; b < Cw; ++b) mx[b] = std::max(mx[b], l[j * Cw + b]);
      std::fill(sum.begin(), sum.end(), T(0));
      for (int64_t j = 0; j < k; ++j)
        for (int64_t b = 0; b < Cw; ++b) {
          const T e = std::exp(l[j * Cw + b] - mx[b]);
          a[j * Cw + b] = e;
          sum[b] += e;
        }
      for (int64_t b = 0; b < Cw; ++b) sum[b] = T(1) / sum[b];
      for (int64_t j = 0; j < k; ++j)
        for (int64_t b = 0; b < Cw; ++b) a[j * Cw + b] *= sum[b];

      T* o = out + i * C;
      std::fill_n(o, C, T(0));
      for (int64_t j = 0; j < k; ++j) {
        const T* v = value + idx[i * k + j] * C;
        const T* p = pos + (i * k + j) * C;
        const T* aj = a + j * Cw;
        for (int64_t g = 0; g < s; ++g)
          for (int64_t b = 0; b < Cw; ++b) {
            const int64_t c = g * Cw + b;
            o[c] += (v[c] + p[c]) * aj[b];
          }
      }
    }
  }
}

template <typename T>
void attention_aggregate_backward(const T* grad_out, const T* value, const T* pos, const T* attention,
                                  const int64_t* idx, const ReverseIndex& rev, int64_t n, int64_t k, int64_t C,
                                  int64_t Cw, int64_t m, T* grad_value, T* grad_pos, T* grad_logits) {
  const int64_t s = C / Cw;
#pragma omp parallel if (n * k * C >= kParallelWork)
  {
    std::vector<T> ga(k * Cw), dot(Cw);
#pragma omp for schedule(static)
    for (int64_t i = 0; i < n; ++i) {
      const T* go = grad_out + i * C;
      const T* a = attention + i * k * Cw;
      if (grad_pos)
        for (int64_t j = 0; j < k; ++j) {
          T* gp = grad_pos + (i * k + j) * C;
          const T* aj = a + j * Cw;
          for (int64_t g = 0; g < s; ++g)
            for (int64_t b = 0; b < Cw; ++b) gp[g * Cw + b] = go[g * Cw + b] * aj[b];
        }
      if (grad_logits) {
        // dL/dA[j, b] = sum_g grad_out[g Cw + b] * (value + pos)[j, g Cw + b]
        std::fill(ga.begin(), ga.end(), T(0));
        for (int64_t j = 0; j < k; ++j) {
          const T* v = value + idx[i * k + j] * C;
          const T* p = pos + (i * k + j) * C;
          T* gaj = ga.data() + j * Cw;
          for (int64_t g = 0; g < s; ++g)
            for (int64_t b = 0; b < Cw; ++b) {
              const int64_t c = g * Cw + b;
              gaj[b] += go[c] * (v[c] + p[c]);
            }
        }
        std::fill(dot.begin(), dot.end(), T(0));
        for (int64_t j = 0; j < k; ++j)
          for (int64_t b = 0; b < Cw; ++b) dot[b] += a[j * Cw + b] * ga[j * Cw + b];
        T* gl = grad_logits + i * k * Cw;
        for (int64_t j = 0; j < k; ++j)
          for (int64_t b = 0; b < Cw; ++b) gl[j * Cw + b] = a[j * Cw + b] * (ga[j * Cw + b] - dot[b]);
      }
    }
  }
  // value[idx[i, j]] enters exactly like pos[i, j], so its gradient is grad_pos gathered back to the rows.
  if (grad_value) group_backward(grad_pos, C, rev, m, grad_value);
}

#define SFA_INSTANTIATE(T)                                                                                    \
  template void attention_aggregate_forward<T>(const T*, const T*, const T*, const int64_t*, int64_t, int64_t, \
                                               int64_t, int64_t, T*, T*);                                     \
  template void attention_aggregate_backward<T>(const T*, const T*, const T*, const T*, const int64_t*,       \
                                                const ReverseIndex&, int64_t, int64_t, int64_t, int64_t,      \
                                                int64_t, T*, T*, T*);
SFA_INSTANTIATE(float)
SFA_INSTANTIATE(double)
#undef SFA_INSTANTIATE

}  // namespace sfa::nn::kernels
