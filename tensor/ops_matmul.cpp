// matmul: plain and batched GEMM (tensor/gemm.h: packed AVX-512 kernel for float32, Eigen for float64).
#include <omp.h>

#include <algorithm>
#include <type_traits>

#include "tensor/gemm.h"

#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tensor/parallel.h"

namespace sfa {

namespace {

// C[M,N] = op(A) · op(B), all operands contiguous row-major (tensor/gemm.h does the work).
template <class T>
void gemm(bool ta, bool tb, int64_t M, int64_t N, int64_t K, const T* A, const T* B, T* C, bool accumulate) {
  const int64_t lda = ta ? M : K, ldb = tb ? K : N;
  if constexpr (std::is_same_v<T, float>) gemm_f32(ta, tb, M, N, K, A, lda, B, ldb, C, N, accumulate);
  else gemm_f64(ta, tb, M, N, K, A, lda, B, ldb, C, N, accumulate);
}
template <class T>
void gemm_serial(bool ta, bool tb, int64_t M, int64_t N, int64_t K, const T* A, const T* B, T* C) {
  const int64_t lda = ta ? M : K, ldb = tb ? K : N;
  if constexpr (std::is_same_v<T, float>) gemm_f32_serial(ta, tb, M, N, K, A, lda, B, ldb, C, N, false);
  else gemm_f64(ta, tb, M, N, K, A, lda, B, ldb, C, N, false);
}

// `count` independent GEMMs; small ones run one per thread (Eigen stays single-threaded inside OpenMP regions),
// large ones one after another with Eigen's own threads. Each output is written by one GEMM either way.
template <class T>
void batched_gemm(int64_t count, bool ta, bool tb, int64_t M, int64_t N, int64_t K, const T* A, int64_t sA,
                  const T* B, int64_t sB, T* C, int64_t sC) {
  const bool small = M * N * K < (int64_t)1 << 21;
  if (count > 1 && small) {
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < count; ++i)
      gemm_serial<T>(ta, tb, M, N, K, A + i * sA, B + i * sB, C + i * sC);
  } else {
    for (int64_t i = 0; i < count; ++i) gemm<T>(ta, tb, M, N, K, A + i * sA, B + i * sB, C + i * sC, false);
  }
}

Shape batch_of(const Shape& s) { return Shape(s.begin(), s.end() - 2); }
Shape with_batch(const Shape& batch, int64_t r, int64_t c) {
  Shape s = batch;
  s.push_back(r);
  s.push_back(c);
  return s;
}

}  // namespace

Tensor matmul(const Tensor& a_in, const Tensor& b_in) {
  check_defined("matmul", a_in);
  check_defined("matmul", b_in);
  check_same_dtype("matmul", a_in, b_in);
  if (a_in.dim() < 2 || b_in.dim() < 2)
    throw std::invalid_argument("matmul: needs operands with at least 2 dims, got " + shape_str(a_in.shape()) +
                                " and " + shape_str(b_in.shape()));
  const int64_t n = a_in.size(-2), k = a_in.size(-1), m = b_in.size(-1);
  if (b_in.size(-2) != k)
    throw std::invalid_argument("matmul: inner dims differ, " + shape_str(a_in.shape()) + " @ " +
                                shape_str(b_in.shape()));
  const Shape ba = batch_of(a_in.shape()), bb = batch_of(b_in.shape());
  const Shape bs = broadcast_shapes("matmul", ba, bb);
  const Shape os = with_batch(bs, n, m);
  const int64_t B = numel_of(bs);
  Tensor out = Tensor::empty(os, a_in.dtype());

  // A shared 2-d right operand: fold the batch into rows, one large GEMM (the Linear layer case).
  const bool fold = bb.empty();
  // Otherwise broadcast both operands to the full batch (a copy only when a batch dim really broadcasts).
  Tensor a = fold ? a_in : (ba == bs ? a_in : expand(a_in.detach(), with_batch(bs, n, k)));
  Tensor b = fold ? b_in : (bb == bs ? b_in : expand(b_in.detach(), with_batch(bs, k, m)));
  dispatch_float(a_in.dtype(), "matmul", [&](auto tag) {
    using T = decltype(tag);
    if (fold) gemm<T>(false, false, B * n, m, k, a.template data<T>(), b.template data<T>(), out.data<T>(), false);
    else batched_gemm<T>(B, false, false, n, m, k, a.template data<T>(), n * k, b.template data<T>(), k * m,
                         out.data<T>(), n * m);
  });
  if (!needs_graph({&a_in, &b_in})) return out;
  Tensor ad = b_in.requires_grad() ? a.detach() : Tensor(), bd = a_in.requires_grad() ? b.detach() : Tensor();
  const Shape sa = a_in.shape(), sb = b_in.shape();
  return record_op("matmul", out, {a_in, b_in}, [ad, bd, sa, sb, fold, B, n, m, k](const Tensor& g) {
    Tensor ga, gb;
    dispatch_float(g.dtype(), "matmul backward", [&](auto tag) {
      using T = decltype(tag);
      if (bd.defined()) {  // dA = g · Bᵀ
        ga = Tensor::empty(fold ? sa : with_batch(batch_of(g.shape()), n, k), g.dtype());
        if (fold) gemm<T>(false, true, B * n, k, m, g.data<T>(), bd.data<T>(), ga.data<T>(), false);
        else batched_gemm<T>(B, false, true, n, k, m, g.data<T>(), n * m, bd.data<T>(), k * m, ga.data<T>(), n * k);
        ga = sum_to(ga, sa);
      }
      if (ad.defined()) {  // dB = Aᵀ · g
        if (fold) {
          gb = Tensor::empty(sb, g.dtype());
          gemm<T>(true, false, k, m, B * n, ad.data<T>(), g.data<T>(), gb.data<T>(), false);
        } else {
          gb = Tensor::empty(with_batch(batch_of(g.shape()), k, m), g.dtype());
          batched_gemm<T>(B, true, false, k, m, n, ad.data<T>(), n * k, g.data<T>(), n * m, gb.data<T>(), k * m);
          gb = sum_to(gb, sb);
        }
      }
    });
    return std::vector<Tensor>{ga, gb};
  });
}

}  // namespace sfa
