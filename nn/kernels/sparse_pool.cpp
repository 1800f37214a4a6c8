#include "nn/kernels/sparse_pool.h"

#include <algorithm>

#include "tensor/parallel.h"

namespace sfa::nn::kernels {

template <class T>
void sparse_max_pool_forward(const KernelMap& m, const T* x, int64_t C, T* y, int64_t* argmax) {
  std::fill(argmax, argmax + m.out_rows * C, int64_t(-1));
  for (int64_t t = 0; t < m.taps; ++t) {
    const int64_t b = m.begin[t], n = m.pairs(t);
    parallel_for(n, kGrainSize / std::max<int64_t>(C, 1), [&](int64_t p0, int64_t p1) {
      for (int64_t p = b + p0; p < b + p1; ++p) {
        const int64_t f = m.in[p], o = m.out[p];
        for (int64_t c = 0; c < C; ++c) {
          const T v = x[f * C + c];
          int64_t& a = argmax[o * C + c];
          if (a < 0 || v > y[o * C + c]) y[o * C + c] = v, a = f;
        }
      }
    });
  }
}

template <class T>
void sparse_max_pool_backward(const KernelMap& m, const T* gy, const int64_t* argmax, int64_t C, T* gx) {
  std::fill(gx, gx + m.in_rows * C, T(0));
  parallel_for(m.out_rows, kGrainSize / std::max<int64_t>(C, 1), [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r)
      for (int64_t c = 0; c < C; ++c) gx[argmax[r * C + c] * C + c] += gy[r * C + c];
  });
}

template void sparse_max_pool_forward<float>(const KernelMap&, const float*, int64_t, float*, int64_t*);
template void sparse_max_pool_forward<double>(const KernelMap&, const double*, int64_t, double*, int64_t*);
template void sparse_max_pool_backward<float>(const KernelMap&, const float*, const int64_t*, int64_t, float*);
template void sparse_max_pool_backward<double>(const KernelMap&, const double*, const int64_t*, int64_t, double*);

}  // namespace sfa::nn::kernels
