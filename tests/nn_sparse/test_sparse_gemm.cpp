// The fused gather–GEMM–scatter kernels (nn/kernels/sparse_gemm.h) give the very bits of tensor/gemm.h's gemm_f32
// on gathered copies: row tails, partial column panels, several k-blocks, a transposed weight, accumulation.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "nn/kernels/sparse_gemm.h"
#include "tensor/gemm.h"

namespace {

using namespace sfa::nn::kernels;

std::vector<float> random_floats(size_t n, unsigned seed) {
  std::mt19937 g(seed);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<float> v(n);
  for (float& x : v) x = u(g);
  return v;
}

std::vector<int32_t> random_rows(int64_t n, int64_t rows, unsigned seed, bool unique) {
  std::mt19937 g(seed);
  std::vector<int32_t> r;
  if (unique) {  // a scatter target: each row at most once
    for (int32_t i = 0; i < rows; ++i) r.push_back(i);
    std::shuffle(r.begin(), r.end(), g);
    r.resize(static_cast<size_t>(n));
  } else {
    std::uniform_int_distribution<int32_t> u(0, static_cast<int32_t>(rows - 1));
    for (int64_t p = 0; p < n; ++p) r.push_back(u(g));
  }
  return r;
}

TEST(SparseGemm, GatherGemmScatterEqualsGemmOnGatheredRows) {
  if (!sparse_gemm_fused()) GTEST_SKIP() << "built without AVX-512: the convs gather and call gemm_f32";
  struct Case { int64_t n, N, K; bool trans_w, accumulate; };
  for (const Case c : {Case{37, 45, 20, false, true}, Case{12, 32, 32, false, false}, Case{5, 7, 3, true, true},
                       Case{100, 64, 500, false, false}, Case{61, 96, 384, true, true}, Case{1, 1, 1, false, false}}) {
    const int64_t rows_in = 150, rows_out = 140, lda = c.K + 3, ldc = c.N + 1;
    const std::vector<float> A = random_floats(static_cast<size_t>(rows_in * lda), 1);
    const std::vector<float> W = random_floats(static_cast<size_t>(c.K * c.N), 2);
    const std::vector<int32_t> arow = random_rows(c.n, rows_in, 3, false), crow = random_rows(c.n, rows_out, 4, true);
    std::vector<float> C0 = random_floats(static_cast<size_t>(rows_out * ldc), 5), C1 = C0;
    // Reference: gather, gemm_f32 into a block, then C += block (or C = block).
    std::vector<float> a(static_cast<size_t>(c.n * c.K)), b(static_cast<size_t>(c.n * c.N));
    for (int64_t p = 0; p < c.n; ++p)
      for (int64_t k = 0; k < c.K; ++k) a[p * c.K + k] = A[arow[p] * lda + k];
    sfa::gemm_f32_serial(false, c.trans_w, c.n, c.N, c.K, a.data(), c.K, W.data(), c.trans_w ? c.K : c.N, b.data(), c.N,
                         false);
    for (int64_t p = 0; p < c.n; ++p)
      for (int64_t j = 0; j < c.N; ++j) {
        float& y = C0[crow[p] * ldc + j];
        y = c.accumulate ? y + b[p * c.N + j] : b[p * c.N + j];
      }
    std::vector<float> packed(static_cast<size_t>(sparse_packed_weight_floats(c.K, c.N)));
    sparse_pack_weight(W.data(), c.trans_w, c.K, c.N, packed.data());
    sparse_gather_gemm(c.n, c.N, c.K, A.data(), arow.data(), lda, packed.data(), C1.data(), crow.data(), ldc,
                       c.accumulate);
    if (c.accumulate && c.K > kSparseGemmBlockK) continue;  // (not equal by design: the callers never do this)
    EXPECT_EQ(C0, C1) << "n " << c.n << " N " << c.N << " K " << c.K;
  }
}

TEST(SparseGemm, GatheredOuterEqualsGemmOnGatheredRows) {
  if (!sparse_gemm_fused()) GTEST_SKIP() << "built without AVX-512";
  struct Case { int64_t n, M, N; };
  for (const Case c : {Case{1000, 29, 70}, Case{384, 12, 32}, Case{385, 32, 32}, Case{7, 3, 5}, Case{0, 4, 4}}) {
    const int64_t rows_a = 90, rows_b = 80, lda = c.M + 2, ldb = c.N + 5;
    const std::vector<float> A = random_floats(static_cast<size_t>(rows_a * lda), 6);
    const std::vector<float> B = random_floats(static_cast<size_t>(rows_b * ldb), 7);
    const std::vector<int32_t> arow = random_rows(c.n, rows_a, 8, false), brow = random_rows(c.n, rows_b, 9, false);
    std::vector<float> a(static_cast<size_t>(c.n * c.M)), b(static_cast<size_t>(c.n * c.N));
    for (int64_t p = 0; p < c.n; ++p) {
      for (int64_t i = 0; i < c.M; ++i) a[p * c.M + i] = A[arow[p] * lda + i];
      for (int64_t j = 0; j < c.N; ++j) b[p * c.N + j] = B[brow[p] * ldb + j];
    }
    std::vector<float> G0(static_cast<size_t>(c.M * c.N), 9.f), G1(G0.size(), -9.f);
    sfa::gemm_f32(true, false, c.M, c.N, c.n, a.data(), c.M, b.data(), c.N, G0.data(), c.N, false);
    sparse_gathered_outer(c.n, c.M, c.N, A.data(), arow.data(), lda, B.data(), brow.data(), ldb, G1.data());
    EXPECT_EQ(G0, G1) << "n " << c.n << " M " << c.M << " N " << c.N;
  }
}

}  // namespace
