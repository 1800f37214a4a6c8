#include "nn/kernels/point_group.h"
#include "nn/kernels/point_parallel.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sfa::nn::kernels {

ReverseIndex build_reverse_index(const int64_t* idx, int64_t n, int64_t k, int64_t m) {
  ReverseIndex rev;
  rev.offsets.assign(m + 1, 0);
  const int64_t total = n * k;
  for (int64_t p = 0; p < total; ++p) {
    const int64_t r = idx[p];
    if (r < 0 || r >= m)
      throw std::out_of_range("neighbour index " + std::to_string(r) + " at position " + std::to_string(p) +
                              " is outside [0, " + std::to_string(m) + ")");
    ++rev.offsets[r + 1];
  }
  for (int64_t r = 0; r < m; ++r) rev.offsets[r + 1] += rev.offsets[r];
  rev.entries.resize(total);
  std::vector<int64_t> cursor(rev.offsets.begin(), rev.offsets.end() - 1);
  for (int64_t p = 0; p < total; ++p) rev.entries[cursor[idx[p]]++] = p;  // counting sort keeps p increasing
  return rev;
}

template <typename T>
void group_forward(const T* src, int64_t C, const int64_t* idx, int64_t n, int64_t k, T* out) {
#pragma omp parallel for schedule(static) if (n * k * C >= kParallelWork)
  for (int64_t p = 0; p < n * k; ++p) std::copy_n(src + idx[p] * C, C, out + p * C);
}

template <typename T>
void group_backward(const T* grad_out, int64_t C, const ReverseIndex& rev, int64_t m, T* grad_src) {
#pragma omp parallel for schedule(static) if (int64_t(rev.entries.size()) * C >= kParallelWork)
  for (int64_t r = 0; r < m; ++r) {
    T* g = grad_src + r * C;
    std::fill_n(g, C, T(0));
    for (int64_t e = rev.offsets[r]; e < rev.offsets[r + 1]; ++e) {
      const T* go = grad_out + rev.entries[e] * C;
      for (int64_t c = 0; c < C; ++c) g[c] += go[c];
    }
  }
}

template <typename T>
void relative_xyz_forward(const T* xyz, const T* centre, const int64_t* idx, int64_t n, int64_t k, T* out) {
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = 0; j < k; ++j) {
      const T* s = xyz + 3 * idx[i * k + j];
      T* o = out + 3 * (i * k + j);
      for (int d = 0; d < 3; ++d) o[d] = s[d] - centre[3 * i + d];
    }
}

template <typename T>
void grouped_subtract_forward(const T* key, const T* query, const T* pos, int64_t C, const int64_t* idx,
                              int64_t n, int64_t k, T* out) {
#pragma omp parallel for schedule(static) if (n * k * C >= kParallelWork)
  for (int64_t i = 0; i < n; ++i) {
    const T* q = query + i * C;
    for (int64_t j = 0; j < k; ++j) {
      const int64_t p = i * k + j;
      const T* kk = key + idx[p] * C;
      T* o = out + p * C;
      if (pos) {
        const T* ps = pos + p * C;
        for (int64_t c = 0; c < C; ++c) o[c] = kk[c] - q[c] + ps[c];
      } else {
        for (int64_t c = 0; c < C; ++c) o[c] = kk[c] - q[c];
      }
    }
  }
}

template <typename T>
void grouped_subtract_backward(const T* grad_out, int64_t C, const ReverseIndex& rev, int64_t n, int64_t k,
                               int64_t m, T* grad_key, T* grad_query) {
  if (grad_key) group_backward(grad_out, C, rev, m, grad_key);
  if (grad_query) {
#pragma omp parallel for schedule(static) if (n * k * C >= kParallelWork)
    for (int64_t i = 0; i < n; ++i) {
      T* g = grad_query + i * C;
      std::fill_n(g, C, T(0));
      for (int64_t j = 0; j < k; ++j) {
        const T* go = grad_out + (i * k + j) * C;
        for (int64_t c = 0; c < C; ++c) g[c] -= go[c];
      }
    }
  }
}

template <typename T>
void neighbour_max_forward(const T* x, int64_t n, int64_t k, int64_t C, T* out, int32_t* argmax) {
#pragma omp parallel for schedule(static) if (n * k * C >= kParallelWork)
  for (int64_t i = 0; i < n; ++i) {
    T* o = out + i * C;
    int32_t* a = argmax + i * C;
    std::copy_n(x + i * k * C, C, o);
    std::fill_n(a, C, 0);
    for (int64_t j = 1; j < k; ++j) {
      const T* xj = x + (i * k + j) * C;
      for (int64_t c = 0; c < C; ++c)
        if (xj[c] > o[c]) {
          o[c] = xj[c];
          a[c] = int32_t(j);
        }
    }
  }
}

template <typename T>
void neighbour_max_backward(const T* grad_out, const int32_t* argmax, int64_t n, int64_t k, int64_t C, T* grad_x) {
#pragma omp parallel for schedule(static) if (n * k * C >= kParallelWork)
  for (int64_t i = 0; i < n; ++i) {
    std::fill_n(grad_x + i * k * C, k * C, T(0));
    for (int64_t c = 0; c < C; ++c) grad_x[(i * k + argmax[i * C + c]) * C + c] = grad_out[i * C + c];
  }
}

#define SFA_INSTANTIATE(T)                                                                                     \
  template void group_forward<T>(const T*, int64_t, const int64_t*, int64_t, int64_t, T*);                    \
  template void group_backward<T>(const T*, int64_t, const ReverseIndex&, int64_t, T*);                       \
  template void relative_xyz_forward<T>(const T*, const T*, const int64_t*, int64_t, int64_t, T*);            \
  template void grouped_subtract_forward<T>(const T*, const T*, const T*, int64_t, const int64_t*, int64_t,   \
                                            int64_t, T*);                                                     \
  template void grouped_subtract_backward<T>(const T*, int64_t, const ReverseIndex&, int64_t, int64_t,        \
                                             int64_t, T*, T*);                                                \
  template void neighbour_max_forward<T>(const T*, int64_t, int64_t, int64_t, T*, int32_t*);                  \
  template void neighbour_max_backward<T>(const T*, const int32_t*, int64_t, int64_t, int64_t, T*);
SFA_INSTANTIATE(float)
SFA_INSTANTIATE(double)
#undef SFA_INSTANTIATE

}  // namespace sfa::nn::kernels
