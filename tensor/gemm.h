// fp32 GEMM for the engine: C = op(A)·op(B) (+ C when accumulate), row-major with leading dimensions.
// A BLIS-style blocked product: B and A are packed into panels, an AVX-512 12×32 register-tile micro-kernel does
// the multiply-adds, and OpenMP threads share each packed B block while splitting the rows of C. Every C element
// accumulates over k in the same order whatever the thread count, so results are thread-count independent.
// float64 (used by the gradient checks) goes through Eigen.
#pragma once
#include <cstdint>

namespace sfa {

// op(A) is M×K: A is stored [M, lda] (or [K, lda] when trans_a). op(B) is K×N: B is [K, ldb] (or [N, ldb]).
void gemm_f32(bool trans_a, bool trans_b, int64_t M, int64_t N, int64_t K, const float* A, int64_t lda,
              const float* B, int64_t ldb, float* C, int64_t ldc, bool accumulate);
void gemm_f64(bool trans_a, bool trans_b, int64_t M, int64_t N, int64_t K, const double* A, int64_t lda,
              const double* B, int64_t ldb, double* C, int64_t ldc, bool accumulate);

// Same product on the calling thread only (for callers that parallelise over many small products themselves).
void gemm_f32_serial(bool trans_a, bool trans_b, int64_t M, int64_t N, int64_t K, const float* A, int64_t lda,
                     const float* B, int64_t ldb, float* C, int64_t ldc, bool accumulate);

}  // namespace sfa
