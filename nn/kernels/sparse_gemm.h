// The GEMMs of sparse convolution with the gather and scatter folded in: rows of A and C are read and written
// through row indices, so no gathered copy and no packing of A is made (the packing cost as much as the
// multiply-adds: K = Cin is short). Each element is the same sum, in the same order, as tensor/gemm.h's gemm_f32
// on the gathered blocks (its k-blocking, one FMA chain per block from zero, the partial added to C), so these
// change no bit of a result (tests/nn_sparse/test_sparse_gemm.cpp). Single-threaded: the callers parallelise over
// row blocks or taps. Built for AVX-512 only; elsewhere `sparse_gemm_fused()` is false and the callers gather.
#pragma once
#include <cstdint>

namespace sfa::nn::kernels {

constexpr bool sparse_gemm_fused() {
#if defined(__AVX512F__)
  return true;
#else
  return false;
#endif
}

// The depth of one k-block of gemm_f32: a product with K above it sums in several blocks, so "C += gathered
// product" equals gemm-into-a-buffer-then-add only for K ≤ this (the callers check).
constexpr int64_t kSparseGemmBlockK = 384;

// W (K×N, or with trans_w N×K read transposed) packed for sparse_gather_gemm: 32-column panels, k-major,
// zero padded. Size: sparse_packed_weight_floats(K, N).
int64_t sparse_packed_weight_floats(int64_t K, int64_t N);
void sparse_pack_weight(const float* W, bool trans_w, int64_t K, int64_t N, float* packed);

// For p < n: C[crow[p]] = A[arow[p]] · W (+ C[crow[p]] when accumulate); a null arow / crow means row p itself.
// A rows hold K floats at stride lda, C rows N floats at stride ldc; `packed` from sparse_pack_weight.
void sparse_gather_gemm(int64_t n, int64_t N, int64_t K, const float* A, const int32_t* arow, int64_t lda,
                        const float* packed, float* C, const int32_t* crow, int64_t ldc, bool accumulate);

// G [M, N] = Σ_p A[arow[p]]ᵀ · B[brow[p]] over p < n (the weight gradient of one tap): A rows of M floats at
// stride lda, B rows of N floats at stride ldb; G row-major (ld N), overwritten.
void sparse_gathered_outer(int64_t n, int64_t M, int64_t N, const float* A, const int32_t* arow, int64_t lda,
                           const float* B, const int32_t* brow, int64_t ldb, float* G);

}  // namespace sfa::nn::kernels
