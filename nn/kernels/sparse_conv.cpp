#include "nn/kernels/sparse_conv.h"

#include <algorithm>
#include <cstring>
#include <vector>

#include "nn/kernels/scratch.h"
#include "tensor/gemm.h"
#include "tensor/parallel.h"

namespace sfa::nn::kernels {

namespace {

struct SparseConvScratch {};

void gemm(bool ta, bool tb, int64_t M, int64_t N, int64_t K, const float* A, int64_t lda, const float* B,
          int64_t ldb, float* C, int64_t ldc, bool acc) {
  gemm_f32(ta, tb, M, N, K, A, lda, B, ldb, C, ldc, acc);
}
void gemm(bool ta, bool tb, int64_t M, int64_t N, int64_t K, const double* A, int64_t lda, const double* B,
          int64_t ldb, double* C, int64_t ldc, bool acc) {
  gemm_f64(ta, tb, M, N, K, A, lda, B, ldb, C, ldc, acc);
}

struct Sides {
  const int32_t* src;
  const int32_t* dst;
  int64_t src_rows, dst_rows;
};
Sides sides(const KernelMap& m, bool transposed) {
  if (transposed) return {m.out.data(), m.in.data(), m.out_rows, m.in_rows};
  return {m.in.data(), m.out.data(), m.in_rows, m.out_rows};
}

int64_t max_pairs(const KernelMap& m) {
  int64_t n = 0;
  for (int64_t t = 0; t < m.taps; ++t) n = std::max(n, m.pairs(t));
  return n;
}

template <class T>
void gather_rows(const T* src, int64_t C, const int32_t* rows, int64_t n, T* out) {
  parallel_for(n, kGrainSize / std::max<int64_t>(C, 1), [&](int64_t p0, int64_t p1) {
    for (int64_t p = p0; p < p1; ++p)
      std::memcpy(out + p * C, src + static_cast<int64_t>(rows[p]) * C, sizeof(T) * static_cast<size_t>(C));
  });
}

template <class T>
void scatter_add_rows(const T* in, int64_t C, const int32_t* rows, int64_t n, T* dst) {
  parallel_for(n, kGrainSize / std::max<int64_t>(C, 1), [&](int64_t p0, int64_t p1) {
    for (int64_t p = p0; p < p1; ++p) {
      T* d = dst + static_cast<int64_t>(rows[p]) * C;
      const T* s = in + p * C;
      for (int64_t c = 0; c < C; ++c) d[c] += s[c];
    }
  });
}

// out[dst] = Σ_t scatter(gather(in, src) · op(W_t)), op = identity ([taps, Ci, Co] read as Ci×Co) or transpose.
template <class T>
void gather_gemm_scatter(const KernelMap& m, const int32_t* src, const int32_t* dst, int64_t dst_rows, const T* in,
                         int64_t ci, const T* w, bool trans_w, int64_t co, T* out) {
  const int64_t wstride = ci * co;
  const int64_t nmax = max_pairs(m);
  T* a = thread_buffer<SparseConvScratch, T, 2>(static_cast<size_t>(nmax * ci), 0);
  T* b = thread_buffer<SparseConvScratch, T, 2>(static_cast<size_t>(nmax * co), 1);
  if (m.identity_tap >= 0) {
    gemm(false, trans_w, dst_rows, co, ci, in, ci, w + m.identity_tap * wstride, trans_w ? ci : co, out, co, false);
  } else {
    std::fill(out, out + dst_rows * co, T(0));
  }
  for (int64_t t = 0; t < m.taps; ++t) {
    const int64_t n = m.pairs(t);
    if (t == m.identity_tap || n == 0) continue;
    gather_rows(in, ci, src + m.begin[t], n, a);
    gemm(false, trans_w, n, co, ci, a, ci, w + t * wstride, trans_w ? ci : co, b, co, false);
    scatter_add_rows(b, co, dst + m.begin[t], n, out);
  }
}

}  // namespace

template <class T>
void sparse_conv_forward(const KernelMap& m, bool transposed, const T* x, int64_t cin, const T* w, const T* bias,
                         int64_t cout, T* y) {
  const Sides s = sides(m, transposed);
  gather_gemm_scatter<T>(m, s.src, s.dst, s.dst_rows, x, cin, w, false, cout, y);
  if (!bias) return;
  parallel_for(s.dst_rows, kGrainSize / std::max<int64_t>(cout, 1), [&](int64_t r0, int64_t r1) {
    for (int64_t r = r0; r < r1; ++r)
      for (int64_t c = 0; c < cout; ++c) y[r * cout + c] += bias[c];
  });
}

template <class T>
void sparse_conv_backward_input(const KernelMap& m, bool transposed, const T* gy, int64_t cout, const T* w,
                                int64_t cin, T* gx) {
  const Sides s = sides(m, !transposed);  // the adjoint runs the map the other way
  gather_gemm_scatter<T>(m, s.src, s.dst, s.dst_rows, gy, cout, w, true, cin, gx);
}

template <class T>
void sparse_conv_backward_weight(const KernelMap& m, bool transposed, const T* x, const T* gy, int64_t cin,
                                 int64_t cout, T* gw, T* gb) {
  const Sides s = sides(m, transposed);
  const int64_t nmax = max_pairs(m);
  T* a = thread_buffer<SparseConvScratch, T, 2>(static_cast<size_t>(nmax * cin), 0);
  T* b = thread_buffer<SparseConvScratch, T, 2>(static_cast<size_t>(nmax * cout), 1);
  for (int64_t t = 0; t < m.taps; ++t) {
    const int64_t n = m.pairs(t);
    T* gwt = gw + t * cin * cout;
    if (n == 0) {
      std::fill(gwt, gwt + cin * cout, T(0));
    } else if (t == m.identity_tap) {
      gemm(true, false, cin, cout, n, x, cin, gy, cout, gwt, cout, false);
    } else {
      gather_rows(x, cin, s.src + m.begin[t], n, a);
      gather_rows(gy, cout, s.dst + m.begin[t], n, b);
      gemm(true, false, cin, cout, n, a, cin, b, cout, gwt, cout, false);
    }
  }
  if (!gb) return;
  std::vector<double> acc(static_cast<size_t>(cout), 0.0);
  for (int64_t r = 0; r < s.dst_rows; ++r)
    for (int64_t c = 0; c < cout; ++c) acc[c] += gy[r * cout + c];
  for (int64_t c = 0; c < cout; ++c) gb[c] = static_cast<T>(acc[c]);
}

#define SFA_INSTANTIATE(T)                                                                                   \
  template void sparse_conv_forward<T>(const KernelMap&, bool, const T*, int64_t, const T*, const T*, int64_t, \
                                       T*);                                                                  \
  template void sparse_conv_backward_input<T>(const KernelMap&, bool, const T*, int64_t, const T*, int64_t, T*); \
  template void sparse_conv_backward_weight<T>(const KernelMap&, bool, const T*, const T*, int64_t, int64_t, T*, \
                                               T*);
SFA_INSTANTIATE(float)
SFA_INSTANTIATE(double)
#undef SFA_INSTANTIATE

}  // namespace sfa::nn::kernels
