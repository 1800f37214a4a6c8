// Shape ops: reshape (a view), permute/transpose (copies), concat/stack, narrow/slice.
#include <cstring>
#include <numeric>

#include "tensor/autograd.h"
#include "tensor/ops.h"
#include "tensor/parallel.h"

namespace sfa {

namespace {
// A new tensor header over x's storage (a view): shape changes, data does not move.
Tensor view_of(const Tensor& x, const Shape& shape, int64_t extra_offset) {
  auto impl = std::make_shared<TensorImpl>();
  impl->storage = x.impl()->storage;
  impl->offset = x.impl()->offset + extra_offset;
  impl->shape = shape;
  impl->dtype = x.dtype();
  return Tensor(std::move(impl));
}

// Copy `rows` blocks of `block` elements: dst[r*dst_stride + i] = src[r*src_stride + i].
void copy_blocks(const char* src, int64_t src_stride, char* dst, int64_t dst_stride, int64_t rows, int64_t block,
                 size_t esize) {
  parallel_for(rows, std::max<int64_t>(1, kGrainSize / std::max<int64_t>(block, 1)), [&](int64_t b, int64_t e) {
    for (int64_t r = b; r < e; ++r)
      std::memcpy(dst + r * dst_stride * esize, src + r * src_stride * esize, block * esize);
  });
}
const char* bytes_of(const Tensor& t) {
  return static_cast<const char*>(t.impl()->storage->data) + t.impl()->offset * dtype_size(t.dtype());
}
char* bytes_of(Tensor& t) {
  return static_cast<char*>(t.impl()->storage->data) + t.impl()->offset * dtype_size(t.dtype());
}
}  // namespace

Tensor reshape(const Tensor& x, Shape shape) {
  check_defined("reshape", x);
  int infer = -1;
  int64_t known = 1;
  for (int d = 0; d < (int)shape.size(); ++d) {
    if (shape[d] == -1) {
      if (infer >= 0) throw std::invalid_argument("reshape: more than one -1 in " + shape_str(shape));
      infer = d;
    } else {
      known *= shape[d];
    }
  }
  if (infer >= 0) {
    if (known == 0 || x.numel() % known != 0)
      throw std::invalid_argument("reshape: cannot reshape " + shape_str(x.shape()) + " into " + shape_str(shape));
    shape[infer] = x.numel() / known;
  }
  check_shape("reshape", shape);
  if (numel_of(shape) != x.numel())
    throw std::invalid_argument("reshape: cannot reshape " + shape_str(x.shape()) + " (" +
                                std::to_string(x.numel()) + " elements) into " + shape_str(shape));
  Tensor out = view_of(x, shape, 0);
  const Shape xs = x.shape();
  return record_op("reshape", out, {x}, [xs](const Tensor& g) { return std::vector<Tensor>{reshape(g, xs)}; });
}

Tensor unsqueeze(const Tensor& x, int dim) {
  check_defined("unsqueeze", x);
  dim = normalize_dim("unsqueeze", dim, x.dim() + 1);
  Shape s = x.shape();
  s.insert(s.begin() + dim, 1);
  return reshape(x, s);
}

Tensor squeeze(const Tensor& x, int dim) {
  check_defined("squeeze", x);
  dim = normalize_dim("squeeze", dim, x.dim());
  if (x.shape()[dim] != 1)
    throw std::invalid_argument("squeeze: dim " + std::to_string(dim) + " of " + shape_str(x.shape()) +
                                " is not 1");
  Shape s = x.shape();
  s.erase(s.begin() + dim);
  return reshape(x, s);
}

Tensor permute(const Tensor& x, const std::vector<int>& dims_in) {
  check_defined("permute", x);
  const int nd = x.dim();
  if ((int)dims_in.size() != nd)
    throw std::invalid_argument("permute: " + std::to_string(dims_in.size()) + " dims given for " +
                                shape_str(x.shape()));
  std::vector<int> dims(nd);
  std::vector<bool> used(nd, false);
  for (int i = 0; i < nd; ++i) {
    dims[i] = normalize_dim("permute", dims_in[i], nd);
    if (used[dims[i]]) throw std::invalid_argument("permute: repeated dim in permutation of " + shape_str(x.shape()));
    used[dims[i]] = true;
  }
  Shape os(nd);
  const Shape xst = contiguous_strides(x.shape());
  std::vector<int64_t> st(nd);  // input stride of each output dim
  for (int i = 0; i < nd; ++i) os[i] = x.shape()[dims[i]], st[i] = xst[dims[i]];
  Tensor out = Tensor::empty(os, x.dtype());
  dispatch_all(x.dtype(), [&](auto tag) {
    using T = decltype(tag);
    const T* px = x.data<T>();
    T* po = out.data<T>();
    const int64_t n = out.numel();
    if (n == 0) return;
    const int64_t inner = nd ? os[nd - 1] : 1, is = nd ? st[nd - 1] : 0;
    parallel_for(n / inner, std::max<int64_t>(1, kGrainSize / inner), [&](int64_t rb, int64_t re) {
      for (int64_t r = rb; r < re; ++r) {
        int64_t rem = r, off = 0;
        for (int d = nd - 2; d >= 0; --d) off += (rem % os[d]) * st[d], rem /= os[d];
        T* o = po + r * inner;
        for (int64_t j = 0; j < inner; ++j) o[j] = px[off + j * is];
      }
    });
  });
  std::vector<int> inv(nd);
  for (int i = 0; i < nd; ++i) inv[dims[i]] = i;
  return record_op("permute", out, {x}, [inv](const Tensor& g) { return std::vector<Tensor>{permute(g, inv)}; });
}

Tensor transpose(const Tensor& x, int d0, int d1) {
  check_defined("transpose", x);
  std::vector<int> dims(x.dim());
  std::iota(dims.begin(), dims.end(), 0);
  std::swap(dims[normalize_dim("transpose", d0, x.dim())], dims[normalize_dim("transpose", d1, x.dim())]);
  return permute(x, dims);
}

Tensor concat(const std::vector<Tensor>& xs, int dim_in) {
  if (xs.empty()) throw std::invalid_argument("concat: no tensors given");
  for (const Tensor& t : xs) check_defined("concat", t);
  const int nd = xs[0].dim();
  const int dim = normalize_dim("concat", dim_in, nd);
  Shape os = xs[0].shape();
  os[dim] = 0;
  for (const Tensor& t : xs) {
    check_same_dtype("concat", xs[0], t);
    bool ok = t.dim() == nd;
    for (int d = 0; ok && d < nd; ++d) ok = d == dim || t.shape()[d] == xs[0].shape()[d];
    if (!ok)
      throw std::invalid_argument("concat: shapes " + shape_str(xs[0].shape()) + " and " + shape_str(t.shape()) +
                                  " differ outside dim " + std::to_string(dim));
    os[dim] += t.shape()[dim];
  }
  Tensor out = Tensor::empty(os, xs[0].dtype());
  int64_t outer = 1, inner = 1;
  for (int d = 0; d < dim; ++d) outer *= os[d];
  for (int d = dim + 1; d < nd; ++d) inner *= os[d];
  const size_t es = dtype_size(out.dtype());
  int64_t at = 0;
  std::vector<int64_t> sizes;
  for (const Tensor& t : xs) {
    const int64_t block = t.shape()[dim] * inner;
    copy_blocks(bytes_of(t), block, bytes_of(out) + at * inner * es, os[dim] * inner, outer, block, es);
    at += t.shape()[dim];
    sizes.push_back(t.shape()[dim]);
  }
  return record_op("concat", out, xs, [sizes, dim](const Tensor& g) {
    std::vector<Tensor> gs;
    int64_t start = 0;
    for (int64_t s : sizes) gs.push_back(narrow(g, dim, start, s)), start += s;
    return gs;
  });
}

Tensor stack(const std::vector<Tensor>& xs, int dim) {
  if (xs.empty()) throw std::invalid_argument("stack: no tensors given");
  std::vector<Tensor> us;
  const int d = normalize_dim("stack", dim, xs[0].dim() + 1);
  for (const Tensor& t : xs) {
    check_defined("stack", t);
    if (t.shape() != xs[0].shape())
      throw std::invalid_argument("stack: shapes " + shape_str(xs[0].shape()) + " and " + shape_str(t.shape()) +
                                  " differ");
    us.push_back(unsqueeze(t, d));
  }
  return concat(us, d);
}

Tensor narrow(const Tensor& x, int dim_in, int64_t start, int64_t length) {
  check_defined("narrow", x);
  const int dim = normalize_dim("narrow", dim_in, x.dim());
  const int64_t D = x.shape()[dim];
  if (start < 0 || length < 0 || start + length > D)
    throw std::out_of_range("narrow: range [" + std::to_string(start) + ", " + std::to_string(start + length) +
                            ") out of bounds for dim " + std::to_string(dim) + " of " + shape_str(x.shape()));
  Shape os = x.shape();
  os[dim] = length;
  int64_t outer = 1, inner = 1;
  for (int d = 0; d < dim; ++d) outer *= os[d];
  for (int d = dim + 1; d < x.dim(); ++d) inner *= os[d];
  Tensor out;
  if (outer == 1) {
    out = view_of(x, os, start * inner);  // contiguous sub-block: no copy
  } else {
    out = Tensor::empty(os, x.dtype());
    const size_t es = dtype_size(x.dtype());
    copy_blocks(bytes_of(x) + start * inner * es, D * inner, bytes_of(out), length * inner, outer, length * inner, es);
  }
  const Shape xs = x.shape();
  return record_op("narrow", out, {x}, [xs, dim, start, length, outer, inner](const Tensor& g) {
    // Scatter the gradient back into a zero tensor of the input's shape.
    Tensor gx = Tensor::zeros(xs, g.dtype());
    const size_t es = dtype_size(g.dtype());
    copy_blocks(bytes_of(g), length * inner, bytes_of(gx) + start * inner * es, xs[dim] * inner, outer,
                length * inner, es);
    return std::vector<Tensor>{gx};
  });
}

Tensor slice(const Tensor& x, int dim, int64_t start, int64_t end) {
  check_defined("slice", x);
  const int d = normalize_dim("slice", dim, x.dim());
  if (end < start)
    throw std::out_of_range("slice: end " + std::to_string(end) + " < start " + std::to_string(start) + " on " +
                            shape_str(x.shape()));
  return narrow(x, d, start, end - start);
}

}  // namespace sfa
