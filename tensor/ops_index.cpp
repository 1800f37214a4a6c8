// Indexing: index_select, gather, scatter_add (PyTorch semantics). Index tensors are int64 and range-checked
// before any read. Scatters are parallel over "fibers" (all positions but the indexed dim), which never write the
// same output element, so results are identical for any thread count.
#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tensor/parallel.h"

namespace sfa {

namespace {

void check_index(const char* op, const Tensor& index, int64_t bound, const Shape& xshape, int dim) {
  check_defined(op, index);
  if (index.dtype() != DType::I64)
    throw std::invalid_argument(std::string(op) + ": index must be int64, got " + dtype_name(index.dtype()));
  const int64_t* p = index.data<int64_t>();
  for (int64_t i = 0; i < index.numel(); ++i)
    if (p[i] < 0 || p[i] >= bound)
      throw std::out_of_range(std::string(op) + ": index " + std::to_string(p[i]) + " out of range [0, " +
                              std::to_string(bound) + ") for dim " + std::to_string(dim) + " of " +
                              shape_str(xshape));
}


// gather/scatter addressing: for every element of `index` (shape is), the offset in a tensor of shape xs whose
// coordinate along dim is replaced by the index value. Visits fibers in parallel, each fiber along dim in order.
template <class F>
void for_each_indexed(const Shape& is, const Shape& xs, int dim, const int64_t* idx, F f) {
  const int nd = (int)is.size();
  const Shape xst = contiguous_strides(xs), ist = contiguous_strides(is);
  const Around ai = around(is, dim);
  parallel_for(ai.outer * ai.inner, 256, [&](int64_t b, int64_t e) {
    for (int64_t fib = b; fib < e; ++fib) {
      // base offsets of this fiber in index space and x space
      int64_t rem = fib, ibase = 0, xbase = 0;
      for (int d = nd - 1; d >= 0; --d) {
        if (d == dim) continue;
        const int64_t c = rem % is[d];
        rem /= is[d];
        ibase += c * ist[d];
        xbase += c * xst[d];
      }
      for (int64_t j = 0; j < ai.D; ++j) {
        const int64_t io = ibase + j * ist[dim];
        f(io, xbase + idx[io] * xst[dim]);
      }
    }
  });
}

void check_gather_shapes(const char* op, const Tensor& x, int dim, const Tensor& index) {
  if (index.dim() != x.dim())
    throw std::invalid_argument(std::string(op) + ": index " + shape_str(index.shape()) + " and input " +
                                shape_str(x.shape()) + " must have the same number of dims");
  for (int d = 0; d < x.dim(); ++d)
    if (d != dim && index.shape()[d] > x.shape()[d])
      throw std::invalid_argument(std::string(op) + ": index " + shape_str(index.shape()) + " is larger than input " +
                                  shape_str(x.shape()) + " in dim " + std::to_string(d));
}

}  // namespace

Tensor index_select(const Tensor& x, int dim_in, const Tensor& index) {
  check_defined("index_select", x);
  const int dim = normalize_dim("index_select", dim_in, x.dim());
  if (index.defined() && index.dim() != 1)
    throw std::invalid_argument("index_select: index must be 1-d, got " + shape_str(index.shape()));
  check_index("index_select", index, x.shape()[dim], x.shape(), dim);
  const Around a = around(x.shape(), dim);
  const int64_t L = index.numel();
  Shape os = x.shape();
  os[dim] = L;
  Tensor out = Tensor::empty(os, x.dtype());
  const int64_t* pi = index.data<int64_t>();
  dispatch_all(x.dtype(), [&](auto tag) {
    using T = decltype(tag);
    const T* px = x.data<T>();
    T* po = out.data<T>();
    parallel_for(a.outer * L, std::max<int64_t>(1, kGrainSize / std::max<int64_t>(a.inner, 1)),
                 [&](int64_t b, int64_t e) {
                   for (int64_t r = b; r < e; ++r) {
                     const int64_t o = r / L, j = r % L;
                     const T* src = px + (o * a.D + pi[j]) * a.inner;
                     T* dst = po + r * a.inner;
                     for (int64_t i = 0; i < a.inner; ++i) dst[i] = src[i];
                   }
                 });
  });
  const Shape xs = x.shape();
  return record_op("index_select", out, {x}, [index, xs, dim](const Tensor& g) {
    // index_add: parallel over (outer, inner-column blocks); each thread walks all selected rows in order.
    const Around a = around(xs, dim);
    const int64_t L = index.numel();
    const int64_t* pi = index.data<int64_t>();
    Tensor gx = Tensor::zeros(xs, g.dtype());
    dispatch_float(g.dtype(), "index_select backward", [&](auto tag) {
      using T = decltype(tag);
      const T* pg = g.data<T>();
      T* px = gx.data<T>();
      constexpr int64_t kCols = 64;
      const int64_t col_blocks = (a.inner + kCols - 1) / kCols;
      parallel_for(a.outer * col_blocks, 1, [&](int64_t b, int64_t e) {
        for (int64_t t = b; t < e; ++t) {
          const int64_t o = t / col_blocks, c0 = (t % col_blocks) * kCols;
          const int64_t c1 = std::min(a.inner, c0 + kCols);
          for (int64_t j = 0; j < L; ++j) {
            const T* src = pg + (o * L + j) * a.inner;
            T* dst = px + (o * a.D + pi[j]) * a.inner;
            for (int64_t i = c0; i < c1; ++i) dst[i] += src[i];
          }
        }
      });
    });
    return std::vector<Tensor>{gx};
  });
}

Tensor gather(const Tensor& x, int dim_in, const Tensor& index) {
  check_defined("gather", x);
  check_defined("gather", index);
  const int dim = normalize_dim("gather", dim_in, x.dim());
  check_gather_shapes("gather", x, dim, index);
  check_index("gather", index, x.shape()[dim], x.shape(), dim);
  Tensor out = Tensor::empty(index.shape(), x.dtype());
  const int64_t* pi = index.data<int64_t>();
  dispatch_all(x.dtype(), [&](auto tag) {
    using T = decltype(tag);
    const T* px = x.data<T>();
    T* po = out.data<T>();
    for_each_indexed(index.shape(), x.shape(), dim, pi, [&](int64_t io, int64_t xo) { po[io] = px[xo]; });
  });
  const Shape xs = x.shape();
  return record_op("gather", out, {x}, [index, xs, dim](const Tensor& g) {
    return std::vector<Tensor>{scatter_add(Tensor::zeros(xs, g.dtype()), dim, index, g)};
  });
}

Tensor scatter_add(const Tensor& x, int dim_in, const Tensor& index, const Tensor& src) {
  check_defined("scatter_add", x);
  check_defined("scatter_add", src);
  check_defined("scatter_add", index);
  check_same_dtype("scatter_add", x, src);
  const int dim = normalize_dim("scatter_add", dim_in, x.dim());
  if (index.shape() != src.shape())
    throw std::invalid_argument("scatter_add: index " + shape_str(index.shape()) + " and src " +
                                shape_str(src.shape()) + " must have the same shape");
  check_gather_shapes("scatter_add", x, dim, index);
  check_index("scatter_add", index, x.shape()[dim], x.shape(), dim);
  Tensor out = x.detach().clone();
  const int64_t* pi = index.data<int64_t>();
  dispatch_float(x.dtype(), "scatter_add", [&](auto tag) {
    using T = decltype(tag);
    const T* ps = src.data<T>();
    T* po = out.data<T>();
    for_each_indexed(index.shape(), x.shape(), dim, pi, [&](int64_t io, int64_t xo) { po[xo] += ps[io]; });
  });
  return record_op("scatter_add", out, {x, src}, [index, dim](const Tensor& g) {
    return std::vector<Tensor>{g, gather(g, dim, index)};
  });
}

}  // namespace sfa
