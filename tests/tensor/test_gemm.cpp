// The packed fp32 GEMM against a double-precision reference on awkward shapes (not multiples of the 12×32
// tile or the 384-deep k block), all transpose combinations, accumulate mode, and 1 vs 2 threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <vector>

#include "tensor/gemm.h"

namespace {
struct Case {
  int64_t M, N, K;
};

void reference(bool ta, bool tb, const Case& c, const std::vector<float>& A, const std::vector<float>& B,
               std::vector<double>& C) {
  const int64_t lda = ta ? c.M : c.K, ldb = tb ? c.K : c.N;
  for (int64_t i = 0; i < c.M; ++i)
    for (int64_t j = 0; j < c.N; ++j) {
      double s = 0;
      for (int64_t k = 0; k < c.K; ++k)
        s += (double)(ta ? A[k * lda + i] : A[i * lda + k]) * (tb ? B[j * ldb + k] : B[k * ldb + j]);
      C[i * c.N + j] += s;
    }
}
}  // namespace

TEST(Gemm, MatchesReferenceOnEdgeShapesAndTransposes) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  for (const Case& c : {Case{1, 1, 1}, Case{13, 33, 7}, Case{12, 32, 384}, Case{25, 70, 385}, Case{200, 65, 800},
                        Case{97, 3100, 50}}) {
    for (int t = 0; t < 4; ++t) {
      const bool ta = t & 1, tb = t & 2;
      std::vector<float> A(c.M * c.K), B(c.K * c.N), C(c.M * c.N);
      for (float& v : A) v = u(rng);
      for (float& v : B) v = u(rng);
      for (float& v : C) v = u(rng);
      std::vector<double> want(C.begin(), C.end());
      reference(ta, tb, c, A, B, want);
      std::vector<float> got = C;
      sfa::gemm_f32(ta, tb, c.M, c.N, c.K, A.data(), ta ? c.M : c.K, B.data(), tb ? c.K : c.N, got.data(), c.N,
                    /*accumulate=*/true);
      double worst = 0;
      for (size_t i = 0; i < got.size(); ++i) worst = std::max(worst, std::abs(got[i] - want[i]));
      EXPECT_LT(worst, 2e-6 * c.K + 1e-5) << c.M << "x" << c.N << "x" << c.K << " ta=" << ta << " tb=" << tb;
      // overwrite mode ignores the old C
      std::vector<float> fresh(C.size(), 1e30f);
      sfa::gemm_f32(ta, tb, c.M, c.N, c.K, A.data(), ta ? c.M : c.K, B.data(), tb ? c.K : c.N, fresh.data(), c.N,
                    false);
      for (size_t i = 0; i < fresh.size(); ++i) ASSERT_NEAR(fresh[i] + C[i], got[i], 1e-4);
    }
  }
}

TEST(Gemm, IdenticalForOneAndTwoThreads) {
  const int64_t M = 517, N = 300, K = 1000;
  std::vector<float> A(M * K), B(K * N), C1(M * N), C2(M * N);
  for (size_t i = 0; i < A.size(); ++i) A[i] = std::sin(0.37f * i);
  for (size_t i = 0; i < B.size(); ++i) B[i] = std::cos(0.11f * i);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  sfa::gemm_f32(false, false, M, N, K, A.data(), K, B.data(), N, C1.data(), N, false);
  omp_set_num_threads(2);
  sfa::gemm_f32(false, false, M, N, K, A.data(), K, B.data(), N, C2.data(), N, false);
  omp_set_num_threads(saved);
  EXPECT_TRUE(C1 == C2);
}
