// Internal kernels shared by the op files: elementwise maps over contiguous data and the broadcasting loop.
// Not part of the public API (ops.h is).
#pragma once
#include <array>

#include "tensor/parallel.h"
#include "tensor/tensor.h"

namespace sfa::detail {

// out[i] = f(x[i])
template <class T, class F>
Tensor map1(const Tensor& x, F f) {
  Tensor out = Tensor::empty(x.shape(), x.dtype());
  const T* px = x.data<T>();
  T* po = out.data<T>();
  parallel_for(x.numel(), kGrainSize, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) po[i] = f(px[i]);
  });
  return out;
}

// out[i] = f(x[i], y[i]) for two tensors of the same shape (used by backward passes)
template <class T, class F>
Tensor map2(const Tensor& x, const Tensor& y, F f) {
  Tensor out = Tensor::empty(x.shape(), x.dtype());
  const T* px = x.data<T>();
  const T* py = y.data<T>();
  T* po = out.data<T>();
  parallel_for(x.numel(), kGrainSize, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) po[i] = f(px[i], py[i]);
  });
  return out;
}

// The broadcasting loop: out (shape `os`) [o] = f(in_0[..], ..., in_{N-1}[..]) with NumPy broadcasting.
// Rows of the last dim are the unit of work: one index decode per row, a strided inner loop.
template <class T, size_t N, class F>
void broadcast_loop(const std::array<const T*, N>& in, const std::array<Shape, N>& shapes, const Shape& os, T* out,
                    F f) {
  const int64_t n = numel_of(os);
  if (n == 0) return;
  bool same = true;
  for (size_t k = 0; k < N; ++k) same = same && shapes[k] == os;
  if (same) {
    parallel_for(n, kGrainSize, [&](int64_t b, int64_t e) {
      for (int64_t i = b; i < e; ++i) {
        std::array<T, N> v;
        for (size_t k = 0; k < N; ++k) v[k] = in[k][i];
        out[i] = std::apply(f, v);
      }
    });
    return;
  }
  const int nd = (int)os.size();
  std::array<std::vector<int64_t>, N> st;
  for (size_t k = 0; k < N; ++k) st[k] = broadcast_strides(shapes[k], os);
  const int64_t inner = nd ? os[nd - 1] : 1;
  const int64_t rows = n / inner;
  parallel_for(rows, std::max<int64_t>(1, kGrainSize / inner), [&](int64_t rb, int64_t re) {
    for (int64_t r = rb; r < re; ++r) {
      std::array<int64_t, N> off{}, inc{};
      int64_t rem = r;
      for (int d = nd - 2; d >= 0; --d) {
        const int64_t idx = rem % os[d];
        rem /= os[d];
        for (size_t k = 0; k < N; ++k) off[k] += idx * st[k][d];
      }
      for (size_t k = 0; k < N; ++k) inc[k] = nd ? st[k][nd - 1] : 0;
      T* o = out + r * inner;
      for (int64_t j = 0; j < inner; ++j) {
        std::array<T, N> v;
        for (size_t k = 0; k < N; ++k) v[k] = in[k][off[k] + j * inc[k]];
        o[j] = std::apply(f, v);
      }
    }
  });
}

}  // namespace sfa::detail
