#include "tensor/gemm.h"

#include <Eigen/Core>
#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace sfa {

namespace {

constexpr int64_t MR = 12, NR = 32;     // register tile: 12 rows × two 16-float vectors = 24 accumulators
constexpr int64_t KC = 384;             // k-depth of a packed block (A panel 12×384 floats = 18 KB, in L1)
constexpr int64_t MC_MAX = 192;         // rows of a packed A block (192×384×4 = 288 KB, in L2)
constexpr int64_t NC = 3072;            // columns of a packed B block (384×3072×4 = 4.5 MB, in L3)

// A growable 64-byte aligned scratch buffer.
struct Scratch {
  float* p = nullptr;
  size_t n = 0;
  float* get(size_t need) {
    if (need > n) {
      std::free(p);
      n = need;
      p = static_cast<float*>(std::aligned_alloc(64, ((need * 4 + 63) / 64) * 64));
    }
    return p;
  }
  ~Scratch() { std::free(p); }
};

// Element (i, j) of op(X) stored row-major with leading dimension ld.
inline float at(const float* X, int64_t ld, bool trans, int64_t i, int64_t j) {
  return trans ? X[j * ld + i] : X[i * ld + j];
}

// Pack rows [i0, i0+mc) × k [p0, p0+kc) of op(A) into MR-row panels, k-major inside a panel, zero padded.
void pack_a(const float* A, int64_t lda, bool ta, int64_t i0, int64_t mc, int64_t p0, int64_t kc, float* dst) {
  for (int64_t ip = 0; ip < mc; ip += MR) {
    const int64_t rows = std::min(MR, mc - ip);
    for (int64_t k = 0; k < kc; ++k) {
      float* d = dst + ip * kc + k * MR;
      if (!ta) {
        for (int64_t i = 0; i < rows; ++i) d[i] = A[(i0 + ip + i) * lda + p0 + k];
      } else {  // op(A)(i, k) = A[k, i]: a contiguous run
        std::memcpy(d, A + (p0 + k) * lda + i0 + ip, rows * sizeof(float));
      }
      for (int64_t i = rows; i < MR; ++i) d[i] = 0.f;
    }
  }
}

// Pack NR-column panel `q` of op(B) rows [p0, p0+kc), columns [j0 + q*NR, ...) (< j_end), zero padded.
void pack_b_panel(const float* B, int64_t ldb, bool tb, int64_t p0, int64_t kc, int64_t j, int64_t j_end,
                  float* dst) {
  const int64_t cols = std::min(NR, j_end - j);
  for (int64_t k = 0; k < kc; ++k) {
    float* d = dst + k * NR;
    if (!tb && cols == NR) {
      std::memcpy(d, B + (p0 + k) * ldb + j, NR * sizeof(float));
    } else {
      for (int64_t c = 0; c < cols; ++c) d[c] = at(B, ldb, tb, p0 + k, j + c);
      for (int64_t c = cols; c < NR; ++c) d[c] = 0.f;
    }
  }
}

#if defined(__AVX512F__)
// C[0:m, 0:n] (+)= a_panel (MR×kc) · b_panel (kc×NR); m ≤ MR, n ≤ NR.
void micro_kernel(int64_t kc, const float* __restrict a, const float* __restrict b, float* C, int64_t ldc,
                  bool accumulate, int64_t m, int64_t n) {
  __m512 c0[MR], c1[MR];
#pragma GCC unroll 12
  for (int i = 0; i < MR; ++i) c0[i] = _mm512_setzero_ps(), c1[i] = _mm512_setzero_ps();
  for (int64_t k = 0; k < kc; ++k) {
    const __m512 b0 = _mm512_load_ps(b + k * NR), b1 = _mm512_load_ps(b + k * NR + 16);
    const float* ak = a + k * MR;
#pragma GCC unroll 12
    for (int i = 0; i < MR; ++i) {
      const __m512 ai = _mm512_set1_ps(ak[i]);
      c0[i] = _mm512_fmadd_ps(ai, b0, c0[i]);
      c1[i] = _mm512_fmadd_ps(ai, b1, c1[i]);
    }
  }
  if (m == MR && n == NR) {
#pragma GCC unroll 12
    for (int i = 0; i < MR; ++i) {
      float* row = C + i * ldc;
      if (accumulate) {
        c0[i] = _mm512_add_ps(c0[i], _mm512_loadu_ps(row));
        c1[i] = _mm512_add_ps(c1[i], _mm512_loadu_ps(row + 16));
      }
      _mm512_storeu_ps(row, c0[i]);
      _mm512_storeu_ps(row + 16, c1[i]);
    }
    return;
  }
  alignas(64) float tile[MR * NR];
  for (int i = 0; i < MR; ++i) _mm512_store_ps(tile + i * NR, c0[i]), _mm512_store_ps(tile + i * NR + 16, c1[i]);
  for (int64_t i = 0; i < m; ++i)
    for (int64_t j = 0; j < n; ++j) C[i * ldc + j] = accumulate ? C[i * ldc + j] + tile[i * NR + j] : tile[i * NR + j];
}
#else
void micro_kernel(int64_t kc, const float* a, const float* b, float* C, int64_t ldc, bool accumulate, int64_t m,
                  int64_t n) {
  float tile[MR * NR] = {};
  for (int64_t k = 0; k < kc; ++k)
    for (int64_t i = 0; i < MR; ++i)
      for (int64_t j = 0; j < NR; ++j) tile[i * NR + j] += a[k * MR + i] * b[k * NR + j];
  for (int64_t i = 0; i < m; ++i)
    for (int64_t j = 0; j < n; ++j) C[i * ldc + j] = accumulate ? C[i * ldc + j] + tile[i * NR + j] : tile[i * NR + j];
}
#endif

// One packed A block (mc rows) times the packed B block (nc columns) into C.
void macro_kernel(int64_t mc, int64_t nc, int64_t kc, const float* pa, const float* pb, float* C, int64_t ldc,
                  bool accumulate) {
  for (int64_t jp = 0; jp < nc; jp += NR)
    for (int64_t ip = 0; ip < mc; ip += MR)
      micro_kernel(kc, pa + ip * kc, pb + jp * kc, C + ip * ldc + jp, ldc, accumulate, std::min(MR, mc - ip),
                   std::min(NR, nc - jp));
}

void gemm_blocked(bool ta, bool tb, int64_t M, int64_t N, int64_t K, const float* A, int64_t lda, const float* B,
                  int64_t ldb, float* C, int64_t ldc, bool accumulate, int threads) {
  if (M <= 0 || N <= 0) return;
  if (K <= 0) {
    if (!accumulate)
      for (int64_t i = 0; i < M; ++i) std::fill(C + i * ldc, C + i * ldc + N, 0.f);
    return;
  }
  // Row blocks of at most MC_MAX rows, their count a multiple of the thread count so the threads get equal
  // work (512 rows on 2 threads: 4 × 128, not 192 + 192 + 128), each rounded up to whole register tiles.
  int64_t n_blocks_m = (M + MC_MAX - 1) / MC_MAX;
  n_blocks_m = (n_blocks_m + threads - 1) / threads * threads;
  const int64_t mc_blk = ((M + n_blocks_m - 1) / n_blocks_m + MR - 1) / MR * MR;
  n_blocks_m = (M + mc_blk - 1) / mc_blk;
  // Equal k blocks too (K = 512: 256 + 256 rather than 384 + 128), the packed panels staying ≤ KC deep.
  const int64_t k_blocks = (K + KC - 1) / KC;
  const int64_t kc_blk = (K + k_blocks - 1) / k_blocks;
  static thread_local Scratch b_scratch;  // owned by the calling thread, shared with its workers
  float* pb = b_scratch.get(size_t(KC) * ((std::min(NC, N) + NR - 1) / NR * NR));

#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    static thread_local Scratch a_scratch;
    float* pa = a_scratch.get(size_t(MC_MAX) * KC);
    for (int64_t jc = 0; jc < N; jc += NC) {
      const int64_t nc = std::min(NC, N - jc);
      const int64_t panels = (nc + NR - 1) / NR;
      for (int64_t pc = 0; pc < K; pc += kc_blk) {
        const int64_t kc = std::min(kc_blk, K - pc);
        const bool acc = accumulate || pc > 0;
#pragma omp for schedule(static)
        for (int64_t q = 0; q < panels; ++q) pack_b_panel(B, ldb, tb, pc, kc, jc + q * NR, jc + nc, pb + q * NR * kc);
        // (implicit barrier: the B block is complete)
#pragma omp for schedule(static)
        for (int64_t ib = 0; ib < n_blocks_m; ++ib) {
          const int64_t ic = ib * mc_blk, mc = std::min(mc_blk, M - ic);
          pack_a(A, lda, ta, ic, mc, pc, kc, pa);
          macro_kernel(mc, nc, kc, pa, pb, C + ic * ldc + jc, ldc, acc);
        }
        // (implicit barrier: nobody still reads the B block when the next one is packed)
      }
    }
  }
}

}  // namespace

void gemm_f32(bool ta, bool tb, int64_t M, int64_t N, int64_t K, const float* A, int64_t lda, const float* B,
              int64_t ldb, float* C, int64_t ldc, bool accumulate) {
  int threads = omp_in_parallel() ? 1 : omp_get_max_threads();
  if (2.0 * M * N * K < 2e6) threads = 1;  // too small to pay for waking threads
  threads = (int)std::min<int64_t>(threads, (M + MR - 1) / MR);
  gemm_blocked(ta, tb, M, N, K, A, lda, B, ldb, C, ldc, accumulate, std::max(threads, 1));
}

void gemm_f32_serial(bool ta, bool tb, int64_t M, int64_t N, int64_t K, const float* A, int64_t lda, const float* B,
                     int64_t ldb, float* C, int64_t ldc, bool accumulate) {
  gemm_blocked(ta, tb, M, N, K, A, lda, B, ldb, C, ldc, accumulate, 1);
}

void gemm_f64(bool ta, bool tb, int64_t M, int64_t N, int64_t K, const double* A, int64_t lda, const double* B,
              int64_t ldb, double* C, int64_t ldc, bool accumulate) {
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Stride = Eigen::OuterStride<>;
  Eigen::Map<const Mat, 0, Stride> a(A, ta ? K : M, ta ? M : K, Stride(lda));
  Eigen::Map<const Mat, 0, Stride> b(B, tb ? N : K, tb ? K : N, Stride(ldb));
  Eigen::Map<Mat, 0, Stride> c(C, M, N, Stride(ldc));
  if (!accumulate) c.setZero();
  if (!ta && !tb) c.noalias() += a * b;
  else if (ta && !tb) c.noalias() += a.transpose() * b;
  else if (!ta && tb) c.noalias() += a * b.transpose();
  else c.noalias() += a.transpose() * b.transpose();
}

}  // namespace sfa
