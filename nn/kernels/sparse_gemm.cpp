#include "nn/kernels/sparse_gemm.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace sfa::nn::kernels {

namespace {

constexpr int64_t MR = 12, NR = 32;  // gemm_f32's register tile: 12 rows × two 16-float vectors

// gemm_f32's k-blocks: ceil(K / 384) blocks of equal depth.
int64_t block_depth(int64_t K) {
  const int64_t blocks = (K + kSparseGemmBlockK - 1) / kSparseGemmBlockK;
  return (K + blocks - 1) / blocks;
}

}  // namespace

int64_t sparse_packed_weight_floats(int64_t K, int64_t N) { return K * ((N + NR - 1) / NR) * NR; }

void sparse_pack_weight(const float* W, bool trans_w, int64_t K, int64_t N, float* packed) {
  const int64_t panels = (N + NR - 1) / NR;
  for (int64_t q = 0; q < panels; ++q)
    for (int64_t k = 0; k < K; ++k) {
      float* d = packed + (q * K + k) * NR;
      for (int64_t c = 0; c < NR; ++c) {
        const int64_t j = q * NR + c;
        d[c] = j < N ? (trans_w ? W[j * K + k] : W[k * N + j]) : 0.f;
      }
    }
}

#if defined(__AVX512F__)

namespace {

__mmask16 lanes(int64_t n) { return n >= 16 ? __mmask16(0xFFFF) : n <= 0 ? __mmask16(0) : __mmask16((1u << n) - 1); }

// Row i < m of a finished tile into row_of(i) (m0 / m1: the columns of its two vectors): the partial sum, plus
// the row's old value when add_old (gemm_f32's epilogue, the same rounding).
template <class RowOf>
inline void store_tile(__m512* c0, __m512* c1, int64_t m, __mmask16 m0, __mmask16 m1, bool add_old, RowOf row_of) {
  for (int64_t i = 0; i < m; ++i) {
    float* row = row_of(i);
    if (add_old) {
      c0[i] = _mm512_add_ps(c0[i], _mm512_maskz_loadu_ps(m0, row));
      c1[i] = _mm512_add_ps(c1[i], _mm512_maskz_loadu_ps(m1, row + 16));
    }
    _mm512_mask_storeu_ps(row, m0, c0[i]);
    _mm512_mask_storeu_ps(row + 16, m1, c1[i]);
  }
}

// Rows a[0..MR) (each at its k-block start) times the panel b (kc × NR) into rows c[0..m) × n columns.
inline void row_kernel(int64_t kc, const float* const* a, const float* __restrict b, float* const* c, bool add_old,
                       int64_t m, int64_t n) {
  __m512 c0[MR], c1[MR];
#pragma GCC unroll 12
  for (int i = 0; i < MR; ++i) c0[i] = _mm512_setzero_ps(), c1[i] = _mm512_setzero_ps();
  for (int64_t k = 0; k < kc; ++k) {
    const __m512 b0 = _mm512_loadu_ps(b + k * NR), b1 = _mm512_loadu_ps(b + k * NR + 16);
#pragma GCC unroll 12
    for (int i = 0; i < MR; ++i) {
      const __m512 ai = _mm512_set1_ps(a[i][k]);
      c0[i] = _mm512_fmadd_ps(ai, b0, c0[i]);
      c1[i] = _mm512_fmadd_ps(ai, b1, c1[i]);
    }
  }
  store_tile(c0, c1, m, lanes(n), lanes(n - 16), add_old, [&](int64_t i) { return c[i]; });
}

}  // namespace

void sparse_gather_gemm(int64_t n, int64_t N, int64_t K, const float* A, const int32_t* arow, int64_t lda,
                        const float* packed, float* C, const int32_t* crow, int64_t ldc, bool accumulate) {
  if (n <= 0 || N <= 0) return;
  if (K <= 0) {
    if (!accumulate)
      for (int64_t p = 0; p < n; ++p) std::fill(C + (crow ? crow[p] : p) * ldc, C + (crow ? crow[p] : p) * ldc + N, 0.f);
    return;
  }
  const int64_t kc_blk = block_depth(K), panels = (N + NR - 1) / NR;
  const float* a[MR];
  float* c[MR];
  for (int64_t pc = 0; pc < K; pc += kc_blk) {
    const int64_t kc = std::min(kc_blk, K - pc);
    const bool add_old = accumulate || pc > 0;
    for (int64_t p = 0; p < n; p += MR) {
      const int64_t m = std::min(MR, n - p);
      for (int64_t i = 0; i < MR; ++i) {
        const int64_t r = p + std::min(i, m - 1);  // rows past the end repeat the last (their results are dropped)
        a[i] = A + (arow ? arow[r] : r) * lda + pc;
      }
      for (int64_t q = 0; q < panels; ++q) {
        for (int64_t i = 0; i < m; ++i) c[i] = C + (crow ? crow[p + i] : p + i) * ldc + q * NR;
        row_kernel(kc, a, packed + (q * K + pc) * NR, c, add_old, m, std::min(NR, N - q * NR));
      }
    }
  }
}

namespace {

// One OR×NR tile of G (channels i0.., columns j0..) over pairs [p0, p0 + kc): an FMA chain from zero per element,
// stored (first k-block) or added to G. `Full`: OR channels from i0 (constant offsets); else m, the last repeated.
// OR = 8, not gemm's 12: the channel counts are multiples of 8 (no idle rows), and the tiling does not change a
// sum (each element is one chain over the pairs in order).
constexpr int64_t OR = 8;
template <bool Full>
inline void outer_tile(int64_t p0, int64_t kc, int64_t i0, int64_t m, int64_t j0, int64_t nn, const float* A,
                       const int32_t* arow, int64_t lda, const float* B, const int32_t* brow, int64_t ldb, float* G,
                       int64_t N, bool add_old) {
  const __mmask16 m0 = lanes(nn), m1 = lanes(nn - 16);
  int64_t col[OR];
  for (int64_t i = 0; i < OR; ++i) col[i] = Full ? i : std::min<int64_t>(i, m - 1);
  __m512 c0[OR], c1[OR];
#pragma GCC unroll 8
  for (int i = 0; i < OR; ++i) c0[i] = _mm512_setzero_ps(), c1[i] = _mm512_setzero_ps();
  for (int64_t p = p0; p < p0 + kc; ++p) {
    const float* b = B + static_cast<int64_t>(brow[p]) * ldb + j0;
    const __m512 b0 = _mm512_maskz_loadu_ps(m0, b), b1 = _mm512_maskz_loadu_ps(m1, b + 16);
    const float* a = A + static_cast<int64_t>(arow[p]) * lda + i0;
#pragma GCC unroll 8
    for (int i = 0; i < OR; ++i) {
      const __m512 ai = _mm512_set1_ps(a[Full ? i : col[i]]);
      c0[i] = _mm512_fmadd_ps(ai, b0, c0[i]);
      c1[i] = _mm512_fmadd_ps(ai, b1, c1[i]);
    }
  }
  store_tile(c0, c1, Full ? OR : m, m0, m1, add_old, [&](int64_t i) { return G + (i0 + i) * N + j0; });
}

}  // namespace

void sparse_gathered_outer(int64_t n, int64_t M, int64_t N, const float* A, const int32_t* arow, int64_t lda,
                           const float* B, const int32_t* brow, int64_t ldb, float* G) {
  if (M <= 0 || N <= 0) return;
  if (n <= 0) {
    std::fill(G, G + M * N, 0.f);
    return;
  }
  const int64_t kc_blk = block_depth(n);
  // k-blocks outermost: every tile of G reads the block's rows while they are in cache.
  for (int64_t pc = 0; pc < n; pc += kc_blk) {
    const int64_t kc = std::min(kc_blk, n - pc);
    for (int64_t i0 = 0; i0 < M; i0 += OR) {
      const int64_t m = std::min(OR, M - i0);
      for (int64_t j0 = 0; j0 < N; j0 += NR) {
        const int64_t nn = std::min(NR, N - j0);
        if (m == OR)
          outer_tile<true>(pc, kc, i0, m, j0, nn, A, arow, lda, B, brow, ldb, G, N, pc > 0);
        else
          outer_tile<false>(pc, kc, i0, m, j0, nn, A, arow, lda, B, brow, ldb, G, N, pc > 0);
      }
    }
  }
}

#else

void sparse_gather_gemm(int64_t, int64_t, int64_t, const float*, const int32_t*, int64_t, const float*, float*,
                        const int32_t*, int64_t, bool) {
  throw std::logic_error("sparse_gather_gemm: built without AVX-512 (callers check sparse_gemm_fused())");
}
void sparse_gathered_outer(int64_t, int64_t, int64_t, const float*, const int32_t*, int64_t, const float*,
                           const int32_t*, int64_t, float*) {
  throw std::logic_error("sparse_gathered_outer: built without AVX-512 (callers check sparse_gemm_fused())");
}

#endif

}  // namespace sfa::nn::kernels
