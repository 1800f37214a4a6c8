#include "nn/kernels/sparse_conv.h"

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <type_traits>
#include <vector>

#include "nn/kernels/scratch.h"
#include "nn/kernels/sparse_gemm.h"
#include "tensor/gemm.h"
#include "tensor/parallel.h"

namespace sfa::nn::kernels {

namespace {

struct SparseConvScratch {};

// Products on the calling thread: the kernels below parallelise over row blocks or taps themselves (one OpenMP
// region per call instead of one per tap and product). Per element the serial and threaded GEMMs sum over k in
// the same order (tensor/gemm.h), so this changes no result.
void gemm_serial(bool ta, bool tb, int64_t M, int64_t N, int64_t K, const float* A, int64_t lda, const float* B,
                 int64_t ldb, float* C, int64_t ldc, bool acc) {
  gemm_f32_serial(ta, tb, M, N, K, A, lda, B, ldb, C, ldc, acc);
}
void gemm_serial(bool ta, bool tb, int64_t M, int64_t N, int64_t K, const double* A, int64_t lda, const double* B,
                 int64_t ldb, double* C, int64_t ldc, bool acc) {
  gemm_f64(ta, tb, M, N, K, A, lda, B, ldb, C, ldc, acc);  // Eigen runs serially inside a parallel region
}

// gw [ci, co] = xᵀ · gy over n rows, on the GEMM's own threads.
void gemm_threaded(int64_t ci, int64_t co, int64_t n, const float* x, const float* gy, float* gw) {
  gemm_f32(true, false, ci, co, n, x, ci, gy, co, gw, co, false);
}
void gemm_threaded(int64_t ci, int64_t co, int64_t n, const double* x, const double* gy, double* gw) {
  gemm_f64(true, false, ci, co, n, x, ci, gy, co, gw, co, false);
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

// Target rows per task of the forward / input-gradient kernels: large enough for the GEMM's register tiles and to
// pay for the per-tap binary searches, small enough to balance two threads on a few thousand sites.
constexpr int64_t kRowBlock = 256;

// Threads for `flops` of work in `tasks` independent pieces (1 below ~2 MFLOP: waking threads costs more).
int threads_for(double flops, int64_t tasks) {
  if (omp_in_parallel() || flops < 2e6 || tasks < 2) return 1;
  return static_cast<int>(std::min<int64_t>(omp_get_max_threads(), tasks));
}

// out[dst] = Σ_t scatter(gather(in, src) · op(W_t)), op = identity ([taps, Ci, Co] read as Ci×Co) or transpose.
// Parallel over blocks of target rows: inside a tap the pairs are sorted by target row (nn/kernel_map.h), so a
// block's pairs of tap t are one contiguous run. Each target row is written by one task, taps added in tap order
// after the identity tap's product, exactly as a tap-by-tap pass over all rows: bit-identical for any thread
// count and to that pass. float with AVX-512 and Ci ≤ one GEMM k-block: the fused kernels (sparse_gemm.h) read
// the source rows and add into the target rows directly, with the same sums.
template <class T>
void gather_gemm_scatter(const KernelMap& m, const int32_t* src, const int32_t* dst, int64_t dst_rows, const T* in,
                         int64_t ci, const T* w, bool trans_w, int64_t co, T* out) {
  const int64_t wstride = ci * co;
  const int64_t blocks = (dst_rows + kRowBlock - 1) / kRowBlock;
  const double flops = 2.0 * static_cast<double>(m.begin[m.taps]) * static_cast<double>(ci * co);
  const int threads = threads_for(flops, blocks);
  constexpr bool is_float = std::is_same_v<T, float>;
  const bool fused = is_float && sparse_gemm_fused() && ci <= kSparseGemmBlockK;
  std::vector<float> packed;  // every tap's W_t packed once, shared by the threads
  const int64_t pstride = sparse_packed_weight_floats(ci, co);
  if (fused) {
    packed.resize(static_cast<size_t>(m.taps * pstride));
    for (int64_t t = 0; t < m.taps; ++t)
      if (t == m.identity_tap || m.pairs(t) > 0)
        sparse_pack_weight(reinterpret_cast<const float*>(w) + t * wstride, trans_w, ci, co, packed.data() + t * pstride);
  }
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    T* a = fused ? nullptr : thread_buffer<SparseConvScratch, T, 2>(static_cast<size_t>(kRowBlock * ci), 0);
    T* b = fused ? nullptr : thread_buffer<SparseConvScratch, T, 2>(static_cast<size_t>(kRowBlock * co), 1);
#pragma omp for schedule(dynamic, 1)
    for (int64_t blk = 0; blk < blocks; ++blk) {
      const int64_t r0 = blk * kRowBlock, r1 = std::min(dst_rows, r0 + kRowBlock);
      if (m.identity_tap >= 0) {
        if constexpr (is_float) {
          if (fused) {
            sparse_gather_gemm(r1 - r0, co, ci, in + r0 * ci, nullptr, ci, packed.data() + m.identity_tap * pstride,
                               out + r0 * co, nullptr, co, false);
          }
        }
        if (!fused)
          gemm_serial(false, trans_w, r1 - r0, co, ci, in + r0 * ci, ci, w + m.identity_tap * wstride,
                      trans_w ? ci : co, out + r0 * co, co, false);
      } else {
        std::fill(out + r0 * co, out + r1 * co, T(0));
      }
      for (int64_t t = 0; t < m.taps; ++t) {
        if (t == m.identity_tap) continue;
        const int32_t* d0 = dst + m.begin[t];
        const int32_t* d1 = dst + m.begin[t + 1];
        const int32_t* lo = std::lower_bound(d0, d1, static_cast<int32_t>(r0));
        const int32_t* hi = std::lower_bound(lo, d1, static_cast<int32_t>(r1));
        const int64_t n = hi - lo, p0 = m.begin[t] + (lo - d0);
        if (n == 0) continue;
        if constexpr (is_float) {
          if (fused) {
            sparse_gather_gemm(n, co, ci, in, src + p0, ci, packed.data() + t * pstride, out, lo, co, true);
            continue;
          }
        }
        for (int64_t p = 0; p < n; ++p)
          std::memcpy(a + p * ci, in + static_cast<int64_t>(src[p0 + p]) * ci, sizeof(T) * static_cast<size_t>(ci));
        gemm_serial(false, trans_w, n, co, ci, a, ci, w + t * wstride, trans_w ? ci : co, b, co, false);
        for (int64_t p = 0; p < n; ++p) {
          T* o = out + static_cast<int64_t>(lo[p]) * co;
          const T* s = b + p * co;
          for (int64_t c = 0; c < co; ++c) o[c] += s[c];
        }
      }
    }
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

// gw_t = gather(x)ᵀ · gather(gy), one task per tap (each tap's product on one thread, whole; the serial GEMM sums
// over the pairs in the order the threaded one does). A map of one tap (the 1×1×1 head) runs its product threaded.
template <class T>
void sparse_conv_backward_weight(const KernelMap& m, bool transposed, const T* x, const T* gy, int64_t cin,
                                 int64_t cout, T* gw, T* gb) {
  const Sides s = sides(m, transposed);
  const double flops = 2.0 * static_cast<double>(m.begin[m.taps]) * static_cast<double>(cin * cout);
  const int threads = threads_for(flops, m.taps);
  if (m.taps == 1 && m.identity_tap == 0) {  // 1×1×1: one product over all rows, threaded inside the GEMM
    gemm_threaded(cin, cout, m.pairs(0), x, gy, gw);
  } else {
    int64_t nmax = 0;
    for (int64_t t = 0; t < m.taps; ++t) nmax = std::max(nmax, m.pairs(t));
#pragma omp parallel num_threads(threads) if (threads > 1)
    {
      const bool gathers = !(std::is_same_v<T, float> && sparse_gemm_fused());
      T* a = gathers ? thread_buffer<SparseConvScratch, T, 2>(static_cast<size_t>(nmax * cin), 0) : nullptr;
      T* b = gathers ? thread_buffer<SparseConvScratch, T, 2>(static_cast<size_t>(nmax * cout), 1) : nullptr;
#pragma omp for schedule(dynamic, 1)
      for (int64_t t = 0; t < m.taps; ++t) {
        const int64_t n = m.pairs(t);
        T* gwt = gw + t * cin * cout;
        if (n == 0) {
          std::fill(gwt, gwt + cin * cout, T(0));
        } else if constexpr (std::is_same_v<T, float> && sparse_gemm_fused()) {
          // (the identity tap's pairs are (r, r) in row order: the same sum as the product on the features)
          sparse_gathered_outer(n, cin, cout, x, s.src + m.begin[t], cin, gy, s.dst + m.begin[t], cout, gwt);
        } else if (t == m.identity_tap) {
          gemm_serial(true, false, cin, cout, n, x, cin, gy, cout, gwt, cout, false);
        } else {
          const int32_t* sr = s.src + m.begin[t];
          const int32_t* dr = s.dst + m.begin[t];
          for (int64_t p = 0; p < n; ++p) {
            std::memcpy(a + p * cin, x + static_cast<int64_t>(sr[p]) * cin, sizeof(T) * static_cast<size_t>(cin));
            std::memcpy(b + p * cout, gy + static_cast<int64_t>(dr[p]) * cout, sizeof(T) * static_cast<size_t>(cout));
          }
          gemm_serial(true, false, cin, cout, n, a, cin, b, cout, gwt, cout, false);
        }
      }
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
